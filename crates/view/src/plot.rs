//! Plotting conventions shared by the report and the surface tool: one colour per quantity in
//! every panel, legends beside the plot (never over the data), equal scales for spatial plots,
//! histograms that respect quantised data.

use anyhow::Result;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// A drawing area of an SVG.
pub type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
/// A 2-D chart of `f64` on an SVG.
pub type Chart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Ten colours that stay apart (Tableau 10). Joint `j` is `color(j)` in every figure.
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The colour of quantity `k` (joint `k`, term `k`, …).
pub fn color(k: usize) -> RGBColor {
    PALETTE[k % PALETTE.len()]
}

/// A neutral colour for what is not one of the indexed quantities (a reference line).
pub const INK: RGBColor = RGBColor(40, 40, 40);

/// Width of the legend column beside a chart, px.
pub const LEGEND_W: u32 = 210;

/// One labelled line.
#[derive(Debug, Clone)]
pub struct Line {
    /// Legend text.
    pub label: String,
    /// Points.
    pub pts: Vec<(f64, f64)>,
    /// Colour.
    pub color: RGBColor,
}

impl Line {
    /// A line.
    pub fn new(label: impl Into<String>, pts: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Self {
            label: label.into(),
            pts,
            color,
        }
    }
}

/// Bounds of the finite points, padded by 5 % (a unit either side of a flat range).
pub fn bounds<'a>(pts: impl IntoIterator<Item = &'a (f64, f64)>) -> ((f64, f64), (f64, f64)) {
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

/// A chart in the report's style over `((x0, x1), (y0, y1))`.
pub fn chart_on<'a, 'b>(
    area: &'a Area<'b>,
    title: &str,
    ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64)),
) -> Result<Chart<'a, 'b>> {
    Ok(ChartBuilder::on(area)
        .caption(title, ("sans-serif", 17))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)?)
}

/// Size in pixels of the plotting area `chart_on` leaves on an area of `size` (measured on a
/// scratch canvas of the same size, so it is what plotters really lays out).
pub fn plotting_size(size: (u32, u32), title: &str) -> Result<(u32, u32)> {
    let mut scratch = String::new();
    let root = SVGBackend::with_string(&mut scratch, size).into_drawing_area();
    let chart = chart_on(&root, title, ((0.0, 1.0), (0.0, 1.0)))?;
    Ok(chart.plotting_area().dim_in_pixel())
}

/// Widen the tighter of the two ranges so that a metre is as long along x as along y on a
/// plotting area of `px` pixels (spatial views must not be stretched).
pub fn equal_scale(
    ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64)),
    px: (u32, u32),
) -> ((f64, f64), (f64, f64)) {
    let (w, h) = (f64::from(px.0.max(1)), f64::from(px.1.max(1)));
    let (sx, sy) = ((x1 - x0) / w, (y1 - y0) / h);
    let s = sx.max(sy);
    let grow = |lo: f64, hi: f64, n: f64| {
        let mid = (lo + hi) / 2.0;
        (mid - s * n / 2.0, mid + s * n / 2.0)
    };
    (grow(x0, x1, w), grow(y0, y1, h))
}

/// Draw the legend of `lines` in `area` (a column beside the chart).
pub fn legend(area: &Area<'_>, lines: &[(String, RGBColor)]) -> Result<()> {
    for (k, (label, color)) in lines.iter().enumerate() {
        let y = 44 + 20 * k as i32;
        area.draw(&PathElement::new(
            vec![(6, y), (26, y)],
            color.stroke_width(3),
        ))?;
        area.draw(&Text::new(
            label.clone(),
            (32, y - 7),
            ("sans-serif", 13).into_font().color(&INK),
        ))?;
    }
    Ok(())
}

/// A line plot of `series` with its legend beside it.
pub fn lines(
    area: &Area<'_>,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[Line],
) -> Result<()> {
    let (w, _) = area.dim_in_pixel();
    let (plot, side) = area.split_horizontally(w.saturating_sub(LEGEND_W));
    let mut chart = chart_on(&plot, title, bounds(series.iter().flat_map(|s| &s.pts)))?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    for s in series {
        chart.draw_series(LineSeries::new(
            s.pts.iter().copied(),
            s.color.stroke_width(2),
        ))?;
    }
    legend(
        &side,
        &series
            .iter()
            .map(|s| (s.label.clone(), s.color))
            .collect::<Vec<_>>(),
    )
}

/// An SVG document of `size` drawn by `draw`.
pub fn svg(size: (u32, u32), draw: impl FnOnce(&Area<'_>) -> Result<()>) -> Result<String> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
    }
    Ok(out)
}

/// One bar of a histogram: `[from, to)` and how many values fell there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bin {
    /// Lower edge.
    pub from: f64,
    /// Upper edge.
    pub to: f64,
    /// Values in it.
    pub count: u64,
}

/// Most distinct values drawn one bar each.
const MAX_DISTINCT: usize = 120;

/// Histogram bins for `values`. Quantised data (a latency measured on a control clock takes a
/// few dozen values) gets one bar per distinct value: equal-width bins over such data would hold
/// one or two of the values each and draw a comb that is not in the data. Otherwise 40 equal
/// bins over the range.
pub fn bins(values: &[f64]) -> Vec<Bin> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return Vec::new();
    }
    v.sort_by(f64::total_cmp);
    // Distinct values, at a resolution far below anything measured (1e-9 of the range).
    let span = (v[v.len() - 1] - v[0]).max(f64::MIN_POSITIVE);
    let mut distinct: Vec<(f64, u64)> = Vec::new();
    for x in &v {
        match distinct.last_mut() {
            Some((d, n)) if (x - *d).abs() <= span * 1e-9 => *n += 1,
            _ => distinct.push((*x, 1)),
        }
    }
    if distinct.len() <= MAX_DISTINCT {
        let gap = distinct
            .windows(2)
            .map(|w| w[1].0 - w[0].0)
            .fold(f64::INFINITY, f64::min);
        let half = if gap.is_finite() { gap * 0.4 } else { 0.5 };
        return distinct
            .into_iter()
            .map(|(x, count)| Bin {
                from: x - half,
                to: x + half,
                count,
            })
            .collect();
    }
    let n = 40;
    let (lo, hi) = (v[0], v[v.len() - 1]);
    let w = (hi - lo) / n as f64;
    let mut out: Vec<Bin> = (0..n)
        .map(|i| Bin {
            from: lo + w * i as f64,
            to: lo + w * (i + 1) as f64,
            count: 0,
        })
        .collect();
    for x in v {
        let i = (((x - lo) / w) as usize).min(n - 1);
        out[i].count += 1;
    }
    out
}

/// Draw a histogram of `values` on `area`.
pub fn histogram(area: &Area<'_>, title: &str, x_desc: &str, values: &[f64]) -> Result<()> {
    let b = bins(values);
    let top = b.iter().map(|b| b.count).max().unwrap_or(1).max(1);
    let (x0, x1) = (
        b.first().map_or(0.0, |b| b.from.min(0.0)),
        b.last().map_or(1.0, |b| b.to),
    );
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 17))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1 + (x1 - x0) * 0.02, 0.0..top as f64 * 1.05)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc("count")
        .draw()?;
    chart.draw_series(b.iter().map(|b| {
        Rectangle::new(
            [(b.from, 0.0), (b.to, b.count as f64)],
            color(0).mix(0.8).filled(),
        )
    }))?;
    Ok(())
}

/// A value of a run's JSON summary as a reader wants it: numbers rounded to what they mean,
/// `—` for none, yes/no.
pub fn show(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Null => "—".into(),
        serde_json::Value::Bool(b) => if *b { "yes" } else { "no" }.into(),
        serde_json::Value::Number(n) => match (n.as_u64(), n.as_i64(), n.as_f64()) {
            (Some(u), _, _) => u.to_string(),
            (_, Some(i), _) => i.to_string(),
            (_, _, Some(f)) if f.abs() >= 100.0 => format!("{f:.1}"),
            (_, _, Some(f)) if f.abs() >= 1.0 => format!("{f:.2}"),
            (_, _, Some(f)) => format!("{f:.3}"),
            _ => n.to_string(),
        },
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantised_latencies_draw_without_a_comb() {
        // 50 discrete ages, 100 commands each — what a 90 Hz glove read by a 500 Hz loop gives.
        let values: Vec<f64> = (0..50)
            .flat_map(|k| std::iter::repeat_n(0.2 * k as f64 + 0.1, 100))
            .collect();
        let b = bins(&values);
        assert_eq!(b.len(), 50);
        assert!(b.iter().all(|b| b.count == 100), "{b:?}");
        assert!(b.windows(2).all(|w| w[0].to < w[1].from), "bars overlap");
        // The old 40 equal bins over the same data: a comb of 100s and 200s.
        let (lo, hi) = (0.1, 0.1 + 0.2 * 49.0);
        let mut old = [0u64; 40];
        for v in &values {
            old[(((v - lo) / ((hi - lo) / 40.0)) as usize).min(39)] += 1;
        }
        assert!(old.iter().max() > old.iter().min());
        // Continuous data still gets 40 equal bins.
        let spread: Vec<f64> = (0..10_000).map(|k| (k as f64 * 0.618).fract()).collect();
        assert_eq!(bins(&spread).len(), 40);
    }

    #[test]
    fn spatial_views_are_at_equal_scale() {
        let px = plotting_size((490, 440), "top view").expect("measures");
        assert!(px.0 > 300 && px.1 > 300, "{px:?}");
        // A path 300 mm long in x and 40 mm in y.
        let ((x0, x1), (y0, y1)) = equal_scale(((0.0, 300.0), (100.0, 140.0)), px);
        let (sx, sy) = ((x1 - x0) / f64::from(px.0), (y1 - y0) / f64::from(px.1));
        assert!((sx / sy - 1.0).abs() < 1e-9, "{sx} vs {sy} mm/px");
        assert!(x0 <= 0.0 && x1 >= 300.0 && y0 <= 100.0 && y1 >= 140.0);
    }

    #[test]
    fn summary_values_read_as_numbers_not_floats() {
        assert_eq!(show(&serde_json::json!(0.9011737518247807)), "0.901");
        assert_eq!(show(&serde_json::json!(71.66)), "71.66");
        assert_eq!(show(&serde_json::json!(35854)), "35854");
        assert_eq!(show(&serde_json::Value::Null), "—");
        assert_eq!(show(&serde_json::json!(true)), "yes");
    }
}
