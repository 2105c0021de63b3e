//! A simulated magnetic wrist tracker: the pose of the operator's wrist at the device's rate,
//! with Gaussian position and orientation noise of the published static precision (seed 002:
//! Polhemus Fastrak 0.8 mm / 0.15° at 120 Hz; Ascension Flock of Birds 1.8 mm / 0.5° at 144 Hz).

use gauntlet_core::TrackerSample;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand::rngs::SmallRng;
use rand_distr::{Distribution, StandardNormal};

/// A tracker model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackerModel {
    /// Name, for reports.
    pub name: &'static str,
    /// Samples per second.
    pub rate_hz: f64,
    /// Position noise, standard deviation per axis, m.
    pub position_sd_m: f64,
    /// Orientation noise, standard deviation of the rotation angle per axis, rad.
    pub orientation_sd_rad: f64,
}

/// Polhemus Fastrak (seed 002).
pub const FASTRAK: TrackerModel = TrackerModel {
    name: "Polhemus Fastrak",
    rate_hz: 120.0,
    position_sd_m: 0.8e-3,
    orientation_sd_rad: 0.15 * std::f64::consts::PI / 180.0,
};

/// Ascension Flock of Birds (seed 002).
pub const FLOCK_OF_BIRDS: TrackerModel = TrackerModel {
    name: "Ascension Flock of Birds",
    rate_hz: 144.0,
    position_sd_m: 1.8e-3,
    orientation_sd_rad: 0.5 * std::f64::consts::PI / 180.0,
};

/// A simulated tracker on the operator's wrist.
#[derive(Debug, Clone)]
pub struct SimTracker {
    model: TrackerModel,
    next_index: u64,
    rng: SmallRng,
}

impl SimTracker {
    /// A tracker of `model`, noise seeded by `seed`.
    pub fn new(model: TrackerModel, seed: u64) -> Self {
        Self {
            model,
            next_index: 0,
            rng: SmallRng::seed_from_u64(seed),
        }
    }

    /// The model.
    pub fn model(&self) -> TrackerModel {
        self.model
    }

    /// The reading due by `now`, if one is, of the wrist at `truth` with the clutch `clutch`.
    pub fn poll(
        &mut self,
        now: f64,
        truth: &Isometry3<f64>,
        clutch: bool,
    ) -> Option<TrackerSample> {
        let period = 1.0 / self.model.rate_hz;
        let due = ((now + 1e-9) / period).floor();
        if !(due >= self.next_index as f64) {
            return None;
        }
        let k = due as u64;
        self.next_index = k + 1;
        let t = gauntlet_core::clock::on_clock(k as f64 * period).min(now);
        let mut n = || -> f64 { StandardNormal.sample(&mut self.rng) };
        let dp = Vector3::new(n(), n(), n()) * self.model.position_sd_m;
        let dr = Vector3::new(n(), n(), n()) * self.model.orientation_sd_rad;
        let pose = Isometry3::from_parts(
            Translation3::from(truth.translation.vector + dp),
            UnitQuaternion::from_scaled_axis(dr) * truth.rotation,
        );
        Some(TrackerSample { t, pose, clutch })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rate_and_noise_are_the_published_ones() {
        for model in [FASTRAK, FLOCK_OF_BIRDS] {
            let mut tr = SimTracker::new(model, 3);
            let truth = Isometry3::translation(0.1, 0.2, 0.3);
            let mut samples = Vec::new();
            for k in 0..10_000u64 {
                if let Some(s) = tr.poll(k as f64 * 0.001, &truth, false) {
                    samples.push(s);
                }
            }
            let rate = (samples.len() - 1) as f64 / (samples[samples.len() - 1].t - samples[0].t);
            assert!((rate - model.rate_hz).abs() < 0.5, "{}: {rate}", model.name);
            let sd = (samples
                .iter()
                .map(|s| (s.pose.translation.vector - truth.translation.vector).norm_squared())
                .sum::<f64>()
                / samples.len() as f64
                / 3.0)
                .sqrt();
            assert!(
                (sd / model.position_sd_m - 1.0).abs() < 0.05,
                "{}: {sd}",
                model.name
            );
            let rot = (samples
                .iter()
                .map(|s| s.pose.rotation.angle().powi(2))
                .sum::<f64>()
                / samples.len() as f64
                / 3.0)
                .sqrt();
            assert!(
                (rot / model.orientation_sd_rad - 1.0).abs() < 0.05,
                "{}: {rot}",
                model.name
            );
        }
    }
}
