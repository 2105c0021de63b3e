//! What the tracking experiment runs: trials, timing, the grasp each joint follows, the noise.

use crate::ControlError;

/// What the experiment does.
#[derive(Debug, Clone, PartialEq)]
pub struct ExperimentConfig {
    /// Randomised trials.
    pub trials: usize,
    /// Seed of the randomisation (same seed, same table).
    pub seed: u64,
    /// Control period (s): seed 003's T_s = 1 ms.
    pub period_s: f64,
    /// Length of each trial (s).
    pub duration_s: f64,
    /// When the grasp starts (s).
    pub move_start_s: f64,
    /// How long the open → closed motion takes (s).
    pub move_s: f64,
    /// Each joint's closed angle (degrees); the hand starts open (0°).
    pub targets_deg: Vec<f64>,
    /// Viscous and Coulomb friction drawn uniformly within ± this fraction, per joint.
    pub friction_spread: f64,
    /// Standard deviation of the glove's noise on the reference (degrees).
    pub reference_noise_deg: f64,
    /// Standard deviation of the noise on the applied voltage (V).
    pub voltage_noise_v: f64,
    /// The added fingertip mass (kg): seed 003's 50 g.
    pub load_kg: f64,
    /// SSE is averaged over this last part of each trial (s).
    pub tail_s: f64,
}

impl Default for ExperimentConfig {
    fn default() -> Self {
        Self {
            trials: 20,
            seed: 1,
            period_s: 1e-3,
            duration_s: 1.0,
            move_start_s: 0.05,
            move_s: 0.15,
            // Four fingers × (MCP, PIP, DIP) closing on a power grasp.
            targets_deg: [70.0, 85.0, 60.0].repeat(4),
            friction_spread: 0.3,
            reference_noise_deg: 0.1,
            voltage_noise_v: 0.05,
            load_kg: 0.05,
            tail_s: 0.1,
        }
    }
}

impl ExperimentConfig {
    pub(super) fn check(&self) -> Result<(), ControlError> {
        let positive = [
            ("period_s", self.period_s),
            ("duration_s", self.duration_s),
            ("move_s", self.move_s),
            ("tail_s", self.tail_s),
        ];
        for (what, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(ControlError::Parameter {
                    what,
                    value,
                    why: "must be a positive number",
                });
            }
        }
        let non_negative = [
            ("move_start_s", self.move_start_s),
            ("friction_spread", self.friction_spread),
            ("reference_noise_deg", self.reference_noise_deg),
            ("voltage_noise_v", self.voltage_noise_v),
            ("load_kg", self.load_kg),
        ];
        for (what, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ControlError::Parameter {
                    what,
                    value,
                    why: "must be a number ≥ 0",
                });
            }
        }
        if self.friction_spread >= 1.0 {
            return Err(ControlError::Parameter {
                what: "friction_spread",
                value: self.friction_spread,
                why: "must be below 1 (friction stays positive)",
            });
        }
        if self.move_start_s + self.move_s + self.tail_s > self.duration_s {
            return Err(ControlError::Parameter {
                what: "duration_s",
                value: self.duration_s,
                why: "must leave the move and the SSE window inside the trial",
            });
        }
        if self.targets_deg.is_empty() || self.targets_deg.iter().any(|t| !t.is_finite()) {
            return Err(ControlError::Parameter {
                what: "targets_deg",
                value: f64::NAN,
                why: "must list at least one finite angle",
            });
        }
        Ok(())
    }

    pub(super) fn steps(&self) -> usize {
        (self.duration_s / self.period_s).round() as usize
    }

    /// The reference of joint `j` at time `t` (rad).
    pub fn reference(&self, j: usize, t: f64) -> f64 {
        let s = ((t - self.move_start_s) / self.move_s).clamp(0.0, 1.0);
        self.targets_deg[j].to_radians() * min_jerk(s)
    }
}

/// The minimum-jerk profile 10s³ − 15s⁴ + 6s⁵ on s ∈ [0, 1]: how a hand closes smoothly.
pub fn min_jerk(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 + s * (-15.0 + 6.0 * s))
}
