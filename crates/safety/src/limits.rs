//! Joint limits and the discrete braking bound.

use nalgebra::SVector;

/// Errors that stop a supervisor from being built (docs/design.md invariant 5).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SafetyError {
    /// A limit that is missing, non-finite or inverted.
    #[error("joint {joint}: {what} limit {value} is not usable ({why})")]
    BadLimit {
        /// Joint index, 1-based.
        joint: usize,
        /// Which limit.
        what: &'static str,
        /// The value given.
        value: f64,
        /// Why it is refused.
        why: &'static str,
    },
    /// A period that is not finite and positive.
    #[error("{what} {value} s must be finite and positive")]
    BadPeriod {
        /// Which period.
        what: &'static str,
        /// The value given.
        value: f64,
    },
}

/// Limits of an `N`-joint arm, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmLimits<const N: usize> {
    /// Lowest joint positions, rad (−∞ allowed for continuous joints).
    pub position_min: SVector<f64, N>,
    /// Highest joint positions, rad.
    pub position_max: SVector<f64, N>,
    /// Largest joint speeds, rad/s.
    pub velocity_max: SVector<f64, N>,
    /// Largest joint accelerations, rad/s².
    pub acceleration_max: SVector<f64, N>,
}

impl<const N: usize> ArmLimits<N> {
    /// Validated limits: position_min < position_max, velocities and accelerations finite and
    /// positive.
    pub fn new(
        position_min: SVector<f64, N>,
        position_max: SVector<f64, N>,
        velocity_max: SVector<f64, N>,
        acceleration_max: SVector<f64, N>,
    ) -> Result<Self, SafetyError> {
        for j in 0..N {
            let bad = |what, value, why| SafetyError::BadLimit {
                joint: j + 1,
                what,
                value,
                why,
            };
            if position_min[j].is_nan()
                || position_max[j].is_nan()
                || position_min[j] >= position_max[j]
            {
                return Err(bad("position", position_min[j], "min must be below max"));
            }
            if !(velocity_max[j].is_finite() && velocity_max[j] > 0.0) {
                return Err(bad(
                    "velocity",
                    velocity_max[j],
                    "must be finite and positive",
                ));
            }
            if !(acceleration_max[j].is_finite() && acceleration_max[j] > 0.0) {
                return Err(bad(
                    "acceleration",
                    acceleration_max[j],
                    "must be finite and positive",
                ));
            }
        }
        Ok(Self {
            position_min,
            position_max,
            velocity_max,
            acceleration_max,
        })
    }
}

/// The largest speed toward a limit `distance` away from which the arm can still stop in
/// time, braking at `accel` in steps of `dt`, counting the distance covered in the current
/// step.
///
/// The stopping distance of speed v is S(v) = Σₖ (v − k·a·dt)·dt over k = 0..⌊v/(a·dt)⌋; this
/// returns the largest v with S(v) ≤ distance. Because S telescopes — S(v − a·dt) =
/// S(v) − v·dt — a speed allowed now leaves the next step's bound reachable within the
/// acceleration limit, so the position and acceleration limits never conflict.
pub fn braking_speed(distance: f64, accel: f64, dt: f64) -> f64 {
    if distance.is_nan() || distance <= 0.0 {
        return 0.0;
    }
    if distance.is_infinite() {
        return f64::INFINITY;
    }
    let step = accel * dt;
    let continuous = accel * (-dt / 2.0 + (dt * dt / 4.0 + 2.0 * distance / accel).sqrt());
    let n0 = (continuous / step).floor().max(0.0);
    for n in [n0, n0 - 1.0, n0 + 1.0, n0 - 2.0, n0 + 2.0] {
        if n < 0.0 {
            continue;
        }
        let v = (distance + step * dt * n * (n + 1.0) / 2.0) / ((n + 1.0) * dt);
        if v >= n * step && v < (n + 1.0) * step {
            return v;
        }
    }
    (continuous - step).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stopping_distance(v: f64, a: f64, dt: f64) -> f64 {
        let mut s = 0.0;
        let mut u = v;
        while u > 0.0 {
            s += u * dt;
            u -= a * dt;
        }
        s
    }

    #[test]
    fn braking_speed_is_the_largest_that_stops_in_time() {
        for &(d, a, dt) in &[
            (0.001, 5.0, 0.002),
            (1.0, 5.0, 0.002),
            (0.3, 50.0, 0.01),
            (1e-7, 1.0, 0.002),
        ] {
            let v = braking_speed(d, a, dt);
            assert!(
                stopping_distance(v, a, dt) <= d * (1.0 + 1e-12) + 1e-15,
                "d {d}: v {v}"
            );
            assert!(
                stopping_distance(v * 1.001 + 1e-9, a, dt) > d,
                "d {d}: v {v} is not the largest"
            );
        }
        assert_eq!(braking_speed(-1.0, 1.0, 0.01), 0.0);
        assert_eq!(braking_speed(f64::INFINITY, 1.0, 0.01), f64::INFINITY);
    }

    #[test]
    fn limits_refuse_nonsense() {
        let v = |x: f64| SVector::<f64, 1>::from([x]);
        assert!(ArmLimits::new(v(-1.0), v(1.0), v(1.0), v(1.0)).is_ok());
        assert!(ArmLimits::new(v(1.0), v(-1.0), v(1.0), v(1.0)).is_err());
        assert!(ArmLimits::new(v(-1.0), v(1.0), v(f64::INFINITY), v(1.0)).is_err());
        assert!(ArmLimits::new(v(-1.0), v(1.0), v(1.0), v(0.0)).is_err());
        assert!(ArmLimits::new(v(f64::NAN), v(1.0), v(1.0), v(1.0)).is_err());
    }
}
