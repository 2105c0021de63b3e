//! The seeds' objects (seed 001: a ball, seven circular blocks for a tower — its drawer is in
//! `drawer.rs`; seed 002: a prism and a box; blocks and a cylinder for the preshapes) as data,
//! and what happens to them in a hand: held, dropped, slipping.

use nalgebra::Vector3;
use serde::Deserialize;

/// An object's shape.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case", tag = "shape")]
pub enum Shape {
    /// A ball.
    Ball {
        /// Radius, m.
        radius: f64,
    },
    /// A box.
    Cuboid {
        /// Half extents, m.
        half_extents: [f64; 3],
    },
    /// An upright cylinder (a circular block).
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Half height, m.
        half_height: f64,
    },
    /// A triangular prism lying on a rectangular face (seed 002), its edges along y.
    Prism {
        /// Triangle side, m.
        side: f64,
        /// Half length, m.
        half_length: f64,
    },
}

impl Shape {
    /// Height of the object's centre above its resting face, m.
    pub fn rest_height(&self) -> f64 {
        match *self {
            Shape::Ball { radius } => radius,
            Shape::Cuboid { half_extents } => half_extents[2],
            Shape::Cylinder { half_height, .. } => half_height,
            Shape::Prism { .. } => 0.0,
        }
    }

    /// Radius of the smallest upright cylinder about the centre that holds its footprint on
    /// the table, m.
    pub fn footprint_radius(&self) -> f64 {
        match *self {
            Shape::Ball { radius } | Shape::Cylinder { radius, .. } => radius,
            Shape::Cuboid {
                half_extents: [x, y, _],
            } => x.hypot(y),
            Shape::Prism { side, half_length } => (side / 2.0).hypot(half_length),
        }
    }

    /// Height of a flat-topped object, something else can stand on (None: a ball or a prism),
    /// m.
    pub fn stack_height(&self) -> Option<f64> {
        match *self {
            Shape::Cuboid { half_extents } => Some(2.0 * half_extents[2]),
            Shape::Cylinder { half_height, .. } => Some(2.0 * half_height),
            Shape::Ball { .. } | Shape::Prism { .. } => None,
        }
    }
}

/// An object on the table.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    /// Name.
    pub name: String,
    /// Shape.
    #[serde(flatten)]
    pub shape: Shape,
    /// Mass, kg.
    pub mass: f64,
    /// Where it rests: x, y on the table (m); z is its resting height unless given.
    pub at: [f64; 2],
    /// Height of its base above the table top, m (0: on the table).
    #[serde(default)]
    pub base_z: f64,
    /// Coulomb friction coefficient.
    #[serde(default = "default_friction")]
    pub friction: f64,
    /// Fixed in place (a wall, a cabinet) instead of free.
    #[serde(default)]
    pub fixed: bool,
    /// Angular damping, 1/s: stands in for rolling resistance, which the engine does not
    /// model (a ball let go on the table rolls on for ever). A ball rolling on the table slows
    /// as e^(−2kt/7): from `v` it rolls `3.5 v / k` further (0: none).
    #[serde(default)]
    pub rolling_damping: f64,
}

fn default_friction() -> f64 {
    0.8
}

/// What happened to one object so far.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ObjectEvents {
    /// Whether the hand holds it now (touched by two fingers or more, or a finger and the
    /// palm, and standing on nothing: off the table and off every other object).
    pub held: bool,
    /// Times it fell from the hand: held, then touching no finger while standing on nothing.
    pub drops: u32,
    /// Times it slipped: held, and moved more than [`SLIP_M`] relative to the palm while
    /// still held.
    pub slips: u32,
    /// Longest time it was held without a break, s.
    pub longest_hold_s: f64,
    /// How long the current hold has lasted, s.
    pub hold_s: f64,
}

/// How far an object's axis (its frame's z) at `pose` stands from upright, deg: 0 standing
/// as it was set on the table, 90 on its side.
pub fn tilt_deg(pose: &nalgebra::Isometry3<f64>) -> f64 {
    (pose.rotation * Vector3::z())
        .z
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees()
}

/// A held object moving this far relative to the palm counts as a slip, m.
pub const SLIP_M: f64 = 0.005;

/// Tracks [`ObjectEvents`] from what touches the object each step.
#[derive(Debug, Clone, Default)]
pub struct GraspMonitor {
    /// The events.
    pub events: ObjectEvents,
    /// The object's position in the palm frame when the hold began (or after the last slip).
    anchor: Option<Vector3<f64>>,
}

impl GraspMonitor {
    /// One step: which fingers touch it, whether the palm does, whether it stands on something
    /// (the table or another object), where it is in the palm frame, the step length.
    pub fn update(
        &mut self,
        fingers_touching: usize,
        palm_touching: bool,
        supported: bool,
        in_palm: Vector3<f64>,
        dt: f64,
    ) {
        let contacts = fingers_touching + usize::from(palm_touching);
        let held = contacts >= 2 && fingers_touching >= 1 && !supported;
        let e = &mut self.events;
        if held {
            e.hold_s += dt;
            e.longest_hold_s = e.longest_hold_s.max(e.hold_s);
            match self.anchor {
                None => self.anchor = Some(in_palm),
                Some(a) if (in_palm - a).norm() > SLIP_M => {
                    e.slips += 1;
                    self.anchor = Some(in_palm);
                }
                Some(_) => {}
            }
        } else if e.held {
            // The hold ended: standing on something again is a release, anything else a drop —
            // once it touches no finger.
            if !supported && fingers_touching == 0 {
                e.drops += 1;
            }
            e.hold_s = 0.0;
            self.anchor = None;
        }
        if !held && (supported || fingers_touching == 0) {
            e.held = false;
        } else if held {
            e.held = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tilt_is_the_angle_of_the_objects_axis_from_upright() {
        use nalgebra::Isometry3;
        let turned = |axis: Vector3<f64>, deg: f64| {
            Isometry3::new(Vector3::new(0.3, -0.2, 0.1), axis * deg.to_radians())
        };
        assert!(
            tilt_deg(&turned(Vector3::z(), 70.0)).abs() < 1e-9,
            "a turn about z"
        );
        assert!((tilt_deg(&turned(Vector3::x(), 30.0)) - 30.0).abs() < 1e-9);
        assert!((tilt_deg(&turned(Vector3::y(), 90.0)) - 90.0).abs() < 1e-9);
        assert!((tilt_deg(&turned(Vector3::x(), 180.0)) - 180.0).abs() < 1e-9);
    }

    #[test]
    fn a_hold_that_ends_in_the_air_is_a_drop_and_on_the_table_is_not() {
        let mut m = GraspMonitor::default();
        let at = Vector3::zeros();
        m.update(2, false, false, at, 0.01);
        assert!(m.events.held);
        m.update(0, false, false, at, 0.01);
        assert_eq!(m.events.drops, 1);
        assert!(!m.events.held);
        let mut m = GraspMonitor::default();
        m.update(3, true, false, at, 0.01);
        m.update(3, true, true, at, 0.01);
        assert_eq!(m.events.drops, 0);
        // One finger alone never holds (it only pushes).
        let mut m = GraspMonitor::default();
        m.update(1, false, false, at, 0.01);
        assert!(!m.events.held);
    }

    #[test]
    fn moving_in_the_hand_is_a_slip() {
        let mut m = GraspMonitor::default();
        m.update(2, false, false, Vector3::zeros(), 0.01);
        m.update(2, false, false, Vector3::new(0.0, 0.0, -0.004), 0.01);
        assert_eq!(m.events.slips, 0);
        m.update(2, false, false, Vector3::new(0.0, 0.0, -0.006), 0.01);
        assert_eq!(m.events.slips, 1);
        assert!((m.events.longest_hold_s - 0.03).abs() < 1e-12);
    }
}
