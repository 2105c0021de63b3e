//! The `gauntlet` command.

use std::io::IsTerminal;
use std::path::PathBuf;

use anyhow::{Context, Result};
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
        /// Scenario: `glove-fuzzy-ur3e` (seed 000) or `dual-arm` (seed 002; recording, the live
        /// view and the controller options apply to `glove-fuzzy-ur3e`).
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
    /// `residual_m` and `residual_rad` on stdout. Damped least squares with adaptive damping;
    /// each row starts from the previous solution.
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

/// Write to stdout; a closed pipe (`| head`) ends the program quietly instead of panicking.
fn emit(text: &str) -> Result<()> {
    use std::io::Write;
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        other => Ok(other?),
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
    println!(
        "collision guard     {} commands braked; {} invalid configurations sent",
        s.guard.braked, s.guard.invalid_configurations_sent
    );
    println!("rejected samples    {}", s.rejected_samples);
}

/// `runs/<scenario>-<YYYYmmdd-HHMMSS>.mcap`, UTC.
fn default_recording(scenario: &str) -> PathBuf {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let days = (secs / 86_400) as i64 + 719_468;
    let era = days.div_euclid(146_097);
    let doe = days.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    let s = secs % 86_400;
    PathBuf::from("runs").join(format!(
        "{scenario}-{y:04}{m:02}{d:02}-{:02}{:02}{:02}.mcap",
        s / 3600,
        s / 60 % 60,
        s % 60
    ))
}

fn print_replay(file: &std::path::Path, r: &gauntlet::replay::ReplayReport) {
    println!(
        "replay              {} (recorded by Gauntlet {})",
        file.display(),
        r.recorded_by
    );
    println!("glove samples       {}", r.samples);
    println!(
        "commands            {} of {} identical to the last bit",
        r.identical, r.commands
    );
    if let Some(m) = &r.first_mismatch {
        println!(
            "first difference    t = {} s: recorded {:?}, replayed {:?}",
            m.t, m.recorded, m.replayed
        );
    }
    if let Some(d) = &r.damage {
        println!("damage              {d} (replayed up to there)");
    }
    println!(
        "result              {}",
        if r.reproduced() {
            "reproduced bit for bit"
        } else {
            "NOT reproduced"
        }
    );
}

fn inspection_text(i: &gauntlet::replay::Inspection) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(s, "file      {} ({} bytes)", i.file, i.bytes);
    let _ = writeln!(
        s,
        "state     {}",
        match (&i.damage, i.complete) {
            (None, true) => "complete".to_owned(),
            (Some(d), _) => format!("DAMAGED {d}; everything before is readable"),
            (None, false) => "incomplete".to_owned(),
        }
    );
    for k in [
        "version",
        "format",
        "scenario",
        "controller",
        "seed",
        "scenario_origin",
    ] {
        if let Some(v) = i.metadata.get(k) {
            let _ = writeln!(s, "{k:<9} {v}");
        }
    }
    let _ = writeln!(
        s,
        "\n{:<26} {:<38} {:>8} {:>10} {:>9} {:>16}",
        "topic", "schema", "messages", "rate (Hz)", "span (s)", "largest gap (s)"
    );
    for c in &i.channels {
        let _ = writeln!(
            s,
            "{:<26} {:<38} {:>8} {:>10.1} {:>9.2} {:>8.4} at {:.2}",
            c.topic,
            c.schema,
            c.messages,
            c.rate_hz,
            c.span_s.1 - c.span_s.0,
            c.largest_gap_s.0,
            c.largest_gap_s.1
        );
    }
    let peak: Vec<String> = i
        .peak_joint_speed_deg_s
        .iter()
        .map(|v| format!("{v:.1}"))
        .collect();
    let _ = writeln!(s, "\npeak joint speed    {} deg/s", peak.join("  "));
    let _ = writeln!(
        s,
        "supervisor          {} commands altered",
        i.supervised_commands_altered
    );
    match &i.summary {
        Some(j) => {
            let f = |k: &str| j.get(k).map(|v| v.to_string()).unwrap_or_default();
            let _ = writeln!(
                s,
                "run summary         task_success {}, placement_error_mm {}, task_time_s {}, steps {}",
                f("task_success"),
                f("placement_error_mm"),
                f("task_time_s"),
                f("steps")
            );
        }
        None => {
            let _ = writeln!(s, "run summary         none (the run did not finish)");
        }
    }
    s
}

fn run_dual(config: Option<&std::path::Path>, seed: Option<u64>, json: bool) -> Result<()> {
    let (text, origin) = match config {
        Some(p) => (
            std::fs::read_to_string(p)
                .with_context(|| format!("reading scenario {}", p.display()))?,
            p.display().to_string(),
        ),
        None => (
            gauntlet::dual::DUAL_SCENARIO.to_owned(),
            "embedded dual-arm".to_owned(),
        ),
    };
    let scenario = gauntlet::dual::DualScenario::parse(&text, &origin)?;
    let mut bar = Bar(None);
    let s = gauntlet::dual::run(&scenario, seed, &mut bar)?;
    if let Some(b) = bar.0 {
        b.finish_and_clear();
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&s)?);
    } else {
        println!("scenario            {} (seed {})", s.scenario, s.seed);
        match &s.failure {
            None => println!("task                success"),
            Some(why) => println!("task                FAILED: {why}"),
        }
        println!(
            "placement error     {:.1} mm from the box centre",
            s.placement_error_mm
        );
        println!(
            "task time           {:.1} s (simulated; {} control steps in {:.2} s wall)",
            s.task_time_s, s.steps, s.wall_time_s
        );
        for (name, a) in [("arm a", &s.arm_a), ("arm b", &s.arm_b)] {
            let holds: Vec<String> = a.holds.iter().map(|(k, v)| format!("{k} {v}")).collect();
            println!(
                "{name}               holds: {}; re-syncs: {} automatic, {} manual; {} re-couplings for a camera or scale change; {} steps holding; {} limiter clamps",
                if holds.is_empty() {
                    "none".to_owned()
                } else {
                    holds.join(", ")
                },
                a.automatic_resyncs,
                a.manual_resyncs,
                a.view_recouplings,
                a.steps_holding,
                a.limiter_clamps
            );
        }
        println!(
            "invalid sent        {} configurations",
            s.invalid_configurations_sent
        );
        let p = s.control_step_us;
        println!(
            "control step        p50 {:.1} us   p99 {:.1} us   max {:.1} us (two arms, {} collision pairs)",
            p.p50, p.p99, p.max, s.collision_pairs
        );
    }
    if !s.task_success {
        std::process::exit(2);
    }
    Ok(())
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
            if scenario == "dual-arm" {
                let unsupported = [
                    ("--record", record.is_some()),
                    ("--live", live.is_some()),
                    ("--controller", controller.is_some()),
                    ("--realtime", realtime),
                ];
                if let Some((flag, _)) = unsupported.iter().find(|(_, set)| *set) {
                    anyhow::bail!(
                        "{flag} applies to glove-fuzzy-ur3e; the dual-arm scenario is not recorded or paced yet"
                    );
                }
                if show_default_config {
                    emit(gauntlet::dual::DUAL_SCENARIO)?;
                    return Ok(());
                }
                return run_dual(config.as_deref(), seed, json);
            }
            if show_default_config {
                emit(DEFAULT_SCENARIO)?;
                return Ok(());
            }
            let loaded = match config {
                Some(path) => Loaded::from_file(&path)?,
                None if scenario == "glove-fuzzy-ur3e" => Loaded::embedded()?,
                None => {
                    anyhow::bail!(
                        "unknown scenario `{scenario}` (available: glove-fuzzy-ur3e, dual-arm)"
                    )
                }
            };
            let mut bar = Bar(None);
            let summary = scenario::run(
                &loaded,
                RunOptions {
                    record: match record {
                        Some(p) => Some(p),
                        None if no_record => None,
                        None => Some(default_recording(&loaded.scenario.name)),
                    },
                    live,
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
            if let Some(r) = &summary.recording {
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
            if !summary.task_success {
                std::process::exit(2);
            }
        }
        Command::Replay { file, json } => {
            let rec = gauntlet::replay::Recording::open(&file)?;
            let r = gauntlet::replay::replay(&rec)?;
            if json {
                emit(&format!("{}\n", serde_json::to_string_pretty(&r)?))?;
            } else {
                print_replay(&file, &r);
            }
            if !r.reproduced() {
                std::process::exit(2);
            }
        }
        Command::Inspect { file, json } => {
            let rec = gauntlet::replay::Recording::open(&file)?;
            let i = gauntlet::replay::inspect(&rec)?;
            if json {
                emit(&format!("{}\n", serde_json::to_string_pretty(&i)?))?;
            } else {
                emit(&inspection_text(&i))?;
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
            let ik = gauntlet_kinematics::DlsIk {
                max_iterations: iterations.max(1),
                tolerance_m,
                tolerance_rad,
                ..Default::default()
            };
            gauntlet::tools::kin_ik(&c, &ik, std::io::stdin().lock(), std::io::stdout().lock())?;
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
