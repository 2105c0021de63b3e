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

use crate::fuzzy_joint::{SEED003_FLL, TABLE_POINTS};
use crate::{
    ControlError, Drive, DriveParams, FuzzyBank, FuzzyScaling, JointController, Metrics, Pid,
    PidGains, StepMetrics,
};

/// The seed's own figures: (metric, unit, PID mean, PID std, fuzzy mean, fuzzy std).
pub const SEED003_TABLE: [(&str, &str, f64, f64, f64, f64); 4] = [
    ("steady-state error", "°", 2.8, 0.5, 0.9, 0.2),
    ("overshoot", "%", 15.5, 3.2, 4.1, 1.1),
    ("rise time 10–90 %", "ms", 120.0, 10.0, 135.0, 8.0),
    ("settling time ±2 %", "ms", 450.0, 50.0, 220.0, 20.0),
];

/// The seed's SSE increase with +50 g at the fingertip (%): PID, fuzzy.
pub const SEED003_LOAD_SSE_INCREASE: (f64, f64) = (210.0, 25.0);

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
    fn check(&self) -> Result<(), ControlError> {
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

    fn steps(&self) -> usize {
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

/// The two controllers' parameters.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Controllers {
    /// PID gains.
    pub pid: PidGains,
    /// Fuzzy scaling.
    pub fuzzy: FuzzyScaling,
}

/// One trial's random draw, shared by both controllers (paired comparison).
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Per joint: (viscous, Coulomb) friction factors.
    pub friction: Vec<(f64, f64)>,
    /// Seed of the noise streams.
    pub noise_seed: u64,
}

/// Joint-averaged metrics of one run.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TrialResult {
    /// PID, nominal load.
    pub pid: StepMetrics,
    /// PID with the added fingertip mass.
    pub pid_loaded: StepMetrics,
    /// Fuzzy, nominal load.
    pub fuzzy: StepMetrics,
    /// Fuzzy with the added fingertip mass.
    pub fuzzy_loaded: StepMetrics,
}

/// One line of the table: mean ± std of a metric for both controllers.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Row {
    /// Metric.
    pub metric: String,
    /// Unit.
    pub unit: String,
    /// PID (mean, std).
    pub pid: (f64, f64),
    /// Fuzzy (mean, std).
    pub fuzzy: (f64, f64),
    /// The seed's PID (mean, std), when it gives one.
    pub seed_pid: Option<(f64, f64)>,
    /// The seed's fuzzy (mean, std).
    pub seed_fuzzy: Option<(f64, f64)>,
}

/// The experiment's outcome.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    /// Trials run.
    pub trials: usize,
    /// Joints per trial.
    pub joints: usize,
    /// The tuned parameters.
    pub controllers: Controllers,
    /// The table (nominal load).
    pub rows: Vec<Row>,
    /// SSE increase with the added load (%): PID, fuzzy (ratio of the trial means).
    pub load_sse_increase_pct: (f64, f64),
    /// Trials in which the joint-averaged response never settled within ±2 %: PID, fuzzy
    /// (the settling row averages the others).
    pub unsettled: (usize, usize),
    /// Every trial's results.
    pub results: Vec<TrialResult>,
    /// One response for the plots (trial 1, joint 1): time (s), reference, PID, fuzzy,
    /// PID loaded, fuzzy loaded (degrees).
    pub trace: Vec<[f64; 6]>,
    /// Largest interpolation error of the compiled table (normalised Δu).
    pub table_error: f64,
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
                Some(b) => b.step(&r, &y, &mut u)?,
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
        // Mean ± std over the trials where the metric exists (a run that never settles has
        // no settling time; `unsettled` counts those).
        let stat = |f: &dyn Fn(&TrialResult) -> f64| {
            let v: Vec<f64> = results.iter().map(f).filter(|x| x.is_finite()).collect();
            let n = v.len() as f64;
            let mean = v.iter().sum::<f64>() / n;
            let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
            (mean, var.sqrt())
        };
        let unsettled =
            |f: &dyn Fn(&TrialResult) -> f64| results.iter().filter(|r| !f(r).is_finite()).count();
        let unsettled = (
            unsettled(&|r| r.pid.settling_s),
            unsettled(&|r| r.fuzzy.settling_s),
        );
        let seed = |i: usize| {
            (
                Some((SEED003_TABLE[i].2, SEED003_TABLE[i].3)),
                Some((SEED003_TABLE[i].4, SEED003_TABLE[i].5)),
            )
        };
        let row =
            |i: Option<usize>, metric: &str, unit: &str, pid: (f64, f64), fuzzy: (f64, f64)| {
                let (seed_pid, seed_fuzzy) = i.map_or((None, None), seed);
                Row {
                    metric: metric.into(),
                    unit: unit.into(),
                    pid,
                    fuzzy,
                    seed_pid,
                    seed_fuzzy,
                }
            };
        let deg = |m: &StepMetrics| m.sse.to_degrees();
        let rows = vec![
            row(
                Some(0),
                "steady-state error",
                "°",
                stat(&|r| deg(&r.pid)),
                stat(&|r| deg(&r.fuzzy)),
            ),
            row(
                Some(1),
                "overshoot",
                "%",
                stat(&|r| r.pid.overshoot_pct),
                stat(&|r| r.fuzzy.overshoot_pct),
            ),
            row(
                Some(2),
                "rise time 10–90 %",
                "ms",
                stat(&|r| 1e3 * r.pid.rise_s),
                stat(&|r| 1e3 * r.fuzzy.rise_s),
            ),
            row(
                Some(3),
                "settling time ±2 %",
                "ms",
                stat(&|r| 1e3 * r.pid.settling_s),
                stat(&|r| 1e3 * r.fuzzy.settling_s),
            ),
            row(
                None,
                "IAE",
                "°·s",
                stat(&|r| r.pid.iae.to_degrees()),
                stat(&|r| r.fuzzy.iae.to_degrees()),
            ),
            row(
                None,
                "steady-state error, +load",
                "°",
                stat(&|r| deg(&r.pid_loaded)),
                stat(&|r| deg(&r.fuzzy_loaded)),
            ),
        ];
        let increase = |nominal: f64, loaded: f64| 100.0 * (loaded / nominal - 1.0);
        let load_sse_increase_pct = (
            increase(rows[0].pid.0, rows[5].pid.0),
            increase(rows[0].fuzzy.0, rows[5].fuzzy.0),
        );
        let table_error = self.table.max_error[0];
        Ok(Summary {
            trials: c.trials,
            joints: c.targets_deg.len(),
            controllers,
            rows,
            load_sse_increase_pct,
            unsettled,
            results,
            trace,
            table_error,
        })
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
