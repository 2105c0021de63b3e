//! A parallel gripper and an object on a table.

use gauntlet_kinematics::Chain;
use nalgebra::{Isometry3, Point3, Vector3};

/// What the workcell looks like now.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkcellState {
    /// Gripper closure, 0 open … 1 closed.
    pub closure: f64,
    /// Whether the gripper holds the object.
    pub holding: bool,
    /// Grasp point of the object in the world (robot base) frame, m.
    pub object_in_world: Point3<f64>,
    /// Tool centre point in the world frame, m.
    pub tcp_in_world: Point3<f64>,
    /// The object fell from more than the drop height.
    pub dropped: bool,
}

/// Gripper, object and table. The object rests with its grasp point at `rest_z`; the gripper
/// catches it when it closes with the TCP within `capture_radius` of the grasp point.
#[derive(Debug, Clone)]
pub struct Workcell {
    chain: Chain,
    closure: f64,
    held_offset: Option<Vector3<f64>>,
    object: Point3<f64>,
    rest_z: f64,
    capture_radius: f64,
    dropped: bool,
    tcp: Isometry3<f64>,
}

impl Workcell {
    /// Tap the gripper (closure, whether it holds the object) and the object's position.
    pub fn record(&self, t: f64, tap: &mut impl gauntlet_core::Tap) {
        let w = self.state();
        tap.record(
            gauntlet_core::Stage::Gripper,
            t,
            &[w.closure, f64::from(u8::from(w.holding))],
        );
        let o = w.object_in_world;
        tap.record(gauntlet_core::Stage::ObjectPosition, t, &[o.x, o.y, o.z]);
    }

    /// Closing or opening speed, full travel per second.
    const SPEED: f64 = 2.5;
    /// Released from higher than this above rest, the object counts as dropped.
    const DROP_HEIGHT: f64 = 0.03;

    /// A workcell with the object's grasp point at `object` (resting there) and the arm's
    /// chain from base to TCP.
    pub fn new(chain: Chain, object: Point3<f64>, capture_radius: f64) -> Self {
        Self {
            chain,
            closure: 0.0,
            held_offset: None,
            rest_z: object.z,
            object,
            capture_radius,
            dropped: false,
            tcp: Isometry3::identity(),
        }
    }

    /// Advance by `dt` with the arm at `q` and the gripper commanded closed or open.
    pub fn advance(&mut self, dt: f64, q: &[f64], close: bool) {
        self.tcp = self.chain.forward(q);
        let goal = if close { 1.0 } else { 0.0 };
        let step = Self::SPEED * dt;
        self.closure += (goal - self.closure).clamp(-step, step);
        let tcp = Point3::from(self.tcp.translation.vector);
        match self.held_offset {
            None if self.closure > 0.8
                && self.closure < 0.95
                && (tcp - self.object).norm() <= self.capture_radius =>
            {
                self.held_offset = Some(self.tcp.inverse_transform_vector(&(self.object - tcp)));
            }
            Some(offset) if self.closure < 0.5 => {
                let at = tcp + self.tcp.transform_vector(&offset);
                self.held_offset = None;
                if at.z - self.rest_z > Self::DROP_HEIGHT {
                    self.dropped = true;
                }
                // The object settles on the table under its grasp point.
                self.object = Point3::new(at.x, at.y, self.rest_z);
            }
            Some(offset) => self.object = tcp + self.tcp.transform_vector(&offset),
            None => {}
        }
    }

    /// The current state.
    pub fn state(&self) -> WorkcellState {
        WorkcellState {
            closure: self.closure,
            holding: self.held_offset.is_some(),
            object_in_world: self.object,
            tcp_in_world: Point3::from(self.tcp.translation.vector),
            dropped: self.dropped,
        }
    }
}
