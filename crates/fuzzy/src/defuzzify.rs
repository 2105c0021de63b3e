//! Defuzzifiers: fuzzylite's integral ones (sampled by the midpoint rule at the same
//! resolution), its weighted ones (Takagi–Sugeno and Tsukamoto), and an exact centroid for
//! piecewise-linear sets (seed 000 Eq. 3).

use crate::{SNorm, TNorm, Term, Vars};

/// How a weighted defuzzifier reads its terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WeightedType {
    /// Inferred from the output's terms when the engine is loaded.
    Automatic,
    /// Constant and Linear terms: z = the term's value.
    TakagiSugeno,
    /// Monotonic terms: z = the term's inverse at the degree.
    Tsukamoto,
}

impl WeightedType {
    /// The FLL name.
    pub fn name(self) -> &'static str {
        match self {
            WeightedType::Automatic => "Automatic",
            WeightedType::TakagiSugeno => "TakagiSugeno",
            WeightedType::Tsukamoto => "Tsukamoto",
        }
    }

    /// The type with this FLL name.
    pub fn from_name(name: &str) -> Option<Self> {
        [
            WeightedType::Automatic,
            WeightedType::TakagiSugeno,
            WeightedType::Tsukamoto,
        ]
        .into_iter()
        .find(|t| t.name() == name)
    }
}

/// How an output variable turns its fuzzy output into a number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Defuzzifier {
    /// Σxμ(x)/Σμ(x) over `resolution` midpoints of the range.
    Centroid {
        /// Number of samples (fuzzylite's default is 1000).
        resolution: usize,
    },
    /// The sample where the cumulative area is closest to half.
    Bisector {
        /// Number of samples.
        resolution: usize,
    },
    /// Largest sample of maximum membership.
    LargestOfMaximum {
        /// Number of samples.
        resolution: usize,
    },
    /// Mean of the samples of maximum membership.
    MeanOfMaximum {
        /// Number of samples.
        resolution: usize,
    },
    /// Smallest sample of maximum membership.
    SmallestOfMaximum {
        /// Number of samples.
        resolution: usize,
    },
    /// Σwz/Σw over the activated terms.
    WeightedAverage(WeightedType),
    /// Σwz over the activated terms.
    WeightedSum(WeightedType),
    /// The centroid integral computed exactly, breakpoint by breakpoint (no sampling error).
    /// Needs piecewise-linear terms, Maximum aggregation and Minimum or AlgebraicProduct
    /// implication. Written to FLL as `Centroid`.
    CentroidExact,
    /// The abscissa that halves the area, computed exactly (same needs). Written as `Bisector`.
    BisectorExact,
}

/// fuzzylite's default resolution for integral defuzzifiers.
pub const DEFAULT_RESOLUTION: usize = 1000;

/// The largest resolution an engine may ask for: beyond it one evaluation would take seconds,
/// which a control loop (or a file from elsewhere) must not be able to demand.
pub const MAX_RESOLUTION: usize = 1_000_000;

impl Defuzzifier {
    /// The FLL class name.
    pub fn class(self) -> &'static str {
        match self {
            Defuzzifier::Centroid { .. } | Defuzzifier::CentroidExact => "Centroid",
            Defuzzifier::Bisector { .. } | Defuzzifier::BisectorExact => "Bisector",
            Defuzzifier::LargestOfMaximum { .. } => "LargestOfMaximum",
            Defuzzifier::MeanOfMaximum { .. } => "MeanOfMaximum",
            Defuzzifier::SmallestOfMaximum { .. } => "SmallestOfMaximum",
            Defuzzifier::WeightedAverage(_) => "WeightedAverage",
            Defuzzifier::WeightedSum(_) => "WeightedSum",
        }
    }

    /// The resolution of an integral defuzzifier.
    pub fn resolution(self) -> Option<usize> {
        match self {
            Defuzzifier::Centroid { resolution }
            | Defuzzifier::Bisector { resolution }
            | Defuzzifier::LargestOfMaximum { resolution }
            | Defuzzifier::MeanOfMaximum { resolution }
            | Defuzzifier::SmallestOfMaximum { resolution } => Some(resolution),
            _ => None,
        }
    }

    /// The same defuzzifier at another resolution (weighted ones are unchanged).
    pub fn with_resolution(self, resolution: usize) -> Self {
        match self {
            Defuzzifier::Centroid { .. } | Defuzzifier::CentroidExact => {
                Defuzzifier::Centroid { resolution }
            }
            Defuzzifier::Bisector { .. } | Defuzzifier::BisectorExact => {
                Defuzzifier::Bisector { resolution }
            }
            Defuzzifier::LargestOfMaximum { .. } => Defuzzifier::LargestOfMaximum { resolution },
            Defuzzifier::MeanOfMaximum { .. } => Defuzzifier::MeanOfMaximum { resolution },
            Defuzzifier::SmallestOfMaximum { .. } => Defuzzifier::SmallestOfMaximum { resolution },
            other => other,
        }
    }

    /// Whether this defuzzifier samples the aggregated set (needs implication and aggregation).
    pub fn is_integral(self) -> bool {
        self.resolution().is_some()
            || matches!(
                self,
                Defuzzifier::CentroidExact | Defuzzifier::BisectorExact
            )
    }

    /// Build from an FLL class name and its parameter text.
    pub fn from_fll(class: &str, parameter: Option<&str>) -> Result<Self, String> {
        let resolution = || match parameter {
            None => Ok(DEFAULT_RESOLUTION),
            Some(r) => r
                .parse::<usize>()
                .ok()
                .filter(|r| (1..=MAX_RESOLUTION).contains(r))
                .ok_or_else(|| {
                    format!("resolution must be an integer from 1 to {MAX_RESOLUTION}, found `{r}`")
                }),
        };
        let weighted = || {
            match parameter {
            None => Ok(WeightedType::Automatic),
            Some(t) => WeightedType::from_name(t)
                .ok_or_else(|| format!("weighted defuzzifier type `{t}` is not one of Automatic, TakagiSugeno, Tsukamoto")),
        }
        };
        Ok(match class {
            "Centroid" => Defuzzifier::Centroid {
                resolution: resolution()?,
            },
            "Bisector" => Defuzzifier::Bisector {
                resolution: resolution()?,
            },
            "LargestOfMaximum" => Defuzzifier::LargestOfMaximum {
                resolution: resolution()?,
            },
            "MeanOfMaximum" => Defuzzifier::MeanOfMaximum {
                resolution: resolution()?,
            },
            "SmallestOfMaximum" => Defuzzifier::SmallestOfMaximum {
                resolution: resolution()?,
            },
            "WeightedAverage" => Defuzzifier::WeightedAverage(weighted()?),
            "WeightedSum" => Defuzzifier::WeightedSum(weighted()?),
            other => {
                return Err(format!(
                    "defuzzifier `{other}` is not supported (supported: Centroid, Bisector, LargestOfMaximum, MeanOfMaximum, SmallestOfMaximum, WeightedAverage, WeightedSum)"
                ));
            }
        })
    }

    /// The FLL text (`Centroid 1000`, `WeightedAverage TakagiSugeno`).
    pub fn to_fll(self) -> String {
        match self {
            Defuzzifier::CentroidExact => "Centroid".to_owned(),
            Defuzzifier::BisectorExact => "Bisector".to_owned(),
            Defuzzifier::WeightedAverage(t) | Defuzzifier::WeightedSum(t) => {
                format!("{} {}", self.class(), t.name())
            }
            other => format!(
                "{} {}",
                other.class(),
                other.resolution().unwrap_or(DEFAULT_RESOLUTION)
            ),
        }
    }
}

/// One rule conclusion's contribution to an output: (term, degree, implication).
pub(crate) type Activated = (usize, f64, Option<TNorm>);

/// μ of the aggregated set at `x`, folded in rule order as fuzzylite's `Aggregated` does.
#[inline]
pub(crate) fn aggregated(
    terms: &[Term],
    acts: &[Activated],
    aggregation: SNorm,
    x: f64,
    vars: Vars<'_>,
) -> f64 {
    let mut y = 0.0;
    for &(t, degree, implication) in acts {
        let imp = implication.unwrap_or(TNorm::Minimum);
        y = aggregation.compute(y, imp.compute(degree, terms[t].membership_with(x, vars)));
    }
    y
}

/// The sample abscissae of fuzzylite's midpoint rule.
#[inline]
fn midpoint(min: f64, dx: f64, i: usize) -> f64 {
    min + (i as f64 + 0.5) * dx
}

/// Integral defuzzification by sampling, exactly as fuzzylite 8.
pub(crate) fn integral(
    kind: Defuzzifier,
    terms: &[Term],
    acts: &[Activated],
    aggregation: SNorm,
    (min, max): (f64, f64),
    vars: Vars<'_>,
    samples: &mut Vec<f64>,
) -> f64 {
    let Some(resolution) = kind.resolution() else {
        return f64::NAN;
    };
    let dx = (max - min) / resolution as f64;
    let y = |i: usize| aggregated(terms, acts, aggregation, midpoint(min, dx, i), vars);
    match kind {
        Defuzzifier::Centroid { .. } => {
            let (first, last) = centroid_window(terms, acts, aggregation, min, dx, resolution);
            let (mut sxy, mut sy) = (0.0, 0.0);
            for i in first..last {
                let (x, yi) = (midpoint(min, dx, i), y(i));
                sxy += x * yi;
                sy += yi;
            }
            sxy / sy
        }
        Defuzzifier::Bisector { .. } => {
            // numpy: area = nancumsum(y); |area/area[-1] − ½|; mean x at the minimum. Each
            // sample is evaluated once; the buffer then holds |area/total − ½|.
            samples.clear();
            samples.extend((0..resolution).map(y));
            let total = samples
                .iter()
                .filter(|v| !v.is_nan())
                .fold(0.0, |a, v| a + v);
            let mut cum = 0.0;
            for v in samples.iter_mut() {
                if !v.is_nan() {
                    cum += *v;
                }
                *v = (cum / total - 0.5).abs();
            }
            if samples.iter().any(|d| d.is_nan()) {
                return f64::NAN;
            }
            let best = samples.iter().fold(f64::INFINITY, |m, d| m.min(*d));
            if !best.is_finite() {
                return f64::NAN;
            }
            let (mut sum, mut n) = (0.0, 0usize);
            for (i, d) in samples.iter().enumerate() {
                if *d == best {
                    sum += midpoint(min, dx, i);
                    n += 1;
                }
            }
            sum / n as f64
        }
        Defuzzifier::LargestOfMaximum { .. }
        | Defuzzifier::MeanOfMaximum { .. }
        | Defuzzifier::SmallestOfMaximum { .. } => {
            samples.clear();
            samples.extend((0..resolution).map(y));
            if samples.iter().any(|v| v.is_nan()) {
                return f64::NAN;
            }
            let top = samples.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v));
            if !(top > 0.0) {
                return f64::NAN;
            }
            let (mut lo, mut hi, mut sum, mut n) = (f64::NAN, f64::NAN, 0.0, 0usize);
            for (i, v) in samples.iter().enumerate() {
                if *v == top {
                    let x = midpoint(min, dx, i);
                    if n == 0 {
                        lo = x;
                    }
                    hi = x;
                    sum += x;
                    n += 1;
                }
            }
            match kind {
                Defuzzifier::LargestOfMaximum { .. } => hi,
                Defuzzifier::SmallestOfMaximum { .. } => lo,
                _ => sum / n as f64,
            }
        }
        _ => f64::NAN,
    }
}

/// The sample indices that can be non-zero. Outside the union of the activated terms'
/// supports every sample is exactly 0 and adds exactly nothing to either centroid sum, so
/// skipping them gives fuzzylite's full sweep bit for bit. Only done where that is provable:
/// bounded supports, non-negative heights and degrees, Minimum or AlgebraicProduct
/// implication, and an aggregation with S(y, 0) = y for every y the fold can reach.
fn centroid_window(
    terms: &[Term],
    acts: &[Activated],
    aggregation: SNorm,
    min: f64,
    dx: f64,
    resolution: usize,
) -> (usize, usize) {
    let full = (0, resolution);
    if !matches!(
        aggregation,
        SNorm::Maximum | SNorm::AlgebraicSum | SNorm::UnboundedSum
    ) {
        return full;
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &(t, degree, implication) in acts {
        if !matches!(implication, Some(TNorm::Minimum | TNorm::AlgebraicProduct))
            || !(degree >= 0.0)
            || !(terms[t].height >= 0.0)
        {
            return full;
        }
        if degree == 0.0 {
            continue;
        }
        let (a, b) = terms[t].support();
        lo = lo.min(a);
        hi = hi.max(b);
    }
    if lo > hi {
        return (0, 0);
    }
    let first = ((lo - min) / dx - 1.0)
        .floor()
        .clamp(0.0, resolution as f64) as usize;
    let last = ((hi - min) / dx + 1.0).ceil().clamp(0.0, resolution as f64) as usize;
    (first, last)
}

/// fuzzylite's WeightedAverage (`sum == false`) and WeightedSum (`sum == true`): group the
/// activated terms by name (degrees combined with the aggregation, or UnboundedSum), then
/// Σwz/Σw or (Σwz/Σw)·Σw.
pub(crate) fn weighted(
    terms: &[Term],
    acts: &[Activated],
    aggregation: Option<SNorm>,
    kind: WeightedType,
    sum: bool,
    vars: Vars<'_>,
    groups: &mut Vec<(usize, f64)>,
) -> f64 {
    groups.clear();
    let agg = aggregation.unwrap_or(SNorm::UnboundedSum);
    for &(t, degree, _) in acts {
        match groups.iter_mut().find(|g| terms[g.0].name == terms[t].name) {
            Some(g) => g.1 = agg.compute(g.1, degree),
            None => groups.push((t, degree)),
        }
    }
    let mut weighted_sum = if acts.is_empty() { f64::NAN } else { 0.0 };
    let mut weights = 0.0;
    for &(t, w) in groups.iter() {
        let z = match kind {
            WeightedType::Tsukamoto => terms[t].tsukamoto(w),
            _ => terms[t].membership_with(w, vars),
        };
        weighted_sum += w * z;
        weights += w;
    }
    let y = weighted_sum / weights;
    if sum { y * weights } else { y }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Shape;

    /// fuzzylite's full sweep, for comparison with the support-trimmed one.
    fn full_sweep(
        terms: &[Term],
        acts: &[Activated],
        agg: SNorm,
        (min, max): (f64, f64),
        n: usize,
    ) -> f64 {
        let dx = (max - min) / n as f64;
        let (mut sxy, mut sy) = (0.0, 0.0);
        for i in 0..n {
            let x = min + (i as f64 + 0.5) * dx;
            let y = aggregated(terms, acts, agg, x, Vars::default());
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
        let mut next = crate::compile::uniform_sequence(0x2545_f491_4f6c_dd1d);
        for case in 0..500 {
            for (imp, agg) in [
                (TNorm::Minimum, SNorm::Maximum),
                (TNorm::AlgebraicProduct, SNorm::AlgebraicSum),
            ] {
                let acts: Vec<Activated> = (0..1 + case % 4)
                    .map(|_| {
                        (
                            (next() * 7.0) as usize % 7,
                            if next() < 0.2 { 0.0 } else { next() },
                            Some(imp),
                        )
                    })
                    .collect();
                for n in [7, 100, 1000] {
                    let kind = Defuzzifier::Centroid { resolution: n };
                    let a = integral(
                        kind,
                        &terms,
                        &acts,
                        agg,
                        (-1.0, 1.0),
                        Vars::default(),
                        &mut Vec::new(),
                    );
                    let b = full_sweep(&terms, &acts, agg, (-1.0, 1.0), n);
                    assert!(
                        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                        "{acts:?} {n}: {a} vs {b}"
                    );
                }
            }
        }
    }
}
