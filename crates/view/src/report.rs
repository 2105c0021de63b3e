//! `gauntlet report`: an HTML page (inline SVG, no network) with the seed's figures of one
//! recorded run, each scenario kind drawing its own (its folder's `figures.rs`: seed 000's for
//! `glove-fuzzy-ur3e`, seed 002's for `dual-arm`, seed 001's for `arm-hand`) with the helpers
//! here.

use std::fmt::Write as _;

use anyhow::Result;
use gauntlet_core::clock::seconds;
use plotters::prelude::*;

use crate::plot::{LEGEND_W, Line, chart_on, color, equal_scale, legend, plotting_size, show, svg};
use gauntlet_runtime::replay::Recording;

/// A figure: its id, its SVG, its caption.
pub type Figure = (String, String, String);
/// A scenario's figures, and the rows it adds to the summary table.
pub type Figures = (Vec<Figure>, Vec<(String, String)>);

/// Most points a line of a figure keeps (a 500 Hz run of minutes is more than an SVG needs).
pub const MAX_POINTS: usize = 3000;

/// A time series of vectors.
#[derive(Debug, Default)]
pub struct Series {
    /// Times, s.
    pub t: Vec<f64>,
    /// The vector at each time.
    pub v: Vec<Vec<f64>>,
}

impl Series {
    /// Append the vector `v` at time `t`.
    pub fn push(&mut self, t: f64, v: Vec<f64>) {
        self.t.push(t);
        self.v.push(v);
    }

    /// Component `j` over time, as (t, value).
    pub fn column(&self, j: usize) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.t
            .iter()
            .zip(&self.v)
            .filter_map(move |(t, v)| v.get(j).map(|x| (*t, *x)))
    }

    /// Every `k`-th point of column `j`, at most about `max`.
    pub fn thinned(&self, j: usize, max: usize) -> Vec<(f64, f64)> {
        let k = (self.t.len() / max.max(1)).max(1);
        self.column(j).step_by(k).collect()
    }
}

/// One line per joint, joint `j` in colour `j`.
pub fn joint_lines(s: &Series, unit: &str) -> Vec<Line> {
    let n = s.v.first().map_or(0, Vec::len);
    (0..n)
        .map(|j| {
            Line::new(
                format!("joint {} ({unit})", j + 1),
                s.thinned(j, MAX_POINTS),
                color(j),
            )
        })
        .collect()
}

/// Walk `rec`'s messages, each given to `visit` as (topic, time in s, bytes) to decode; the
/// first message that does not decode fails the report, named by its topic and time.
pub fn decode_each(
    rec: &Recording,
    mut visit: impl FnMut(&str, f64, &[u8]) -> Result<(), gauntlet_record::cdr::DecodeError>,
) -> Result<()> {
    let mut bad = None;
    gauntlet_record::walk(&rec.bytes, |m| {
        let (topic, t) = (m.channel.topic.as_str(), seconds(m.log_time));
        if let Err(e) = visit(topic, t, m.data) {
            bad.get_or_insert(format!("{topic} at {t} s: {e}"));
        }
    })?;
    match bad {
        Some(e) => Err(anyhow::anyhow!("{}: {e}", rec.origin)),
        None => Ok(()),
    }
}

/// A marked event on a spatial view.
pub struct Mark {
    /// What it marks (the legend's entry).
    pub label: &'static str,
    /// Where, mm.
    pub at: [f64; 3],
    /// Its colour.
    pub color: RGBColor,
}

/// Top (y over x) and side (z over x) views of 3-D paths in mm, at equal scale in each view,
/// with each path's start and end and the `marks`.
pub fn tcp_views(paths: &[(&str, Vec<[f64; 3]>, RGBColor)], marks: &[Mark]) -> Result<String> {
    const SIZE: (u32, u32) = (1000, 460);
    let panel_w = (SIZE.0 - LEGEND_W) / 2;
    svg(SIZE, |a| {
        let (plots, side) = a.split_horizontally(SIZE.0 - LEGEND_W);
        let panels = plots.split_evenly((1, 2));
        for (panel, (j, name, y_desc)) in panels.iter().zip([
            (1, "top view: y over x", "y (mm)"),
            (2, "side view: z over x", "z (mm)"),
        ]) {
            let all: Vec<(f64, f64)> = paths
                .iter()
                .flat_map(|(_, p, _)| p.iter().map(|p| (p[0], p[j])))
                .chain(marks.iter().map(|m| (m.at[0], m.at[j])))
                .collect();
            let px = plotting_size((panel_w, SIZE.1), name)?;
            let ranges = equal_scale(crate::plot::bounds(&all), px);
            let mut chart = chart_on(panel, name, ranges)?;
            chart
                .configure_mesh()
                .x_desc("x (mm)")
                .y_desc(y_desc)
                .draw()?;
            for (_, p, c) in paths {
                let pts: Vec<(f64, f64)> = p.iter().map(|p| (p[0], p[j])).collect();
                chart.draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(2)))?;
                if let (Some(first), Some(last)) = (pts.first(), pts.last()) {
                    chart.draw_series([Circle::new(*first, 6, GREEN.filled())])?;
                    chart.draw_series([Circle::new(*last, 6, RED.filled())])?;
                }
            }
            for m in marks {
                chart.draw_series([Cross::new((m.at[0], m.at[j]), 6, m.color.stroke_width(2))])?;
            }
        }
        let mut entries: Vec<(String, RGBColor)> = paths
            .iter()
            .map(|(l, _, c)| ((*l).to_owned(), *c))
            .collect();
        entries.push(("start".into(), GREEN));
        entries.push(("end".into(), RED));
        let mut seen = Vec::new();
        for m in marks {
            if !seen.contains(&m.label) {
                seen.push(m.label);
                entries.push((format!("× {}", m.label), m.color));
            }
        }
        legend(&side, &entries)
    })
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The report of `rec` as one HTML page: its metadata and summary, `rows` and `figures` (its
/// kind's, `ScenarioKind::figures` in `gauntlet-scenarios`).
pub fn page(rec: &Recording, (figures, rows): &Figures) -> Result<String> {
    let meta = rec.gauntlet_metadata()?;
    let mut h = String::new();
    let get = |k: &str| escape(meta.get(k).map_or("?", String::as_str));
    write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>Gauntlet report: {scenario}</title>\n<style>\
         body{{font-family:sans-serif;max-width:1040px;margin:2em auto;color:#222}}\
         table{{border-collapse:collapse}}td,th{{padding:2px 10px;border-bottom:1px solid #ddd;text-align:left}}\
         figure{{margin:2em 0}}figcaption{{color:#444;margin-top:.4em}}svg{{max-width:100%;height:auto}}\
         </style></head><body>\n<h1>Gauntlet report: {scenario}</h1>\n<table>\n",
        scenario = get("scenario")
    )?;
    let mut row = |k: &str, v: String| writeln!(h, "<tr><th>{k}</th><td>{v}</td></tr>");
    row("recording", escape(&rec.origin))?;
    row("Gauntlet version", get("version"))?;
    row("seed", get("seed"))?;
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
    )?;
    for (k, v) in rows {
        row(&escape(k), escape(v))?;
    }
    if let Some(j) = rec
        .contents
        .metadata
        .get("summary")
        .and_then(|m| m.get("json"))
        .and_then(|j| serde_json::from_str::<serde_json::Value>(j).ok())
    {
        for (k, label) in [
            ("task_success", "task success"),
            ("failure", "failure"),
            ("placement_error_mm", "placement error (mm)"),
            ("task_time_s", "task time (s)"),
            ("steps", "control steps"),
            ("invalid_configurations_sent", "invalid configurations sent"),
        ] {
            if let Some(v) = j.get(k) {
                row(label, escape(&show(v)))?;
            }
        }
    }
    writeln!(h, "</table>")?;
    for (id, svg, caption) in figures {
        writeln!(
            h,
            "<figure id=\"{id}\" class=\"figure\">\n{svg}\n<figcaption>{}</figcaption></figure>",
            escape(caption)
        )?;
    }
    // Marks the page once every figure has been laid out with a drawn plot, so a headless
    // browser can check it (and any script error is shown on the page).
    writeln!(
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
    )?;
    Ok(h)
}
