//! The scenario clock: integer nanoseconds, read as `f64` seconds.
//!
//! Every time stamp in Gauntlet (glove samples, control ticks, commands) lies on the
//! nanosecond grid, so a stamp written to a recording as integer nanoseconds (MCAP log
//! times, ROS `builtin_interfaces/Time`) reads back as the very same `f64`. That is what lets
//! a replay reproduce a run's commands bit for bit.

/// Seconds for `ns` nanoseconds (exact round trip with [`nanos`] below 2^51 ns, 26 days).
#[inline]
pub fn seconds(ns: u64) -> f64 {
    ns as f64 / 1e9
}

/// Nanoseconds nearest to `t` seconds (negative and non-finite times saturate: NaN → 0).
#[inline]
pub fn nanos(t: f64) -> u64 {
    (t * 1e9).round() as u64
}

/// `t` moved to the nearest nanosecond: the time a recording gives back for it.
#[inline]
pub fn on_clock(t: f64) -> f64 {
    seconds(nanos(t))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn nanoseconds_round_trip(ns in 0u64..(1 << 51)) {
            prop_assert_eq!(nanos(seconds(ns)), ns);
        }

        #[test]
        fn a_time_on_the_clock_survives_a_recording(t in 0.0f64..1e6) {
            let c = on_clock(t);
            prop_assert_eq!(seconds(nanos(c)).to_bits(), c.to_bits());
            prop_assert!((c - t).abs() <= 0.5e-9 + t * 1e-15);
        }
    }
}
