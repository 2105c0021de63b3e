//! `gauntlet experiment` and `gauntlet mine`: the offline analyses (seed 003's PID-vs-fuzzy
//! tracking and seed 001's autograsp experiments; seed 003's data mining of glove postures).

use anyhow::Result;
use gauntlet_runtime::files::write_file;

use crate::args::{ExperimentCommand, MineCommand};
use crate::emit;

/// Run one `gauntlet experiment` subcommand.
pub fn experiment(command: ExperimentCommand) -> Result<()> {
    match command {
        ExperimentCommand::Tracking {
            trials,
            seed,
            drive,
            rules,
            tuning_rounds,
            out,
            json,
        } => {
            let o = gauntlet_lab::experiment::TrackingOptions {
                trials,
                seed,
                drive,
                rules,
                tuning_rounds: tuning_rounds as usize,
                out,
            };
            let t = gauntlet_lab::experiment::tracking(&o, |k, n| {
                if k == n || k % 5 == 0 {
                    eprintln!("trial {k}/{n}");
                }
            })?;
            emit(&if json {
                serde_json::to_string_pretty(&t)? + "\n"
            } else {
                gauntlet_lab::experiment::table(&t.tracking)
                    + "\n"
                    + &gauntlet_lab::experiment::budget_text(&t.latency)
            })?;
            eprintln!(
                "wrote {0}/tracking.csv, {0}/tracking.json, {0}/tracking.html",
                o.out.display()
            );
        }
        ExperimentCommand::Autograsp {
            tremor,
            seed,
            out,
            placement_error,
            json,
        } => {
            let o = gauntlet_lab::autograsp::AutograspOptions {
                tremor_rad: tremor,
                seed,
                out,
                placement_error_m: placement_error * 1e-3,
            };
            let rows = gauntlet_lab::autograsp::autograsp(&o, |line| eprintln!("{line}"))?;
            emit(&if json {
                serde_json::to_string_pretty(&rows)? + "\n"
            } else {
                gauntlet_lab::autograsp::table(&rows)
            })?;
            eprintln!("wrote {}/autograsp.csv", o.out.display());
        }
    }
    Ok(())
}

/// Run one `gauntlet mine` subcommand.
pub fn mine(command: MineCommand) -> Result<()> {
    match command {
        MineCommand::Grasps {
            files,
            topic_suffix,
            components,
            k,
            seed,
            out,
        } => {
            let p = gauntlet_lab::mine::read_postures(&files, &topic_suffix)?;
            let g = gauntlet_lab::mine::grasps(p, components, k, seed)?;
            emit(&gauntlet_lab::mine::grasps_text(&g)?)?;
            if let Some(out) = out {
                write_file(&out, gauntlet_lab::mine::grasps_csv(&g)?)?;
                eprintln!("wrote {}", out.display());
            }
        }
        MineCommand::Rules {
            file,
            min_support,
            min_confidence,
            top,
        } => {
            let (t, rules) = gauntlet_lab::mine::rules(&file, min_support, min_confidence)?;
            emit(&gauntlet_lab::mine::rules_text(&t, &rules, top))?;
        }
        MineCommand::Tune {
            scans,
            rules,
            cells,
            trials,
            seed,
            out,
        } => {
            if !(2..=gauntlet_lab::experiment::MAX_TRIALS).contains(&trials) {
                anyhow::bail!(
                    "--trials {trials}: between 2 and {}",
                    gauntlet_lab::experiment::MAX_TRIALS
                );
            }
            let t = gauntlet_lab::mine::tune(&scans, rules.as_deref(), cells, trials, seed)?;
            gauntlet_lab::mine::write_tuned(&t, &out)?;
            emit(&gauntlet_lab::mine::tune_text(&t))?;
            eprintln!("wrote {}", out.display());
        }
    }
    Ok(())
}
