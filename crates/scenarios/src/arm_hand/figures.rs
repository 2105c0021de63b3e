//! Seed 001's figures of an `arm-hand` recording: its Fig. 11 — the closing joints' angles,
//! actuator torques and contact torques through the autonomous grasp's switch from position to
//! torque control — and the hand's torques and modes over the whole run (the holds under the
//! autonomous grasp and under full teleoperation side by side).

use anyhow::{Result, anyhow};
use gauntlet_hands::Mode;
use gauntlet_record::JointStateMsg;

use gauntlet_runtime::replay::Recording;
use gauntlet_view::plot::{Line, color, lines, svg};
use gauntlet_view::report::{Figures, MAX_POINTS, Series, decode_each};

/// How long after the grasp began Fig. 11 shows, s.
const WINDOW_S: f64 = 3.0;

/// What the hand's streams hold.
#[derive(Default)]
struct Hand {
    names: Vec<String>,
    /// Angles, rad, and contact torques, N·m.
    angles: Series,
    contact: Series,
    /// Actuator torques, N·m.
    command: Series,
    /// The mode (`Mode as u8`) and, per degree of freedom, 1 in torque control.
    mode: Series,
}

fn collect(rec: &Recording) -> Result<Hand> {
    let mut h = Hand::default();
    decode_each(rec, |topic, t, data| match topic {
        "/hand/joint_states" => JointStateMsg::decode(data).map(|j| {
            h.angles.push(t, j.position);
            h.contact.push(t, j.effort);
        }),
        "/hand/command" => JointStateMsg::decode(data).map(|j| {
            if h.names.is_empty() {
                h.names = j.name.clone();
            }
            h.command.push(t, j.effort);
        }),
        "/hand/mode" => JointStateMsg::decode(data).map(|j| h.mode.push(t, j.position)),
        _ => Ok(()),
    })?;
    if h.command.t.is_empty() {
        return Err(anyhow!("{}: no /hand/command", rec.origin));
    }
    Ok(h)
}

/// When the autonomous grasp began, and when each degree of freedom first went into torque
/// control (s, in degree-of-freedom order).
fn switches(h: &Hand) -> Option<(f64, Vec<(usize, f64)>)> {
    let grasp = f64::from(Mode::Grasp as u8);
    let start = h
        .mode
        .t
        .iter()
        .zip(&h.mode.v)
        .find(|(_, v)| v[0] == grasp)?
        .0;
    let n = h.names.len();
    let mut out = Vec::new();
    for d in 0..n {
        if let Some((t, _)) = h.mode.column(d + 1).find(|(t, x)| *t >= *start && *x > 0.5) {
            out.push((d, t));
        }
    }
    Some((*start, out))
}

/// The points of column `j` of `s` between `t0` and `t1`, scaled, at most about `MAX_POINTS`.
fn window(s: &Series, j: usize, (t0, t1): (f64, f64), scale: f64) -> Vec<(f64, f64)> {
    let pts: Vec<(f64, f64)> = s
        .column(j)
        .filter(|(t, _)| *t >= t0 && *t <= t1)
        .map(|(t, x)| (t, x * scale))
        .collect();
    let k = (pts.len() / MAX_POINTS).max(1);
    pts.into_iter().step_by(k).collect()
}

/// Seed 001's figures of `rec`, and what the summary table adds.
pub fn figures(rec: &Recording) -> Result<Figures> {
    rec.check_format()?;
    let h = collect(rec)?;
    let mut figures = Vec::new();
    let mut rows = Vec::new();
    let end = h.command.t.last().copied().unwrap_or(0.0);
    if let Some((start, switched)) = switches(&h) {
        let fig11 = (start - 0.2, start + WINDOW_S);
        // One line per switched joint over `span`, labelled with its switch time in Fig. 11.
        let per_joint = |s: &Series, scale: f64, span: (f64, f64)| -> Vec<Line> {
            switched
                .iter()
                .enumerate()
                .map(|(k, (d, at))| {
                    let label = if span == fig11 {
                        format!("{} ({:.0} ms)", h.names[*d], (at - start) * 1e3)
                    } else {
                        h.names[*d].clone()
                    };
                    Line::new(label, window(s, *d, span, scale), color(k))
                })
                .collect()
        };
        let fig = svg((1000, 1000), |area| {
            let panels = area.split_evenly((3, 1));
            lines(
                &panels[0],
                "joint angles",
                "time (s)",
                "deg",
                &per_joint(&h.angles, 180.0 / std::f64::consts::PI, fig11),
            )?;
            lines(
                &panels[1],
                "actuator torques",
                "time (s)",
                "N·mm",
                &per_joint(&h.command, 1e3, fig11),
            )?;
            lines(
                &panels[2],
                "contact torques (the joint torque sensors)",
                "time (s)",
                "N·mm",
                &per_joint(&h.contact, 1e3, fig11),
            )
        })?;
        figures.push((
            "fig11".into(),
            fig,
            format!(
                "Seed 001's Fig. 11 from this run: each joint the autonomous grasp switched from \
                 position to torque control (in the legend: when, after button 3 at {start:.2} s), \
                 its angle, its actuator's torque and the torque its sensor read from the contacts, \
                 from 0.2 s before the grasp to {WINDOW_S} s after."
            ),
        ));
        rows.push(("autonomous grasp began".into(), format!("{start:.3} s")));
        rows.push((
            "joints switched to torque control".into(),
            format!("{} of {}", switched.len(), h.names.len()),
        ));
        let fig = svg((1000, 660), |area| {
            let (top, bottom) = area.split_vertically(400);
            lines(
                &top,
                "actuator torques of the joints the grasp switched",
                "time (s)",
                "N·mm",
                &per_joint(&h.command, 1e3, (0.0, end)),
            )?;
            lines(
                &bottom,
                "hand mode (0 full teleoperation, 1 hold, 2 preshape, 3 autonomous grasp)",
                "time (s)",
                "mode",
                &[Line::new(
                    "mode",
                    window(&h.mode, 0, (0.0, end), 1.0),
                    color(0),
                )],
            )
        })?;
        figures.push((
            "hold".into(),
            fig,
            "The same joints' actuator torques over the whole run, and the hand's mode: the \
             object held under the autonomous grasp (mode 3), then under full teleoperation \
             (mode 0, the glove closed on it) — seed 001's comparison of holding torques."
                .into(),
        ));
    } else {
        rows.push(("autonomous grasp".into(), "not in this run".into()));
    }
    Ok((figures, rows))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn switch_times_are_the_first_torque_flags_after_the_grasp_began() {
        let mut h = Hand {
            names: vec!["a".into(), "b".into()],
            ..Hand::default()
        };
        let grasp = f64::from(Mode::Grasp as u8);
        for (t, v) in [
            (0.0, vec![1.0, 1.0, 0.0]),
            (1.0, vec![grasp, 0.0, 0.0]),
            (1.5, vec![grasp, 0.0, 1.0]),
            (2.0, vec![grasp, 1.0, 1.0]),
        ] {
            h.mode.push(t, v);
        }
        let (start, s) = switches(&h).unwrap();
        // Before the grasp a flag does not count (mode 1 with `a` set is not a switch).
        assert_eq!((start, s), (1.0, vec![(0, 2.0), (1, 1.5)]));
    }
}
