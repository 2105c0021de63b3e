//! What `gauntlet run arm-hand` (and its variants)` prints.

use super::ArmHandSummary;
use crate::text::{control_step, holds, out, task_line};

/// What `gauntlet run arm-hand` prints.
pub fn summary_text(s: &ArmHandSummary) -> String {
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

crate::kind::run_summary!(ArmHandSummary, summary_text);
