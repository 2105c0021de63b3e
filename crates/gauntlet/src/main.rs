//! The `gauntlet` command.

use std::io::IsTerminal;
use std::path::PathBuf;

use anyhow::Result;
use clap::{Parser, Subcommand};
use gauntlet::config::{ControllerKind, DEFAULT_SCENARIO, Loaded};
use gauntlet::scenario::{self, Progress, RunOptions, Summary};
use indicatif::{ProgressBar, ProgressStyle};

/// Teleoperate robot arms and hands from data gloves — filtered, mapped, fuzzy- or
/// PID-controlled, supervised for safety, simulated or real.
#[derive(Parser)]
#[command(name = "gauntlet", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario (default: the embedded `glove-fuzzy-ur3e`, seed 000's grasp experiment
    /// in simulation) and print a summary.
    Run {
        /// Scenario name; only `glove-fuzzy-ur3e` exists so far.
        #[arg(default_value = "glove-fuzzy-ur3e")]
        scenario: String,
        /// Run a scenario from this TOML file instead of the embedded one.
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
        /// Print the embedded scenario file and exit.
        #[arg(long)]
        show_default_config: bool,
        /// Joint-velocity controller: Table 2 (fuzzy) or Eq. (4) (piecewise).
        #[arg(long, value_enum)]
        controller: Option<ControllerKind>,
        /// Simulation seed (same seed, same run).
        #[arg(long, value_name = "N")]
        seed: Option<u64>,
        /// Pace simulated time to the wall clock (default: as fast as the machine allows).
        #[arg(long)]
        realtime: bool,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Fuzzy-logic tools.
    Fuzzy {
        #[command(subcommand)]
        command: FuzzyCommand,
    },
    /// Signal tools.
    Signal {
        #[command(subcommand)]
        command: SignalCommand,
    },
}

#[derive(Subcommand)]
enum FuzzyCommand {
    /// Evaluate an FLL engine on CSV from stdin (header = input names); write inputs and
    /// outputs as CSV to stdout, like fuzzylite's batch mode.
    Eval {
        /// The FLL file.
        file: PathBuf,
        /// Samples of the integral defuzzifiers (default: the file's, else fuzzylite's 1000).
        #[arg(long, value_name = "N")]
        resolution: Option<usize>,
        /// Compute the centroid analytically (piecewise-linear terms only).
        #[arg(long, conflicts_with = "resolution")]
        exact: bool,
    },
}

#[derive(Subcommand)]
enum SignalCommand {
    /// Butterworth low-pass every column of CSV from stdin (with a header) to stdout.
    Lowpass {
        /// Filter order.
        #[arg(long, default_value_t = 2)]
        order: usize,
        /// Cut-off frequency, Hz.
        #[arg(long, default_value_t = 5.0)]
        cutoff: f64,
        /// Sample rate, Hz.
        #[arg(long, default_value_t = 90.0)]
        rate: f64,
        /// Start from steady state at the first row instead of from zero (scipy's sosfilt
        /// starts from zero).
        #[arg(long)]
        prime: bool,
    },
}

struct Bar(Option<ProgressBar>);

impl Progress for Bar {
    fn start(&mut self, steps: usize) {
        if std::io::stderr().is_terminal() {
            let bar = ProgressBar::new(steps as u64);
            bar.set_style(
                ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}")
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            self.0 = Some(bar);
        }
    }

    fn update(&mut self, index: usize, what: &str, t: f64) {
        match &self.0 {
            Some(bar) => {
                bar.set_position(index as u64);
                bar.set_message(format!("{what} (t = {t:.1} s)"));
            }
            None => eprintln!("[{t:7.2} s] step {}: {what}", index + 1),
        }
    }
}

fn print_summary(s: &Summary) {
    let row = |v: &[f64; 6], digits: usize| {
        v.iter()
            .map(|x| format!("{x:.digits$}"))
            .collect::<Vec<_>>()
            .join("  ")
    };
    println!(
        "scenario            {} (controller {}, seed {})",
        s.scenario, s.controller, s.seed
    );
    match &s.failure {
        None => println!("task                success"),
        Some(why) => println!("task                FAILED: {why}"),
    }
    println!("placement error     {:.1} mm", s.placement_error_mm);
    println!(
        "task time           {:.1} s (simulated; {} control steps in {:.2} s wall)",
        s.task_time_s, s.steps, s.wall_time_s
    );
    println!(
        "peak joint speed    {} deg/s (joints 1-6)",
        row(&s.peak_joint_velocity_deg_s, 1)
    );
    println!("RMS jerk            {} deg/s^3", row(&s.rms_jerk_deg_s3, 0));
    let p = s.control_step_us;
    println!(
        "control step        p50 {:.1} us   p99 {:.1} us   max {:.1} us",
        p.p50, p.p99, p.max
    );
    let l = s.sample_to_command_latency_ms;
    println!(
        "sample->command     p50 {:.2} ms   p99 {:.2} ms   (+ filter group delay {:.1} ms)",
        l.p50, l.p99, s.filter_group_delay_ms
    );
    let v = &s.supervisor;
    println!(
        "supervisor          {} commands: {} clamped ({} near position limits), {} non-finite, {} stale",
        v.commands, v.clamped, v.position_clamps, v.non_finite, v.stale
    );
    println!("rejected samples    {}", s.rejected_samples);
}

fn main() -> Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Run {
            scenario,
            config,
            show_default_config,
            controller,
            seed,
            realtime,
            json,
        } => {
            if show_default_config {
                print!("{DEFAULT_SCENARIO}");
                return Ok(());
            }
            let loaded = match config {
                Some(path) => Loaded::from_file(&path)?,
                None if scenario == "glove-fuzzy-ur3e" => Loaded::embedded()?,
                None => {
                    anyhow::bail!("unknown scenario `{scenario}` (available: glove-fuzzy-ur3e)")
                }
            };
            let mut bar = Bar(None);
            let summary = scenario::run(
                &loaded,
                RunOptions {
                    controller,
                    seed,
                    realtime,
                },
                &mut bar,
            )?;
            if let Some(b) = bar.0 {
                b.finish_and_clear();
            }
            if json {
                println!("{}", serde_json::to_string_pretty(&summary)?);
            } else {
                print_summary(&summary);
            }
            if !summary.task_success {
                std::process::exit(2);
            }
        }
        Command::Fuzzy {
            command:
                FuzzyCommand::Eval {
                    file,
                    resolution,
                    exact,
                },
        } => {
            gauntlet::tools::fuzzy_eval(
                &file.display().to_string(),
                resolution,
                exact,
                std::io::stdin().lock(),
                std::io::stdout().lock(),
            )?;
        }
        Command::Signal {
            command:
                SignalCommand::Lowpass {
                    order,
                    cutoff,
                    rate,
                    prime,
                },
        } => {
            gauntlet::tools::lowpass(
                order,
                cutoff,
                rate,
                prime,
                std::io::stdin().lock(),
                std::io::stdout().lock(),
            )?;
        }
    }
    Ok(())
}
