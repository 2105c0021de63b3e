//! What the commands print besides a run's summary (each scenario kind prints its own):
//! where a run is recorded by default, replay and inspection reports.

use std::path::{Path, PathBuf};

use gauntlet_runtime::replay::ReplayReport;
use gauntlet_scenarios::text::out;
use gauntlet_view::inspect::Inspection;

/// `runs/<scenario>-<YYYYmmdd-HHMMSS>.mcap`, UTC.
pub fn default_recording(scenario: &str) -> PathBuf {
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

/// What `gauntlet replay` prints; `inputs` says what its kind's operator samples are
/// ([`gauntlet_scenarios::ScenarioKind::inputs`]).
pub fn replay(file: &Path, r: &ReplayReport, inputs: &str) -> String {
    let mut s = String::new();
    out!(
        s,
        "replay              {} (recorded by Gauntlet {})",
        file.display(),
        r.recorded_by
    );
    out!(s, "operator samples    {} ({inputs})", r.samples);
    out!(
        s,
        "commands            {} of {} identical to the last bit",
        r.identical,
        r.commands
    );
    if let Some(m) = &r.first_mismatch {
        out!(
            s,
            "first difference    t = {} s: recorded {:?}, replayed {:?}",
            m.t,
            m.recorded,
            m.replayed
        );
    }
    if let Some(d) = &r.damage {
        out!(s, "damage              {d} (replayed up to there)");
    }
    out!(
        s,
        "result              {}",
        match (r.reproduced(), &r.damage, &r.first_mismatch) {
            (true, None, _) => "reproduced bit for bit",
            (true, Some(_), _) =>
                "PARTIAL: reproduced bit for bit up to the damage; the rest could not be read",
            (false, Some(_), None) =>
                "PARTIAL: the damage comes before any command; nothing could be compared",
            (false, _, _) => "NOT reproduced",
        }
    );
    s
}

/// What `gauntlet inspect` prints.
pub fn inspection(i: &Inspection) -> String {
    let mut s = String::new();
    out!(s, "file            {} ({} bytes)", i.file, i.bytes);
    out!(
        s,
        "state           {}",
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
        "scenario_kind",
        "controller",
        "seed",
        "scenario_origin",
    ] {
        if let Some(v) = i.metadata.get(k) {
            out!(s, "{k:<15} {v}");
        }
    }
    out!(
        s,
        "\n{:<26} {:<38} {:>8} {:>10} {:>9} {:>16}",
        "topic",
        "schema",
        "messages",
        "rate (Hz)",
        "span (s)",
        "largest gap (s)"
    );
    for c in &i.channels {
        out!(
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
    s.push('\n');
    for (topic, v) in &i.peak_joint_speed_deg_s {
        let peak: Vec<String> = v.iter().map(|v| format!("{v:.1}")).collect();
        out!(s, "peak joint speed    {} deg/s ({topic})", peak.join("  "));
    }
    for (topic, n) in &i.supervised_commands_altered {
        out!(s, "supervisor          {n} commands altered ({topic})");
    }
    match &i.summary {
        Some(j) => {
            let f = |k: &str| j.get(k).map(gauntlet_view::plot::show).unwrap_or_default();
            out!(
                s,
                "run summary         task_success {}, placement_error_mm {}, task_time_s {}, steps {}",
                f("task_success"),
                f("placement_error_mm"),
                f("task_time_s"),
                f("steps")
            );
            if let Some(why) = j.get("failure").and_then(|v| v.as_str()) {
                out!(s, "run failure         {why}");
            }
            if let Some(faults) = i.metadata.get("faults") {
                out!(s, "injected faults     {faults}");
            }
        }
        None => {
            out!(s, "run summary         none (the run did not finish)");
        }
    }
    s
}
