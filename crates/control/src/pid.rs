//! The PID baseline of seed 003's comparison: parallel form, derivative on the measurement
//! (no kick when the reference jumps) through a first-order filter, output saturated to the
//! supply with conditional integration as the anti-windup (the integrator stops while the
//! output is saturated in the direction the error pushes).

use crate::ControlError;

/// One joint's controller: a reference and a measurement in, a voltage out.
pub trait JointController {
    /// One control period: the command for reference `r` and measurement `y` (rad).
    fn step(&mut self, r: f64, y: f64) -> f64;
    /// Forget the history.
    fn reset(&mut self);
}

/// PID gains in SI: V/rad, V/(rad·s), V·s/rad.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PidGains {
    /// Proportional.
    pub kp: f64,
    /// Integral.
    pub ki: f64,
    /// Derivative.
    pub kd: f64,
}

/// A discrete PID.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pid {
    gains: PidGains,
    period_s: f64,
    limit: f64,
    /// Derivative filter time constant (s): a tenth of the derivative's own, at least 2 periods.
    filter_s: f64,
    integral: f64,
    last_y: Option<f64>,
    derivative: f64,
}

impl Pid {
    /// A PID run every `period_s`, its output saturated to ±`limit`.
    pub fn new(gains: PidGains, period_s: f64, limit: f64) -> Result<Self, ControlError> {
        for (what, value) in [("kp", gains.kp), ("ki", gains.ki), ("kd", gains.kd)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ControlError::Parameter {
                    what,
                    value,
                    why: "must be a number ≥ 0",
                });
            }
        }
        for (what, value) in [("period_s", period_s), ("limit", limit)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(ControlError::Parameter {
                    what,
                    value,
                    why: "must be a positive number",
                });
            }
        }
        Ok(Self {
            gains,
            period_s,
            limit,
            filter_s: 2.0 * period_s,
            integral: 0.0,
            last_y: None,
            derivative: 0.0,
        })
    }

    /// The gains.
    pub fn gains(&self) -> PidGains {
        self.gains
    }
}

impl JointController for Pid {
    fn step(&mut self, r: f64, y: f64) -> f64 {
        if !(r.is_finite() && y.is_finite()) {
            // Bad input holds still: no command, no integration.
            return 0.0;
        }
        let g = self.gains;
        let e = r - y;
        let dt = self.period_s;
        let raw = match self.last_y {
            Some(prev) => -(y - prev) / dt,
            None => 0.0,
        };
        self.last_y = Some(y);
        let a = dt / (self.filter_s + dt);
        self.derivative += a * (raw - self.derivative);
        let unsat = g.kp * e + self.integral + g.ki * e * dt + g.kd * self.derivative;
        let u = unsat.clamp(-self.limit, self.limit);
        // Integrate unless saturated with the error pushing further into the limit.
        if u == unsat || e.signum() != unsat.signum() {
            self.integral += g.ki * e * dt;
        }
        u
    }

    fn reset(&mut self) {
        self.integral = 0.0;
        self.last_y = None;
        self.derivative = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn proportional_integral_and_derivative_parts() {
        let mut p = Pid::new(
            PidGains {
                kp: 2.0,
                ki: 0.0,
                kd: 0.0,
            },
            1e-3,
            100.0,
        )
        .expect("valid");
        assert_eq!(p.step(1.0, 0.25), 1.5);
        let mut i = Pid::new(
            PidGains {
                kp: 0.0,
                ki: 10.0,
                kd: 0.0,
            },
            1e-3,
            100.0,
        )
        .expect("valid");
        let mut u = 0.0;
        for _ in 0..1000 {
            u = i.step(1.0, 0.0);
        }
        assert!((u - 10.0).abs() < 1e-9, "{u}");
        // The derivative acts on the measurement: a reference jump gives no kick.
        let mut d = Pid::new(
            PidGains {
                kp: 0.0,
                ki: 0.0,
                kd: 1.0,
            },
            1e-3,
            100.0,
        )
        .expect("valid");
        assert_eq!(d.step(0.0, 0.0), 0.0);
        assert_eq!(d.step(5.0, 0.0), 0.0);
        let u = d.step(5.0, 0.001);
        assert!(u < 0.0, "{u}");
    }

    #[test]
    fn saturation_stops_the_integrator_and_bad_input_commands_nothing() {
        let g = PidGains {
            kp: 1.0,
            ki: 100.0,
            kd: 0.0,
        };
        let mut p = Pid::new(g, 1e-3, 1.0).expect("valid");
        for _ in 0..10_000 {
            assert!(p.step(10.0, 0.0).abs() <= 1.0);
        }
        // Without anti-windup the integral would be 10 000 V; it recovers at once.
        let u = p.step(0.0, 0.5);
        assert!(u < 0.0, "wound up: {u}");
        assert_eq!(p.step(f64::NAN, 0.0), 0.0);
        assert_eq!(p.step(0.0, f64::INFINITY), 0.0);
        assert!(Pid::new(g, 0.0, 1.0).is_err());
        assert!(Pid::new(PidGains { kp: -1.0, ..g }, 1e-3, 1.0).is_err());
    }
}
