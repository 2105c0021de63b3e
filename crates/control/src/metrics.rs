//! The step-response metrics of seed 003's comparison table, on a sampled response y(t) to a
//! reference r(t) that ends at r_f, starting from y(0) = r₀ (the seed's "open to closed
//! grasp").
//!
//! - SSE: mean |r_f − y| over the last `tail_s` of the record (the seed's lim |r − y|);
//! - overshoot: 100·(y_max − r_f)/(r_f − r₀), 0 when y never passes r_f (the seed's
//!   100·(y_max − r_final)/r_final with r₀ = 0);
//! - rise time: from the first time y passes r₀ + 10 % of the move to the first time it passes
//!   90 % (NaN if it never does);
//! - settling time: from the start of the reference's move until y enters the ±2 % band
//!   around r_f (2 % of the move) for good (NaN if it is outside at the end);
//! - IAE: ∫|r − y| dt over the whole record (rectangle rule at the sample times).

/// Metrics of one response.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct StepMetrics {
    /// Steady-state error (rad).
    pub sse: f64,
    /// Overshoot (%).
    pub overshoot_pct: f64,
    /// Rise time 10–90 % (s).
    pub rise_s: f64,
    /// Settling time ±2 % (s).
    pub settling_s: f64,
    /// Integral of the absolute error (rad·s).
    pub iae: f64,
}

/// How the metrics are taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    /// Sample period (s).
    pub dt: f64,
    /// When the reference starts to move (s).
    pub move_start_s: f64,
    /// Length of the window at the end over which SSE is averaged (s).
    pub tail_s: f64,
}

impl Metrics {
    /// The metrics of `y` tracking `r` (same length, sampled every `dt` from t = 0).
    pub fn of(&self, r: &[f64], y: &[f64]) -> StepMetrics {
        let n = r.len().min(y.len());
        if n == 0 {
            return StepMetrics {
                sse: f64::NAN,
                overshoot_pct: f64::NAN,
                rise_s: f64::NAN,
                settling_s: f64::NAN,
                iae: f64::NAN,
            };
        }
        let (r0, rf) = (y[0], r[n - 1]);
        let span = rf - r0;
        let dir = if span < 0.0 { -1.0 } else { 1.0 };
        let t = |i: usize| i as f64 * self.dt;
        let tail = ((self.tail_s / self.dt).round() as usize).clamp(1, n);
        let sse = y[n - tail..n].iter().map(|v| (rf - v).abs()).sum::<f64>() / tail as f64;
        let peak = y[..n]
            .iter()
            .map(|v| dir * (v - rf))
            .fold(f64::NEG_INFINITY, f64::max);
        let overshoot_pct = if span == 0.0 {
            f64::NAN
        } else {
            100.0 * peak.max(0.0) / span.abs()
        };
        let first_past = |frac: f64| {
            let level = r0 + frac * span;
            (0..n).find(|&i| dir * (y[i] - level) >= 0.0)
        };
        let rise_s = match (first_past(0.1), first_past(0.9)) {
            (Some(a), Some(b)) => t(b) - t(a),
            _ => f64::NAN,
        };
        let band = 0.02 * span.abs();
        let settling_s = match (0..n).rev().find(|&i| (y[i] - rf).abs() > band) {
            None => 0.0,
            Some(i) if i + 1 >= n => f64::NAN,
            Some(i) => (t(i + 1) - self.move_start_s).max(0.0),
        };
        let iae = r[..n]
            .iter()
            .zip(&y[..n])
            .map(|(a, b)| (a - b).abs())
            .sum::<f64>()
            * self.dt;
        StepMetrics {
            sse,
            overshoot_pct,
            rise_s,
            settling_s,
            iae,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 1e-5;
    const M: Metrics = Metrics {
        dt: DT,
        move_start_s: 0.0,
        tail_s: 0.01,
    };

    fn sampled(f: impl Fn(f64) -> f64, seconds: f64) -> Vec<f64> {
        (0..(seconds / DT) as usize)
            .map(|i| f(i as f64 * DT))
            .collect()
    }

    #[test]
    fn first_order_response_has_the_textbook_figures() {
        // y = 1 − e^(−t/τ): rise τ·ln 9, settling τ·ln 50, no overshoot, IAE τ.
        let tau = 0.05;
        let r = sampled(|_| 1.0, 1.0);
        let y = sampled(|t| 1.0 - (-t / tau).exp(), 1.0);
        let m = M.of(&r, &y);
        assert!((m.rise_s - tau * 9f64.ln()).abs() < 2.0 * DT, "{m:?}");
        assert!((m.settling_s - tau * 50f64.ln()).abs() < 2.0 * DT, "{m:?}");
        assert_eq!(m.overshoot_pct, 0.0);
        assert!((m.iae - tau).abs() < 1e-4, "{m:?}");
        assert!(m.sse < 1e-8);
    }

    #[test]
    fn second_order_overshoot_and_a_steady_offset() {
        // Underdamped: overshoot exp(−ζπ/√(1−ζ²)).
        let (zeta, wn) = (0.3_f64, 40.0_f64);
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let phi = (1.0 - zeta * zeta).sqrt().atan2(zeta);
        let y = sampled(
            |t| {
                2.0 * (1.0
                    - (-zeta * wn * t).exp() * (wd * t + phi).sin() / (1.0 - zeta * zeta).sqrt())
            },
            2.0,
        );
        let r = sampled(|_| 2.0, 2.0);
        let m = M.of(&r, &y);
        let want = 100.0 * (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).sqrt()).exp();
        assert!(
            (m.overshoot_pct - want).abs() < 0.01,
            "{} vs {want}",
            m.overshoot_pct
        );
        // A response that stops 0.1 short: SSE 0.1, and it never settles within 2 %.
        let y = sampled(|t| 0.9 * (1.0 - (-t / 0.01).exp()), 0.5);
        let r = sampled(|_| 1.0, 0.5);
        let m = M.of(&r, &y);
        assert!((m.sse - 0.1).abs() < 1e-9, "{m:?}");
        assert!(m.settling_s.is_nan());
        // A closing move downwards is measured the same way.
        let y = sampled(|t| -(1.0 - (-t / 0.05).exp()), 1.0);
        let r = sampled(|_| -1.0, 1.0);
        assert!((M.of(&r, &y).rise_s - 0.05 * 9f64.ln()).abs() < 2.0 * DT);
    }

    #[test]
    fn settling_counts_from_the_start_of_the_move() {
        let start = 0.1;
        let m = Metrics {
            move_start_s: start,
            ..M
        };
        let r = sampled(|t| if t < start { 0.0 } else { 1.0 }, 1.0);
        let y = sampled(
            |t| {
                if t < start {
                    0.0
                } else {
                    1.0 - (-(t - start) / 0.05).exp()
                }
            },
            1.0,
        );
        let got = m.of(&r, &y);
        assert!(
            (got.settling_s - 0.05 * 50f64.ln()).abs() < 3.0 * DT,
            "{got:?}"
        );
        assert!(M.of(&[], &[]).sse.is_nan());
    }
}
