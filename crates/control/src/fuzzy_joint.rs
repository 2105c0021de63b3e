//! Seed 003's fuzzy (e, Δe) → Δu joint controller, every joint of the hand in one scan, read
//! from a lookup table compiled from the rule base (`assets/fuzzy/seed003_e_de.fll`, the
//! seed's 5×5 table, Mamdani min, centroid) — the seed's "discretized and optimized via lookup
//! tables for real-time execution".
//!
//! The output is incremental: u_k = u_{k−1} + Δu_k, saturated to the supply, so the
//! accumulated command stops at the limit (the anti-windup: nothing is stored beyond it).
//!
//! **Sign.** Read with e = r − y (the seed's Eq. for e), the seed's table answers a positive
//! error with a negative Δu (row ZE: e = PL → NL) and would drive the joint away from its
//! target; it is MacVicar-Whelan's standard table with Δu's sign reversed, i.e. written for
//! e = y − r. The controller therefore applies −Δu. The test
//! `the_table_read_literally_drives_the_joint_away` shows the literal reading diverging.

use gauntlet_fuzzy::{Compiled, Engine};

use crate::ControlError;

/// The seed's rule base.
pub const SEED003_FLL: &str = include_str!("../../../assets/fuzzy/seed003_e_de.fll");

/// Grid points per input of the compiled table.
pub const TABLE_POINTS: usize = 201;

/// How physical signals map to the rule base's normalised [−1, 1] universes.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FuzzyScaling {
    /// Error that is "large" (rad): e / this is the `e` input.
    pub e_rad: f64,
    /// Change of error per period that is "large" (rad): Δe / this is the `de` input.
    pub de_rad: f64,
    /// Change of command per period for a full Δu (V).
    pub du_v: f64,
}

/// The controller for a bank of joints sharing one rule base.
#[derive(Debug, Clone)]
pub struct FuzzyBank {
    table: Compiled,
    scaling: FuzzyScaling,
    limit: f64,
    /// −1 as the seed's table needs (see the module docs); +1 reads it literally.
    sign: f64,
    last_e: Vec<Option<f64>>,
    u: Vec<f64>,
    inputs: Vec<[f64; 2]>,
}

impl FuzzyBank {
    /// `joints` controllers, commands saturated to ±`limit` (V).
    pub fn new(joints: usize, scaling: FuzzyScaling, limit: f64) -> Result<Self, ControlError> {
        let mut engine = Engine::from_fll(SEED003_FLL, "seed003_e_de.fll")?;
        Self::with_engine(&mut engine, joints, scaling, limit)
    }

    /// The same with another (e, de) → du rule base.
    pub fn with_engine(
        engine: &mut Engine,
        joints: usize,
        scaling: FuzzyScaling,
        limit: f64,
    ) -> Result<Self, ControlError> {
        let table = engine.compile(&[TABLE_POINTS, TABLE_POINTS])?;
        Self::with_table(table, joints, scaling, limit)
    }

    /// The same from a table already compiled (compiling takes 40 000 evaluations).
    pub fn with_table(
        table: Compiled,
        joints: usize,
        scaling: FuzzyScaling,
        limit: f64,
    ) -> Result<Self, ControlError> {
        for (what, value) in [
            ("e_rad", scaling.e_rad),
            ("de_rad", scaling.de_rad),
            ("du_v", scaling.du_v),
            ("limit", limit),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(ControlError::Parameter {
                    what,
                    value,
                    why: "must be a positive number",
                });
            }
        }
        if table.inputs.len() != 2 || table.outputs.len() != 1 {
            return Err(ControlError::Joints {
                what: "rule base inputs (e, de) and outputs (du)",
                joints: 3,
                got: table.inputs.len() + table.outputs.len(),
            });
        }
        Ok(Self {
            table,
            scaling,
            limit,
            sign: -1.0,
            last_e: vec![None; joints],
            u: vec![0.0; joints],
            inputs: vec![[f64::NAN; 2]; joints],
        })
    }

    /// Read the table literally (Δu applied as is), to show why it is not.
    pub fn literal(mut self) -> Self {
        self.sign = 1.0;
        self
    }

    /// The compiled table (its measured interpolation error is in `max_error`).
    pub fn table(&self) -> &Compiled {
        &self.table
    }

    /// Number of joints.
    pub fn joints(&self) -> usize {
        self.u.len()
    }

    /// One scan: every joint's command from its reference and measurement. A joint with a
    /// non-finite reference or measurement is commanded 0 V and its history forgotten, so it
    /// holds still and restarts cleanly.
    pub fn step(&mut self, r: &[f64], y: &[f64], u: &mut [f64]) -> Result<(), ControlError> {
        let n = self.u.len();
        for (what, got) in [
            ("references", r.len()),
            ("measurements", y.len()),
            ("commands", u.len()),
        ] {
            if got != n {
                return Err(ControlError::Joints {
                    what,
                    joints: n,
                    got,
                });
            }
        }
        let s = self.scaling;
        let mut du = [0.0];
        for j in 0..n {
            if !(r[j].is_finite() && y[j].is_finite()) {
                self.inputs[j] = [f64::NAN; 2];
                self.last_e[j] = None;
                self.u[j] = 0.0;
                u[j] = 0.0;
                continue;
            }
            let e = r[j] - y[j];
            let de = self.last_e[j].map_or(0.0, |prev| e - prev);
            self.last_e[j] = Some(e);
            let x = [
                (e / s.e_rad).clamp(-1.0, 1.0),
                (de / s.de_rad).clamp(-1.0, 1.0),
            ];
            self.inputs[j] = x;
            self.table.process(&x, &mut du)?;
            let step = if du[0].is_finite() { du[0] } else { 0.0 };
            self.u[j] = (self.u[j] + self.sign * s.du_v * step).clamp(-self.limit, self.limit);
            u[j] = self.u[j];
        }
        Ok(())
    }

    /// Each joint's normalised (e, de) of the last scan (NaN where the input was bad).
    pub fn last_inputs(&self) -> &[[f64; 2]] {
        &self.inputs
    }

    /// Forget every joint's history.
    pub fn reset(&mut self) {
        self.last_e.iter_mut().for_each(|e| *e = None);
        self.u.iter_mut().for_each(|u| *u = 0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Drive, DriveParams};

    const SCALING: FuzzyScaling = FuzzyScaling {
        e_rad: 0.2,
        de_rad: 0.002,
        du_v: 0.2,
    };

    fn track(mut bank: FuzzyBank, target: f64) -> Drive {
        let mut d = Drive::new(DriveParams::embedded());
        d.angle = 0.6;
        let mut u = [0.0];
        for _ in 0..2000 {
            bank.step(&[target], &[d.measured()], &mut u)
                .expect("one joint");
            d.step(u[0], 1e-3);
        }
        d
    }

    #[test]
    fn the_controller_holds_a_target_and_the_table_matches_the_rule_base() {
        let bank = FuzzyBank::new(1, SCALING, 12.0).expect("loads");
        assert!(
            bank.table().max_error[0] < 0.02,
            "{:?}",
            bank.table().max_error
        );
        let d = track(bank, 0.9);
        assert!((d.angle - 0.9).abs() < 0.01, "{}", d.angle);
    }

    #[test]
    fn the_table_read_literally_drives_the_joint_away() {
        let bank = FuzzyBank::new(1, SCALING, 12.0).expect("loads").literal();
        let d = track(bank, 0.9);
        // It runs to the open stop, away from 0.9 rad.
        assert!(d.angle < 0.1, "{}", d.angle);
    }

    #[test]
    fn the_command_saturates_without_winding_up_and_bad_input_holds_still() {
        let mut bank = FuzzyBank::new(2, SCALING, 3.0).expect("loads");
        let mut u = [0.0; 2];
        for _ in 0..5000 {
            bank.step(&[10.0, f64::NAN], &[0.0, 0.0], &mut u)
                .expect("two joints");
            assert!(u[0].abs() <= 3.0);
            assert_eq!(u[1], 0.0);
        }
        assert_eq!(u[0], 3.0);
        assert_eq!(bank.last_inputs()[0], [1.0, 0.0]);
        assert!(bank.last_inputs()[1][0].is_nan());
        // Saturated, the command leaves the limit on the first reversed error.
        bank.step(&[-10.0, 0.0], &[0.0, 0.0], &mut u)
            .expect("two joints");
        assert!(u[0] < 3.0, "{u:?}");
        assert!(bank.step(&[0.0], &[0.0, 0.0], &mut u).is_err());
        assert!(
            FuzzyBank::new(
                1,
                FuzzyScaling {
                    e_rad: 0.0,
                    ..SCALING
                },
                1.0
            )
            .is_err()
        );
    }
}
