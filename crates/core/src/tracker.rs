//! Wrist trackers: one reading is the wrist's pose and the tracker's clutch button.

use nalgebra::Isometry3;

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
        let (p, q) = (self.pose.translation.vector, self.pose.rotation.coords);
        [p.x, p.y, p.z, q.x, q.y, q.z, q.w]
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
