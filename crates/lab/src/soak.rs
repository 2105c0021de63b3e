//! `gauntlet soak`: the busiest scenario, in real time at 1 kHz with recording and the live view
//! on, back to back for a bounded time; deadline misses, step-time percentiles to p99.99,
//! memory growth and recording drops.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use gauntlet_runtime::{Distribution, Percentiles, Progress, Stop};
use serde::Serialize;

use gauntlet_scenarios::RunOptions;
use gauntlet_scenarios::config::with_values;
use gauntlet_scenarios::dual_arm::{self, DUAL_SCENARIO};
use gauntlet_scenarios::text::out;

/// What a soak asks for.
#[derive(Debug, Clone)]
pub struct SoakOptions {
    /// How long, wall clock.
    pub duration: Duration,
    /// Control rate, Hz.
    pub rate_hz: f64,
    /// Serve the live view (on a free port) during every run.
    pub live: bool,
    /// Where the runs' recordings go (each is checked and removed after its run unless kept).
    pub dir: PathBuf,
    /// Keep every recording.
    pub keep: bool,
    /// Stop early on this.
    pub stop: Stop,
}

/// What a soak measured.
#[derive(Debug, Clone, Serialize)]
pub struct SoakReport {
    /// Scenario.
    pub scenario: &'static str,
    /// Control rate, Hz.
    pub rate_hz: f64,
    /// Wall-clock time, s.
    pub wall_time_s: f64,
    /// Runs made, back to back.
    pub runs: u64,
    /// Control steps, all runs.
    pub steps: u64,
    /// Ticks that ended after the next was due.
    pub deadline_misses: u64,
    /// Control step, µs, all runs.
    pub control_step_us: Percentiles,
    /// Resident memory when the soak started, MB.
    pub rss_start_mb: f64,
    /// Resident memory a quarter of the way through (everything warmed up), MB.
    pub rss_warm_mb: f64,
    /// Largest resident memory seen (sampled every 250 ms), MB.
    pub rss_peak_mb: f64,
    /// Resident memory at the end, MB.
    pub rss_end_mb: f64,
    /// Messages recorded, all runs.
    pub messages: u64,
    /// Records dropped by the recorder, all runs (must be 0).
    pub dropped: u64,
    /// Bytes recorded, all runs.
    pub bytes: u64,
    /// Invalid configurations sent, all runs (must be 0).
    pub invalid_configurations_sent: u64,
    /// Runs whose task failed.
    pub failed_runs: u64,
    /// Stopped early (Ctrl-C).
    pub interrupted: bool,
}

impl SoakReport {
    /// Memory growth from a quarter of the way through to the end, MB.
    pub fn growth_mb(&self) -> f64 {
        self.rss_end_mb - self.rss_warm_mb
    }
}

/// Resident set size of this process, MB (Linux: /proc/self/status).
pub fn rss_mb() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("VmRSS:"))
                .and_then(|v| v.split_whitespace().next()?.parse::<f64>().ok())
        })
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

/// Run the soak.
pub fn soak(o: &SoakOptions, progress: &mut dyn Progress) -> Result<SoakReport> {
    std::fs::create_dir_all(&o.dir).map_err(|e| {
        gauntlet_runtime::files::Internal(format!("creating {}: {e}", o.dir.display()))
    })?;
    let origin = "soak (embedded dual-arm)";
    let mut r = SoakReport {
        scenario: gauntlet_scenarios::dual_arm::DUAL_ARM,
        rate_hz: o.rate_hz,
        wall_time_s: 0.0,
        runs: 0,
        steps: 0,
        deadline_misses: 0,
        control_step_us: Percentiles::of(&mut []),
        rss_start_mb: rss_mb(),
        rss_warm_mb: f64::NAN,
        rss_peak_mb: f64::NAN,
        rss_end_mb: f64::NAN,
        messages: 0,
        dropped: 0,
        bytes: 0,
        invalid_configurations_sent: 0,
        failed_runs: 0,
        interrupted: false,
    };
    // Each run's own time limit, unless the soak ends first.
    let full_run_s = dual_arm::DualScenario::parse(DUAL_SCENARIO, origin)?.time_limit_s;
    let mut steps = Distribution::new();
    let started = Instant::now();
    // Memory, sampled every 250 ms on its own thread: a quarter of the way through (warm), the
    // peak. A run can be the whole soak, so the samples cannot wait for runs to end.
    let done = Stop::new();
    let sampler = {
        let done = done.clone();
        let warm_at = o.duration / 4;
        std::thread::Builder::new()
            .name("gauntlet-soak-rss".into())
            .spawn(move || {
                let (mut warm, mut peak) = (f64::NAN, 0.0f64);
                while !done.is_requested() {
                    let now = rss_mb();
                    peak = peak.max(now);
                    if warm.is_nan() && started.elapsed() >= warm_at {
                        warm = now;
                    }
                    std::thread::sleep(Duration::from_millis(250));
                }
                (warm, peak)
            })
            .map_err(|e| {
                gauntlet_runtime::files::Internal(format!("starting the memory sampler: {e}"))
            })?
    };
    while started.elapsed() < o.duration && !o.stop.is_requested() {
        let path = o.dir.join(format!("soak-{:04}.mcap", r.runs + 1));
        // The last run is cut to what is left of the soak.
        let left = (o.duration.saturating_sub(started.elapsed())).as_secs_f64();
        let limit = left.clamp(0.1, full_run_s);
        let text = with_values(
            DUAL_SCENARIO,
            origin,
            &[("loop.rate_hz", o.rate_hz), ("time_limit_s", limit)],
        )?;
        let opts = RunOptions {
            record: Some(path.clone()),
            live: o.live.then_some(0),
            realtime: true,
            stop: o.stop.clone(),
            ..RunOptions::default()
        };
        let s = dual_arm::run(&text, origin, opts, &mut ())?;
        r.runs += 1;
        r.steps += s.steps;
        r.deadline_misses += s.deadline_misses;
        steps.merge(&s.control_step_distribution);
        r.invalid_configurations_sent += s.invalid_configurations_sent;
        // The last run, cut short by the end of the soak, fails on its time limit: not counted.
        let cut = limit < full_run_s && s.task_time_s + 1.5 / o.rate_hz >= limit;
        r.failed_runs += u64::from(!s.task_success && !s.interrupted && !cut);
        r.interrupted |= s.interrupted;
        if let Some(e) = s.recording_error {
            anyhow::bail!(gauntlet_runtime::files::Internal(format!(
                "run {}: {e}",
                r.runs
            )));
        }
        if let Some(rec) = &s.recording {
            r.messages += rec.messages;
            r.dropped += rec.dropped;
            r.bytes += rec.bytes;
        }
        check_and_remove(&path, o.keep)?;
        progress.update(
            0,
            &format!(
                "run {}: {} steps, {} deadline misses so far, RSS {:.1} MB",
                r.runs,
                r.steps,
                r.deadline_misses,
                rss_mb()
            ),
            started.elapsed().as_secs_f64(),
        );
    }
    r.wall_time_s = started.elapsed().as_secs_f64();
    r.rss_end_mb = rss_mb();
    done.request();
    let (warm, peak) = sampler.join().unwrap_or((f64::NAN, f64::NAN));
    r.rss_warm_mb = if warm.is_nan() { r.rss_end_mb } else { warm };
    r.rss_peak_mb = peak.max(r.rss_end_mb);
    r.control_step_us = steps.percentiles();
    Ok(r)
}

/// A soak's recording must read whole; then it is removed unless kept.
fn check_and_remove(path: &Path, keep: bool) -> Result<()> {
    let rec = gauntlet_runtime::replay::Recording::open(path)?;
    if let Some(d) = &rec.contents.damage {
        anyhow::bail!(gauntlet_runtime::files::Internal(format!(
            "{}: the soak's recording is damaged {d}",
            path.display()
        )));
    }
    if !keep {
        std::fs::remove_file(path).with_context(|| format!("removing {}", path.display()))?;
    }
    Ok(())
}

/// What `gauntlet soak` prints.
pub fn soak_text(r: &SoakReport, max_growth_mb: f64) -> String {
    let mut s = String::new();
    let p = &r.control_step_us;
    out!(
        s,
        "soak                {} at {} Hz in real time, recorded, {:.1} min wall",
        r.scenario,
        r.rate_hz,
        r.wall_time_s / 60.0
    );
    out!(
        s,
        "runs                {} back to back ({} failed tasks), {} control steps{}",
        r.runs,
        r.failed_runs,
        r.steps,
        if r.interrupted {
            "; STOPPED by Ctrl-C"
        } else {
            ""
        }
    );
    out!(
        s,
        "deadline misses     {} ({:.4} % of steps)",
        r.deadline_misses,
        100.0 * r.deadline_misses as f64 / r.steps.max(1) as f64
    );
    out!(
        s,
        "control step        p50 {:.1} us   p99 {:.1} us   p99.9 {:.1} us   p99.99 {:.1} us   max {:.1} us",
        p.p50,
        p.p99,
        p.p99_9,
        p.p99_99,
        p.max
    );
    out!(
        s,
        "memory (RSS)        start {:.1} MB, a quarter through {:.1} MB, peak {:.1} MB, end {:.1} MB: growth {:+.1} MB (bound {max_growth_mb} MB)",
        r.rss_start_mb,
        r.rss_warm_mb,
        r.rss_peak_mb,
        r.rss_end_mb,
        r.growth_mb()
    );
    out!(
        s,
        "recording           {} messages, {:.1} MB, {} dropped; every file read back whole",
        r.messages,
        r.bytes as f64 / 1e6,
        r.dropped
    );
    out!(
        s,
        "invalid sent        {} configurations",
        r.invalid_configurations_sent
    );
    s
}
