//! Percentiles of measured distributions.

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
    /// Largest.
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
            max: v[v.len() - 1],
            worst_at_s: None,
        }
    }

    /// Percentiles of `v`, with the time stamp `at(k)` of the largest, `v[k]`.
    pub fn with_worst(v: &[f64], at: impl Fn(usize) -> f64) -> Self {
        let worst = (0..v.len()).max_by(|a, b| v[*a].total_cmp(&v[*b])).map(at);
        let mut sorted = v.to_vec();
        Self {
            worst_at_s: worst,
            ..Self::of(&mut sorted)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_of_a_known_distribution() {
        let mut v: Vec<f64> = (0..=1000).rev().map(f64::from).collect();
        let p = Percentiles::with_worst(&v, |k| k as f64 * 0.002);
        assert_eq!(
            (p.p50, p.p99, p.p99_9, p.max),
            (500.0, 990.0, 999.0, 1000.0)
        );
        // The largest value (1000) came first, at t = 0.
        assert_eq!(p.worst_at_s, Some(0.0));
        assert!(Percentiles::of(&mut v[..0]).p50.is_nan());
    }
}
