//! `gauntlet experiment tracking`: seed 003's PID-vs-fuzzy table from simulation, beside the
//! seed's own figures, with CSV, JSON and an HTML report of the responses.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use gauntlet_control::{
    Controllers, Drive, DriveParams, Experiment, ExperimentConfig, FuzzyBank, JointController, Pid,
    SEED003_LOAD_SSE_INCREASE, Summary,
};
use gauntlet_drivers::can::{broadcast, frame_bits};
use gauntlet_fuzzy::Engine;

use gauntlet_runtime::files::{read_text, write_file};
use gauntlet_view::plot::{self, Line};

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

/// What `experiment tracking` found.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Tracking {
    /// The table and every trial.
    pub tracking: Summary,
    /// The latency budget.
    pub latency: LatencyBudget,
}

/// Scans timed for the latency budget.
const BUDGET_SCANS: usize = 20_000;

/// Run the experiment and write its files.
pub fn tracking(o: &TrackingOptions, mut progress: impl FnMut(usize, usize)) -> Result<Tracking> {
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
    let latency = latency_budget(drive, controllers, s.joints, BUDGET_SCANS)?;
    let t = Tracking {
        tracking: s,
        latency,
    };
    std::fs::create_dir_all(&o.out)
        .with_context(|| format!("cannot create {}", o.out.display()))?;
    write_file(
        &o.out.join("tracking.json"),
        serde_json::to_string_pretty(&t)?,
    )?;
    write_file(&o.out.join("tracking.csv"), csv(&t.tracking))?;
    // Trial 1's fuzzy scans, for `gauntlet mine tune`.
    let mut scans = String::from("t,joint,e_norm,de_norm,e_rad\n");
    for s in e.fuzzy_scans(controllers, 0)? {
        let _ = writeln!(
            scans,
            "{},{},{},{},{}",
            s.t, s.joint, s.e_norm, s.de_norm, s.e_rad
        );
    }
    write_file(&o.out.join("fuzzy_scans.csv"), scans)?;
    write_file(&o.out.join("tracking.html"), html(&t)?)?;
    Ok(t)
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

fn html(t: &Tracking) -> Result<String> {
    let s = &t.tracking;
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
    let table = (table(s) + "\n" + &budget_text(&t.latency))
        .replace('&', "&amp;")
        .replace('<', "&lt;");
    Ok(format!(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>seed 003 tracking</title></head>\
         <body><h1>Seed 003: PID vs fuzzy (e, Δe) tracking</h1><pre>{table}</pre>{svg}</body></html>\n"
    ))
}

/// Seed 003's latency budget L ≈ T_s/2 + τ_scan + τ_CAN + τ_DSP, each term measured.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LatencyBudget {
    /// Half the sampling period (s): the mean wait of an encoder sample for the next scan.
    pub half_period_s: f64,
    /// The central controller's scan, every joint's fuzzy controller (s): p50, p99, max on
    /// this machine.
    pub scan_s: [f64; 3],
    /// The scan's broadcast frames on a 1 Mbit/s bus, stuff bits included (s): mean, max.
    pub can_s: [f64; 2],
    /// Bits of the largest scan (all frames).
    pub can_bits_max: u32,
    /// One joint's DSP: decode its command and run its local PID (s): p50, p99, max.
    pub dsp_s: [f64; 3],
    /// The budget with each measured term at its p99 and the bus at its largest scan (s).
    pub total_s: f64,
}

/// Run the fuzzy controller for `joints` joints against the drive model for `scans` scans,
/// broadcasting each scan's commands, and time every term.
pub fn latency_budget(
    drive: DriveParams,
    controllers: Controllers,
    joints: usize,
    scans: usize,
) -> Result<LatencyBudget> {
    let period = 1e-3;
    let limit = drive.motor.supply_v;
    let mut bank = FuzzyBank::new(joints, controllers.fuzzy, limit)?;
    let mut drives = vec![Drive::new(drive); joints];
    let mut dsp = Pid::new(controllers.pid, period, limit)?;
    let (mut r, mut y, mut u) = (vec![0.0; joints], vec![0.0; joints], vec![0.0; joints]);
    let (mut scan, mut dspt) = (
        Vec::with_capacity(scans),
        Vec::with_capacity(scans * joints),
    );
    let (mut bits_sum, mut bits_max) = (0u64, 0u32);
    for k in 0..scans {
        // Open and close the hand once a second.
        let phase = (k as f64 * period) % 1.0;
        for j in 0..joints {
            r[j] = 1.2
                * gauntlet_control::min_jerk(if phase < 0.5 {
                    phase / 0.15
                } else {
                    (1.0 - phase) / 0.15
                });
            y[j] = drives[j].measured();
        }
        let t = std::time::Instant::now();
        bank.step(&r, &y, &mut u)?;
        scan.push(t.elapsed().as_secs_f64());
        let frames = broadcast::encode(&u)?;
        let bits: u32 = frames.iter().map(frame_bits).sum();
        bits_sum += u64::from(bits);
        bits_max = bits_max.max(bits);
        for j in 0..joints {
            let t = std::time::Instant::now();
            let cmd = frames
                .iter()
                .find_map(|f| broadcast::decode(f, j).ok().flatten())
                .unwrap_or(0.0);
            let local = dsp.step(cmd, drives[j].applied_v);
            std::hint::black_box(local);
            dspt.push(t.elapsed().as_secs_f64());
            drives[j].step(cmd, period);
        }
    }
    let pct = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize];
        [at(0.5), at(0.99), at(1.0)]
    };
    let scan_s = pct(&mut scan);
    let dsp_s = pct(&mut dspt);
    let can_s = [
        bits_sum as f64 / scans as f64 / 1e6,
        f64::from(bits_max) / 1e6,
    ];
    Ok(LatencyBudget {
        half_period_s: period / 2.0,
        scan_s,
        can_s,
        can_bits_max: bits_max,
        dsp_s,
        total_s: period / 2.0 + scan_s[1] + can_s[1] + dsp_s[1],
    })
}

/// The budget as text.
pub fn budget_text(b: &LatencyBudget) -> String {
    let us = |s: f64| format!("{:.1} µs", s * 1e6);
    format!(
        "latency budget L ≈ T_s/2 + τ_scan + τ_CAN + τ_DSP (seed 003: below 2–3 ms)\n\
         \x20 T_s/2    {}\n\
         \x20 τ_scan   {} p50, {} p99, {} max (12 fuzzy joint controllers, this machine)\n\
         \x20 τ_CAN    {} mean, {} max (3 broadcast frames, {} bits with stuffing, 1 Mbit/s)\n\
         \x20 τ_DSP    {} p50, {} p99, {} max (decode + local PID, this machine)\n\
         \x20 L        {} (τ_scan, τ_DSP at p99; τ_CAN at its largest scan)\n",
        us(b.half_period_s),
        us(b.scan_s[0]),
        us(b.scan_s[1]),
        us(b.scan_s[2]),
        us(b.can_s[0]),
        us(b.can_s[1]),
        b.can_bits_max,
        us(b.dsp_s[0]),
        us(b.dsp_s[1]),
        us(b.dsp_s[2]),
        us(b.total_s)
    )
}

/// Where the files go by default.
pub fn default_out() -> PathBuf {
    Path::new("runs").join("experiment-tracking")
}
