//! What `gauntlet run dual-arm` and `gauntlet run dual-hand` prints.

use super::DualSummary;
use crate::text::{control_step, holds, out, task_line};

/// The summary of a `dual-arm` run, as printed.
pub fn summary_text(s: &DualSummary) -> String {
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

crate::kind::run_summary!(DualSummary, summary_text);
