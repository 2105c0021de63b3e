//! Seed 002's figures of a `dual-arm` recording: the operator's hand against the TCP with holds
//! and re-synchronisations marked (its Fig. 5), clearance to the nearest obstacle and the
//! condition number over time, and each arm's hold timeline.

use anyhow::Result;
use gauntlet_core::pose_from_values;
use gauntlet_kinematics::Chain;
use gauntlet_record::{EventMsg, JointStateMsg, PoseMsg, VerdictMsg};
use nalgebra::Point3;
use plotters::prelude::*;

use crate::dual_arm::{ARMS, DualScenario, arm_topic, base_in_world, guard};
use gauntlet_runtime::replay::Recording;
use gauntlet_view::plot::{LEGEND_W, Line, chart_on, color, legend, lines, svg};
use gauntlet_view::report::{Figures, MAX_POINTS, Mark, Series, decode_each, tcp_views};

/// What one arm's streams hold.
#[derive(Default)]
struct Arm {
    /// Joint positions, rad.
    q: Series,
    /// The coupling's target (the operator's hand mapped into the robot's base frame).
    target: Vec<(f64, [f64; 7])>,
    /// Condition number at each assessed step.
    condition: Vec<(f64, f64)>,
    /// Servo events: time, event, reason.
    events: Vec<(f64, String, String)>,
}

fn collect(rec: &Recording) -> Result<[Arm; 2]> {
    let mut arms: [Arm; 2] = Default::default();
    decode_each(rec, |topic, t, data| {
        let Some((k, what)) = arm_topic(topic) else {
            return Ok(());
        };
        let a = &mut arms[k];
        match what {
            "joint_states" => JointStateMsg::decode(data).map(|j| a.q.push(t, j.position)),
            "target" => PoseMsg::decode(data).map(|p| a.target.push((t, p.pose))),
            "guard" => VerdictMsg::decode(data).map(|v| a.condition.push((t, v.condition_number))),
            "events" => EventMsg::decode(data).map(|e| a.events.push((t, e.event, e.reason))),
            _ => Ok(()),
        }
    })?;
    Ok(arms)
}

fn mm(p: Point3<f64>) -> [f64; 3] {
    [p.x * 1e3, p.y * 1e3, p.z * 1e3]
}

/// Intervals of holding and of the clutch from an arm's events, with their labels.
fn timeline(events: &[(f64, String, String)], end: f64) -> Vec<(f64, f64, String)> {
    let mut out = Vec::new();
    let mut open: Option<(f64, String)> = None;
    for (t, e, reason) in events {
        match e.as_str() {
            "hold" => open = Some((*t, format!("hold: {reason}"))),
            "clutch" => open = Some((*t, "clutch".into())),
            "automatic_resync" | "manual_resync" => {
                if let Some((t0, what)) = open.take() {
                    out.push((t0, *t, what));
                }
            }
            _ => {}
        }
    }
    if let Some((t0, what)) = open {
        out.push((t0, end, what));
    }
    out
}

/// Seed 002's figures of `rec`, and what the summary table adds.
pub fn figures(rec: &Recording) -> Result<Figures> {
    rec.check_format()?;
    let s = DualScenario::parse(rec.get("scenario_toml")?, &rec.origin)?;
    let mut guard = guard(&s)?;
    let chain = Chain::from_urdf(rec.get("urdf")?, "base_link", "tcp")?;
    let arms = collect(rec)?;
    let bases = [base_in_world(&s.arm_a), base_in_world(&s.arm_b)];
    let mut figures = Vec::new();

    // Fig. 5: arm A's hand (through the coupling) against its TCP, holds and re-syncs marked.
    let a = &arms[0];
    let k = (a.q.t.len() / MAX_POINTS).max(1);
    let tcp_at = |q: &[f64]| {
        mm(Point3::from(
            (bases[0] * chain.forward(q)).translation.vector,
        ))
    };
    let tcp: Vec<[f64; 3]> = a.q.v.iter().step_by(k).map(|q| tcp_at(q)).collect();
    let kt = (a.target.len() / MAX_POINTS).max(1);
    let hand: Vec<[f64; 3]> = a
        .target
        .iter()
        .step_by(kt)
        .map(|(_, p)| {
            mm(Point3::from(
                (bases[0] * pose_from_values(p)).translation.vector,
            ))
        })
        .collect();
    let q_at = |t: f64| {
        let i =
            a.q.t
                .partition_point(|x| *x < t)
                .min(a.q.t.len().saturating_sub(1));
        a.q.v.get(i).map(|q| tcp_at(q))
    };
    let marks: Vec<Mark> = a
        .events
        .iter()
        .filter_map(|(t, e, _)| {
            let (label, c) = match e.as_str() {
                "hold" => ("hold", color(3)),
                "automatic_resync" => ("automatic re-sync", color(2)),
                "manual_resync" => ("manual re-sync (clutch released)", color(4)),
                _ => return None,
            };
            q_at(*t).map(|at| Mark {
                label,
                at,
                color: c,
            })
        })
        .collect();
    let fig = tcp_views(
        &[
            ("operator's hand, through the coupling", hand, color(7)),
            ("arm A's TCP", tcp, color(0)),
        ],
        &marks,
    )?;
    figures.push((
        "fig5".into(),
        fig,
        "Arm A: where the operator's hand points (the coupling's target) against where the TCP \
         went (seed 002 Fig. 5). Where they part, the supervisor held the arm (× hold) until the \
         command was valid again (× re-sync); the clutch moves the hand while the arm stays."
            .into(),
    ));

    // Clearance to the nearest obstacle (the other arm, the table, the box; 50 Hz) and the
    // condition number of the unit-free Jacobian over time.
    let mut clearance: [Vec<(f64, f64)>; 2] = Default::default();
    let n = arms[0].q.t.len().min(arms[1].q.t.len());
    let every = 10;
    for i in (0..n).step_by(every) {
        let qs = [arms[0].q.v[i].as_slice(), arms[1].q.v[i].as_slice()];
        for (r, c) in clearance.iter_mut().enumerate() {
            if let Some(near) = guard.checker_mut().clearance(&qs, r) {
                c.push((arms[r].q.t[i], near.distance * 1e3));
            }
        }
    }
    let fig = svg((1000, 720), |area| {
        let (top, bottom) = area.split_vertically(360);
        let arm_lines = |series: &[Vec<(f64, f64)>; 2]| -> Vec<Line> {
            (0..2)
                .map(|r| {
                    let k = (series[r].len() / MAX_POINTS).max(1);
                    Line::new(
                        format!("arm {}", ARMS[r].to_uppercase()),
                        series[r].iter().step_by(k).copied().collect(),
                        color(r),
                    )
                })
                .collect()
        };
        lines(
            &top,
            "clearance to the nearest other body (arm, table, box walls)",
            "time (s)",
            "mm",
            &arm_lines(&clearance),
        )?;
        let condition = [arms[0].condition.clone(), arms[1].condition.clone()];
        lines(
            &bottom,
            &format!(
                "condition number of the unit-free Jacobian (slows at {}, stops at {})",
                s.guard.slow_condition, s.guard.stop_condition
            ),
            "time (s)",
            "condition number",
            &arm_lines(&condition),
        )
    })?;
    figures.push((
        "clearance".into(),
        fig,
        format!(
            "Clearance of each arm to the nearest body it is checked against, from the recorded \
             joint states (every {every}th step; the guard keeps {} mm), and the condition number \
             the guard saw at each step.",
            s.guard.collision_margin_m * 1e3
        ),
    ));

    // The hold timeline of each arm.
    let end = arms[0].q.t.last().copied().unwrap_or(0.0);
    let fig = svg((1000, 260), |area| {
        let (w, _) = area.dim_in_pixel();
        let (plot, side) = area.split_horizontally(w.saturating_sub(LEGEND_W));
        let mut chart = chart_on(
            &plot,
            "holds and clutch, per arm",
            ((0.0, end.max(1.0)), (-0.6, 1.6)),
        )?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc("arm")
            .y_labels(2)
            .y_label_formatter(&|y| match y.round() as i64 {
                0 => "A".into(),
                1 => "B".into(),
                _ => String::new(),
            })
            .disable_y_mesh()
            .draw()?;
        let mut kinds: Vec<String> = Vec::new();
        for (r, arm) in arms.iter().enumerate() {
            for (t0, t1, what) in timeline(&arm.events, end) {
                let i = kinds.iter().position(|k| *k == what).unwrap_or_else(|| {
                    kinds.push(what.clone());
                    kinds.len() - 1
                });
                let y = r as f64;
                chart.draw_series([Rectangle::new(
                    [(t0, y - 0.3), (t1.max(t0 + end * 0.002), y + 0.3)],
                    color(3 + i).filled(),
                )])?;
            }
        }
        legend(
            &side,
            &kinds
                .iter()
                .enumerate()
                .map(|(i, k)| (k.clone(), color(3 + i)))
                .collect::<Vec<_>>(),
        )
    })?;
    figures.push((
        "holds".into(),
        fig,
        "When each arm held its last valid configuration (by reason) or was clutched, from the \
         servo's events."
            .into(),
    ));

    let summary = rec
        .contents
        .metadata
        .get("summary")
        .and_then(|m| m.get("json"))
        .and_then(|j| serde_json::from_str::<serde_json::Value>(j).ok());
    let mut rows = Vec::new();
    for (r, p) in ARMS.iter().enumerate() {
        let events = &arms[r].events;
        let count = |e: &str| events.iter().filter(|(_, x, _)| x == e).count();
        rows.push((
            format!("arm {}", p.to_uppercase()),
            format!(
                "{} holds, {} automatic and {} manual re-syncs, {} camera or scale changes",
                count("hold"),
                count("automatic_resync"),
                count("manual_resync"),
                count("view")
            ),
        ));
    }
    if let Some(v) = summary.as_ref().and_then(|j| j.get("collision_pairs")) {
        rows.push(("collision pairs".into(), gauntlet_view::plot::show(v)));
    }
    Ok((figures, rows))
}
