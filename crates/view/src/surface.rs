//! `gauntlet fuzzy surface`: a fuzzy engine's control surface as CSV and as an SVG with the
//! membership functions and the surface (seed 000 Figs. 8–10).

use anyhow::{Context, Result, bail};
use gauntlet_fuzzy::{Engine, Term};
use plotters::prelude::*;

/// Which inputs span the surface, and where the others are held.
#[derive(Debug, Clone)]
pub struct SurfaceSpec {
    /// Input along x (default: the first).
    pub x: Option<String>,
    /// Input along y (default: the second, if any).
    pub y: Option<String>,
    /// Output to plot (default: the first).
    pub output: Option<String>,
    /// Grid points per axis.
    pub points: usize,
    /// Values for the other inputs (default: the middle of their range).
    pub at: Vec<(String, f64)>,
}

/// A sampled surface.
#[derive(Debug, Clone)]
pub struct Surface {
    /// x input name and samples.
    pub x: (String, Vec<f64>),
    /// y input name and samples (one sample for a 1-input engine).
    pub y: Option<(String, Vec<f64>)>,
    /// Output name.
    pub output: String,
    /// `z[iy][ix]`: the output at `(x[ix], y[iy])`.
    pub z: Vec<Vec<f64>>,
}

fn index(engine: &Engine, name: &str) -> Result<usize> {
    engine
        .input_names()
        .position(|n| n == name)
        .with_context(|| {
            format!(
                "`{name}` is not an input (inputs: {})",
                engine.input_names().collect::<Vec<_>>().join(", ")
            )
        })
}

/// Most grid points per axis: 1001 × 1001 is a million evaluations, far finer than any plot
/// shows (a larger grid would run for minutes and write hundreds of MB of CSV).
pub const MAX_POINTS: usize = 1001;

/// Sample the surface (a grid over 10⁵ points reports its progress on stderr).
pub fn sample(engine: &mut Engine, spec: &SurfaceSpec) -> Result<Surface> {
    if !(2..=MAX_POINTS).contains(&spec.points) {
        bail!(
            "--points {}: must be from 2 to {MAX_POINTS} per axis",
            spec.points
        );
    }
    let ni = engine.inputs.len();
    if ni == 0 {
        bail!("the engine has no inputs");
    }
    let xi = match &spec.x {
        Some(n) => index(engine, n)?,
        None => 0,
    };
    let yi = match &spec.y {
        Some(n) => Some(index(engine, n)?),
        None => (ni > 1).then_some(if xi == 0 { 1 } else { 0 }),
    };
    if yi == Some(xi) {
        bail!("--x and --y name the same input");
    }
    let oi = match &spec.output {
        Some(n) => engine
            .output_names()
            .position(|o| o == n)
            .with_context(|| format!("`{n}` is not an output"))?,
        None => 0,
    };
    if engine.outputs.is_empty() {
        bail!("the engine has no outputs");
    }
    let mut base: Vec<f64> = engine
        .inputs
        .iter()
        .map(|v| (v.range.0 + v.range.1) / 2.0)
        .collect();
    for (name, value) in &spec.at {
        base[index(engine, name)?] = *value;
    }
    let axis = |i: usize| {
        let (lo, hi) = engine.inputs[i].range;
        (0..spec.points)
            .map(|k| lo + (hi - lo) * k as f64 / (spec.points - 1) as f64)
            .collect::<Vec<f64>>()
    };
    let xs = axis(xi);
    let ys = yi.map(axis);
    let mut out = vec![0.0; engine.outputs.len()];
    let mut z = Vec::new();
    let rows = ys.as_ref().map_or(1, Vec::len);
    let report = rows * xs.len() > 100_000;
    for (r, yv) in ys
        .clone()
        .unwrap_or_else(|| vec![f64::NAN])
        .into_iter()
        .enumerate()
    {
        if report && r % (rows / 10).max(1) == 0 {
            eprintln!("surface: row {} of {rows}", r + 1);
        }
        let mut row = Vec::with_capacity(xs.len());
        for &xv in &xs {
            let mut x = base.clone();
            x[xi] = xv;
            if let Some(yi) = yi {
                x[yi] = yv;
            }
            engine.process(&x, &mut out)?;
            row.push(out[oi]);
        }
        z.push(row);
    }
    Ok(Surface {
        x: (engine.inputs[xi].name.clone(), xs),
        y: yi.map(|i| (engine.inputs[i].name.clone(), ys.unwrap_or_default())),
        output: engine.outputs[oi].name.clone(),
        z,
    })
}

impl Surface {
    /// x,y,z rows (x,z for one input).
    pub fn to_csv(&self) -> String {
        let mut s = match &self.y {
            Some((y, _)) => format!("{},{},{}\n", self.x.0, y, self.output),
            None => format!("{},{}\n", self.x.0, self.output),
        };
        for (iy, row) in self.z.iter().enumerate() {
            for (ix, z) in row.iter().enumerate() {
                let x = gauntlet_fuzzy::format_number(self.x.1[ix]);
                match &self.y {
                    Some((_, ys)) => s.push_str(&format!(
                        "{x},{},{}\n",
                        gauntlet_fuzzy::format_number(ys[iy]),
                        gauntlet_fuzzy::format_number(*z)
                    )),
                    None => s.push_str(&format!("{x},{}\n", gauntlet_fuzzy::format_number(*z))),
                }
            }
        }
        s
    }
}

fn terms_panel(
    area: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    title: &str,
    range: (f64, f64),
    terms: &[Term],
) -> Result<()> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(48)
        .build_cartesian_2d(range.0..range.1, 0.0..1.25)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("value")
        .y_desc("membership")
        .draw()?;
    for (k, t) in terms.iter().enumerate() {
        let c = crate::plot::color(k);
        let pts: Vec<(f64, f64)> = (0..=400)
            .map(|i| {
                let x = range.0 + (range.1 - range.0) * i as f64 / 400.0;
                (x, t.membership(x).clamp(0.0, 1.05))
            })
            .collect();
        // Each term is named above its peak, in its colour: no legend box over the curves.
        let peak = pts
            .iter()
            .copied()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((range.0, 0.0));
        chart.draw_series(LineSeries::new(pts, c.stroke_width(2)))?;
        chart.draw_series([Text::new(
            t.name.clone(),
            (peak.0, peak.1 + 0.17),
            ("sans-serif", 12).into_font().color(&c),
        )])?;
    }
    Ok(())
}

/// The heat map's colour for `u` in 0…1 (blue … red).
fn heat(u: f64) -> HSLColor {
    HSLColor(0.66 * (1.0 - u.clamp(0.0, 1.0)), 0.8, 0.5)
}

/// A colour bar for the heat map: `zmin` … `zmax` of `what`.
fn color_bar(
    area: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    what: &str,
    (zmin, zmax): (f64, f64),
) -> Result<()> {
    let mut bar = ChartBuilder::on(area)
        .caption(what, ("sans-serif", 14))
        .margin_top(40)
        .margin_bottom(44)
        .margin_right(8)
        .y_label_area_size(52)
        .build_cartesian_2d(0.0..1.0, zmin..zmax)?;
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(7)
        .draw()?;
    let n = 100;
    bar.draw_series((0..n).map(|i| {
        let (a, b) = (i as f64 / n as f64, (i + 1) as f64 / n as f64);
        let (z0, z1) = (zmin + (zmax - zmin) * a, zmin + (zmax - zmin) * b);
        Rectangle::new([(0.0, z0), (1.0, z1)], heat((a + b) / 2.0).filled())
    }))?;
    Ok(())
}

/// An SVG: membership functions of the plotted inputs and the output, and the surface
/// (a heat map for two inputs, a curve for one).
pub fn to_svg(engine: &Engine, s: &Surface) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1100, 760)).into_drawing_area();
        root.fill(&WHITE)?;
        let (top, bottom) = root.split_vertically(260);
        let panels = top.split_evenly((1, 3));
        let var = |name: &str| engine.inputs.iter().find(|v| v.name == name);
        if let Some(v) = var(&s.x.0) {
            terms_panel(&panels[0], &format!("input {}", v.name), v.range, &v.terms)?;
        }
        if let Some((yn, _)) = &s.y
            && let Some(v) = var(yn)
        {
            terms_panel(&panels[1], &format!("input {}", v.name), v.range, &v.terms)?;
        }
        if let Some(o) = engine.outputs.iter().find(|o| o.name == s.output) {
            terms_panel(&panels[2], &format!("output {}", o.name), o.range, &o.terms)?;
        }
        let finite = s.z.iter().flatten().filter(|v| v.is_finite());
        let (zmin, zmax) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
        let (zmin, zmax) = if zmin < zmax {
            (zmin, zmax)
        } else {
            (zmin - 1.0, zmin + 1.0)
        };
        let (xlo, xhi) = (s.x.1[0], s.x.1[s.x.1.len() - 1]);
        match &s.y {
            Some((yname, ys)) => {
                let (ylo, yhi) = (ys[0], ys[ys.len() - 1]);
                let (w, _) = bottom.dim_in_pixel();
                let (map, bar) = bottom.split_horizontally(w.saturating_sub(110));
                color_bar(&bar, &s.output, (zmin, zmax))?;
                let mut chart = ChartBuilder::on(&map)
                    .caption(
                        format!(
                            "{} over ({}, {}), range {zmin:.3} … {zmax:.3}",
                            s.output, s.x.0, yname
                        ),
                        ("sans-serif", 18),
                    )
                    .margin(12)
                    .x_label_area_size(32)
                    .y_label_area_size(48)
                    .build_cartesian_2d(xlo..xhi, ylo..yhi)?;
                chart
                    .configure_mesh()
                    .x_desc(s.x.0.as_str())
                    .y_desc(yname.as_str())
                    .disable_mesh()
                    .draw()?;
                let dx = (xhi - xlo) / (s.x.1.len() - 1) as f64;
                let dy = (yhi - ylo) / (ys.len() - 1) as f64;
                chart.draw_series(s.z.iter().enumerate().flat_map(|(iy, row)| {
                    row.iter().enumerate().map(move |(ix, z)| {
                        let u = if z.is_finite() {
                            (z - zmin) / (zmax - zmin)
                        } else {
                            0.5
                        };
                        let color = if z.is_finite() {
                            heat(u).filled()
                        } else {
                            BLACK.filled()
                        };
                        let (x0, y0) = (s.x.1[ix] - dx / 2.0, ys[iy] - dy / 2.0);
                        Rectangle::new([(x0, y0), (x0 + dx, y0 + dy)], color)
                    })
                }))?;
            }
            None => {
                let mut chart = ChartBuilder::on(&bottom)
                    .caption(format!("{} over {}", s.output, s.x.0), ("sans-serif", 18))
                    .margin(12)
                    .x_label_area_size(32)
                    .y_label_area_size(48)
                    .build_cartesian_2d(xlo..xhi, zmin..zmax)?;
                chart
                    .configure_mesh()
                    .x_desc(s.x.0.as_str())
                    .y_desc(s.output.as_str())
                    .draw()?;
                let pts =
                    s.x.1
                        .iter()
                        .zip(&s.z[0])
                        .filter(|(_, z)| z.is_finite())
                        .map(|(x, z)| (*x, *z));
                chart.draw_series(LineSeries::new(pts, BLUE.stroke_width(2)))?;
            }
        }
        root.present()?;
    }
    Ok(svg)
}
