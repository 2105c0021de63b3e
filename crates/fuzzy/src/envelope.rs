//! The aggregated set of piecewise-linear terms as straight pieces, and what integrates it
//! exactly: the exact centroid and bisector, and the sampled centroid in closed form.

use crate::defuzzify::{Activated, aggregated};
use crate::{SNorm, Shape, TNorm, Term, Vars};

/// Scratch space for the piecewise-linear centroids, reused between calls so the loop does
/// not allocate once warm.
#[derive(Debug, Clone, Default)]
pub(crate) struct ExactScratch {
    alpha: Vec<f64>,
    xs: Vec<f64>,
    cuts: Vec<f64>,
    left: Vec<f64>,
    right: Vec<f64>,
    active: Vec<usize>,
    /// The aggregated set as straight pieces (x0, x1, y0, y1).
    pieces: Vec<(f64, f64, f64, f64)>,
    /// Samples of the aggregated set, for the defuzzifiers that look at them more than once.
    pub(crate) samples: Vec<f64>,
    pub(crate) groups: Vec<(usize, f64)>,
}

/// The edge of a Triangle or Trapezoid (with finite feet) under `x`, strictly inside one of
/// its pieces: (slope, μ(x)). `None` for other shapes, which are sampled.
fn edge(t: &Term, x: f64) -> Option<(f64, f64)> {
    let h = t.height;
    let (a, b, c, d) = match t.shape {
        Shape::Triangle { a, b, c } => (a, b, b, c),
        Shape::Trapezoid { a, b, c, d } => (a, b, c, d),
        _ => return None,
    };
    if !(a.is_finite() && d.is_finite()) || x.is_nan() {
        return None;
    }
    Some(if x < a || x > d {
        (0.0, 0.0)
    } else if x < b {
        let m = h / (b - a);
        (m, m * (x - a))
    } else if x <= c {
        (0.0, h)
    } else {
        let m = -h / (d - c);
        (m, -m * (d - x))
    })
}

/// Cut max_t imp(α_t, μ_t(x)) over [min, max] into straight pieces. Needs piecewise-linear
/// terms with non-negative heights, Maximum aggregation and one Minimum or AlgebraicProduct
/// implication; returns false (and leaves no pieces) when a degree is NaN or negative.
///
/// With Maximum aggregation, rules sharing a consequent term combine into one clipped (or
/// scaled) copy of the term at the largest degree, because min and product are monotone in
/// α. Between consecutive breakpoints — term vertices, clip levels and the crossings of any
/// two terms — the set is one straight line.
///
/// `fast` takes triangles' and trapezoids' edges in closed form, leaves out pieces and terms
/// that are 0 and the peak of a clipped triangle: the same set, cut with other roundings. The
/// sampled centroid (what recorded runs use) keeps `fast` off, so recordings made before
/// replay bit for bit; the exact centroid and bisector use it.
fn pieces(
    terms: &[Term],
    acts: &[Activated],
    (min, max): (f64, f64),
    s: &mut ExactScratch,
    fast: bool,
) -> bool {
    s.pieces.clear();
    s.alpha.clear();
    s.alpha.resize(terms.len(), 0.0);
    let mut implication = TNorm::Minimum;
    for &(t, degree, imp) in acts {
        if !(degree >= 0.0) {
            return false;
        }
        implication = imp.unwrap_or(TNorm::Minimum);
        s.alpha[t] = s.alpha[t].max(degree);
    }
    s.active.clear();
    s.active
        .extend((0..terms.len()).filter(|&t| s.alpha[t] > 0.0));
    s.xs.clear();
    s.xs.extend([min, max]);
    for &t in &s.active {
        match (implication, &terms[t].shape) {
            // A triangle clipped below its peak: its feet and the two clip points; the peak
            // is inside the flat top, not a corner of the clipped set.
            (TNorm::Minimum, Shape::Triangle { a, c, .. })
                if fast && s.alpha[t] < terms[t].height && a.is_finite() && c.is_finite() =>
            {
                s.xs.extend([*a, *c]);
                terms[t].level_crossings(s.alpha[t], &mut s.xs);
            }
            _ => {
                terms[t].vertices(&mut s.xs);
                if implication == TNorm::Minimum {
                    terms[t].level_crossings(s.alpha[t], &mut s.xs);
                }
            }
        }
    }
    s.xs.retain(|x| *x >= min && *x <= max);
    s.xs.sort_by(f64::total_cmp);
    s.xs.dedup();
    let f = |t: usize, x: f64| implication.compute(s.alpha[t], terms[t].membership(x));
    for w in 0..s.xs.len().saturating_sub(1) {
        let (l, r) = (s.xs[w], s.xs[w + 1]);
        if r <= l {
            continue;
        }
        // Each term is linear inside (l, r): sample two interior points and extend the line
        // to the ends, which avoids the jump of a vertical edge sitting at l or r.
        let (p, q) = (l + (r - l) / 3.0, l + 2.0 * (r - l) / 3.0);
        s.left.clear();
        s.right.clear();
        for &t in &s.active {
            // A term that is 0 over the whole interval adds a line at 0: the envelope starts
            // there anyway.
            let (lo, hi) = terms[t].support();
            if fast && (hi <= l || lo >= r) {
                continue;
            }
            // Triangles and trapezoids: the line of the edge the piece lies on, in closed form.
            if let Some((slope, at)) = edge(&terms[t], (l + r) / 2.0).filter(|_| fast) {
                let alpha = s.alpha[t];
                let (yl, yr) = (
                    at + slope * (l - (l + r) / 2.0),
                    at + slope * (r - (l + r) / 2.0),
                );
                let (yl, yr) = match implication {
                    // No clip level crosses inside a piece: the line is all above it or not.
                    TNorm::Minimum if at >= alpha => (alpha, alpha),
                    TNorm::Minimum => (yl, yr),
                    _ => (
                        implication.compute(alpha, yl),
                        implication.compute(alpha, yr),
                    ),
                };
                s.left.push(yl);
                s.right.push(yr);
                continue;
            }
            let (fp, fq) = (f(t, p), f(t, q));
            let slope = (fq - fp) / (q - p);
            s.left.push(fp - slope * (p - l));
            s.right.push(fq + slope * (r - q));
        }
        // No term here: the set is 0 (no area, no moment); one term: its own line.
        match s.left.len() {
            _ if !fast => {}
            0 => continue,
            1 => {
                s.pieces
                    .push((l, r, s.left[0].max(0.0), s.right[0].max(0.0)));
                continue;
            }
            _ => {}
        }
        s.cuts.clear();
        s.cuts.extend([0.0, 1.0]);
        for i in 0..s.left.len() {
            for j in i + 1..s.left.len() {
                let dl = s.left[i] - s.left[j];
                let dr = s.right[i] - s.right[j];
                if (dl > 0.0 && dr < 0.0) || (dl < 0.0 && dr > 0.0) {
                    s.cuts.push(dl / (dl - dr));
                }
            }
        }
        s.cuts.sort_by(f64::total_cmp);
        let envelope = |u: f64| {
            s.left
                .iter()
                .zip(&s.right)
                .fold(0.0f64, |m, (a, b)| m.max(a + (b - a) * u))
        };
        for c in 0..s.cuts.len() - 1 {
            let (u0, u1) = (s.cuts[c], s.cuts[c + 1]);
            s.pieces.push((
                l + u0 * (r - l),
                l + u1 * (r - l),
                envelope(u0),
                envelope(u1),
            ));
        }
    }
    true
}

/// The exact centroid of the aggregated set (no sampling error).
pub(crate) fn exact_centroid(
    terms: &[Term],
    acts: &[Activated],
    range: (f64, f64),
    s: &mut ExactScratch,
) -> f64 {
    if !pieces(terms, acts, range, s, true) {
        return f64::NAN;
    }
    let (mut sxy, mut sy) = (0.0, 0.0);
    for &(x0, x1, y0, y1) in &s.pieces {
        let h = x1 - x0;
        sy += h * (y0 + y1) / 2.0;
        sxy += h / 6.0 * (x0 * (2.0 * y0 + y1) + x1 * (y0 + 2.0 * y1));
    }
    sxy / sy
}

/// The exact bisector: the x where the area of the aggregated set to its left is half the
/// total, solved on the straight piece where the running area crosses half.
pub(crate) fn exact_bisector(
    terms: &[Term],
    acts: &[Activated],
    range: (f64, f64),
    s: &mut ExactScratch,
) -> f64 {
    if !pieces(terms, acts, range, s, true) {
        return f64::NAN;
    }
    let total: f64 = s
        .pieces
        .iter()
        .map(|&(x0, x1, y0, y1)| (x1 - x0) * (y0 + y1) / 2.0)
        .sum();
    if !(total > 0.0) {
        return f64::NAN;
    }
    let mut left = total / 2.0;
    for &(x0, x1, y0, y1) in &s.pieces {
        let area = (x1 - x0) * (y0 + y1) / 2.0;
        if area < left {
            left -= area;
            continue;
        }
        // ∫₀ᵗ (y0 + m u) du = y0 t + m t²/2 = left.
        let m = (y1 - y0) / (x1 - x0);
        let t = if m.abs() < 1e-300 {
            left / y0
        } else {
            (-y0 + (y0 * y0 + 2.0 * m * left).max(0.0).sqrt()) / m
        };
        return (x0 + t).clamp(x0, x1);
    }
    s.pieces.last().map_or(f64::NAN, |p| p.1)
}

/// fuzzylite's sampled centroid — Σxᵢμ(xᵢ)/Σμ(xᵢ) at the `resolution` midpoints — computed
/// piece by piece in closed form instead of sample by sample: on a straight piece
/// μ = c₀ + c₁x, so Σμ and Σxμ over the midpoints inside it are sums of an arithmetic
/// sequence and of its squares. Same sum as fuzzylite's to rounding (~1e-13), at a cost set
/// by the number of pieces rather than the resolution. Midpoints that fall exactly on a
/// breakpoint are evaluated directly, so jumps keep fuzzylite's values there.
pub(crate) fn closed_form_centroid(
    terms: &[Term],
    acts: &[Activated],
    (min, max): (f64, f64),
    resolution: usize,
    s: &mut ExactScratch,
) -> Option<f64> {
    if !pieces(terms, acts, (min, max), s, false) {
        return None;
    }
    let dx = (max - min) / resolution as f64;
    let n = resolution as f64;
    // Sample i sits at min + (i + ½)·dx; sample "index" of abscissa x is (x − min)/dx − ½.
    let index = |x: f64| (x - min) / dx - 0.5;
    let (mut sxy, mut sy) = (0.0, 0.0);
    let direct = |x: f64, sxy: &mut f64, sy: &mut f64| {
        let y = aggregated(terms, acts, SNorm::Maximum, x, Vars::default());
        *sxy += x * y;
        *sy += y;
    };
    let mut last_direct = f64::NEG_INFINITY;
    for &(x0, x1, y0, y1) in &s.pieces {
        let (a, b) = (index(x0), index(x1));
        // Samples strictly inside (x0, x1).
        let mut i0 = a.floor() + 1.0;
        let mut i1 = b.ceil() - 1.0;
        i0 = i0.max(0.0);
        i1 = i1.min(n - 1.0);
        // A sample exactly on a breakpoint is taken once, directly.
        for edge in [a, b] {
            if edge == edge.round() && (0.0..n).contains(&edge) && edge != last_direct {
                direct(min + (edge + 0.5) * dx, &mut sxy, &mut sy);
                last_direct = edge;
            }
        }
        if i1 < i0 {
            continue;
        }
        let c1 = (y1 - y0) / (x1 - x0);
        let c0 = y0 - c1 * x0;
        // Σ over k = i0..=i1 of (k + ½) and (k + ½)².
        let count = i1 - i0 + 1.0;
        let sum_k = (i0 + i1) * count / 2.0 + 0.5 * count;
        let sum_k2 =
            (i1 * (i1 + 1.0) * (2.0 * i1 + 1.0) - (i0 - 1.0) * i0 * (2.0 * i0 - 1.0)) / 6.0 + sum_k
                - 0.25 * count;
        let sum_x = count * min + dx * sum_k;
        let sum_x2 = count * min * min + 2.0 * min * dx * sum_k + dx * dx * sum_k2;
        sy += c0 * count + c1 * sum_x;
        sxy += c0 * sum_x + c1 * sum_x2;
    }
    Some(sxy / sy)
}
