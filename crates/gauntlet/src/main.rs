//! The `gauntlet` command: argument parsing (`args.rs`), exit statuses (`exit.rs`), printing
//! (`text.rs` and each subcommand's module), and what only a command does — URLs of robots and
//! devices turned into drivers (`robots.rs`, `devices.rs`), the robot process (`remote/`), the
//! interactive calibration. The scenarios, the readers of recordings and the offline tools are
//! libraries: `gauntlet-scenarios`, `gauntlet-view`, `gauntlet-lab`.

// Its doc comments are the commands' `--help` text, not rustdoc Markdown.
#[allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]
mod args;
mod calibrate;
mod devices;
mod exit;
mod fuzzy;
mod kin;
mod offline;
mod remote;
mod robots;
mod text;

use std::io::IsTerminal;

use crate::exit::{Exit, Internal, status_of, write_file};
use anyhow::{Context, Result};
use args::{Cli, Command, HandActionArg, SignalCommand};
use clap::Parser;
use gauntlet_runtime::{Progress, RecordingSummary};
use gauntlet_scenarios::{self as scenarios, RunOptions, ScenarioFile};
use indicatif::{ProgressBar, ProgressStyle};

struct Bar(Option<ProgressBar>);

/// A progress bar of `len` steps drawn as `template` says, when stderr is a terminal.
fn progress_bar(len: usize, template: &str) -> Option<ProgressBar> {
    std::io::stderr().is_terminal().then(|| {
        let bar = ProgressBar::new(len as u64);
        bar.set_style(
            ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        bar
    })
}

impl Progress for Bar {
    fn start(&mut self, steps: usize) {
        self.0 = progress_bar(steps, "{bar:30} {pos}/{len} {msg}");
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
        Err(e) => Err(anyhow::Error::new(Internal(format!(
            "writing to stdout: {e}"
        )))),
        Ok(()) => Ok(()),
    }
}

fn main() {
    // A panic is a bug: say so, and end with the internal-error status (not Rust's 101).
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        default_hook(info);
        eprintln!(
            "Error: internal error (a bug in Gauntlet {}; please report it with the command that caused it)",
            env!("CARGO_PKG_VERSION")
        );
    }));
    let cli = Cli::parse();
    let status = match std::panic::catch_unwind(move || run(cli)) {
        Ok(Ok(status)) => status,
        Ok(Err(e)) => {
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
                Exit::Success
            } else {
                eprintln!("Error: {e:#}");
                status_of(&e)
            }
        }
        Err(_) => Exit::Internal,
    };
    status.exit()
}

/// Ctrl-C (SIGINT) and SIGTERM request `stop`; a second one ends the process at once.
fn stop_on_signals(stop: &gauntlet_runtime::Stop) -> Result<()> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    for signal in [SIGINT, SIGTERM] {
        let flag = stop.flag();
        signal_hook::flag::register_conditional_shutdown(signal, Exit::Interrupted.code(), flag)
            .and_then(|_| signal_hook::flag::register(signal, stop.flag()))
            .map_err(|e| {
                anyhow::Error::new(Internal(format!("installing the signal handler: {e}")))
            })?;
    }
    Ok(())
}

/// The status of a command that read a recording: partial if the file is damaged.
fn whole_or_partial(rec: &gauntlet_runtime::replay::Recording) -> Exit {
    if rec.contents.damage.is_some() {
        Exit::Partial
    } else {
        Exit::Success
    }
}

/// The scenario file: `--config`, or `named`'s embedded one (named so in errors).
fn scenario_file(
    config: Option<&std::path::Path>,
    named: &scenarios::Named,
) -> Result<ScenarioFile> {
    Ok(match config {
        Some(p) => ScenarioFile {
            text: gauntlet_runtime::files::read_text(p)
                .with_context(|| format!("reading scenario {}", p.display()))?,
            origin: p.display().to_string(),
            path: Some(p.to_owned()),
        },
        None => ScenarioFile::embedded(named),
    })
}

/// A run's status: success, failure, or stopped on request.
fn run_status(success: bool, interrupted: bool) -> Exit {
    match (success, interrupted) {
        (_, true) => Exit::Interrupted,
        (true, false) => Exit::Success,
        (false, false) => Exit::Failed,
    }
}

fn run(cli: Cli) -> Result<Exit> {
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
            fault,
            robot,
            credentials,
        } => {
            if list {
                let mut s = String::new();
                for (_, n) in scenarios::all() {
                    s.push_str(&format!("{:<18} {}\n", n.name, n.about));
                }
                emit(&s)?;
                return Ok(Exit::Success);
            }
            let (kind, named) = scenarios::named(&scenario)?;
            if show_default_config {
                emit(named.file)?;
                return Ok(Exit::Success);
            }
            let file = scenario_file(config.as_deref(), named)?;
            let faults = gauntlet_runtime::Faults(
                fault
                    .iter()
                    .map(|f| gauntlet_runtime::Fault::parse(f))
                    .collect::<Result<_, _>>()
                    .map_err(anyhow::Error::msg)?,
            );
            let stop = gauntlet_runtime::Stop::new();
            stop_on_signals(&stop)?;
            kind.refuse(
                &scenarios::Asked {
                    controller: controller.is_some(),
                    robot: robot.is_some(),
                },
                named.name,
            )?;
            // `--robot URL`: parsed here, connected when the scenario is assembled; a real robot
            // runs in real time.
            let arms = match &robot {
                Some(url) => crate::robots::RobotTarget::parse(url, credentials.as_deref())
                    .map_err(anyhow::Error::msg)?
                    .drivers(),
                None => scenarios::ArmDrivers::default(),
            };
            let record = match record {
                Some(p) => Some(p),
                None if no_record => None,
                None => Some(text::default_recording(&kind.recording_stem(&file, named)?)),
            };
            let opts = RunOptions {
                record,
                live,
                controller: controller.map(Into::into),
                seed,
                realtime: realtime || robot.is_some(),
                stop: stop.clone(),
                faults,
                arms,
            };
            let mut bar = Bar(None);
            let ran = kind.run(&file, opts, &mut bar)?;
            if let Some(b) = bar.0 {
                b.finish_and_clear();
            }
            emit(if json { &ran.json } else { &ran.text })?;
            if let Some(r) = &ran.recording {
                recorded(r);
            }
            if let Some(e) = ran.recording_error {
                // The summary is printed; what was written before the failure is readable.
                return Err(anyhow::Error::new(Internal(format!(
                    "{e}; what was recorded before is readable up to its last complete chunk"
                ))));
            }
            return Ok(run_status(ran.success, ran.interrupted));
        }
        Command::Calibrate {
            glove,
            operator,
            out,
            hold,
            base,
            force,
        } => {
            if !(hold.is_finite() && (0.1..=60.0).contains(&hold)) {
                anyhow::bail!("--hold {hold}: hold each pose 0.1 to 60 s");
            }
            if out.exists() && !force {
                anyhow::bail!(
                    "{} exists: choose another --out or add --force",
                    out.display()
                );
            }
            let base = match &base {
                Some(p) => gauntlet_signal::Calibration::from_toml(
                    &gauntlet_runtime::files::read_text(p).context("reading --base")?,
                    &p.display().to_string(),
                )?,
                None => gauntlet_signal::Calibration::from_toml(
                    gauntlet_scenarios::config::DEFAULT_CALIBRATION,
                    "embedded calibration",
                )?,
            };
            let mut gloves = Vec::new();
            for spec in &glove {
                let d =
                    crate::devices::open_glove(spec).with_context(|| format!("--glove {spec}"))?;
                let hand = if spec.ends_with(":left") {
                    gauntlet_core::Hand::Left
                } else {
                    gauntlet_core::Hand::Right
                };
                if gloves.iter().any(|(h, _)| *h == hand) {
                    anyhow::bail!("--glove {spec}: the {hand} hand is named twice");
                }
                gloves.push((hand, d));
            }
            let cal = crate::calibrate::calibrate(
                gloves,
                &operator,
                base,
                hold,
                &mut std::io::stdin().lock(),
                &mut std::io::stdout().lock(),
            )?;
            let text = format!(
                "# Glove calibration of {operator}, written by `gauntlet calibrate`: raw readings at the two ends\n\
                 # of each joint's range (seed 000 Eq. 2): [flat, fist] for flexion, [together, spread] for *_spread.\n{}",
                cal.to_toml()
            );
            write_file(&out, text)?;
            eprintln!("calibration written to {}", out.display());
            return Ok(Exit::Success);
        }
        Command::Devices {
            stream,
            count,
            seconds,
        } => {
            let mut out = std::io::stdout().lock();
            match stream {
                None => crate::devices::list(&mut out)?,
                Some(spec) => {
                    if !(seconds.is_finite() && seconds > 0.0) {
                        anyhow::bail!("--seconds {seconds}: must be a positive number");
                    }
                    let n = crate::devices::stream_named(&spec, count, seconds, &mut out)?;
                    eprintln!("{n} readings");
                }
            }
            return Ok(Exit::Success);
        }
        Command::Keys { dir } => {
            let k = gauntlet_net::make_keys(&dir)?;
            println!(
                "wrote {} (for `gauntlet robot --users`), {} and {} (for `--credentials`)",
                k.dictionary.display(),
                k.operator.display(),
                k.viewer.display()
            );
            return Ok(Exit::Success);
        }
        Command::Hand {
            action,
            name,
            torque,
            connect,
            credentials,
            timeout,
            json,
        } => {
            let goal = match (action, name) {
                (HandActionArg::Preshape, Some(name)) if torque.is_none() => {
                    gauntlet_net::HandGoal::Preshape { name }
                }
                (HandActionArg::Preshape, None) => {
                    anyhow::bail!("`gauntlet hand preshape NAME`: which preshape?");
                }
                (HandActionArg::Grasp, None) => gauntlet_net::HandGoal::Grasp {
                    torque_target: torque.unwrap_or(0.0),
                },
                _ => {
                    anyhow::bail!(
                        "`gauntlet hand preshape NAME` or `gauntlet hand grasp [--torque N·m]`"
                    );
                }
            };
            let o = crate::remote::HandGoalOptions {
                connect,
                credentials,
                goal,
                timeout_s: timeout,
            };
            let r = crate::remote::hand_goal(&o, &mut std::io::stderr())?;
            if json {
                emit(&format!("{}\n", serde_json::to_string(&r)?))?;
            } else {
                emit(&format!(
                    "{}: {} ({} feedback messages, {:.2} s)\n",
                    r.goal,
                    if r.success { "succeeded" } else { "failed" },
                    r.feedback,
                    r.took_s
                ))?;
                emit(&format!("  {}\n", r.message))?;
            }
            return Ok(if r.success {
                Exit::Success
            } else {
                Exit::Failed
            });
        }
        Command::Robot {
            listen,
            users,
            robot,
            duration,
            status_every,
            hand,
            json,
        } => {
            if let Some(url) = &robot
                && !url.starts_with("ur://")
            {
                anyhow::bail!(
                    "--robot {url}: the robot node drives a UR (ur://HOST) or the simulated arm"
                );
            }
            let stop = gauntlet_runtime::Stop::new();
            stop_on_signals(&stop)?;
            let o = crate::remote::RobotNodeOptions {
                listen,
                users,
                robot: robot.map(|u| u.to_owned()),
                duration_s: duration,
                status_every_s: status_every,
                hand,
            };
            // Not a held lock on stderr: zenoh's threads may write to it.
            let s = crate::remote::robot_node(&o, &stop, &mut std::io::stderr())?;
            if json {
                emit(&format!("{}\n", serde_json::to_string(&s)?))?;
            } else {
                emit(&format!(
                    "robot: {} steps, {} commands taken, {} dropped, {} malformed; {} halts, {} resumed; \
                     refused: {} messages (access control), {} peers (authentication)\n\
                     link (send → receipt)      p50 {:.0} us   p99 {:.0} us   max {:.0} us\n\
                     receipt → applied          p50 {:.0} us   p99 {:.0} us   max {:.0} us\n\
                     oldest input → applied     p50 {:.2} ms   p99 {:.2} ms   max {:.2} ms\n",
                    s.steps,
                    s.accepted,
                    s.dropped,
                    s.malformed,
                    s.halts,
                    s.resumed,
                    s.refused_unauthorized,
                    s.refused_unauthenticated,
                    s.link_us.p50,
                    s.link_us.p99,
                    s.link_us.max,
                    s.receipt_to_apply_us.p50,
                    s.receipt_to_apply_us.p99,
                    s.receipt_to_apply_us.max,
                    s.input_to_apply_ms.p50,
                    s.input_to_apply_ms.p99,
                    s.input_to_apply_ms.max
                ))?;
                if let Some(h) = &s.hand {
                    emit(&format!(
                        "hand                       {} goals: {} succeeded, {} failed; {} physics steps, {} late\n",
                        h.goals, h.succeeded, h.failed, h.steps, h.late_steps
                    ))?;
                }
            }
            return Ok(Exit::Success);
        }
        Command::FakeUr {
            host,
            dashboard_port,
            script_port,
            rtde_port,
            duration,
            status_every,
        } => {
            let stop = gauntlet_runtime::Stop::new();
            stop_on_signals(&stop)?;
            let o = crate::robots::FakeUrOptions {
                host,
                dashboard_port,
                script_port,
                rtde_port,
                duration_s: duration,
                status_every_s: status_every,
            };
            crate::robots::fake_ur(&o, &stop, &mut std::io::stdout().lock())?;
            return Ok(Exit::Success);
        }
        Command::Sweep {
            scenario,
            seeds,
            config,
            jobs,
            csv,
            json,
            min_rate,
        } => {
            if !(min_rate.is_finite() && (0.0..=1.0).contains(&min_rate)) {
                anyhow::bail!("--min-rate {min_rate}: a rate from 0 to 1");
            }
            let (kind, named) = scenarios::named(&scenario)?;
            let file = scenario_file(config.as_deref(), named)?;
            let seeds = gauntlet_lab::sweep::parse_seeds(&seeds)?;
            let jobs = match jobs {
                Some(0) => anyhow::bail!("--jobs 0: at least one"),
                Some(n) => n,
                None => std::thread::available_parallelism().map_or(1, usize::from),
            };
            let bar = progress_bar(seeds.len(), "{bar:30} {pos}/{len} seeds, {eta} left");
            let o = gauntlet_lab::sweep::SweepOptions {
                kind,
                named,
                file,
                seeds,
                jobs,
            };
            let s = gauntlet_lab::sweep::sweep(&o, |done, _| {
                if let Some(b) = &bar {
                    b.set_position(done as u64);
                }
            })?;
            if let Some(b) = bar {
                b.finish_and_clear();
            }
            if let Some(path) = &csv {
                write_file(path, gauntlet_lab::sweep::csv(&s)?)?;
                eprintln!("{} rows written to {}", s.rows.len(), path.display());
            }
            emit(&if json {
                serde_json::to_string_pretty(&s)? + "\n"
            } else {
                gauntlet_lab::sweep::text(&s)
            })?;
            return Ok(if s.success_rate < min_rate {
                Exit::Failed
            } else {
                Exit::Success
            });
        }
        Command::Soak {
            minutes,
            seconds,
            rate,
            no_live,
            dir,
            keep,
            max_growth_mb,
            json,
        } => {
            let secs = seconds.unwrap_or(minutes * 60.0);
            if !(secs.is_finite() && secs > 0.0 && secs <= 7.0 * 86_400.0) {
                anyhow::bail!("--minutes/--seconds: {secs} s must be above 0 and at most a week");
            }
            gauntlet_scenarios::config::within_range(
                "--rate",
                rate,
                gauntlet_scenarios::config::LOOP_RATE_HZ,
                "Hz",
            )?;
            let stop = gauntlet_runtime::Stop::new();
            stop_on_signals(&stop)?;
            let o = gauntlet_lab::soak::SoakOptions {
                duration: std::time::Duration::from_secs_f64(secs),
                rate_hz: rate,
                live: !no_live,
                dir,
                keep,
                stop,
            };
            let r = gauntlet_lab::soak::soak(&o, &mut Bar(None))?;
            emit(&if json {
                serde_json::to_string_pretty(&r)? + "\n"
            } else {
                gauntlet_lab::soak::soak_text(&r, max_growth_mb)
            })?;
            let passed = r.dropped == 0
                && r.invalid_configurations_sent == 0
                && r.growth_mb() <= max_growth_mb;
            return Ok(match (r.interrupted, passed) {
                (true, _) => Exit::Interrupted,
                (false, true) => Exit::Success,
                (false, false) => Exit::Failed,
            });
        }
        Command::Experiment { command } => offline::experiment(command)?,
        Command::Mine { command } => offline::mine(command)?,
        Command::Replay { file, json } => {
            let rec = gauntlet_runtime::replay::Recording::open(&file)?;
            let kind = scenarios::kind_of(&rec)?;
            let r = kind.replay(&rec)?;
            if json {
                emit(&format!("{}\n", serde_json::to_string_pretty(&r)?))?;
            } else {
                emit(&text::replay(&file, &r, kind.inputs()))?;
            }
            // A difference fails; damage before any difference is partial, even with nothing
            // before it to compare.
            return Ok(
                if r.first_mismatch.is_some() || (!r.reproduced() && rec.contents.damage.is_none())
                {
                    Exit::Failed
                } else {
                    whole_or_partial(&rec)
                },
            );
        }
        Command::Inspect { file, json } => {
            let rec = gauntlet_runtime::replay::Recording::open(&file)?;
            let i = gauntlet_view::inspect::inspect(&rec)?;
            if json {
                emit(&format!("{}\n", serde_json::to_string_pretty(&i)?))?;
            } else {
                emit(&text::inspection(&i))?;
            }
            return Ok(whole_or_partial(&rec));
        }
        Command::Report { file, out } => {
            let rec = gauntlet_runtime::replay::Recording::open(&file)?;
            let html = scenarios::report(&rec)?;
            let out = out.unwrap_or_else(|| file.with_extension("html"));
            write_file(&out, html)?;
            if let Some(d) = &rec.contents.damage {
                eprintln!(
                    "{}: damaged {d}; the report covers what came before",
                    file.display()
                );
            }
            eprintln!("report written to {}", out.display());
            return Ok(whole_or_partial(&rec));
        }
        Command::Fuzzy { command } => fuzzy::run(command)?,
        Command::Kin { command } => kin::run(command)?,
        Command::Signal {
            command:
                SignalCommand::Lowpass {
                    order,
                    cutoff,
                    rate,
                    prime,
                },
        } => {
            gauntlet_lab::tools::lowpass(
                order,
                cutoff,
                rate,
                prime,
                std::io::stdin().lock(),
                std::io::stdout().lock(),
            )?;
        }
    }
    Ok(Exit::Success)
}
