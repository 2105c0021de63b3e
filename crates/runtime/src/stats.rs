//! Percentiles of measured distributions, in constant memory: a run of any length (a ten-minute
//! soak at 1 kHz, a day in the lab) keeps the same few hundred kilobytes of histogram.

use hdrhistogram::Histogram;
use serde::Serialize;

/// Percentiles of a measured distribution.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct Percentiles {
    /// Median.
    pub p50: f64,
    /// 99th percentile.
    pub p99: f64,
    /// 99.9th percentile.
    pub p99_9: f64,
    /// 99.99th percentile.
    pub p99_99: f64,
    /// Largest (exact).
    pub max: f64,
    /// When the largest was measured, s on the scenario clock (if known).
    pub worst_at_s: Option<f64>,
}

impl Percentiles {
    /// Percentiles of `v` (sorted in place; nearest rank); NaN for an empty slice.
    pub fn of(v: &mut [f64]) -> Self {
        if v.is_empty() {
            return Self {
                p50: f64::NAN,
                p99: f64::NAN,
                p99_9: f64::NAN,
                p99_99: f64::NAN,
                max: f64::NAN,
                worst_at_s: None,
            };
        }
        v.sort_by(f64::total_cmp);
        let at = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
        Self {
            p50: at(0.5),
            p99: at(0.99),
            p99_9: at(0.999),
            p99_99: at(0.9999),
            max: v[v.len() - 1],
            worst_at_s: None,
        }
    }
}

/// A distribution measured one value at a time (e.g. µs per control step), kept as a
/// histogram with three significant digits (0.1 % relative error) from 0.001 to 10⁹ units: its
/// memory is fixed when it is made, and adding a value never allocates. The largest value and
/// when it came are kept exactly.
#[derive(Debug, Clone)]
pub struct Distribution {
    histogram: Histogram<u64>,
    max: f64,
    worst_at: Option<f64>,
}

/// Values are stored as integer thousandths of the unit.
const SCALE: f64 = 1000.0;

impl Default for Distribution {
    fn default() -> Self {
        Self::new()
    }
}

impl Distribution {
    /// An empty distribution.
    pub fn new() -> Self {
        Self {
            histogram: Histogram::new_with_bounds(1, 1_000_000_000_000, 3)
                .expect("fixed bounds are valid"),
            max: f64::NEG_INFINITY,
            worst_at: None,
        }
    }

    /// Values added so far.
    pub fn len(&self) -> u64 {
        self.histogram.len()
    }

    /// Whether no value has been added.
    pub fn is_empty(&self) -> bool {
        self.histogram.is_empty()
    }

    /// Add `v` measured at `at` (s on the scenario clock). Values below the range count as its
    /// lowest, above as its highest; NaN is ignored.
    pub fn add(&mut self, v: f64, at: f64) {
        if v.is_nan() {
            return;
        }
        self.histogram
            .saturating_record((v * SCALE).round().clamp(1.0, 1e12) as u64);
        if v > self.max {
            self.max = v;
            self.worst_at = Some(at);
        }
    }

    /// Add every value of `other` (its largest too, with its time).
    pub fn merge(&mut self, other: &Distribution) {
        // Both have the same fixed bounds, so adding cannot fail.
        let _ = self.histogram.add(&other.histogram);
        if other.max > self.max {
            self.max = other.max;
            self.worst_at = other.worst_at;
        }
    }

    /// The percentiles (NaN when empty).
    pub fn percentiles(&self) -> Percentiles {
        if self.is_empty() {
            return Percentiles::of(&mut []);
        }
        let q = |p: f64| self.histogram.value_at_quantile(p) as f64 / SCALE;
        Percentiles {
            p50: q(0.5),
            p99: q(0.99),
            p99_9: q(0.999),
            p99_99: q(0.9999),
            max: self.max,
            worst_at_s: self.worst_at,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_of_a_known_distribution() {
        let mut v: Vec<f64> = (0..=10_000).rev().map(f64::from).collect();
        let mut d = Distribution::new();
        for (k, x) in v.iter().enumerate() {
            d.add(*x, k as f64 * 0.002);
        }
        let p = d.percentiles();
        let exact = Percentiles::of(&mut v);
        assert_eq!(
            (exact.p50, exact.p99, exact.p99_9, exact.p99_99, exact.max),
            (5000.0, 9900.0, 9990.0, 9999.0, 10_000.0)
        );
        // The histogram agrees to its three significant digits.
        for (h, e) in [
            (p.p50, exact.p50),
            (p.p99, exact.p99),
            (p.p99_9, exact.p99_9),
            (p.p99_99, exact.p99_99),
        ] {
            assert!((h - e).abs() <= e * 1e-3, "{h} vs {e}");
        }
        // The largest value (10000) came first, at t = 0, and is exact.
        assert_eq!((p.max, p.worst_at_s), (10_000.0, Some(0.0)));
        assert!(Distribution::new().percentiles().p50.is_nan());
        let mut small = Distribution::new();
        small.add(0.0123, 1.0);
        small.add(f64::NAN, 2.0);
        assert_eq!(small.len(), 1);
        assert!((small.percentiles().p50 - 0.012).abs() < 1e-3);
    }
}
