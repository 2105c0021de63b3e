//! `gauntlet report`: an HTML page (inline SVG, no network) with the seed 000 figures of one
//! recorded run.

use std::fmt::Write as _;

use anyhow::{Context, Result, anyhow};
use gauntlet_core::clock::seconds;
use gauntlet_core::{GLOVE_CHANNELS, Hand, channel_name};
use gauntlet_kinematics::Chain;
use gauntlet_mapping::{JointVelocityController, LEFT_RING, Piecewise, TABLE1};
use gauntlet_record::{DecisionMsg, JointStateMsg, topic};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::replay::Recording;
use crate::surface::{SurfaceSpec, sample, to_svg};

/// A time series of vectors.
#[derive(Debug, Default)]
struct Series {
    t: Vec<f64>,
    v: Vec<Vec<f64>>,
}

impl Series {
    fn push(&mut self, t: f64, v: Vec<f64>) {
        self.t.push(t);
        self.v.push(v);
    }

    fn column(&self, j: usize) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.t
            .iter()
            .zip(&self.v)
            .filter_map(move |(t, v)| v.get(j).map(|x| (*t, *x)))
    }

    /// Every `k`-th point of column `j` (a 500 Hz run of minutes is more points than an SVG
    /// needs).
    fn thinned(&self, j: usize, max: usize) -> Vec<(f64, f64)> {
        let k = (self.t.len() / max.max(1)).max(1);
        self.column(j).step_by(k).collect()
    }
}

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

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

fn bounds<'a>(pts: impl IntoIterator<Item = &'a (f64, f64)>) -> ((f64, f64), (f64, f64)) {
    let mut b = (
        (f64::INFINITY, f64::NEG_INFINITY),
        (f64::INFINITY, f64::NEG_INFINITY),
    );
    for (x, y) in pts {
        if x.is_finite() && y.is_finite() {
            b.0 = (b.0.0.min(*x), b.0.1.max(*x));
            b.1 = (b.1.0.min(*y), b.1.1.max(*y));
        }
    }
    let pad = |(lo, hi): (f64, f64)| {
        if !(lo <= hi) {
            (0.0, 1.0)
        } else if hi - lo < 1e-9 {
            (lo - 1.0, hi + 1.0)
        } else {
            let m = (hi - lo) * 0.05;
            (lo - m, hi + m)
        }
    };
    (pad(b.0), pad(b.1))
}

type Chart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The report's chart style over the ranges `((x0, x1), (y0, y1))`.
fn chart_on<'a, 'b>(
    area: &'a Area<'b>,
    title: &str,
    ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64)),
) -> Result<Chart<'a, 'b>> {
    Ok(ChartBuilder::on(area)
        .caption(title, ("sans-serif", 17))
        .margin(10)
        .x_label_area_size(34)
        .y_label_area_size(54)
        .build_cartesian_2d(x0..x1, y0..y1)?)
}

/// Line plot of labelled series on `area`.
fn lines(
    area: &Area<'_>,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<()> {
    let mut chart = chart_on(area, title, bounds(series.iter().flat_map(|s| &s.1)))?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    for (k, (label, pts)) in series.iter().enumerate() {
        let color = Palette99::pick(k).to_rgba();
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), color.stroke_width(2)))?
            .label(label.as_str())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .border_style(BLACK)
        .background_style(WHITE.mix(0.85))
        .draw()?;
    Ok(())
}

fn svg(size: (u32, u32), draw: impl FnOnce(&Area<'_>) -> Result<()>) -> Result<String> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
    }
    Ok(out)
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

const MAX_POINTS: usize = 3000;

fn joint_series(s: &Series, unit: &str) -> Vec<(String, Vec<(f64, f64)>)> {
    let n = s.v.first().map_or(0, Vec::len);
    (0..n)
        .map(|j| {
            (
                format!("joint {} ({unit})", j + 1),
                s.thinned(j, MAX_POINTS),
            )
        })
        .collect()
}

/// Write the report of `rec` as one HTML page.
pub fn report(rec: &Recording) -> Result<String> {
    let (loaded, kind, seed) = rec.scenario()?;
    let meta = rec.gauntlet_metadata()?;
    let s = collect(rec)?;
    let mut figures: Vec<(String, String, String)> = Vec::new();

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
                ("raw".into(), window(raw.clone())),
                ("filtered".into(), window(s.filtered[h].column(c).collect())),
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
        ("fuzzy, positive".to_owned(), curve(&mut fuzzy, 1.0)),
        ("fuzzy, negative".to_owned(), curve(&mut fuzzy, -1.0)),
        (
            "piecewise Eq. 4, positive".to_owned(),
            curve(&mut piecewise, 1.0),
        ),
        (
            "piecewise Eq. 4, negative".to_owned(),
            curve(&mut piecewise, -1.0),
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
            match kind {
                crate::config::ControllerKind::Fuzzy => "fuzzy",
                crate::config::ControllerKind::Piecewise => "piecewise",
            }
        ),
    ));

    // Figs. 15 and 18: flexion and joint velocity over time.
    let fig = svg((1000, 720), |a| {
        let (top, bottom) = a.split_vertically(360);
        let mut flex = vec![(
            "left ring (direction)".to_owned(),
            s.normalised[0].thinned(LEFT_RING, MAX_POINTS),
        )];
        for (j, ch) in TABLE1.iter().enumerate() {
            flex.push((
                format!("right {} (joint {})", channel_name(*ch), j + 1),
                s.normalised[1].thinned(*ch, MAX_POINTS),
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
            &joint_series(&s.command, "deg/s"),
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
    let fig = svg((1000, 440), |a| {
        let panels = a.split_evenly((1, 2));
        for (panel, (i, j, name)) in panels
            .iter()
            .zip([(0, 1, "top view: y over x"), (0, 2, "side view: z over x")])
        {
            let pts: Vec<(f64, f64)> = tcp.iter().map(|p| (p[i], p[j])).collect();
            let mut chart = chart_on(panel, name, bounds(&pts))?;
            chart
                .configure_mesh()
                .x_desc("x (mm)")
                .y_desc(if j == 1 { "y (mm)" } else { "z (mm)" })
                .draw()?;
            chart.draw_series(LineSeries::new(pts.iter().copied(), BLUE.stroke_width(2)))?;
            if let (Some(first), Some(last)) = (pts.first(), pts.last()) {
                chart
                    .draw_series([Circle::new(*first, 6, GREEN.filled())])?
                    .label("start")
                    .legend(|(x, y)| Circle::new((x + 8, y), 5, GREEN.filled()));
                chart
                    .draw_series([Circle::new(*last, 6, RED.filled())])?
                    .label("end")
                    .legend(|(x, y)| Circle::new((x + 8, y), 5, RED.filled()));
            }
            chart
                .configure_series_labels()
                .border_style(BLACK)
                .background_style(WHITE.mix(0.85))
                .draw()?;
        }
        Ok(())
    })?;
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
            &joint_series(&s.position, "deg"),
        )?;
        lines(
            &bottom,
            "measured joint velocities",
            "time (s)",
            "deg/s",
            &joint_series(&s.velocity, "deg/s"),
        )
    })?;
    figures.push((
        "fig19".into(),
        fig,
        "Measured joint positions and velocities (seed 000 Fig. 19).".into(),
    ));

    // The latency histogram.
    let fig = svg((1000, 380), |a| histogram(a, &s.latency_ms))?;
    figures.push((
        "latency".into(),
        fig,
        "Age of the newest glove sample when each command was sent (the filter's group delay \
         comes on top)."
            .into(),
    ));

    Ok(page(rec, meta, seed, &s, &figures))
}

fn histogram(a: &Area<'_>, ms: &[f64]) -> Result<()> {
    let max = ms.iter().copied().fold(0.0f64, f64::max).max(1e-3);
    let bins = 40;
    let w = max / bins as f64;
    let mut counts = vec![0u64; bins];
    for v in ms {
        counts[((v / w) as usize).min(bins - 1)] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(1).max(1);
    let mut chart = ChartBuilder::on(a)
        .caption(
            format!("sample → command latency, {} commands", ms.len()),
            ("sans-serif", 17),
        )
        .margin(10)
        .x_label_area_size(34)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..max * 1.02, 0.0..top as f64 * 1.05)?;
    chart
        .configure_mesh()
        .x_desc("latency (ms)")
        .y_desc("commands")
        .draw()?;
    chart.draw_series(counts.iter().enumerate().map(|(i, c)| {
        let x = i as f64 * w;
        Rectangle::new(
            [(x, 0.0), (x + w * 0.92, *c as f64)],
            BLUE.mix(0.7).filled(),
        )
    }))?;
    Ok(())
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn page(
    rec: &Recording,
    meta: &std::collections::BTreeMap<String, String>,
    seed: u64,
    s: &Streams,
    figures: &[(String, String, String)],
) -> String {
    let mut h = String::new();
    let get = |k: &str| escape(meta.get(k).map_or("?", String::as_str));
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>Gauntlet report: {scenario}</title>\n<style>\
         body{{font-family:sans-serif;max-width:1040px;margin:2em auto;color:#222}}\
         table{{border-collapse:collapse}}td,th{{padding:2px 10px;border-bottom:1px solid #ddd;text-align:left}}\
         figure{{margin:2em 0}}figcaption{{color:#444;margin-top:.4em}}svg{{max-width:100%;height:auto}}\
         </style></head><body>\n<h1>Gauntlet report: {scenario}</h1>\n<table>\n",
        scenario = get("scenario")
    );
    let mut row = |k: &str, v: String| {
        let _ = writeln!(h, "<tr><th>{k}</th><td>{v}</td></tr>");
    };
    row("recording", escape(&rec.origin));
    row("Gauntlet version", get("version"));
    row("controller", get("controller"));
    row("seed", seed.to_string());
    row(
        "file",
        if rec.contents.complete {
            "complete".into()
        } else {
            escape(&format!(
                "damaged {}; the report covers what came before",
                rec.contents
                    .damage
                    .as_ref()
                    .map_or(String::new(), |d| d.to_string())
            ))
        },
    );
    row(
        "commands",
        format!("{} ({} altered by the supervisor)", s.commands, s.altered),
    );
    if let Some(j) = rec
        .contents
        .metadata
        .get("summary")
        .and_then(|m| m.get("json"))
        .and_then(|j| serde_json::from_str::<serde_json::Value>(j).ok())
    {
        for k in [
            "task_success",
            "failure",
            "placement_error_mm",
            "task_time_s",
            "steps",
        ] {
            if let Some(v) = j.get(k) {
                row(k, escape(&v.to_string()));
            }
        }
    }
    let _ = writeln!(h, "</table>");
    for (id, svg, caption) in figures {
        let _ = writeln!(
            h,
            "<figure id=\"{id}\" class=\"figure\">\n{svg}\n<figcaption>{}</figcaption></figure>",
            escape(caption)
        );
    }
    // Marks the page once every figure has been laid out with a drawn plot, so a headless
    // browser can check it (and any script error is shown on the page).
    let _ = writeln!(
        h,
        "<script>\n\
         window.addEventListener('error', e => {{ document.body.dataset.errors = (document.body.dataset.errors || '') + e.message + ';'; }});\n\
         window.addEventListener('load', () => {{\n\
           const figs = [...document.querySelectorAll('figure.figure')];\n\
           const drawn = figs.filter(f => {{ const s = f.querySelector('svg'); if (!s) return false;\n\
             const b = s.getBoundingClientRect(); return b.width > 100 && b.height > 100 && s.querySelectorAll('polyline,path,rect,circle').length > 2; }});\n\
           document.body.dataset.figures = figs.length;\n\
           document.body.dataset.drawn = drawn.length;\n\
         }});\n</script>\n</body></html>"
    );
    h
}
