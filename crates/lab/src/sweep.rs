//! `gauntlet sweep`: one scenario over many seeds, as users will run it — the success rate with
//! its 95 % (Wilson score) interval, the failures grouped by cause, and a row per seed. The
//! seeds run in parallel on their own threads; a seed's row depends on the seed alone (every
//! run is deterministic), not on the order or the number of threads.

use std::collections::BTreeMap;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::{Result, bail};
use gauntlet_scenarios::{Named, RunOptions, ScenarioFile, ScenarioKind};
use serde::Serialize;

/// Most seeds one sweep runs.
pub const MAX_SEEDS: usize = 100_000;

/// What a sweep runs.
pub struct SweepOptions<'a> {
    /// The scenario's kind.
    pub kind: &'a dyn ScenarioKind,
    /// The scenario's name (for the rows).
    pub named: &'a Named,
    /// Its file.
    pub file: ScenarioFile,
    /// The seeds, in the order the rows are listed.
    pub seeds: Vec<u64>,
    /// Threads (at least 1).
    pub jobs: usize,
}

/// One seed's run.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SweepRow {
    /// The seed.
    pub seed: u64,
    /// The task succeeded.
    pub success: bool,
    /// Why not, as the summary says.
    pub failure: Option<String>,
    /// The failure with its numbers and parenthesised details taken out: what groups it.
    pub cause: Option<String>,
    /// The summary's placement error, mm (where the scenario has one).
    pub placement_error_mm: Option<f64>,
    /// Simulated task time, s.
    pub task_time_s: Option<f64>,
    /// Configurations sent that the guard should have refused (0 by the safety invariants).
    pub invalid_configurations_sent: Option<u64>,
    /// Control steps simulated.
    pub steps: Option<u64>,
}

/// What a sweep found.
#[derive(Debug, Clone, Serialize)]
pub struct Sweep {
    /// The scenario.
    pub scenario: String,
    /// Seeds run.
    pub runs: usize,
    /// Of them, succeeded.
    pub successes: usize,
    /// successes / runs.
    pub success_rate: f64,
    /// The rate's 95 % Wilson score interval.
    pub interval_95: (f64, f64),
    /// Failures by cause, most frequent first: (cause, count, the seeds).
    pub causes: Vec<(String, usize, Vec<u64>)>,
    /// Every seed's row, in the order asked.
    pub rows: Vec<SweepRow>,
}

/// The Wilson score interval of `k` successes in `n` trials at z = 1.96 (95 %): unlike the
/// normal approximation it stays inside [0, 1] and is not empty at k = 0 or k = n.
pub fn wilson_95(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let z = 1.959_963_984_540_054_f64;
    let (n, p) = (n as f64, k as f64 / n as f64);
    let d = 1.0 + z * z / n;
    let centre = (p + z * z / (2.0 * n)) / d;
    let half = z / d * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// A failure's cause: its parenthesised details dropped and its numbers written `N`.
pub fn cause(failure: &str) -> String {
    let mut out = String::new();
    let mut depth = 0usize;
    let mut in_number = false;
    for c in failure.chars() {
        match c {
            '(' => depth += 1,
            ')' => depth = depth.saturating_sub(1),
            _ if depth > 0 => {}
            c if c.is_ascii_digit() || (in_number && (c == '.' || c == '-')) => {
                if !in_number {
                    out.push('N');
                    in_number = true;
                }
            }
            c => {
                in_number = false;
                out.push(c);
            }
        }
    }
    out.split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .replace(" ;", ";")
        .replace(" ,", ",")
}

/// Parse `A..B` (inclusive) or `A,B,C` into seeds.
pub fn parse_seeds(text: &str) -> Result<Vec<u64>> {
    let bad = || anyhow::anyhow!("--seeds `{text}`: give a range FIRST..LAST or a list A,B,C");
    let seeds: Vec<u64> = match text.split_once("..") {
        Some((a, b)) => {
            let (a, b): (u64, u64) = (
                a.trim().parse().map_err(|_| bad())?,
                b.trim()
                    .trim_start_matches('=')
                    .parse()
                    .map_err(|_| bad())?,
            );
            if b < a {
                bail!("--seeds `{text}`: the range is empty ({b} < {a})");
            }
            if b - a >= MAX_SEEDS as u64 {
                bail!("--seeds `{text}`: at most {MAX_SEEDS} seeds");
            }
            (a..=b).collect()
        }
        None => text
            .split(',')
            .map(|s| s.trim().parse().map_err(|_| bad()))
            .collect::<Result<_>>()?,
    };
    if seeds.is_empty() || seeds.len() > MAX_SEEDS {
        bail!("--seeds `{text}`: between 1 and {MAX_SEEDS} seeds");
    }
    Ok(seeds)
}

/// Run every seed, `progress(done, total)` after each; a seed whose run cannot start (a bad
/// file) fails the sweep, naming the seed.
pub fn sweep(o: &SweepOptions<'_>, progress: impl Fn(usize, usize) + Sync) -> Result<Sweep> {
    if o.seeds.is_empty() {
        bail!("no seeds to run");
    }
    // Check the file once, before any thread starts.
    o.kind.check(&o.file.text, &o.file.origin)?;
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let rows: Mutex<Vec<Option<SweepRow>>> = Mutex::new(vec![None; o.seeds.len()]);
    let first_error: Mutex<Option<anyhow::Error>> = Mutex::new(None);
    std::thread::scope(|scope| {
        for t in 0..o.jobs.clamp(1, o.seeds.len()) {
            let (next, done, rows, first_error, progress) =
                (&next, &done, &rows, &first_error, &progress);
            std::thread::Builder::new()
                .name(format!("sweep-{t}"))
                .spawn_scoped(scope, move || {
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        let Some(&seed) = o.seeds.get(i) else { break };
                        match run_one(o, seed) {
                            Ok(row) => {
                                if let Ok(mut r) = rows.lock() {
                                    r[i] = Some(row);
                                }
                            }
                            Err(e) => {
                                if let Ok(mut f) = first_error.lock() {
                                    f.get_or_insert(e.context(format!("seed {seed}")));
                                }
                                next.store(o.seeds.len(), Ordering::Relaxed);
                            }
                        }
                        progress(done.fetch_add(1, Ordering::Relaxed) + 1, o.seeds.len());
                    }
                })
                .map(drop)
                .unwrap_or_else(|e| {
                    if let Ok(mut f) = first_error.lock() {
                        f.get_or_insert(anyhow::anyhow!("starting a sweep thread: {e}"));
                    }
                });
        }
    });
    if let Some(e) = first_error.into_inner().ok().flatten() {
        return Err(e);
    }
    let rows: Vec<SweepRow> = rows
        .into_inner()
        .map_err(|_| anyhow::anyhow!("a sweep thread panicked"))?
        .into_iter()
        .flatten()
        .collect();
    Ok(summarise(o.named.name, rows))
}

fn run_one(o: &SweepOptions<'_>, seed: u64) -> Result<SweepRow> {
    let opts = RunOptions {
        seed: Some(seed),
        ..RunOptions::default()
    };
    let ran = o.kind.run(&o.file, opts, &mut ())?;
    let j: serde_json::Value = serde_json::from_str(&ran.json)?;
    let failure = j["failure"].as_str().map(str::to_owned);
    Ok(SweepRow {
        seed,
        success: ran.success,
        cause: failure.as_deref().map(cause),
        failure,
        placement_error_mm: j["placement_error_mm"].as_f64(),
        task_time_s: j["task_time_s"].as_f64(),
        invalid_configurations_sent: j["invalid_configurations_sent"].as_u64(),
        steps: j["steps"].as_u64(),
    })
}

/// The rate, its interval and the causes of `rows`.
pub fn summarise(scenario: &str, rows: Vec<SweepRow>) -> Sweep {
    let successes = rows.iter().filter(|r| r.success).count();
    let mut by_cause: BTreeMap<String, Vec<u64>> = BTreeMap::new();
    for r in rows.iter().filter(|r| !r.success) {
        let c = r.cause.clone().unwrap_or_else(|| "no failure given".into());
        by_cause.entry(c).or_default().push(r.seed);
    }
    let mut causes: Vec<(String, usize, Vec<u64>)> = by_cause
        .into_iter()
        .map(|(c, seeds)| (c, seeds.len(), seeds))
        .collect();
    causes.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
    let runs = rows.len();
    Sweep {
        scenario: scenario.to_owned(),
        runs,
        successes,
        success_rate: if runs == 0 {
            0.0
        } else {
            successes as f64 / runs as f64
        },
        interval_95: wilson_95(successes, runs),
        causes,
        rows,
    }
}

/// The rows as CSV.
pub fn csv(s: &Sweep) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "seed",
        "success",
        "cause",
        "failure",
        "placement_error_mm",
        "task_time_s",
        "invalid_configurations_sent",
        "steps",
    ])?;
    let opt = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
    for r in &s.rows {
        w.write_record([
            r.seed.to_string(),
            r.success.to_string(),
            r.cause.clone().unwrap_or_default(),
            r.failure.clone().unwrap_or_default(),
            opt(r.placement_error_mm),
            opt(r.task_time_s),
            r.invalid_configurations_sent
                .map(|v| v.to_string())
                .unwrap_or_default(),
            r.steps.map(|v| v.to_string()).unwrap_or_default(),
        ])?;
    }
    Ok(String::from_utf8(w.into_inner()?)?)
}

/// What `gauntlet sweep` prints.
pub fn text(s: &Sweep) -> String {
    let mut t = String::new();
    let seeds = |v: &[u64]| {
        let shown: Vec<String> = v.iter().take(12).map(u64::to_string).collect();
        let more = if v.len() > 12 {
            format!(", … ({} more)", v.len() - 12)
        } else {
            String::new()
        };
        format!("{}{more}", shown.join(", "))
    };
    t.push_str(&format!(
        "scenario            {}\nsucceeded           {} of {} ({:.1} %; 95 % interval {:.1}–{:.1} %)\n",
        s.scenario,
        s.successes,
        s.runs,
        100.0 * s.success_rate,
        100.0 * s.interval_95.0,
        100.0 * s.interval_95.1
    ));
    let invalid: u64 = s
        .rows
        .iter()
        .filter_map(|r| r.invalid_configurations_sent)
        .sum();
    t.push_str(&format!(
        "invalid sent        {invalid} configurations over every run\n"
    ));
    if !s.causes.is_empty() {
        t.push_str("failures by cause:\n");
        for (c, n, v) in &s.causes {
            t.push_str(&format!("  {n:>5}  {c}\n         seeds {}\n", seeds(v)));
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_scipy() {
        // scipy.stats.binomtest(k, n).proportion_ci(method="wilson"): tools/gen_sweep_fixtures.py.
        let f: serde_json::Value =
            serde_json::from_str(include_str!("../tests/fixtures/wilson.json")).expect("JSON");
        let cases = f["cases"].as_array().expect("cases");
        assert!(cases.len() >= 10);
        for c in cases {
            let (k, n) = (c["k"].as_u64().expect("k"), c["n"].as_u64().expect("n"));
            let (lo, hi) = (
                c["low"].as_f64().expect("low"),
                c["high"].as_f64().expect("high"),
            );
            let (a, b) = wilson_95(k as usize, n as usize);
            assert!(
                (a - lo).abs() < 1e-12 && (b - hi).abs() < 1e-12,
                "{k}/{n}: {a} {b} vs {lo} {hi}"
            );
        }
    }

    #[test]
    fn causes_group_failures_that_differ_only_in_numbers_and_details() {
        assert_eq!(
            cause(
                "the hand never took the object (it lies at 0.31, -0.2, 0.05); time limit 40 s reached at `lift`"
            ),
            "the hand never took the object; time limit N s reached at `lift`"
        );
        assert_eq!(
            cause("the object was dropped 3 times"),
            cause("the object was dropped 12 times")
        );
        let rows = [
            (1, None),
            (2, Some("dropped 2 times")),
            (3, Some("dropped 5 times")),
        ]
        .map(|(seed, f): (u64, Option<&str>)| SweepRow {
            seed,
            success: f.is_none(),
            failure: f.map(str::to_owned),
            cause: f.map(cause),
            placement_error_mm: None,
            task_time_s: None,
            invalid_configurations_sent: Some(0),
            steps: None,
        });
        let s = summarise("x", rows.to_vec());
        assert_eq!((s.runs, s.successes), (3, 1));
        assert_eq!(s.causes, vec![("dropped N times".into(), 2, vec![2, 3])]);
    }

    #[test]
    fn seeds_parse_as_ranges_or_lists_and_bad_ones_are_refused() {
        assert_eq!(parse_seeds("1..3").expect("range"), vec![1, 2, 3]);
        assert_eq!(parse_seeds("5,7").expect("list"), vec![5, 7]);
        for bad in ["", "3..1", "a..b", "1..", "1,x", "0..200000"] {
            assert!(parse_seeds(bad).is_err(), "{bad}");
        }
    }
}
