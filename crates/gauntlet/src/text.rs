//! What the commands print: summaries, replay and inspection reports.

use std::path::{Path, PathBuf};

use crate::inspect::Inspection;
use crate::replay::ReplayReport;
use crate::scenarios::arm_hand::ArmHandSummary;
use crate::scenarios::dual_arm::DualSummary;
use crate::scenarios::glove_fuzzy_ur3e::Summary;

/// Append one formatted line to a `String`.
macro_rules! out {
    ($s:expr, $($arg:tt)*) => {{
        $s.push_str(&format!($($arg)*));
        $s.push('\n');
    }};
}

/// The control-step line of a summary (and the deadline misses of a real-time run).
fn control_step(t: &mut String, p: &gauntlet_runtime::Percentiles, note: &str, misses: u64) {
    out!(
        t,
        "control step        p50 {:.1} us   p99 {:.1} us   p99.9 {:.1} us   max {:.1} us{note}",
        p.p50,
        p.p99,
        p.p99_9,
        p.max
    );
    if misses > 0 {
        out!(t, "deadline misses     {misses}");
    }
}

/// The summary of a `glove-fuzzy-ur3e` run, as printed.
pub fn glove_summary(s: &Summary) -> String {
    let mut text = String::new();
    let t = &mut text;
    let row = |v: &[f64; 6], digits: usize| {
        v.iter()
            .map(|x| format!("{x:.digits$}"))
            .collect::<Vec<_>>()
            .join("  ")
    };
    out!(
        t,
        "scenario            {} (controller {}, seed {})",
        s.scenario,
        s.controller,
        s.seed
    );
    task_line(t, &s.failure, s.interrupted, s.halted_in_s);
    out!(t, "placement error     {:.1} mm", s.placement_error_mm);
    out!(
        t,
        "task time           {:.1} s (simulated; {} control steps in {:.2} s wall)",
        s.task_time_s,
        s.steps,
        s.wall_time_s
    );
    out!(
        t,
        "peak joint speed    {} deg/s (joints 1-6)",
        row(&s.peak_joint_velocity_deg_s, 1)
    );
    out!(
        t,
        "RMS jerk            {} deg/s^3",
        row(&s.rms_jerk_deg_s3, 0)
    );
    control_step(t, &s.control_step_us, "", s.deadline_misses);
    let l = s.sample_to_command_latency_ms;
    out!(
        t,
        "sample->command     p50 {:.2} ms   p99 {:.2} ms   (+ filter group delay {:.1} ms)",
        l.p50,
        l.p99,
        s.filter_group_delay_ms
    );
    let v = &s.supervisor;
    out!(
        t,
        "supervisor          {} commands: {} clamped ({} near position limits), {} non-finite, {} stale",
        v.commands,
        v.clamped,
        v.position_clamps,
        v.non_finite,
        v.stale
    );
    out!(
        t,
        "collision guard     {} commands braked; {} invalid configurations sent",
        s.guard.braked,
        s.guard.invalid_configurations_sent
    );
    out!(t, "rejected samples    {}", s.rejected_samples);
    text
}

/// The task's line of a summary, and how the arms were stopped if the run ended early.
fn task_line(t: &mut String, failure: &Option<String>, interrupted: bool, halted: Option<f64>) {
    match (failure, interrupted) {
        (None, _) => out!(t, "task                success"),
        (Some(why), true) => out!(t, "task                STOPPED: {why}"),
        (Some(why), false) => out!(t, "task                FAILED: {why}"),
    }
    if let Some(h) = halted {
        out!(
            t,
            "stopping            arms braked to rest in {:.3} s (coordinated, within the acceleration limits)",
            h
        );
    }
}

/// The summary of a `dual-arm` run, as printed.
pub fn dual_summary(s: &DualSummary) -> String {
    let mut text = String::new();
    let t = &mut text;
    out!(t, "scenario            {} (seed {})", s.scenario, s.seed);
    task_line(t, &s.failure, s.interrupted, s.halted_in_s);
    out!(
        t,
        "placement error     {:.1} mm from the box centre",
        s.placement_error_mm
    );
    out!(
        t,
        "task time           {:.1} s (simulated; {} control steps in {:.2} s wall)",
        s.task_time_s,
        s.steps,
        s.wall_time_s
    );
    for (name, a) in [("arm a", &s.arm_a), ("arm b", &s.arm_b)] {
        out!(
            t,
            "{name}               holds: {}; re-syncs: {} automatic, {} manual; {} re-couplings for a camera or scale change; {} steps holding; {} limiter clamps",
            holds(a),
            a.automatic_resyncs,
            a.manual_resyncs,
            a.view_recouplings,
            a.steps_holding,
            a.limiter_clamps
        );
    }
    out!(
        t,
        "invalid sent        {} configurations",
        s.invalid_configurations_sent
    );
    if let Some(h) = &s.hands {
        for (k, arm) in ["a", "b"].iter().enumerate() {
            let c = &h.sync[k];
            out!(
                t,
                "hand {arm}              {}: {} glove samples paired with the wrist (skew at most {:.1} ms); not paired: {} stale, {} across a gap; {} tracker readings refused; {} glove readings refused",
                h.hands[k],
                c.paired,
                c.max_skew_s * 1e3,
                c.stale,
                c.gaps,
                c.bad_readings,
                h.rejected_glove[k]
            );
        }
        for (o, arm) in h.objects.iter().zip(["a", "b"]) {
            out!(
                t,
                "{:<20}in arm {arm}'s hand: {} drops, {} slips, held {:.1} s at most{}; ends {:.1} mm from its goal, {:.1} deg from upright",
                o.name,
                o.drops,
                o.slips,
                o.longest_hold_s,
                if o.held { ", still held" } else { "" },
                o.from_goal_mm,
                o.tilt_deg
            );
        }
        let [a, b] = &h.physics_step_us;
        out!(
            t,
            "hand physics        a p50 {:.0} us   p99 {:.0} us   max {:.0} us; b p50 {:.0} us   p99 {:.0} us   max {:.0} us (per control period: hand + object, rapier, substeps of at most 1 ms)",
            a.p50,
            a.p99,
            a.max,
            b.p50,
            b.p99,
            b.max
        );
    }
    let pairs = format!(" (two arms, {} collision pairs)", s.collision_pairs);
    control_step(t, &s.control_step_us, &pairs, s.deadline_misses);
    text
}

/// A servo's holds by reason, those that happened: "workspace 1, singularity 2", or "none".
fn holds(a: &gauntlet_servo::ServoCounts) -> String {
    let holds: Vec<String> = a
        .holds
        .iter()
        .filter(|(_, v)| **v > 0)
        .map(|(k, v)| format!("{k} {v}"))
        .collect();
    if holds.is_empty() {
        "none".to_owned()
    } else {
        holds.join(", ")
    }
}

/// What `gauntlet run arm-hand` prints.
pub fn arm_hand_summary(s: &ArmHandSummary) -> String {
    let mut text = String::new();
    let t = &mut text;
    out!(t, "scenario            {} (seed {})", s.scenario, s.seed);
    task_line(t, &s.failure, s.interrupted, s.halted_in_s);
    let from = if s.drawer.is_some() {
        "where it was set down in the tray (it rolls as the tray moves)"
    } else {
        "the mark"
    };
    out!(
        t,
        "placement error     {:.1} mm from {from}, {:.1} deg from upright",
        s.placement_error_mm,
        s.tilt_deg
    );
    if let Some([stacked, of]) = s.blocks_stacked {
        out!(
            t,
            "tower               {stacked} of {of} blocks stacked (placement: the worst block)"
        );
    }
    if let Some(d) = &s.drawer {
        out!(
            t,
            "drawer              drawn {:.0} mm at most, {:.1} mm open at the end; the object {} the tray",
            d.drawn_max_mm,
            d.open_at_end_mm,
            if d.object_in_tray { "in" } else { "not in" }
        );
        if let (Some(mm), Some([link, part])) = (d.arm_clearance_mm, &d.arm_nearest) {
            out!(
                t,
                "arm and tray        {mm:.1} mm apart at the nearest ({link} and the {part}; the guard keeps the arm from the tray where it is)"
            );
        }
    }
    out!(
        t,
        "task time           {:.1} s (simulated; {} control steps in {:.2} s wall)",
        s.task_time_s,
        s.steps,
        s.wall_time_s
    );
    out!(
        t,
        "object              {} drops, {} slips, held {:.1} s at most",
        s.drops,
        s.slips,
        s.longest_hold_s
    );
    for (at, what, ok, message) in &s.hand_results {
        out!(
            t,
            "hand {what:<14} at {at:.2} s: {} ({message})",
            if *ok { "done" } else { "failed" }
        );
    }
    if !s.switched_to_torque.is_empty() {
        let list: Vec<String> = s
            .switched_to_torque
            .iter()
            .map(|(j, at)| format!("{j} {:.0} ms", at * 1e3))
            .collect();
        out!(t, "torque control      {}", list.join(", "));
    }
    let std =
        |v: Option<f64>| v.map_or("not held so".to_owned(), |x| format!("{:.2} N·mm", x * 1e3));
    out!(
        t,
        "holding torque SD   held still aloft: autonomous grasp {}, full teleoperation {}",
        std(s.hold_torque_std_auto_nm),
        std(s.hold_torque_std_teleop_nm)
    );
    match &s.fingertip_error_mm {
        Some(e) => out!(
            t,
            "glove -> hand       fingertip mapping: {} readings, robot tips {:.2} mm from their targets on average (worst finger), {:.2} mm at most",
            e.readings,
            e.mean_mm,
            e.max_mm
        ),
        None => out!(t, "glove -> hand       {} mapping", s.teleoperation),
    }
    out!(
        t,
        "force feedback      {} CyberGrasp commands; peak N (thumb..little) {:.2} {:.2} {:.2} {:.2} {:.2}",
        s.haptic_commands,
        s.peak_haptic_n[0],
        s.peak_haptic_n[1],
        s.peak_haptic_n[2],
        s.peak_haptic_n[3],
        s.peak_haptic_n[4]
    );
    let h = &s.hand;
    out!(
        t,
        "buttons             pressed {} / {} / {} / {} (1 mode, 2 preshape, 3 grasp, 4 select a preshape); {} ignored under full teleoperation",
        h.presses[0],
        h.presses[1],
        h.presses[2],
        h.presses[3],
        h.ignored_presses
    );
    out!(
        t,
        "inputs              SpaceMouse: {} refused, {} steps stale (target held), {} steps its target pulled back to the palm; glove: {} refused, {} steps stale (hand held)",
        h.rejected_puck,
        h.stale_puck_steps,
        h.leashed_steps,
        h.rejected_glove,
        h.stale_glove_steps
    );
    out!(
        t,
        "arm                 holds: {}; {} re-syncs; {} limiter clamps; {} invalid configurations sent",
        holds(&s.arm),
        s.arm.automatic_resyncs,
        s.arm.limiter_clamps,
        s.invalid_configurations_sent
    );
    let p = &s.physics_step_us;
    out!(
        t,
        "physics step        p50 {:.0} us   p99 {:.0} us   max {:.0} us (hand + object, rapier)",
        p.p50,
        p.p99,
        p.max
    );
    control_step(t, &s.control_step_us, "", s.deadline_misses);
    text
}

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

/// What `gauntlet replay` prints.
pub fn replay(file: &Path, r: &ReplayReport) -> String {
    let mut s = String::new();
    out!(
        s,
        "replay              {} (recorded by Gauntlet {})",
        file.display(),
        r.recorded_by
    );
    out!(
        s,
        "operator samples    {} ({})",
        r.samples,
        if r.scenario == crate::scenarios::DUAL_ARM {
            "tracker readings"
        } else {
            "glove samples"
        }
    );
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
            let f = |k: &str| j.get(k).map(crate::plot::show).unwrap_or_default();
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

/// What `gauntlet soak` prints.
pub fn soak(r: &crate::soak::SoakReport, max_growth_mb: f64) -> String {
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
