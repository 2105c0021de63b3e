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
    /// Supervisor decision flags per joint of robot `k` (see `gauntlet-safety`'s `Decision`).
    SupervisorDecision(u8),
    /// Command sent to robot `k`, rad/s.
    Command(u8),
    /// Measured joint state of robot `k`: its positions (rad), then its velocities (rad/s).
    JointStates(u8),
    /// Gripper: opening command (0 open … 1 closed) and whether an object is held.
    Gripper,
    /// Position of the manipulated object in the robot's base frame, m (x, y, z).
    ObjectPosition,
    /// A wrist tracker reading of robot `k`'s operator, as read: position (m) and unit
    /// quaternion, `x y z qx qy qz qw`.
    TrackerRaw(u8),
    /// The same, low-pass filtered.
    TrackerFiltered(u8),
    /// The tracker's buttons with each reading (1 pressed, 0 released; the first is the clutch).
    TrackerButtons(u8),
    /// The TCP pose the coupling asks of robot `k`, in its base frame (`x y z qx qy qz qw`).
    PoseTarget(u8),
    /// The IK solution for that target (rad), then its remaining error (m, rad).
    IkSolution(u8),
    /// The configuration guard's verdict on robot `k`'s step: reason code (0 valid), the two
    /// bodies of a contact (indices, −1 none), their distance (m, NaN none), condition number.
    GuardVerdict(u8),
    /// A servo event of robot `k`: event code, reason code, camera yaw (deg), scale.
    ServoEvent(u8),
    /// A SpaceMouse reading: its six axes, −1…1 of full scale (x y z, rx ry rz).
    SpaceMouseAxes,
    /// The SpaceMouse's buttons with each reading (1 pressed, 0 released).
    SpaceMouseButtons,
    /// A data glove's calibrated joint angles, rad (the CyberGlove's 22 sensors), of operator
    /// hand `k`.
    GloveAngles(u8),
    /// Actuator torques commanded to dexterous hand `k`, N·m, one per degree of freedom.
    HandCommand(u8),
    /// Measured state of dexterous hand `k`: angles (rad), velocities (rad/s), then the joint
    /// torques its sensors read from contact (N·m), one each per degree of freedom.
    HandState(u8),
    /// Hand `k`'s control: mode code (0 full teleoperation, 1 autonomous hold, 2 preshape,
    /// 3 grasp), then 1 per degree of freedom in torque (impedance) control, else 0.
    HandMode(u8),
    /// Forces sent to operator hand `k`'s force-feedback device, N, one per finger.
    HapticForces(u8),
    /// Pose of object `k` in the world, `x y z qx qy qz qw`.
    ObjectPose(u8),
    /// A wrist tracker reading of robot `k`'s operator before it is paired with the glove
    /// (`x y z qx qy qz qw`; `dual-hand` feeds the servo the paired pose instead).
    TrackerReading(u8),
    /// Operator hand `k`'s glove sample paired with the wrist: the skew, s (glove time to the
    /// nearest tracker reading used).
    GlovePairing(u8),
    /// The camera operator `k` is shown: 0 the world view, 1 the hand-eye view.
    Camera(u8),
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
