//! Seed 003's tracking experiment: the hand follows an open → closed grasp, once under the
//! PID baseline and once under the fuzzy (e, Δe) controller, over randomised trials (friction
//! spread, glove noise on the reference, electrical noise on the drive voltage), nominal and
//! with +50 g at every fingertip; the seed's table as mean ± std over the trials.
//!
//! Both controllers are tuned the same way, on the nominal plant (nominal friction, one fixed
//! draw of the noise): a coordinate
//! search over their three parameters (log scale) that minimises the ITAE summed over the
//! joints (`tune`). The PID is thus "tuned for the nominal load", as in the seed.

use gauntlet_fuzzy::{Compiled, Engine};
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, Normal};

mod config;
mod summary;

pub use config::{ExperimentConfig, min_jerk};
pub use summary::{Row, SEED003_LOAD_SSE_INCREASE, SEED003_TABLE, Summary, TrialResult};

use crate::fuzzy_joint::{SEED003_FLL, TABLE_POINTS};
use crate::{
    ControlError, Drive, DriveParams, FuzzyBank, FuzzyScaling, JointController, Metrics, Pid,
    PidGains, StepMetrics,
};

/// The two controllers' parameters.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Controllers {
    /// PID gains.
    pub pid: PidGains,
    /// Fuzzy scaling.
    pub fuzzy: FuzzyScaling,
}

/// One scan of one joint's fuzzy controller.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Scan {
    /// Time (s).
    pub t: f64,
    /// Joint.
    pub joint: usize,
    /// Normalised error, the rule base's `e`.
    pub e_norm: f64,
    /// Normalised change of error, its `de`.
    pub de_norm: f64,
    /// Error r − y (rad).
    pub e_rad: f64,
}

/// One trial's random draw, shared by both controllers (paired comparison).
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Per joint: (viscous, Coulomb) friction factors.
    pub friction: Vec<(f64, f64)>,
    /// Seed of the noise streams.
    pub noise_seed: u64,
}

/// The experiment: a drive model and a configuration.
#[derive(Debug, Clone)]
pub struct Experiment {
    /// Nominal drive of every joint.
    pub drive: DriveParams,
    /// What to run.
    pub config: ExperimentConfig,
    table: Compiled,
}

enum Which {
    Pid(PidGains),
    Fuzzy(FuzzyScaling),
}

impl Experiment {
    /// An experiment, its configuration checked.
    pub fn new(drive: DriveParams, config: ExperimentConfig) -> Result<Self, ControlError> {
        config.check()?;
        let mut engine = Engine::from_fll(SEED003_FLL, "seed003_e_de.fll")?;
        Self::with_engine(drive, config, &mut engine)
    }

    /// The same with another (e, de) → du rule base (e.g. one `gauntlet mine` tuned).
    pub fn with_engine(
        drive: DriveParams,
        config: ExperimentConfig,
        engine: &mut Engine,
    ) -> Result<Self, ControlError> {
        config.check()?;
        let table = engine.compile(&[TABLE_POINTS, TABLE_POINTS])?;
        Ok(Self {
            drive,
            config,
            table,
        })
    }

    /// Run one controller over every joint; returns the per-joint responses (rad).
    fn run(
        &self,
        which: &Which,
        trial: Option<&Trial>,
        load_kg: f64,
    ) -> Result<Vec<Vec<f64>>, ControlError> {
        self.run_recording(which, trial, load_kg, None)
    }

    /// [`Self::run`], optionally keeping every fuzzy scan.
    fn run_recording(
        &self,
        which: &Which,
        trial: Option<&Trial>,
        load_kg: f64,
        mut scans: Option<&mut Vec<Scan>>,
    ) -> Result<Vec<Vec<f64>>, ControlError> {
        let c = &self.config;
        let joints = c.targets_deg.len();
        let limit = self.drive.motor.supply_v;
        let mut drives: Vec<Drive> = (0..joints)
            .map(|j| {
                let mut p = self.drive;
                if let Some((fv, fc)) = trial.map(|t| t.friction[j]) {
                    p.link.viscous_nm_s_per_rad *= fv;
                    p.link.coulomb_nm *= fc;
                }
                p.load.fingertip_mass_kg += load_kg;
                Drive::new(p)
            })
            .collect();
        let mut pids: Vec<Pid> = Vec::new();
        let mut bank = None;
        match which {
            Which::Pid(g) => {
                for _ in 0..joints {
                    pids.push(Pid::new(*g, c.period_s, limit)?);
                }
            }
            Which::Fuzzy(s) => {
                bank = Some(FuzzyBank::with_table(
                    self.table.clone(),
                    joints,
                    *s,
                    limit,
                )?)
            }
        }
        let mut rng = SmallRng::seed_from_u64(trial.map_or(0, |t| t.noise_seed));
        let noisy = trial.is_some();
        let ref_noise =
            Normal::new(0.0, c.reference_noise_deg.to_radians().max(1e-300)).map_err(|_| {
                ControlError::Parameter {
                    what: "reference_noise_deg",
                    value: c.reference_noise_deg,
                    why: "is not a valid deviation",
                }
            })?;
        let v_noise = Normal::new(0.0, c.voltage_noise_v.max(1e-300)).map_err(|_| {
            ControlError::Parameter {
                what: "voltage_noise_v",
                value: c.voltage_noise_v,
                why: "is not a valid deviation",
            }
        })?;
        // The glove PC low-passes its readings (seed 003); first order at 20 Hz here.
        let a = {
            let tau = 1.0 / (std::f64::consts::TAU * 20.0);
            c.period_s / (tau + c.period_s)
        };
        let mut glove_noise = vec![0.0; joints];
        let steps = c.steps();
        let mut out = vec![Vec::with_capacity(steps); joints];
        let (mut r, mut y, mut u) = (vec![0.0; joints], vec![0.0; joints], vec![0.0; joints]);
        for k in 0..steps {
            let t = k as f64 * c.period_s;
            for j in 0..joints {
                if noisy {
                    glove_noise[j] += a * (ref_noise.sample(&mut rng) - glove_noise[j]);
                }
                r[j] = c.reference(j, t) + glove_noise[j];
                y[j] = drives[j].measured();
                out[j].push(drives[j].angle);
            }
            match &mut bank {
                Some(b) => {
                    b.step(&r, &y, &mut u)?;
                    if let Some(rec) = scans.as_deref_mut() {
                        for (j, x) in b.last_inputs().iter().enumerate() {
                            rec.push(Scan {
                                t,
                                joint: j,
                                e_norm: x[0],
                                de_norm: x[1],
                                e_rad: r[j] - y[j],
                            });
                        }
                    }
                }
                None => {
                    for j in 0..joints {
                        u[j] = pids[j].step(r[j], y[j]);
                    }
                }
            }
            for j in 0..joints {
                let v = u[j] + if noisy { v_noise.sample(&mut rng) } else { 0.0 };
                drives[j].step(v, c.period_s);
            }
        }
        Ok(out)
    }

    fn metrics(&self) -> Metrics {
        Metrics {
            dt: self.config.period_s,
            move_start_s: self.config.move_start_s,
            tail_s: self.config.tail_s,
        }
    }

    /// The noiseless references, one per joint.
    fn references(&self) -> Vec<Vec<f64>> {
        let c = &self.config;
        (0..c.targets_deg.len())
            .map(|j| {
                (0..c.steps())
                    .map(|k| c.reference(j, k as f64 * c.period_s))
                    .collect()
            })
            .collect()
    }

    /// Joint-averaged metrics of one controller in one condition.
    fn averaged(
        &self,
        which: &Which,
        trial: Option<&Trial>,
        load_kg: f64,
    ) -> Result<(StepMetrics, Vec<Vec<f64>>), ControlError> {
        let ys = self.run(which, trial, load_kg)?;
        let rs = self.references();
        let m = self.metrics();
        let all: Vec<StepMetrics> = rs.iter().zip(&ys).map(|(r, y)| m.of(r, y)).collect();
        let n = all.len() as f64;
        let mean = |f: fn(&StepMetrics) -> f64| all.iter().map(f).sum::<f64>() / n;
        Ok((
            StepMetrics {
                sse: mean(|m| m.sse),
                overshoot_pct: mean(|m| m.overshoot_pct),
                rise_s: mean(|m| m.rise_s),
                settling_s: mean(|m| m.settling_s),
                iae: mean(|m| m.iae),
            },
            ys,
        ))
    }

    /// ITAE summed over the joints, on the nominal plant (nominal friction, one fixed draw of
    /// the noise): the tuning cost.
    fn itae(&self, which: &Which) -> f64 {
        let nominal = Trial {
            friction: vec![(1.0, 1.0); self.config.targets_deg.len()],
            noise_seed: self.config.seed ^ 0x7475_6e65,
        };
        let Ok(ys) = self.run(which, Some(&nominal), 0.0) else {
            return f64::INFINITY;
        };
        let dt = self.config.period_s;
        let cost: f64 = self
            .references()
            .iter()
            .zip(&ys)
            .map(|(r, y)| {
                r.iter()
                    .zip(y)
                    .enumerate()
                    .map(|(k, (a, b))| k as f64 * dt * (a - b).abs())
                    .sum::<f64>()
                    * dt
            })
            .sum();
        if cost.is_finite() {
            cost
        } else {
            f64::INFINITY
        }
    }

    /// The tuning cost of the fuzzy controller with this scaling (ITAE summed over the joints
    /// on the nominal plant, rad·s²): what `gauntlet mine tune` compares rule bases by.
    pub fn fuzzy_cost(&self, scaling: FuzzyScaling) -> f64 {
        self.itae(&Which::Fuzzy(scaling))
    }

    /// Tune both controllers (see the module docs). `rounds` passes of the coordinate search.
    pub fn tune(&self, rounds: usize) -> Controllers {
        let pid = search([40.0, 200.0, 0.5], rounds, |p| {
            self.itae(&Which::Pid(PidGains {
                kp: p[0],
                ki: p[1],
                kd: p[2],
            }))
        });
        let fuzzy = search([0.2, 0.002, 0.2], rounds, |p| {
            self.itae(&Which::Fuzzy(FuzzyScaling {
                e_rad: p[0],
                de_rad: p[1],
                du_v: p[2],
            }))
        });
        Controllers {
            pid: PidGains {
                kp: pid[0],
                ki: pid[1],
                kd: pid[2],
            },
            fuzzy: FuzzyScaling {
                e_rad: fuzzy[0],
                de_rad: fuzzy[1],
                du_v: fuzzy[2],
            },
        }
    }

    /// Every scan of the fuzzy controller in trial `k` (nominal load): what `gauntlet mine
    /// tune` reads.
    pub fn fuzzy_scans(
        &self,
        controllers: Controllers,
        k: usize,
    ) -> Result<Vec<Scan>, ControlError> {
        let mut scans = Vec::new();
        self.run_recording(
            &Which::Fuzzy(controllers.fuzzy),
            Some(&self.trial(k)),
            0.0,
            Some(&mut scans),
        )?;
        Ok(scans)
    }

    /// The random draw of trial `k`.
    pub fn trial(&self, k: usize) -> Trial {
        let c = &self.config;
        let mut rng = SmallRng::seed_from_u64(
            c.seed
                .wrapping_mul(0x9E37_79B9_7F4A_7C15)
                .wrapping_add(k as u64),
        );
        let s = c.friction_spread;
        let friction = (0..c.targets_deg.len())
            .map(|_| {
                (
                    rng.random_range(1.0 - s..=1.0 + s),
                    rng.random_range(1.0 - s..=1.0 + s),
                )
            })
            .collect();
        Trial {
            friction,
            noise_seed: rng.random(),
        }
    }

    /// Run every trial with these controllers; `progress(k)` after each.
    pub fn evaluate(
        &self,
        controllers: Controllers,
        mut progress: impl FnMut(usize),
    ) -> Result<Summary, ControlError> {
        let c = &self.config;
        let pid = Which::Pid(controllers.pid);
        let fuzzy = Which::Fuzzy(controllers.fuzzy);
        let mut results = Vec::with_capacity(c.trials);
        let mut trace = Vec::new();
        for k in 0..c.trials {
            let trial = self.trial(k);
            let (p, yp) = self.averaged(&pid, Some(&trial), 0.0)?;
            let (pl, ypl) = self.averaged(&pid, Some(&trial), c.load_kg)?;
            let (f, yf) = self.averaged(&fuzzy, Some(&trial), 0.0)?;
            let (fl, yfl) = self.averaged(&fuzzy, Some(&trial), c.load_kg)?;
            if k == 0 {
                trace = (0..c.steps())
                    .map(|i| {
                        [
                            i as f64 * c.period_s,
                            c.reference(0, i as f64 * c.period_s).to_degrees(),
                            yp[0][i].to_degrees(),
                            yf[0][i].to_degrees(),
                            ypl[0][i].to_degrees(),
                            yfl[0][i].to_degrees(),
                        ]
                    })
                    .collect();
            }
            results.push(TrialResult {
                pid: p,
                pid_loaded: pl,
                fuzzy: f,
                fuzzy_loaded: fl,
            });
            progress(k);
        }
        Ok(summary::summarise(
            c.trials,
            c.targets_deg.len(),
            controllers,
            results,
            trace,
            self.table.max_error[0],
        ))
    }
}

/// Coordinate search in log space: each parameter in turn multiplied by factors around 1,
/// the step halving each round. Deterministic.
fn search(start: [f64; 3], rounds: usize, cost: impl Fn([f64; 3]) -> f64) -> [f64; 3] {
    let mut best = start;
    let mut best_cost = cost(best);
    let mut step = 4.0_f64;
    for _ in 0..rounds {
        for i in 0..3 {
            for f in [step, step.sqrt(), 1.0 / step.sqrt(), 1.0 / step] {
                let mut p = best;
                p[i] *= f;
                let c = cost(p);
                if c < best_cost {
                    best = p;
                    best_cost = c;
                }
            }
        }
        step = step.sqrt();
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small() -> Experiment {
        Experiment::new(
            DriveParams::embedded(),
            ExperimentConfig {
                trials: 3,
                targets_deg: vec![70.0, 85.0],
                duration_s: 0.6,
                ..Default::default()
            },
        )
        .expect("valid")
    }

    #[test]
    fn min_jerk_starts_and_ends_at_rest() {
        assert_eq!(min_jerk(0.0), 0.0);
        assert_eq!(min_jerk(1.0), 1.0);
        assert_eq!(min_jerk(0.5), 0.5);
        let d = |s: f64| (min_jerk(s + 1e-6) - min_jerk(s - 1e-6)) / 2e-6;
        assert!(d(1e-3).abs() < 1e-4 && d(1.0 - 1e-3).abs() < 1e-4);
    }

    #[test]
    fn both_controllers_track_and_the_table_is_filled() {
        let e = small();
        let c = e.tune(1);
        let s = e.evaluate(c, |_| {}).expect("runs");
        assert_eq!(s.results.len(), 3);
        assert_eq!(s.rows.len(), 6);
        for row in &s.rows {
            assert!(row.pid.0.is_finite() && row.fuzzy.0.is_finite(), "{row:?}");
        }
        // Both settle near the target: SSE below a degree.
        assert!(
            s.rows[0].pid.0 < 1.0 && s.rows[0].fuzzy.0 < 1.0,
            "{:?}",
            s.rows[0]
        );
        // Same seed, same table; another seed, another draw.
        let again = e.evaluate(c, |_| {}).expect("runs");
        assert_eq!(format!("{s:?}"), format!("{again:?}"));
        assert_ne!(e.trial(0), e.trial(1));
    }

    #[test]
    fn tuning_lowers_the_cost_and_bad_configs_are_refused() {
        let e = small();
        let start = e.itae(&Which::Pid(PidGains {
            kp: 40.0,
            ki: 200.0,
            kd: 0.5,
        }));
        let c = e.tune(1);
        assert!(e.itae(&Which::Pid(c.pid)) <= start);
        let bad = ExperimentConfig {
            friction_spread: 1.5,
            ..Default::default()
        };
        assert!(Experiment::new(DriveParams::embedded(), bad).is_err());
        let bad = ExperimentConfig {
            duration_s: 0.1,
            ..Default::default()
        };
        assert!(Experiment::new(DriveParams::embedded(), bad).is_err());
    }
}
