//! The two joint-velocity controllers of seed 000.

use gauntlet_fuzzy::{Engine, FuzzyError};

/// Errors building a controller.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MappingError {
    /// The rule base does not load or does not have the expected variables.
    #[error(transparent)]
    Fuzzy(#[from] FuzzyError),
    /// The rule base lacks a variable the mapping needs.
    #[error(
        "rule base `{engine}` must have inputs (left_ring, right_x) and one output; it has {found}"
    )]
    Shape {
        /// Engine name.
        engine: String,
        /// What it has.
        found: String,
    },
    /// A velocity scale that is not finite and positive.
    #[error("joint {joint}: velocity scale {value} rad/s must be finite and positive")]
    BadScale {
        /// Joint, 1-based.
        joint: usize,
        /// The value.
        value: f64,
    },
}

/// Maps (left ring flexion, right finger flexion), both normalised to [−1, 1], to one
/// joint's velocity as a fraction of its velocity scale.
pub trait JointVelocityController: Send {
    /// A short name for reports.
    fn name(&self) -> &'static str;
    /// Normalised joint velocity. Non-finite inputs give 0.
    fn velocity(&mut self, left_ring: f64, right_x: f64) -> f64;
    /// The left-ring flexion an operator holds for positive motion (the other sign of it
    /// gives negative motion). The two controllers disagree: Table 2 moves positive with a
    /// bent ring finger, Eq. (4) with a straight one; both are reproduced as published.
    fn positive_direction(&self) -> f64;
}

/// Seed 000 Table 2 as a Mamdani engine read from FLL (inputs `left_ring`, `right_x`,
/// output in [−1, 1]).
#[derive(Debug, Clone)]
pub struct Fuzzy {
    engine: Engine,
    left: usize,
}

impl Fuzzy {
    /// Load the rule base; it must have inputs named `left_ring` and `right_x` and one output.
    pub fn from_fll(text: &str, source: &str) -> Result<Self, MappingError> {
        Self::from_engine(Engine::from_fll(text, source)?)
    }

    /// Use an engine already loaded.
    pub fn from_engine(engine: Engine) -> Result<Self, MappingError> {
        let names: Vec<&str> = engine.input_names().collect();
        let left = names.iter().position(|n| *n == "left_ring");
        let right = names.iter().position(|n| *n == "right_x");
        match (left, right, engine.outputs.len(), names.len()) {
            (Some(left), Some(_), 1, 2) => Ok(Self { engine, left }),
            _ => Err(MappingError::Shape {
                engine: engine.name.clone(),
                found: format!("inputs {names:?} and {} outputs", engine.outputs.len()),
            }),
        }
    }

    /// Switch to the exact centroid.
    pub fn set_exact(&mut self) -> Result<(), MappingError> {
        Ok(self.engine.set_exact()?)
    }
}

impl JointVelocityController for Fuzzy {
    fn name(&self) -> &'static str {
        "fuzzy"
    }

    fn velocity(&mut self, left_ring: f64, right_x: f64) -> f64 {
        if !(left_ring.is_finite() && right_x.is_finite()) {
            return 0.0;
        }
        let x = if self.left == 0 {
            [left_ring, right_x]
        } else {
            [right_x, left_ring]
        };
        let mut y = [0.0];
        // Arity was checked at construction, so process cannot fail here.
        match self.engine.process(&x, &mut y) {
            Ok(()) if y[0].is_finite() => y[0],
            _ => 0.0,
        }
    }

    fn positive_direction(&self) -> f64 {
        1.0
    }
}

/// Seed 000 Eq. (4), reproduced literally (thresholds 0.5, slope 1; docs/design.md).
#[derive(Debug, Clone, Copy, Default)]
pub struct Piecewise;

impl JointVelocityController for Piecewise {
    fn name(&self) -> &'static str {
        "piecewise"
    }

    fn velocity(&mut self, left_ring: f64, right_x: f64) -> f64 {
        if !(left_ring.is_finite() && right_x.is_finite()) || right_x <= 0.5 {
            return 0.0;
        }
        if left_ring < 0.5 {
            right_x - 0.5
        } else if left_ring > 0.5 {
            -(right_x - 0.5)
        } else {
            0.0
        }
    }

    fn positive_direction(&self) -> f64 {
        -1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FLL: &str = include_str!("../../../assets/fuzzy/seed000_joint_velocity.fll");

    #[test]
    fn table2_signs_and_dead_zones() {
        let mut f = Fuzzy::from_fll(FLL, "seed000").expect("loads");
        // Straight right finger (VS): ZE whatever the left ring does.
        assert!(f.velocity(1.0, -1.0).abs() < 1e-12);
        assert!(f.velocity(-1.0, -1.0).abs() < 1e-12);
        // Left ring at M (0): ZE whatever the right finger does.
        assert!(f.velocity(0.0, 1.0).abs() < 1e-12);
        // Bent right finger: direction from the left ring.
        assert!(f.velocity(1.0, 1.0) > 0.7);
        assert!(f.velocity(-1.0, 1.0) < -0.7);
        // NaN never becomes motion.
        assert_eq!(f.velocity(f64::NAN, 1.0), 0.0);
    }

    #[test]
    fn positive_direction_gives_positive_motion() {
        let mut f = Fuzzy::from_fll(FLL, "seed000").expect("loads");
        let d = f.positive_direction();
        assert!(f.velocity(d, 0.8) > 0.0);
        let mut p = Piecewise;
        let d = p.positive_direction();
        assert!(p.velocity(d, 0.8) > 0.0);
        assert!(p.velocity(-d, 0.8) < 0.0);
    }

    #[test]
    fn wrong_rule_base_is_refused() {
        let e3 = include_str!("../../../assets/fuzzy/seed003_e_de.fll");
        assert!(matches!(
            Fuzzy::from_fll(e3, "e3"),
            Err(MappingError::Shape { .. })
        ));
    }
}
