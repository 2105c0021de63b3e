//! Control-step percentiles of every scenario against the figures the README recorded at the
//! commit before the runtime (`d3b2694`), as ratios: this run's over those.
//!
//!     cargo bench -p gauntlet --bench steps [-- ROUNDS]
//!
//! Each scenario runs ROUNDS times (default 5) as fast as the machine allows, unrecorded; the
//! medians over rounds of each run's p50 and p99 are compared. The README's figures are one
//! run each on the same kind of 2-core machine, so a ratio within about ±20 % is noise; for a
//! side-by-side measurement of two builds on the same machine at the same time use
//! `tools/compare_steps.py`.

use gauntlet_runtime::Percentiles;
use gauntlet_scenarios::RunOptions;
use gauntlet_scenarios::config::Loaded;
use gauntlet_scenarios::dual_arm::{self, DUAL_SCENARIO};
use gauntlet_scenarios::glove_fuzzy_ur3e;

/// The README at `d3b2694`: scenario, control step p50 and p99, µs.
const PREVIOUS: [(&str, f64, f64); 2] = [("glove-fuzzy-ur3e", 9.8, 30.5), ("dual-arm", 39.9, 97.4)];

fn main() {
    let rounds: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(5);
    let loaded = Loaded::embedded().expect("loads");
    for (name, p50_before, p99_before) in PREVIOUS {
        let mut runs: Vec<Percentiles> = Vec::new();
        for _ in 0..rounds {
            let p = if name == "dual-arm" {
                dual_arm::run(DUAL_SCENARIO, "embedded", RunOptions::default(), &mut ())
                    .expect("runs")
                    .control_step_us
            } else {
                glove_fuzzy_ur3e::run(&loaded, RunOptions::default(), &mut ())
                    .expect("runs")
                    .control_step_us
            };
            eprintln!(
                "{name}: p50 {:.1} us  p99 {:.1} us  p99.9 {:.1} us",
                p.p50, p.p99, p.p99_9
            );
            runs.push(p);
        }
        let median = |mut v: Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let p50 = median(runs.iter().map(|p| p.p50).collect());
        let p99 = median(runs.iter().map(|p| p.p99).collect());
        println!(
            "{name:<18} p50 {p50:6.1} us (README {p50_before} us, ratio {:.2})   p99 {p99:6.1} us (README {p99_before} us, ratio {:.2})",
            p50 / p50_before,
            p99 / p99_before
        );
    }
}
