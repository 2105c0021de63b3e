//! Wrist trackers: one reading is the wrist's pose and the tracker's clutch button.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};

use crate::DriverError;

/// One tracker reading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackerSample {
    /// Time of the reading, s (on the nanosecond clock).
    pub t: f64,
    /// Wrist pose in the operator's workspace frame.
    pub pose: Isometry3<f64>,
    /// The clutch button on the tracker is pressed.
    pub clutch: bool,
}

impl TrackerSample {
    /// Whether every number of the reading is finite.
    pub fn is_finite(&self) -> bool {
        let p = self.pose.translation.vector;
        let q = self.pose.rotation.coords;
        self.t.is_finite() && p.iter().chain(q.iter()).all(|v| v.is_finite())
    }

    /// The pose as `x y z qx qy qz qw` (what recordings store).
    pub fn pose_values(&self) -> [f64; 7] {
        pose_values(&self.pose)
    }
}

/// A wrist tracker: real (a magnetic or optical tracker on its own thread) or simulated.
///
/// `poll` never blocks: it returns the next reading not yet returned, or `None`. A device that
/// has vanished returns an error; the servo then gets no fresh input and the watchdog brings
/// the arm to rest.
pub trait TrackerSource: Send {
    /// The next reading not returned before, if one has arrived by `now`.
    fn poll(&mut self, now: f64) -> Result<Option<TrackerSample>, DriverError>;
}

/// A pose as `x y z qx qy qz qw`, the layout recordings store.
pub fn pose_values(p: &Isometry3<f64>) -> [f64; 7] {
    let (t, q) = (p.translation.vector, p.rotation.coords);
    [t.x, t.y, t.z, q.x, q.y, q.z, q.w]
}

/// The pose of `x y z qx qy qz qw`, exactly as stored: the quaternion is taken as it is, not
/// renormalised, so a recorded pose reads back to the bit (a replay needs that).
pub fn pose_from_values(v: &[f64; 7]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(v[0], v[1], v[2]),
        UnitQuaternion::new_unchecked(Quaternion::new(v[6], v[3], v[4], v[5])),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pose_reads_back_to_the_bit() {
        let p = Isometry3::from_parts(
            Translation3::new(0.1, -0.25, 1.0 / 3.0),
            UnitQuaternion::from_euler_angles(0.3, -1.1, 2.0),
        );
        let back = pose_from_values(&pose_values(&p));
        assert_eq!(pose_values(&back), pose_values(&p));
    }
}
