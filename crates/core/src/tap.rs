//! The recording hook: every pipeline stage hands its output to a [`Tap`].
//!
//! A tap receives borrowed slices and must not block; the recorder (MCAP) copies what it needs
//! into its own buffers. The default [`NullTap`] compiles to nothing, so an unrecorded loop
//! pays nothing.

use crate::Hand;

/// A stage of the pipeline whose output a tap can see.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Stage {
    /// Raw glove sensor values, device units.
    GloveRaw(Hand),
    /// Low-pass filtered glove values, device units.
    GloveFiltered(Hand),
    /// Normalised flexion, −1 (straight) … +1 (fully bent), seed 000 Eq. (1)–(2).
    Normalised(Hand),
    /// Controller output per joint, before the supervisor, rad/s.
    ControllerOutput,
    /// Supervisor decision flags per joint (see `gauntlet-safety`'s `Decision`).
    SupervisorDecision,
    /// Command sent to the robot, rad/s.
    Command,
    /// Measured joint positions, rad.
    RobotPosition,
    /// Measured joint velocities, rad/s.
    RobotVelocity,
    /// Gripper: opening command (0 open … 1 closed) and whether an object is held.
    Gripper,
    /// Position of the manipulated object in the robot's base frame, m (x, y, z).
    ObjectPosition,
}

/// Receives each stage's output as it is produced.
pub trait Tap {
    /// Called once per stage output; `t` is the scenario clock in seconds.
    fn record(&mut self, stage: Stage, t: f64, values: &[f64]);
}

/// A tap that drops everything.
#[derive(Debug, Default, Clone, Copy)]
pub struct NullTap;

impl Tap for NullTap {
    #[inline(always)]
    fn record(&mut self, _stage: Stage, _t: f64, _values: &[f64]) {}
}

impl<T: Tap + ?Sized> Tap for &mut T {
    #[inline(always)]
    fn record(&mut self, stage: Stage, t: f64, values: &[f64]) {
        (**self).record(stage, t, values);
    }
}

/// Two taps in one: each record goes to both, the first first.
impl<A: Tap, B: Tap> Tap for (A, B) {
    #[inline(always)]
    fn record(&mut self, stage: Stage, t: f64, values: &[f64]) {
        self.0.record(stage, t, values);
        self.1.record(stage, t, values);
    }
}
