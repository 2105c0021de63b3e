//! The table of the tracking experiment: mean ± std of each metric over the trials, beside
//! the seed's own figures.

use super::Controllers;
use crate::StepMetrics;

/// The seed's own figures: (metric, unit, PID mean, PID std, fuzzy mean, fuzzy std).
pub const SEED003_TABLE: [(&str, &str, f64, f64, f64, f64); 4] = [
    ("steady-state error", "°", 2.8, 0.5, 0.9, 0.2),
    ("overshoot", "%", 15.5, 3.2, 4.1, 1.1),
    ("rise time 10–90 %", "ms", 120.0, 10.0, 135.0, 8.0),
    ("settling time ±2 %", "ms", 450.0, 50.0, 220.0, 20.0),
];

/// The seed's SSE increase with +50 g at the fingertip (%): PID, fuzzy.
pub const SEED003_LOAD_SSE_INCREASE: (f64, f64) = (210.0, 25.0);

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

/// The summary of finished trials.
pub(super) fn summarise(
    trials: usize,
    joints: usize,
    controllers: Controllers,
    results: Vec<TrialResult>,
    trace: Vec<[f64; 6]>,
    table_error: f64,
) -> Summary {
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
    let row = |i: Option<usize>, metric: &str, unit: &str, pid: (f64, f64), fuzzy: (f64, f64)| {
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
    Summary {
        trials,
        joints,
        controllers,
        rows,
        load_sse_increase_pct,
        unsettled,
        results,
        trace,
        table_error,
    }
}
