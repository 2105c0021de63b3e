//! The `gauntlet` command.

use std::io::IsTerminal;
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use gauntlet::config::{ControllerKind, DEFAULT_SCENARIO, Loaded};
use gauntlet::scenarios::{
    self, DUAL_ARM, GLOVE_FUZZY_UR3E, RunOptions, dual_arm, glove_fuzzy_ur3e,
};
use gauntlet::text;
use gauntlet_runtime::{Progress, RecordingSummary};
use indicatif::{ProgressBar, ProgressStyle};

/// Teleoperate robot arms from data gloves and wrist trackers — filtered, mapped, fuzzy- or
/// piecewise-controlled or servoed through IK, supervised for safety, recorded; in simulation.
#[derive(Parser)]
#[command(name = "gauntlet", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario (default: the embedded `glove-fuzzy-ur3e`, seed 000's grasp experiment
    /// in simulation), record it, and print a summary.
    Run {
        /// Scenario: `glove-fuzzy-ur3e` (seed 000) or `dual-arm` (seed 002); `--list` names
        /// them all.
        #[arg(default_value = GLOVE_FUZZY_UR3E)]
        scenario: String,
        /// List the scenarios, one line each, and exit.
        #[arg(long)]
        list: bool,
        /// Run a scenario from this TOML file instead of the embedded one.
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
        /// Print the embedded scenario file and exit.
        #[arg(long)]
        show_default_config: bool,
        /// Joint-velocity controller: Table 2 (fuzzy) or Eq. (4) (piecewise); `glove-fuzzy-ur3e`
        /// only.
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
        /// Record every stream to this MCAP file (default: `runs/<scenario>-<UTC time>.mcap`).
        #[arg(long, value_name = "FILE.mcap", conflicts_with = "no_record")]
        record: Option<PathBuf>,
        /// Do not record.
        #[arg(long)]
        no_record: bool,
        /// Serve a live 3-D view for the Foxglove app on ws://127.0.0.1:PORT while the run goes
        /// on (implies --realtime).
        #[arg(long, value_name = "PORT", num_args = 0..=1, default_missing_value = "8765")]
        live: Option<u16>,
    },
    /// Re-drive the pipeline from a recording's glove samples and check that every command
    /// reproduces bit for bit (exit status 0 if so, 2 if not).
    Replay {
        /// The recording.
        file: PathBuf,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Summarise a recording: metadata, channels, rates, gaps, damage and the run's figures.
    Inspect {
        /// The recording.
        file: PathBuf,
        /// Print as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Write an HTML report of a recording (inline SVG, no network): seed 000's figures for
    /// that run and its latency histogram.
    Report {
        /// The recording.
        file: PathBuf,
        /// Where to write the page (default: the recording's name with `.html`).
        #[arg(long, short, value_name = "FILE.html")]
        out: Option<PathBuf>,
    },
    /// Fuzzy-logic tools.
    Fuzzy {
        #[command(subcommand)]
        command: FuzzyCommand,
    },
    /// Kinematics tools: forward and inverse kinematics of a URDF chain, CSV in and out.
    Kin {
        #[command(subcommand)]
        command: KinCommand,
    },
    /// Signal tools.
    Signal {
        #[command(subcommand)]
        command: SignalCommand,
    },
}

#[derive(Subcommand)]
enum FuzzyCommand {
    /// Evaluate an FLL (or `.fis`) engine on CSV from stdin (header = input names); write inputs and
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
    /// Sample an engine's control surface over two inputs (the others held fixed): CSV, and
    /// an SVG of the membership functions and the surface (seed 000 Figs. 8–10).
    Surface {
        /// The FLL file.
        file: PathBuf,
        /// Input along x (default: the first).
        #[arg(long)]
        x: Option<String>,
        /// Input along y (default: the second).
        #[arg(long)]
        y: Option<String>,
        /// Output to plot (default: the first).
        #[arg(long)]
        output: Option<String>,
        /// Grid points per axis.
        #[arg(long, default_value_t = 41)]
        points: usize,
        /// Hold another input at a value: `--at name=value` (default: its range's middle).
        #[arg(long, value_name = "NAME=VALUE")]
        at: Vec<String>,
        /// Write the CSV here (default: stdout).
        #[arg(long, value_name = "FILE")]
        csv: Option<PathBuf>,
        /// Write the SVG here.
        #[arg(long, value_name = "FILE")]
        svg: Option<PathBuf>,
    },
    /// Convert between FLL and MATLAB FIS (by the files' extensions).
    Convert {
        /// Engine to read (`.fll` or `.fis`).
        from: PathBuf,
        /// Engine to write (`.fll` or `.fis`).
        to: PathBuf,
    },
    /// Compile an engine to a lookup table (multilinear interpolation), write it as CSV and
    /// print its measured worst-case error.
    Compile {
        /// The FLL file.
        file: PathBuf,
        /// Grid points per input: one number for all, or one per input (`33,17`).
        #[arg(long, default_value = "65")]
        points: String,
        /// Write the table here (default: stdout).
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
    },
}

#[derive(clap::Args)]
struct ChainArgs {
    /// The robot description.
    #[arg(long, value_name = "FILE")]
    urdf: PathBuf,
    /// First link of the chain.
    #[arg(long, default_value = "base_link")]
    base: String,
    /// Last link of the chain.
    #[arg(long, default_value = "tcp")]
    tip: String,
}

#[derive(Subcommand)]
enum KinCommand {
    /// Joint values on stdin (CSV, one column per joint: named by the joints' names, or in
    /// chain order), tip poses `x,y,z,qx,qy,qz,qw` on stdout (m, unit quaternion).
    Fk {
        #[command(flatten)]
        chain: ChainArgs,
    },
    /// Tip poses on stdin (CSV `x,y,z,qx,qy,qz,qw`), joint values, `converged` (1/0),
    /// `residual_m` and `residual_rad` on stdout. Damped least squares with adaptive damping.
    ///
    /// A row may give its own start in `start_<joint>` columns, one for every joint (e.g. the
    /// robot's current configuration, as a teleoperation loop would); without them each row
    /// starts from the previous row's solution (the first from the joints' mid-range). If that
    /// start does not converge, five fallback shapes (mid-range, elbow up and down, shoulder
    /// left and right) and then up to `--restarts` random configurations are tried; the first
    /// that converges is returned, else the closest. Any other column is an error.
    Ik {
        #[command(flatten)]
        chain: ChainArgs,
        /// Iterations per start.
        #[arg(long, default_value_t = 100)]
        iterations: usize,
        /// Position tolerance, m.
        #[arg(long, default_value_t = 1e-5)]
        tolerance_m: f64,
        /// Orientation tolerance, rad.
        #[arg(long, default_value_t = 1e-4)]
        tolerance_rad: f64,
        /// Random restarts after the given and fallback starts (deterministic: the same input
        /// gives the same output).
        #[arg(long, default_value_t = 32)]
        restarts: usize,
        /// Add a `solve_us` column: each row's solve time, µs.
        #[arg(long)]
        time: bool,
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

    fn note(&mut self, what: &str) {
        match &self.0 {
            Some(bar) => bar.println(what),
            None => eprintln!("{what}"),
        }
    }
}

/// Say where the run was recorded (on stderr: stdout is the summary).
fn recorded(r: &RecordingSummary) {
    eprintln!(
        "recorded to {} ({} messages, {:.1} MB{})",
        r.path.display(),
        r.messages,
        r.bytes as f64 / 1e6,
        if r.dropped > 0 {
            format!(", {} records DROPPED: the writer fell behind", r.dropped)
        } else {
            String::new()
        }
    );
}

/// Write to stdout; a closed pipe (`| head`) ends the program quietly instead of panicking.
fn emit(text: &str) -> Result<()> {
    use std::io::Write;
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        other => Ok(other?),
    }
}

fn main() {
    if let Err(e) = run(Cli::parse()) {
        // `gauntlet … | head` closes the pipe early: that is not an error worth a message.
        let broken_pipe = e.chain().any(|c| {
            let io = c.downcast_ref::<std::io::Error>().or_else(|| {
                match c.downcast_ref::<csv::Error>().map(csv::Error::kind) {
                    Some(csv::ErrorKind::Io(io)) => Some(io),
                    _ => None,
                }
            });
            io.is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
        });
        if broken_pipe {
            std::process::exit(0);
        }
        eprintln!("Error: {e:#}");
        std::process::exit(1);
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Run {
            scenario,
            list,
            config,
            show_default_config,
            controller,
            seed,
            realtime,
            json,
            record,
            no_record,
            live,
        } => {
            if list {
                let mut s = String::new();
                for (name, what) in scenarios::LIST {
                    s.push_str(&format!("{name:<18} {what}\n"));
                }
                return emit(&s);
            }
            if !scenarios::LIST.iter().any(|(n, _)| *n == scenario) {
                anyhow::bail!(
                    "unknown scenario `{scenario}` (available: {}; `gauntlet run --list` says what each is)",
                    scenarios::LIST.map(|(n, _)| n).join(", ")
                );
            }
            if show_default_config {
                return emit(if scenario == DUAL_ARM {
                    dual_arm::DUAL_SCENARIO
                } else {
                    DEFAULT_SCENARIO
                });
            }
            let opts = |name: &str| RunOptions {
                record: match &record {
                    Some(p) => Some(p.clone()),
                    None if no_record => None,
                    None => Some(text::default_recording(name)),
                },
                live,
                controller,
                seed,
                realtime,
            };
            let mut bar = Bar(None);
            let (printed, recording, success) = if scenario == DUAL_ARM {
                if controller.is_some() {
                    anyhow::bail!(
                        "--controller chooses seed 000's joint-velocity controller; `dual-arm` servos poses through IK and has none"
                    );
                }
                let (text_, origin) = match &config {
                    Some(p) => (
                        std::fs::read_to_string(p)
                            .with_context(|| format!("reading scenario {}", p.display()))?,
                        p.display().to_string(),
                    ),
                    None => (
                        dual_arm::DUAL_SCENARIO.to_owned(),
                        "embedded dual-arm".to_owned(),
                    ),
                };
                let s = dual_arm::run(&text_, &origin, opts(DUAL_ARM), &mut bar)?;
                let printed = if json {
                    serde_json::to_string_pretty(&s)? + "\n"
                } else {
                    text::dual_summary(&s)
                };
                (printed, s.recording, s.task_success)
            } else {
                let loaded = match &config {
                    Some(path) => Loaded::from_file(path)?,
                    None => Loaded::embedded()?,
                };
                let s = glove_fuzzy_ur3e::run(&loaded, opts(&loaded.scenario.name), &mut bar)?;
                let printed = if json {
                    serde_json::to_string_pretty(&s)? + "\n"
                } else {
                    text::glove_summary(&s)
                };
                (printed, s.recording, s.task_success)
            };
            if let Some(b) = bar.0 {
                b.finish_and_clear();
            }
            emit(&printed)?;
            if let Some(r) = &recording {
                recorded(r);
            }
            if !success {
                std::process::exit(2);
            }
        }
        Command::Replay { file, json } => {
            let rec = gauntlet::replay::Recording::open(&file)?;
            let r = gauntlet::replay::replay(&rec)?;
            if json {
                emit(&format!("{}\n", serde_json::to_string_pretty(&r)?))?;
            } else {
                emit(&text::replay(&file, &r))?;
            }
            if !r.reproduced() {
                std::process::exit(2);
            }
        }
        Command::Inspect { file, json } => {
            let rec = gauntlet::replay::Recording::open(&file)?;
            let i = gauntlet::inspect::inspect(&rec)?;
            if json {
                emit(&format!("{}\n", serde_json::to_string_pretty(&i)?))?;
            } else {
                emit(&text::inspection(&i))?;
            }
        }
        Command::Report { file, out } => {
            let rec = gauntlet::replay::Recording::open(&file)?;
            let html = gauntlet::report::report(&rec)?;
            let out = out.unwrap_or_else(|| file.with_extension("html"));
            std::fs::write(&out, html).with_context(|| format!("writing {}", out.display()))?;
            if let Some(d) = &rec.contents.damage {
                eprintln!(
                    "{}: damaged {d}; the report covers what came before",
                    file.display()
                );
            }
            eprintln!("report written to {}", out.display());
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
                &file,
                resolution,
                exact,
                std::io::stdin().lock(),
                std::io::stdout().lock(),
            )?;
        }
        Command::Fuzzy {
            command:
                FuzzyCommand::Surface {
                    file,
                    x,
                    y,
                    output,
                    points,
                    at,
                    csv,
                    svg,
                },
        } => {
            let mut engine = gauntlet::tools::load_engine(&file)?;
            let at = at
                .iter()
                .map(|a| {
                    let (n, v) = a
                        .split_once('=')
                        .with_context(|| format!("--at `{a}`: expected NAME=VALUE"))?;
                    let v: f64 = v
                        .parse()
                        .with_context(|| format!("--at `{a}`: `{v}` is not a number"))?;
                    Ok((n.to_owned(), v))
                })
                .collect::<Result<Vec<_>>>()?;
            let spec = gauntlet::surface::SurfaceSpec {
                x,
                y,
                output,
                points,
                at,
            };
            let surface = gauntlet::surface::sample(&mut engine, &spec)?;
            let text = surface.to_csv();
            match csv {
                Some(p) => {
                    std::fs::write(&p, text).with_context(|| format!("writing {}", p.display()))?
                }
                None => emit(&text)?,
            }
            if let Some(p) = svg {
                std::fs::write(&p, gauntlet::surface::to_svg(&engine, &surface)?)
                    .with_context(|| format!("writing {}", p.display()))?;
            }
        }
        Command::Fuzzy {
            command: FuzzyCommand::Convert { from, to },
        } => gauntlet::tools::convert(&from, &to)?,
        Command::Fuzzy {
            command: FuzzyCommand::Compile { file, points, out },
        } => {
            let mut engine = gauntlet::tools::load_engine(&file)?;
            let n: Vec<usize> = points
                .split(',')
                .map(|p| {
                    p.trim()
                        .parse::<usize>()
                        .with_context(|| format!("--points `{points}`: `{p}` is not a count"))
                })
                .collect::<Result<_>>()?;
            let n = if n.len() == 1 {
                vec![n[0]; engine.inputs.len()]
            } else {
                n
            };
            let table = engine.compile(&n)?;
            match out {
                Some(p) => std::fs::write(&p, table.to_csv())
                    .with_context(|| format!("writing {}", p.display()))?,
                None => emit(&table.to_csv())?,
            }
            for (o, e) in table.outputs.iter().zip(&table.max_error) {
                eprintln!(
                    "{o}: grid {n:?}, largest error {e:.3e} over {} probe points (cell centres and random points)",
                    table.probes
                );
            }
        }
        Command::Kin {
            command: KinCommand::Fk { chain },
        } => {
            let c = gauntlet::tools::load_chain(&chain.urdf, &chain.base, &chain.tip)?;
            gauntlet::tools::kin_fk(&c, std::io::stdin().lock(), std::io::stdout().lock())?;
        }
        Command::Kin {
            command:
                KinCommand::Ik {
                    chain,
                    iterations,
                    tolerance_m,
                    tolerance_rad,
                    restarts,
                    time,
                },
        } => {
            for (name, v) in [
                ("--tolerance-m", tolerance_m),
                ("--tolerance-rad", tolerance_rad),
            ] {
                if !(v.is_finite() && v > 0.0) {
                    anyhow::bail!("{name} {v}: must be a finite number above 0");
                }
            }
            let c = gauntlet::tools::load_chain(&chain.urdf, &chain.base, &chain.tip)?;
            let options = gauntlet::tools::IkOptions {
                ik: gauntlet_kinematics::DlsIk {
                    max_iterations: iterations.max(1),
                    tolerance_m,
                    tolerance_rad,
                    ..Default::default()
                },
                restarts,
                time,
            };
            gauntlet::tools::kin_ik(
                &c,
                &options,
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
