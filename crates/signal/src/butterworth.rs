//! Butterworth low-pass design as second-order sections.
//!
//! The design follows `scipy.signal.butter(order, cutoff, fs=rate, output='sos')` step for
//! step — analog prototype, pre-warped bilinear transform, and `zpk2sos` with "nearest"
//! pairing — so the sections agree with scipy's to rounding (checked by
//! `tests/scipy_fixtures.rs` against fixtures from `tools/gen_signal_fixtures.py`).

use std::f64::consts::PI;

use nalgebra::Complex;

use crate::SignalError;

type C64 = Complex<f64>;

/// One biquad: `H(z) = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// Numerator `[b0, b1, b2]`.
    pub b: [f64; 3],
    /// Denominator `[a1, a2]` (`a0` is 1).
    pub a: [f64; 2],
}

impl Section {
    /// Gain at DC, `H(1)`.
    pub fn dc_gain(&self) -> f64 {
        (self.b[0] + self.b[1] + self.b[2]) / (1.0 + self.a[0] + self.a[1])
    }
}

/// A validated Butterworth low-pass design.
#[derive(Debug, Clone, PartialEq)]
pub struct Butterworth {
    order: usize,
    cutoff_hz: f64,
    rate_hz: f64,
    sections: Vec<Section>,
}

impl Butterworth {
    /// Design an `order`-th order low-pass with cut-off `cutoff_hz` for samples at `rate_hz`.
    pub fn lowpass(order: usize, cutoff_hz: f64, rate_hz: f64) -> Result<Self, SignalError> {
        if !(1..=32).contains(&order) {
            return Err(SignalError::BadOrder { order });
        }
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(SignalError::BadRate { rate_hz });
        }
        let nyquist_hz = rate_hz / 2.0;
        if !(cutoff_hz.is_finite() && cutoff_hz > 0.0 && cutoff_hz < nyquist_hz) {
            return Err(SignalError::BadCutoff {
                cutoff_hz,
                nyquist_hz,
            });
        }
        Ok(Self {
            order,
            cutoff_hz,
            rate_hz,
            sections: design(order, cutoff_hz / nyquist_hz),
        })
    }

    /// The filter order.
    pub fn order(&self) -> usize {
        self.order
    }

    /// The cut-off frequency, Hz.
    pub fn cutoff_hz(&self) -> f64 {
        self.cutoff_hz
    }

    /// The sample rate the design is for, Hz.
    pub fn rate_hz(&self) -> f64 {
        self.rate_hz
    }

    /// The second-order sections, first to last (the last has the poles nearest the unit
    /// circle; the overall gain sits in the first, as in scipy).
    pub fn sections(&self) -> &[Section] {
        &self.sections
    }

    /// Group delay at DC in seconds: how far the filtered glove signal lags the raw one for
    /// slow motions. Reported so the latency budget counts it.
    pub fn dc_group_delay_s(&self) -> f64 {
        // τ(0) of b(z)/a(z) is Σ k·c_k / Σ c_k for numerator minus the same for denominator.
        let moment = |c: [f64; 3]| (c[1] + 2.0 * c[2]) / (c[0] + c[1] + c[2]);
        let samples: f64 = self
            .sections
            .iter()
            .map(|s| moment(s.b) - moment([1.0, s.a[0], s.a[1]]))
            .sum();
        samples / self.rate_hz
    }
}

/// scipy's `butter(order, wn, output='sos')` with `wn` normalised to Nyquist.
fn design(order: usize, wn: f64) -> Vec<Section> {
    // buttap: poles -exp(iπm/(2N)), m = -N+1, -N+3, …, N-1; no zeros; gain 1.
    let n = order as f64;
    // Pre-warp with scipy's internal fs = 2: ω₀ = 2·fs·tan(π·wn/fs).
    let fs2 = 4.0;
    let warped = fs2 * (PI * wn / 2.0).tan();
    let analog: Vec<C64> = (0..order)
        .map(|i| {
            let m = -(n - 1.0) + 2.0 * i as f64;
            -C64::from_polar(1.0, PI * m / (2.0 * n)) * warped
        })
        .collect();
    // bilinear_zpk: z = (fs2 + s) / (fs2 - s); all N zeros move from ∞ to -1.
    let mut gain = warped.powi(order as i32);
    let mut denom = C64::new(1.0, 0.0);
    for s in &analog {
        denom *= C64::new(fs2, 0.0) - s;
    }
    gain *= (C64::new(1.0, 0.0) / denom).re;
    let mut poles: Vec<C64> = analog
        .iter()
        .map(|s| (C64::new(fs2, 0.0) + s) / (C64::new(fs2, 0.0) - s))
        .collect();
    // zpk2sos("nearest") pads an odd order with a pole and a zero at the origin.
    let mut zeros_at_minus_one = order;
    let mut zeros_at_origin = 0;
    if order % 2 == 1 {
        poles.push(C64::new(0.0, 0.0));
        zeros_at_origin = 1;
    }
    // Keep one pole of each conjugate pair (positive imaginary part) plus the reals.
    let mut remaining: Vec<C64> = poles
        .into_iter()
        .filter(|p| p.im >= 0.0)
        .map(|p| {
            if p.im.abs() < 1e-300 {
                C64::new(p.re, 0.0)
            } else {
                p
            }
        })
        .collect();
    let n_sections = order.div_ceil(2);
    let mut sections = vec![
        Section {
            b: [0.0; 3],
            a: [0.0; 2],
        };
        n_sections
    ];
    let worst = |ps: &[C64]| -> usize {
        let mut best = 0;
        for (i, p) in ps.iter().enumerate() {
            if (1.0 - p.norm()).abs() < (1.0 - ps[best].norm()).abs() {
                best = i;
            }
        }
        best
    };
    let is_real = |p: &C64| p.im == 0.0;
    for si in (0..n_sections).rev() {
        let p1 = remaining.remove(worst(&remaining));
        let a = if is_real(&p1) {
            // Pair with the worst remaining real pole (for Butterworth: the padded origin).
            let reals: Vec<usize> = (0..remaining.len())
                .filter(|&i| is_real(&remaining[i]))
                .collect();
            let real_values: Vec<C64> = reals.iter().map(|&i| remaining[i]).collect();
            let p2 = remaining.remove(reals[worst(&real_values)]);
            [-(p1.re + p2.re), p1.re * p2.re]
        } else {
            [-2.0 * p1.re, p1.re * p1.re + p1.im * p1.im]
        };
        // Zeros: the nearest to p1 of those left, then the nearest real one again.
        let mut take_zero = |p: C64| -> f64 {
            let d_minus_one = (p + C64::new(1.0, 0.0)).norm();
            let d_origin = p.norm();
            if zeros_at_origin > 0 && (zeros_at_minus_one == 0 || d_origin < d_minus_one) {
                zeros_at_origin -= 1;
                0.0
            } else {
                zeros_at_minus_one -= 1;
                -1.0
            }
        };
        let z1 = take_zero(p1);
        let z2 = take_zero(p1);
        sections[si] = Section {
            b: [1.0, -(z1 + z2), z1 * z2],
            a,
        };
    }
    for c in &mut sections[0].b {
        *c *= gain;
    }
    sections
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_dc_gain_for_every_order() {
        for order in 1..=12 {
            let d = Butterworth::lowpass(order, 5.0, 90.0).expect("valid design");
            let g: f64 = d.sections().iter().map(Section::dc_gain).product();
            assert!((g - 1.0).abs() < 1e-9, "order {order}: DC gain {g}");
        }
    }

    #[test]
    fn rejects_bad_parameters_naming_them() {
        let e = Butterworth::lowpass(2, 45.0, 90.0).unwrap_err();
        assert!(e.to_string().contains("45"), "{e}");
        assert!(matches!(
            Butterworth::lowpass(2, f64::NAN, 90.0),
            Err(SignalError::BadCutoff { .. })
        ));
        assert!(matches!(
            Butterworth::lowpass(0, 5.0, 90.0),
            Err(SignalError::BadOrder { order: 0 })
        ));
        assert!(matches!(
            Butterworth::lowpass(2, 5.0, -1.0),
            Err(SignalError::BadRate { .. })
        ));
    }

    #[test]
    fn group_delay_of_first_order_matches_closed_form() {
        // One real pole p, zero at -1: τ = ½ + p/(1-p) samples… checked numerically instead:
        let d = Butterworth::lowpass(1, 5.0, 90.0).expect("valid");
        let s = d.sections()[0];
        let p = -s.a[0];
        let expected = (0.5 + p / (1.0 - p)) / 90.0;
        assert!((d.dc_group_delay_s() - expected).abs() < 1e-12);
    }
}
