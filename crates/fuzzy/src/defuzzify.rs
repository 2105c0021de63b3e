//! Centroid defuzzification: fuzzylite's sampled midpoint rule, and an exact integral for
//! piecewise-linear sets (seed 000 Eq. 3).

use crate::{SNorm, TNorm, Term};

/// How an output variable turns its aggregated fuzzy set into a number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Defuzzifier {
    /// fuzzylite's `Centroid`: the midpoint rule over `resolution` samples of the range.
    Centroid {
        /// Number of samples (fuzzylite's default is 1000).
        resolution: usize,
    },
    /// The centroid integral computed exactly, breakpoint by breakpoint (no sampling error).
    /// Needs piecewise-linear terms, Maximum aggregation and Minimum or AlgebraicProduct
    /// implication. Written to FLL as `Centroid`.
    CentroidExact,
}

/// fuzzylite's default resolution for integral defuzzifiers.
pub const DEFAULT_RESOLUTION: usize = 1000;

/// One rule's contribution to an output: (term index, activation degree).
pub(crate) type Activation = (usize, f64);

/// μ of the aggregated set at `x`, folded in rule order as fuzzylite's `Aggregated` does.
#[inline]
pub(crate) fn aggregated(
    terms: &[Term],
    acts: &[Activation],
    implication: TNorm,
    aggregation: SNorm,
    x: f64,
) -> f64 {
    let mut y = 0.0;
    for &(t, degree) in acts {
        y = aggregation.compute(y, implication.compute(degree, terms[t].membership(x)));
    }
    y
}

/// fuzzylite's `Centroid.defuzzify`: Σxμ(x) / Σμ(x) at the midpoints of `resolution` cells.
pub(crate) fn sampled_centroid(
    terms: &[Term],
    acts: &[Activation],
    implication: TNorm,
    aggregation: SNorm,
    (min, max): (f64, f64),
    resolution: usize,
) -> f64 {
    let dx = (max - min) / resolution as f64;
    // Outside the union of the activated terms' supports every sample is exactly 0 and adds
    // exactly nothing to either sum, so only the samples inside it are visited: the result is
    // the same as fuzzylite's full sweep, bit for bit (NaN degrees take the full sweep).
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &(t, degree) in acts {
        if degree.is_nan() {
            (lo, hi) = (f64::NEG_INFINITY, f64::INFINITY);
            break;
        }
        let (a, b) = terms[t].support();
        lo = lo.min(a);
        hi = hi.max(b);
    }
    let first = ((lo - min) / dx - 1.0)
        .floor()
        .clamp(0.0, resolution as f64) as usize;
    let last = ((hi - min) / dx + 1.0).ceil().clamp(0.0, resolution as f64) as usize;
    let (mut sxy, mut sy) = (0.0, 0.0);
    for i in first..last {
        let x = min + (i as f64 + 0.5) * dx;
        let y = aggregated(terms, acts, implication, aggregation, x);
        sxy += x * y;
        sy += y;
    }
    sxy / sy
}

/// Scratch space for [`exact_centroid`], reused between calls so the loop does not allocate
/// once warm.
#[derive(Debug, Clone, Default)]
pub(crate) struct ExactScratch {
    alpha: Vec<f64>,
    xs: Vec<f64>,
    cuts: Vec<f64>,
    left: Vec<f64>,
    right: Vec<f64>,
    active: Vec<usize>,
}

/// The exact centroid of max_t imp(α_t, μ_t(x)) over [min, max].
///
/// With Maximum aggregation, rules sharing a consequent term combine into one clipped (or
/// scaled) copy of the term at the largest degree, because min and product are monotone in
/// α. Between consecutive breakpoints — term vertices, clip levels and the crossings of any
/// two terms — the set is one straight line, integrated in closed form.
pub(crate) fn exact_centroid(
    terms: &[Term],
    acts: &[Activation],
    implication: TNorm,
    (min, max): (f64, f64),
    s: &mut ExactScratch,
) -> f64 {
    s.alpha.clear();
    s.alpha.resize(terms.len(), 0.0);
    for &(t, degree) in acts {
        if degree.is_nan() {
            return f64::NAN;
        }
        s.alpha[t] = s.alpha[t].max(degree);
    }
    s.active.clear();
    s.active
        .extend((0..terms.len()).filter(|&t| s.alpha[t] > 0.0));
    s.xs.clear();
    s.xs.extend([min, max]);
    for &t in &s.active {
        terms[t].vertices(&mut s.xs);
        if implication == TNorm::Minimum {
            terms[t].level_crossings(s.alpha[t], &mut s.xs);
        }
    }
    s.xs.retain(|x| *x >= min && *x <= max);
    s.xs.sort_by(f64::total_cmp);
    s.xs.dedup();
    let f = |t: usize, x: f64| implication.compute(s.alpha[t], terms[t].membership(x));
    let (mut sxy, mut sy) = (0.0, 0.0);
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
            let (fp, fq) = (f(t, p), f(t, q));
            let slope = (fq - fp) / (q - p);
            s.left.push(fp - slope * (p - l));
            s.right.push(fq + slope * (r - q));
        }
        s.cuts.clear();
        s.cuts.extend([0.0, 1.0]);
        for i in 0..s.active.len() {
            for j in i + 1..s.active.len() {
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
            let (x0, x1) = (l + u0 * (r - l), l + u1 * (r - l));
            let (y0, y1) = (envelope(u0), envelope(u1));
            let h = x1 - x0;
            sy += h * (y0 + y1) / 2.0;
            sxy += h / 6.0 * (x0 * (2.0 * y0 + y1) + x1 * (y0 + 2.0 * y1));
        }
    }
    sxy / sy
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Shape;

    /// fuzzylite's full sweep, for comparison with the support-trimmed one.
    fn full_sweep(
        terms: &[Term],
        acts: &[Activation],
        imp: TNorm,
        agg: SNorm,
        (min, max): (f64, f64),
        n: usize,
    ) -> f64 {
        let dx = (max - min) / n as f64;
        let (mut sxy, mut sy) = (0.0, 0.0);
        for i in 0..n {
            let x = min + (i as f64 + 0.5) * dx;
            let y = aggregated(terms, acts, imp, agg, x);
            sxy += x * y;
            sy += y;
        }
        sxy / sy
    }

    #[test]
    fn trimmed_sweep_is_bit_identical_to_the_full_one() {
        let terms: Vec<Term> = (0..7)
            .map(|k| {
                let p = -1.0 + k as f64 / 3.0;
                Term::new(
                    format!("t{k}"),
                    Shape::Triangle {
                        a: p - 0.41,
                        b: p,
                        c: p + 0.29,
                    },
                )
            })
            .collect();
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..500 {
            let acts: Vec<Activation> = (0..1 + case % 4)
                .map(|_| ((next() * 7.0) as usize % 7, next()))
                .collect();
            for (imp, agg) in [
                (TNorm::Minimum, SNorm::Maximum),
                (TNorm::AlgebraicProduct, SNorm::AlgebraicSum),
            ] {
                for n in [7, 100, 1000] {
                    let a = sampled_centroid(&terms, &acts, imp, agg, (-1.0, 1.0), n);
                    let b = full_sweep(&terms, &acts, imp, agg, (-1.0, 1.0), n);
                    assert!(
                        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                        "{acts:?} {n}: {a} vs {b}"
                    );
                }
            }
        }
    }
}
