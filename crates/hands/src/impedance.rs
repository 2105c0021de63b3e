//! Seed 001's target impedance, Δθ = (τ_d − τ_ext) / (J_d s² + B_d s + K_d), discretised by
//! the bilinear (Tustin) transform at the control period: s = (2/T)(1 − z⁻¹)/(1 + z⁻¹). The
//! bilinear map keeps the filter stable for every stable (J, B, K) and every period, and its
//! step response matches the continuous one to O(T²) (tested against the closed form).

use crate::error::HandError;

/// Target impedance of a finger joint.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct ImpedanceParams {
    /// J_d, N·m·s²/rad.
    pub j_d: f64,
    /// B_d, N·m·s/rad.
    pub b_d: f64,
    /// K_d, N·m/rad.
    pub k_d: f64,
}

/// The discretised 1/(J s² + B s + K): torque error in, angle out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impedance {
    b: [f64; 3],
    a: [f64; 2],
    x: [f64; 2],
    y: [f64; 2],
}

impl Impedance {
    /// The filter for `p` at period `dt` s. J, B ≥ 0, K > 0 (a static gain exists), finite.
    pub fn new(p: ImpedanceParams, dt: f64) -> Result<Self, HandError> {
        for (what, v, positive) in [
            ("j_d", p.j_d, false),
            ("b_d", p.b_d, false),
            ("k_d", p.k_d, true),
            ("dt", dt, true),
        ] {
            let ok = v.is_finite() && if positive { v > 0.0 } else { v >= 0.0 };
            if !ok {
                return Err(HandError::Parameter {
                    what,
                    value: v,
                    why: if positive {
                        "must be a positive number"
                    } else {
                        "must be a number ≥ 0"
                    },
                });
            }
        }
        let c = 2.0 / dt;
        let (jc, bc) = (p.j_d * c * c, p.b_d * c);
        let a0 = jc + bc + p.k_d;
        Ok(Self {
            b: [1.0 / a0, 2.0 / a0, 1.0 / a0],
            a: [(2.0 * p.k_d - 2.0 * jc) / a0, (jc - bc + p.k_d) / a0],
            x: [0.0; 2],
            y: [0.0; 2],
        })
    }

    /// One period: the torque error τ_d − τ_ext (N·m) in, Δθ (rad) out.
    pub fn step(&mut self, e: f64) -> f64 {
        let y = self.b[0] * e + self.b[1] * self.x[0] + self.b[2] * self.x[1]
            - self.a[0] * self.y[0]
            - self.a[1] * self.y[1];
        self.x = [e, self.x[0]];
        self.y = [y, self.y[0]];
        y
    }

    /// Forget the past (a new contact).
    pub fn reset(&mut self) {
        self.x = [0.0; 2];
        self.y = [0.0; 2];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Step response of J y'' + B y' + K y = E from rest, in closed form.
    fn continuous(p: ImpedanceParams, e: f64, t: f64) -> f64 {
        let wn = (p.k_d / p.j_d).sqrt();
        let zeta = p.b_d / (2.0 * (p.k_d * p.j_d).sqrt());
        let ss = e / p.k_d;
        if zeta < 1.0 {
            let wd = wn * (1.0 - zeta * zeta).sqrt();
            ss * (1.0
                - (-zeta * wn * t).exp()
                    * ((wd * t).cos() + zeta / (1.0 - zeta * zeta).sqrt() * (wd * t).sin()))
        } else if zeta == 1.0 {
            ss * (1.0 - (1.0 + wn * t) * (-wn * t).exp())
        } else {
            let r = (zeta * zeta - 1.0).sqrt();
            let (s1, s2) = (-wn * (zeta - r), -wn * (zeta + r));
            ss * (1.0 + (s2 * (s1 * t).exp() - s1 * (s2 * t).exp()) / (s1 - s2))
        }
    }

    #[test]
    fn step_response_matches_the_continuous_one() {
        let dt = 1e-3;
        for (zeta, f) in [(0.3, 5.0), (1.0, 20.0), (2.5, 10.0)] {
            let wn: f64 = 2.0 * std::f64::consts::PI * f;
            let k_d = 100.0;
            let j_d = k_d / (wn * wn);
            let p = ImpedanceParams {
                j_d,
                b_d: 2.0 * zeta * (k_d * j_d).sqrt(),
                k_d,
            };
            let mut imp = Impedance::new(p, dt).unwrap();
            let e = 0.05;
            let mut worst: f64 = 0.0;
            for n in 0..2000 {
                let y = imp.step(e);
                // The bilinear transform turns the held step into the average of the input at
                // the two ends of the period: compare with the continuous response half a
                // period later (the O(T) part), the O(T²) remainder is what is bounded.
                let t = n as f64 * dt + 0.5 * dt;
                worst = worst.max((y - continuous(p, e, t)).abs());
            }
            let ss = e / k_d;
            assert!(worst < 0.02 * ss, "zeta {zeta}: worst {worst:e} of {ss:e}");
            assert!((imp.step(e) - ss).abs() < 1e-9 * ss.max(1.0));
        }
    }

    #[test]
    fn bad_parameters_are_named() {
        let e = Impedance::new(
            ImpedanceParams {
                j_d: 1.0,
                b_d: 1.0,
                k_d: 0.0,
            },
            1e-3,
        )
        .unwrap_err();
        assert!(e.to_string().contains("k_d"));
        assert!(
            Impedance::new(
                ImpedanceParams {
                    j_d: f64::NAN,
                    b_d: 1.0,
                    k_d: 1.0
                },
                1e-3
            )
            .is_err()
        );
    }
}
