//! Recording on versus off: the control step's p50 and p99 over real-time runs of each scenario
//! (cut to 10 s), alternating the two modes, and their ratio.
//!
//!     cargo bench -p gauntlet --bench recording [-- ROUNDS] [SCENARIO]
//!
//! The control step is glove polling to command sent; the recorder's hand-over to its writer
//! thread comes after the command and is reported on its own line.
//!
//! Real time, because that is where the loop runs: at 500 Hz the writer thread is never behind
//! and the loop only pays for copying into the ring. (As fast as the machine allows, a
//! recorded simulation waits for the writer instead of losing data; that is a throughput
//! limit of the simulation, not a cost of the loop.)

use gauntlet_runtime::{Percentiles, RecordingSummary};
use gauntlet_scenarios::RunOptions;
use gauntlet_scenarios::config::Loaded;
use gauntlet_scenarios::dual_arm::{self, DUAL_SCENARIO};
use gauntlet_scenarios::glove_fuzzy_ur3e;

/// What one run gives the comparison.
struct Run {
    steps: u64,
    step: Percentiles,
    handoff: Option<Percentiles>,
    recording: Option<RecordingSummary>,
}

/// Runs a scenario with the given options.
type Runner<'a> = Box<dyn Fn(RunOptions) -> Run + 'a>;

fn main() {
    let rounds: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(3);
    let only: Option<String> = std::env::args()
        .skip(1)
        .find(|a| a.parse::<usize>().is_err() && !a.starts_with('-'));
    let loaded = Loaded::embedded()
        .and_then(|l| l.with_time_limit(10.0))
        .expect("loads");
    let dual = DUAL_SCENARIO.replace("time_limit_s = 120.0", "time_limit_s = 10.0");
    assert_ne!(
        dual, DUAL_SCENARIO,
        "the dual-arm time limit moved: update the bench"
    );
    let path = std::env::temp_dir().join(format!("gauntlet-bench-rec-{}.mcap", std::process::id()));
    let scenarios: [(&str, Runner<'_>); 2] = [
        (
            "glove-fuzzy-ur3e",
            Box::new(|opts| {
                let s = glove_fuzzy_ur3e::run(&loaded, opts, &mut ()).expect("runs");
                Run {
                    steps: s.steps,
                    step: s.control_step_us,
                    handoff: s.recording_handoff_us,
                    recording: s.recording,
                }
            }),
        ),
        (
            "dual-arm",
            Box::new(|opts| {
                let s = dual_arm::run(&dual, "bench", opts, &mut ()).expect("runs");
                Run {
                    steps: s.steps,
                    step: s.control_step_us,
                    handoff: s.recording_handoff_us,
                    recording: s.recording,
                }
            }),
        ),
    ];
    for (name, run) in &scenarios {
        if only.as_deref().is_some_and(|o| o != *name) {
            continue;
        }
        let mut off: Vec<Percentiles> = Vec::new();
        let mut on: Vec<Percentiles> = Vec::new();
        let mut handoff: Vec<Percentiles> = Vec::new();
        for round in 0..rounds {
            for record in [false, true] {
                let s = run(RunOptions {
                    realtime: true,
                    record: record.then(|| path.clone()),
                    ..RunOptions::default()
                });
                let p = s.step;
                eprintln!(
                    "{name} round {} recording {:<3}: {} steps, p50 {:.2} us, p99 {:.2} us, max {:.1} us{}{}",
                    round + 1,
                    if record { "on" } else { "off" },
                    s.steps,
                    p.p50,
                    p.p99,
                    p.max,
                    s.recording
                        .map(|r| format!(", {} messages, {} dropped", r.messages, r.dropped))
                        .unwrap_or_default(),
                    s.handoff
                        .map(|h| format!("; hand-over p50 {:.2} us, p99 {:.2} us", h.p50, h.p99))
                        .unwrap_or_default()
                );
                if record {
                    on.push(p);
                    handoff.extend(s.handoff);
                } else {
                    off.push(p);
                }
            }
        }
        let median = |v: &mut Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let (p50_off, p99_off) = (
            median(&mut off.iter().map(|p| p.p50).collect()),
            median(&mut off.iter().map(|p| p.p99).collect()),
        );
        let (p50_on, p99_on) = (
            median(&mut on.iter().map(|p| p.p50).collect()),
            median(&mut on.iter().map(|p| p.p99).collect()),
        );
        println!("{name}: control step, median over {rounds} rounds of 10 s real-time runs:");
        println!("  recording off  p50 {p50_off:.2} us  p99 {p99_off:.2} us");
        println!("  recording on   p50 {p50_on:.2} us  p99 {p99_on:.2} us");
        println!(
            "  ratio on/off   p50 {:.3}  p99 {:.3}  (goal: p99 within 5 %)",
            p50_on / p50_off,
            p99_on / p99_off
        );
        println!(
            "  hand-over to the writer, after the commands: p50 {:.2} us  p99 {:.2} us",
            median(&mut handoff.iter().map(|p| p.p50).collect()),
            median(&mut handoff.iter().map(|p| p.p99).collect())
        );
    }
    std::fs::remove_file(&path).ok();
}
