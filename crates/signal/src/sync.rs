//! A glove stream paired with its wrist tracker by time stamp (seed 002: the hand's posture and
//! the wrist's pose must describe the same instant before mapping). The tracker's recent
//! readings are kept; each glove sample gets the wrist pose interpolated to its own time
//! (translation linearly, rotation by slerp). Never paired: a tracker whose newest reading is
//! older than the skew bound (stale with fresh), readings on either side of the glove's time
//! that are further apart than the gap bound (a dropout bridged by a guess), readings that come
//! out of order or are not finite. Fixed capacity: pairing allocates nothing.

use gauntlet_core::TrackerSample;
use nalgebra::{Isometry3, Translation3};

/// Tracker readings kept (at 144 Hz, 0.44 s).
pub const HISTORY: usize = 64;

/// The bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SyncParams {
    /// Largest time between a glove sample and the tracker reading it is paired with when it
    /// lies outside the kept readings (the newest tracker reading held), s.
    pub max_skew_s: f64,
    /// Largest time between the two readings a pose is interpolated between, s.
    pub max_gap_s: f64,
}

impl Default for SyncParams {
    /// 20 ms of skew (about two periods of a 120 Hz tracker), 50 ms of gap.
    fn default() -> Self {
        Self {
            max_skew_s: 0.02,
            max_gap_s: 0.05,
        }
    }
}

/// Why a glove sample was not paired, or a reading not kept.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SyncError {
    /// No tracker reading yet.
    #[error("no tracker reading to pair the glove sample at {t} s with")]
    NoTracker {
        /// The glove sample's time.
        t: f64,
    },
    /// The newest tracker reading is too old for the glove sample.
    #[error(
        "tracker stale: its newest reading is {age_s:.4} s older than the glove sample (bound {bound_s} s)"
    )]
    Stale {
        /// Glove time minus the newest reading's time, s.
        age_s: f64,
        /// The bound.
        bound_s: f64,
    },
    /// The glove sample is older than every kept reading by more than the bound.
    #[error(
        "glove sample {behind_s:.4} s older than the oldest kept tracker reading (bound {bound_s} s)"
    )]
    TooOld {
        /// How far behind, s.
        behind_s: f64,
        /// The bound.
        bound_s: f64,
    },
    /// The readings around the glove sample are too far apart.
    #[error(
        "tracker dropout: {gap_s:.4} s between the readings around the glove sample (bound {bound_s} s)"
    )]
    Gap {
        /// Time between the two readings, s.
        gap_s: f64,
        /// The bound.
        bound_s: f64,
    },
    /// A tracker reading not newer than the last one kept.
    #[error("tracker reading at {t} s is not newer than the last one ({last} s)")]
    OutOfOrder {
        /// Its time.
        t: f64,
        /// The last kept.
        last: f64,
    },
    /// A tracker reading or glove time that is not a number.
    #[error("a non-finite {what}")]
    NotFinite {
        /// What.
        what: &'static str,
    },
}

/// A glove sample's wrist pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Paired {
    /// The wrist pose at the glove sample's time.
    pub pose: Isometry3<f64>,
    /// The clutch of the nearer reading.
    pub clutch: bool,
    /// Time from the glove sample to the nearest tracker reading used, s (0 at a reading;
    /// at most half the gap when interpolated; up to `max_skew_s` when held).
    pub skew_s: f64,
}

/// Counts and the largest skew, for the run's summary.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct SyncCounts {
    /// Glove samples paired.
    pub paired: u64,
    /// Refused: the tracker was stale, or the glove sample too old.
    pub stale: u64,
    /// Refused: a dropout between the readings.
    pub gaps: u64,
    /// Tracker readings refused (out of order, not finite).
    pub bad_readings: u64,
    /// Largest skew of a paired sample, s.
    pub max_skew_s: f64,
}

/// One tracker's recent readings and the pairing.
#[derive(Debug, Clone)]
pub struct Synchroniser {
    params: SyncParams,
    ring: [Option<TrackerSample>; HISTORY],
    /// Index of the newest reading.
    head: usize,
    len: usize,
    counts: SyncCounts,
}

impl Synchroniser {
    /// An empty history with these bounds.
    pub fn new(params: SyncParams) -> Self {
        Self {
            params,
            ring: [None; HISTORY],
            head: 0,
            len: 0,
            counts: SyncCounts::default(),
        }
    }

    /// The k-th newest reading (0: newest).
    fn back(&self, k: usize) -> Option<&TrackerSample> {
        if k >= self.len {
            return None;
        }
        self.ring[(self.head + HISTORY - k) % HISTORY].as_ref()
    }

    /// Keep a tracker reading; refused if it is not finite or not newer than the last.
    pub fn push(&mut self, s: TrackerSample) -> Result<(), SyncError> {
        if !s.is_finite() {
            self.counts.bad_readings += 1;
            return Err(SyncError::NotFinite {
                what: "tracker reading",
            });
        }
        if let Some(last) = self.back(0).map(|l| l.t)
            && s.t <= last
        {
            self.counts.bad_readings += 1;
            return Err(SyncError::OutOfOrder { t: s.t, last });
        }
        self.head = (self.head + 1) % HISTORY;
        self.ring[self.head] = Some(s);
        self.len = (self.len + 1).min(HISTORY);
        Ok(())
    }

    /// The wrist pose at glove time `t`.
    pub fn pair(&mut self, t: f64) -> Result<Paired, SyncError> {
        let r = self.find(t);
        match &r {
            Ok(p) => {
                self.counts.paired += 1;
                self.counts.max_skew_s = self.counts.max_skew_s.max(p.skew_s);
            }
            Err(SyncError::Stale { .. } | SyncError::TooOld { .. }) => self.counts.stale += 1,
            Err(SyncError::Gap { .. }) => self.counts.gaps += 1,
            Err(_) => {}
        }
        r
    }

    fn find(&self, t: f64) -> Result<Paired, SyncError> {
        if !t.is_finite() {
            return Err(SyncError::NotFinite { what: "glove time" });
        }
        let bound_s = self.params.max_skew_s;
        let Some(newest) = self.back(0) else {
            return Err(SyncError::NoTracker { t });
        };
        if t >= newest.t {
            let age_s = t - newest.t;
            return if age_s <= bound_s {
                Ok(held(newest, age_s))
            } else {
                Err(SyncError::Stale { age_s, bound_s })
            };
        }
        // Newest first: the first reading at or before t and the one after it.
        let mut after = newest;
        for k in 1..self.len {
            let Some(before) = self.back(k) else { break };
            if before.t <= t {
                let gap_s = after.t - before.t;
                if gap_s > self.params.max_gap_s {
                    return Err(SyncError::Gap {
                        gap_s,
                        bound_s: self.params.max_gap_s,
                    });
                }
                return Ok(interpolate(before, after, t));
            }
            after = before;
        }
        let behind_s = after.t - t;
        if behind_s <= bound_s {
            Ok(held(after, behind_s))
        } else {
            Err(SyncError::TooOld { behind_s, bound_s })
        }
    }

    /// What the pairing did so far.
    pub fn counts(&self) -> SyncCounts {
        self.counts
    }
}

fn held(s: &TrackerSample, skew_s: f64) -> Paired {
    Paired {
        pose: s.pose,
        clutch: s.clutch,
        skew_s,
    }
}

fn interpolate(a: &TrackerSample, b: &TrackerSample, t: f64) -> Paired {
    let s = (t - a.t) / (b.t - a.t);
    let p = a
        .pose
        .translation
        .vector
        .lerp(&b.pose.translation.vector, s);
    // Antipodal quaternions (a half-turn apart) have no unique slerp: take the nearer reading.
    let q = a
        .pose
        .rotation
        .try_slerp(&b.pose.rotation, s, 1e-9)
        .unwrap_or(if s < 0.5 {
            a.pose.rotation
        } else {
            b.pose.rotation
        });
    Paired {
        pose: Isometry3::from_parts(Translation3::from(p), q),
        clutch: if s < 0.5 { a.clutch } else { b.clutch },
        skew_s: (t - a.t).min(b.t - t),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};
    use proptest::prelude::*;

    fn reading(t: f64) -> TrackerSample {
        // Moves 1 m/s along x and turns 1 rad/s about z.
        TrackerSample {
            t,
            pose: Isometry3::from_parts(
                Translation3::new(t, 0.0, 0.0),
                UnitQuaternion::from_scaled_axis(Vector3::z() * t),
            ),
            clutch: false,
        }
    }

    #[test]
    fn glove_times_between_readings_get_the_interpolated_pose() {
        let mut s = Synchroniser::new(SyncParams::default());
        for k in 0..10 {
            s.push(reading(1.0 + k as f64 / 120.0)).expect("in order");
        }
        let t = 1.0 + 4.5 / 120.0;
        let p = s.pair(t).expect("paired");
        assert!((p.pose.translation.x - t).abs() < 1e-12);
        assert!((p.pose.rotation.angle() - t).abs() < 1e-12);
        assert!((p.skew_s - 0.5 / 120.0).abs() < 1e-12);
        // At a reading, exactly it.
        let p = s.pair(1.0 + 3.0 / 120.0).expect("paired");
        assert!(p.skew_s.abs() < 1e-12);
        assert_eq!(s.counts().paired, 2);
    }

    #[test]
    fn stale_gaps_old_and_bad_readings_are_refused_and_counted() {
        let mut s = Synchroniser::new(SyncParams::default());
        assert!(matches!(s.pair(0.0), Err(SyncError::NoTracker { .. })));
        s.push(reading(1.0)).expect("first");
        // Held for up to the skew bound past the newest reading, then stale.
        assert!(s.pair(1.015).is_ok());
        let e = s.pair(1.03).expect_err("stale");
        assert!(matches!(e, SyncError::Stale { .. }), "{e}");
        s.push(reading(1.2)).expect("after a dropout");
        assert!(matches!(s.pair(1.1), Err(SyncError::Gap { .. })));
        assert!(matches!(s.pair(0.9), Err(SyncError::TooOld { .. })));
        assert!(matches!(
            s.push(reading(1.2)),
            Err(SyncError::OutOfOrder { .. })
        ));
        let mut nan = reading(1.3);
        nan.pose.translation.y = f64::NAN;
        assert!(s.push(nan).is_err());
        assert!(s.pair(f64::NAN).is_err());
        let c = s.counts();
        assert_eq!((c.paired, c.stale, c.gaps, c.bad_readings), (1, 2, 1, 2));
        assert!((c.max_skew_s - 0.015).abs() < 1e-12);
    }

    #[test]
    fn the_history_wraps_and_keeps_the_newest() {
        let mut s = Synchroniser::new(SyncParams::default());
        for k in 0..(3 * HISTORY) {
            s.push(reading(k as f64 * 0.01)).expect("in order");
        }
        let newest = (3 * HISTORY - 1) as f64 * 0.01;
        let oldest = (2 * HISTORY) as f64 * 0.01;
        assert!(s.pair(newest - 0.005).is_ok());
        assert!(s.pair(oldest + 0.005).is_ok());
        assert!(matches!(
            s.pair(oldest - 0.05),
            Err(SyncError::TooOld { .. })
        ));
    }

    proptest! {
        /// Whatever the readings' spacing, a paired pose lies between the two readings around
        /// the glove time, and its skew never exceeds the bounds.
        #[test]
        fn pairs_lie_between_their_readings(
            gaps in proptest::collection::vec(0.001f64..0.04, 2..80),
            at in 0.0f64..1.0,
        ) {
            let mut s = Synchroniser::new(SyncParams::default());
            let mut t = 0.0;
            let mut times = Vec::new();
            for g in &gaps {
                t += g;
                s.push(reading(t)).expect("in order");
                times.push(t);
            }
            let kept = &times[times.len().saturating_sub(HISTORY)..];
            let tg = kept[0] + at * (kept[kept.len() - 1] - kept[0]);
            if let Ok(p) = s.pair(tg) {
                prop_assert!(p.skew_s <= SyncParams::default().max_gap_s / 2.0 + 1e-12);
                let i = kept.iter().rposition(|&x| x <= tg).expect("bracketed");
                let hi = kept.get(i + 1).copied().unwrap_or(kept[i]);
                prop_assert!(p.pose.translation.x >= kept[i] - 1e-12);
                prop_assert!(p.pose.translation.x <= hi + 1e-12);
            }
        }
    }
}
