//! Seed 000's figures of a `glove-fuzzy-ur3e` recording.

use anyhow::{Context, Result, anyhow};
use gauntlet_core::clock::seconds;
use gauntlet_core::{GLOVE_CHANNELS, Hand, channel_name};
use gauntlet_kinematics::Chain;
use gauntlet_mapping::{JointVelocityController, LEFT_RING, Piecewise, TABLE1};
use gauntlet_record::{DecisionMsg, JointStateMsg, topic};

use gauntlet_runtime::replay::Recording;
use gauntlet_view::plot::{INK, Line, bounds, color, histogram, lines, svg};
use gauntlet_view::report::{Figure, Figures, Series, joint_lines, tcp_views};
use gauntlet_view::surface::{SurfaceSpec, sample, to_svg};

/// The streams a report draws.
#[derive(Debug, Default)]
struct Streams {
    raw: [Series; 2],
    filtered: [Series; 2],
    normalised: [Series; 2],
    command: Series,
    position: Series,
    velocity: Series,
    latency_ms: Vec<f64>,
    altered: u64,
    commands: u64,
}

fn hand_index(h: Hand) -> usize {
    h as usize
}

fn collect(rec: &Recording) -> Result<Streams> {
    let mut s = Streams::default();
    let mut newest_sample: Option<u64> = None;
    let mut bad = None;
    gauntlet_record::walk(&rec.bytes, |m| {
        let name = m.channel.topic.as_str();
        let t = seconds(m.log_time);
        if name == "/arm/supervisor" {
            if let Ok(d) = DecisionMsg::decode(m.data) {
                s.altered += u64::from(d.flags.iter().any(|f| *f != 0));
            }
            return;
        }
        let wanted = name == "/arm/command"
            || name == topic::JOINT_STATES
            || topic::glove_hand(name).is_some();
        if !wanted {
            return;
        }
        let j = match JointStateMsg::decode(m.data) {
            Ok(j) => j,
            Err(e) => {
                bad.get_or_insert(format!("{name} at {t} s: {e}"));
                return;
            }
        };
        if let Some(h) = topic::glove_hand(name) {
            let k = hand_index(h);
            if name.ends_with("/raw") {
                newest_sample = Some(newest_sample.map_or(j.stamp, |n| n.max(j.stamp)));
                s.raw[k].push(t, j.position);
            } else if name.ends_with("/filtered") {
                s.filtered[k].push(t, j.position);
            } else if name.ends_with("/normalised") {
                s.normalised[k].push(t, j.position);
            }
        } else if name == "/arm/command" {
            s.commands += 1;
            if let Some(n) = newest_sample {
                s.latency_ms
                    .push((m.log_time.saturating_sub(n)) as f64 / 1e6);
            }
            s.command
                .push(t, j.velocity.iter().map(|v| v.to_degrees()).collect());
        } else {
            s.position
                .push(t, j.position.iter().map(|v| v.to_degrees()).collect());
            s.velocity
                .push(t, j.velocity.iter().map(|v| v.to_degrees()).collect());
        }
    })?;
    if let Some(e) = bad {
        return Err(anyhow!("{}: {e}", rec.origin));
    }
    Ok(s)
}

/// The glove channel that moved most in the run, as (hand, channel).
fn busiest(s: &Streams) -> (usize, usize) {
    let mut best = (1, TABLE1[0], f64::NEG_INFINITY);
    for h in 0..2 {
        for c in 0..GLOVE_CHANNELS {
            let ((_, _), (lo, hi)) = bounds(&s.raw[h].column(c).collect::<Vec<_>>());
            if s.raw[h].t.len() > 1 && hi - lo > best.2 {
                best = (h, c, hi - lo);
            }
        }
    }
    (best.0, best.1)
}

fn hand_name(h: usize) -> &'static str {
    if h == 0 { "left" } else { "right" }
}

use gauntlet_view::report::MAX_POINTS;

/// Write the report of `rec` as one HTML page.
/// Seed 000's figures of `rec`, and what the summary table adds (commands, supervisor).
pub fn figures(rec: &Recording) -> Result<Figures> {
    let (loaded, kind, _) = super::replay::recorded_scenario(rec)?;
    let s = collect(rec)?;
    let mut figures: Vec<Figure> = Vec::new();

    // Seed 000 Fig. 4: raw versus filtered flexion.
    let (h, c) = busiest(&s);
    // Two seconds around the channel's largest sample-to-sample change: the filter's lag and
    // smoothing are visible at that scale, not over the whole run.
    let raw: Vec<(f64, f64)> = s.raw[h].column(c).collect();
    let jump = raw
        .windows(2)
        .max_by(|a, b| (a[1].1 - a[0].1).abs().total_cmp(&(b[1].1 - b[0].1).abs()))
        .map_or(0.0, |w| w[1].0);
    let window = |pts: Vec<(f64, f64)>| -> Vec<(f64, f64)> {
        pts.into_iter()
            .filter(|(t, _)| (t - jump).abs() <= 1.0)
            .collect()
    };
    let fig = svg((1000, 380), |a| {
        lines(
            a,
            &format!(
                "{} glove {}: raw and Butterworth-filtered, around t = {jump:.2} s",
                hand_name(h),
                channel_name(c)
            ),
            "time (s)",
            "sensor counts",
            &[
                Line::new("raw", window(raw.clone()), color(7)),
                Line::new(
                    "filtered",
                    window(s.filtered[h].column(c).collect()),
                    color(0),
                ),
            ],
        )
    })?;
    figures.push((
        "fig4".into(),
        fig,
        format!(
            "Filtered versus raw flexion (seed 000 Fig. 4): the channel that moved most in this run, \
             order-{} Butterworth at {} Hz.",
            loaded.scenario.filter.order, loaded.scenario.filter.cutoff_hz
        ),
    ));

    // Figs. 8–10: membership functions and the control surface of the recorded rule base.
    let mut engine = gauntlet_fuzzy::Engine::from_fll(&loaded.fll.0, &loaded.fll.1)?;
    let surface = sample(
        &mut engine,
        &SurfaceSpec {
            x: None,
            y: None,
            output: None,
            points: 41,
            at: Vec::new(),
        },
    )?;
    figures.push((
        "fig8-10".into(),
        to_svg(&engine, &surface)?,
        "Membership functions of the inputs and the output, and the control surface of the \
         recorded rule base (seed 000 Figs. 8–10)."
            .into(),
    ));

    // Figs. 13–14: the two controllers' joint velocity over finger flexion.
    let mut fuzzy = gauntlet_mapping::Fuzzy::from_fll(&loaded.fll.0, &loaded.fll.1)?;
    let mut piecewise = Piecewise;
    let curve = |c: &mut dyn JointVelocityController, dir: f64| -> Vec<(f64, f64)> {
        let left = if c.positive_direction() * dir > 0.0 {
            1.0
        } else {
            -1.0
        };
        (0..=200)
            .map(|i| {
                let x = -1.0 + 2.0 * i as f64 / 200.0;
                (x, c.velocity(left, x))
            })
            .collect()
    };
    let curves = vec![
        Line::new("fuzzy, positive", curve(&mut fuzzy, 1.0), color(0)),
        Line::new("fuzzy, negative", curve(&mut fuzzy, -1.0), color(9)),
        Line::new(
            "piecewise Eq. 4, positive",
            curve(&mut piecewise, 1.0),
            color(1),
        ),
        Line::new(
            "piecewise Eq. 4, negative",
            curve(&mut piecewise, -1.0),
            color(8),
        ),
    ];
    let fig = svg((1000, 400), |a| {
        lines(
            a,
            "joint velocity over right-finger flexion, left ring finger at either end",
            "normalised flexion of the joint's right finger",
            "velocity / speed scale",
            &curves,
        )
    })?;
    figures.push((
        "fig13-14".into(),
        fig,
        format!(
            "Joint velocity under fuzzy versus piecewise control (seed 000 Figs. 13–14), as a \
             fraction of each joint's speed scale. This run used the {} controller.",
            kind.name()
        ),
    ));

    // Figs. 15 and 18: flexion and joint velocity over time.
    let fig = svg((1000, 720), |a| {
        let (top, bottom) = a.split_vertically(360);
        // Each Table 1 finger in its joint's colour, in both panels; the direction finger in ink.
        let mut flex = vec![Line::new(
            "left ring (direction)",
            s.normalised[0].thinned(LEFT_RING, MAX_POINTS),
            INK,
        )];
        for (j, ch) in TABLE1.iter().enumerate() {
            flex.push(Line::new(
                format!("right {} (joint {})", channel_name(*ch), j + 1),
                s.normalised[1].thinned(*ch, MAX_POINTS),
                color(j),
            ));
        }
        lines(
            &top,
            "normalised flexion (Eq. 1)",
            "time (s)",
            "flexion",
            &flex,
        )?;
        lines(
            &bottom,
            "commanded joint velocity",
            "time (s)",
            "deg/s",
            &joint_lines(&s.command, "deg/s"),
        )
    })?;
    figures.push((
        "fig15-18".into(),
        fig,
        "Flexion of the Table 1 fingers and the commanded joint velocities over time (seed 000 \
         Figs. 15 and 18)."
            .into(),
    ));

    // Fig. 17: the end-effector trajectory.
    let chain = Chain::from_urdf(&loaded.urdf.0, "base_link", "tcp")
        .with_context(|| format!("{}: recorded robot description", rec.origin))?;
    let k = (s.position.t.len() / MAX_POINTS).max(1);
    let tcp: Vec<[f64; 3]> = s
        .position
        .v
        .iter()
        .step_by(k)
        .map(|q| {
            let q: Vec<f64> = q.iter().map(|d| d.to_radians()).collect();
            let p = chain.forward(&q).translation.vector;
            [p.x * 1e3, p.y * 1e3, p.z * 1e3]
        })
        .collect();
    let fig = tcp_views(&[("TCP", tcp, color(0))], &[])?;
    figures.push((
        "fig17".into(),
        fig,
        "End-effector (TCP) trajectory from the measured joint positions, with its start and end \
         points (seed 000 Fig. 17)."
            .into(),
    ));

    // Fig. 19: measured joint positions and velocities.
    let fig = svg((1000, 720), |a| {
        let (top, bottom) = a.split_vertically(360);
        lines(
            &top,
            "measured joint positions",
            "time (s)",
            "deg",
            &joint_lines(&s.position, "deg"),
        )?;
        lines(
            &bottom,
            "measured joint velocities",
            "time (s)",
            "deg/s",
            &joint_lines(&s.velocity, "deg/s"),
        )
    })?;
    figures.push((
        "fig19".into(),
        fig,
        "Measured joint positions and velocities (seed 000 Fig. 19).".into(),
    ));

    // The latency histogram.
    let title = format!("sample → command latency, {} commands", s.latency_ms.len());
    let fig = svg((1000, 380), |a| {
        histogram(a, &title, "latency (ms)", &s.latency_ms)
    })?;
    figures.push((
        "latency".into(),
        fig,
        "Age of the newest glove sample when each command was sent (the filter's group delay \
         comes on top)."
            .into(),
    ));

    let rows = vec![
        ("controller".to_owned(), kind.name().to_owned()),
        (
            "commands".to_owned(),
            format!("{} ({} altered by the supervisor)", s.commands, s.altered),
        ),
    ];
    Ok((figures, rows))
}
