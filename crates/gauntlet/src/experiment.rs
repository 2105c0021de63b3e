//! `gauntlet experiment tracking`: seed 003's PID-vs-fuzzy table from simulation, beside the
//! seed's own figures, with CSV, JSON and an HTML report of the responses.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use gauntlet_control::{
    DriveParams, Experiment, ExperimentConfig, SEED003_LOAD_SSE_INCREASE, Summary,
};
use gauntlet_fuzzy::Engine;

use crate::exit::{read_text, write_file};
use crate::plot::{self, Line};

/// What `experiment tracking` asks for.
#[derive(Debug, Clone)]
pub struct TrackingOptions {
    /// Randomised trials.
    pub trials: usize,
    /// Seed of the randomisation.
    pub seed: u64,
    /// Drive parameter file (default: the embedded `assets/hands/finger_drive.toml`).
    pub drive: Option<PathBuf>,
    /// An (e, de) → du rule base instead of seed 003's (e.g. one `gauntlet mine tune` wrote).
    pub rules: Option<PathBuf>,
    /// Coordinate-search rounds when tuning the two controllers.
    pub tuning_rounds: usize,
    /// Where tracking.csv, tracking.json and tracking.html go.
    pub out: PathBuf,
}

/// Most trials one run accepts.
pub const MAX_TRIALS: usize = 10_000;

/// Run the experiment and write its files; returns the summary.
pub fn tracking(o: &TrackingOptions, mut progress: impl FnMut(usize, usize)) -> Result<Summary> {
    if o.trials < 2 || o.trials > MAX_TRIALS {
        anyhow::bail!(
            "--trials {}: at least 2 (a standard deviation needs two) and at most {MAX_TRIALS}",
            o.trials
        );
    }
    let drive = match &o.drive {
        Some(p) => DriveParams::from_toml(&read_text(p)?, &p.display().to_string())?,
        None => DriveParams::embedded(),
    };
    let config = ExperimentConfig {
        trials: o.trials,
        seed: o.seed,
        ..Default::default()
    };
    let e = match &o.rules {
        Some(p) => {
            let mut engine = Engine::from_fll(&read_text(p)?, &p.display().to_string())?;
            Experiment::with_engine(drive, config, &mut engine)?
        }
        None => Experiment::new(drive, config)?,
    };
    let controllers = e.tune(o.tuning_rounds);
    let s = e.evaluate(controllers, |k| progress(k + 1, o.trials))?;
    std::fs::create_dir_all(&o.out)
        .with_context(|| format!("cannot create {}", o.out.display()))?;
    write_file(
        &o.out.join("tracking.json"),
        serde_json::to_string_pretty(&s)?,
    )?;
    write_file(&o.out.join("tracking.csv"), csv(&s))?;
    write_file(&o.out.join("tracking.html"), html(&s)?)?;
    Ok(s)
}

fn pm((m, s): (f64, f64)) -> String {
    format!("{m:.2} ± {s:.2}")
}

/// The table as text: both controllers beside the seed's figures.
pub fn table(s: &Summary) -> String {
    let mut t = format!(
        "seed 003 tracking: {} trials × {} joints, 1 kHz, open → closed grasp; mean ± std\n\n",
        s.trials, s.joints
    );
    let _ = writeln!(
        t,
        "{:<28} {:>18} {:>18}   {:>14} {:>14}",
        "metric", "PID (sim)", "fuzzy (sim)", "PID (seed)", "fuzzy (seed)"
    );
    for r in &s.rows {
        let seed = |v: Option<(f64, f64)>| v.map_or("—".into(), pm);
        let _ = writeln!(
            t,
            "{:<28} {:>18} {:>18}   {:>14} {:>14}",
            format!("{} ({})", r.metric, r.unit),
            pm(r.pid),
            pm(r.fuzzy),
            seed(r.seed_pid),
            seed(r.seed_fuzzy)
        );
    }
    let (p, f) = s.load_sse_increase_pct;
    let (sp, sf) = SEED003_LOAD_SSE_INCREASE;
    let _ = writeln!(
        t,
        "{:<28} {:>18} {:>18}   {:>14} {:>14}",
        "SSE change with +50 g (%)",
        format!("{p:+.1}"),
        format!("{f:+.1}"),
        format!("+{sp:.0}"),
        format!("+{sf:.0}")
    );
    if s.unsettled != (0, 0) {
        let _ = writeln!(
            t,
            "\nnever settled within ±2 %: PID {} trials, fuzzy {} (the settling row averages the rest)",
            s.unsettled.0, s.unsettled.1
        );
    }
    let c = &s.controllers;
    let _ = writeln!(
        t,
        "\ntuned alike (ITAE on the nominal plant): PID kp {:.4} V/rad, ki {:.4} V/(rad·s), kd {:.4} V·s/rad; \
         fuzzy e {:.4} rad, Δe {:.6} rad/period, Δu {:.4} V/period; table error ≤ {:.4} (normalised Δu)",
        c.pid.kp, c.pid.ki, c.pid.kd, c.fuzzy.e_rad, c.fuzzy.de_rad, c.fuzzy.du_v, s.table_error
    );
    t
}

fn csv(s: &Summary) -> String {
    let mut out =
        String::from("trial,controller,load,sse_deg,overshoot_pct,rise_ms,settling_ms,iae_deg_s\n");
    for (k, r) in s.results.iter().enumerate() {
        for (name, load, m) in [
            ("pid", "nominal", r.pid),
            ("pid", "+load", r.pid_loaded),
            ("fuzzy", "nominal", r.fuzzy),
            ("fuzzy", "+load", r.fuzzy_loaded),
        ] {
            let _ = writeln!(
                out,
                "{},{name},{load},{},{},{},{},{}",
                k + 1,
                m.sse.to_degrees(),
                m.overshoot_pct,
                1e3 * m.rise_s,
                1e3 * m.settling_s,
                m.iae.to_degrees()
            );
        }
    }
    out
}

fn html(s: &Summary) -> Result<String> {
    let series =
        |i: usize| -> Vec<(f64, f64)> { s.trace.iter().map(|p| (1e3 * p[0], p[i])).collect() };
    let svg = plot::svg((900, 420), |area| {
        plot::lines(
            area,
            "trial 1, joint 1 (index MCP): reference and responses",
            "time (ms)",
            "angle (°)",
            &[
                Line::new("reference", series(1), plot::color(0)),
                Line::new("PID", series(2), plot::color(1)),
                Line::new("fuzzy", series(3), plot::color(2)),
                Line::new("PID +50 g", series(4), plot::color(3)),
                Line::new("fuzzy +50 g", series(5), plot::color(4)),
            ],
        )
    })?;
    let table = table(s).replace('&', "&amp;").replace('<', "&lt;");
    Ok(format!(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>seed 003 tracking</title></head>\
         <body><h1>Seed 003: PID vs fuzzy (e, Δe) tracking</h1><pre>{table}</pre>{svg}</body></html>\n"
    ))
}

/// Where the files go by default.
pub fn default_out() -> PathBuf {
    Path::new("runs").join("experiment-tracking")
}
