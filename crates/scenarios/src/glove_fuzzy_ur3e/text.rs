//! What `gauntlet run glove-fuzzy-ur3e` prints.

use super::GloveSummary;
use crate::text::{control_step, out, task_line};

/// The summary of a `glove-fuzzy-ur3e` run, as printed.
pub fn summary_text(s: &GloveSummary) -> String {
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

crate::kind::run_summary!(GloveSummary, summary_text);
