//! A simulated data glove and the hand wearing it.

use gauntlet_core::{ALL_JOINTS, DriverError, GLOVE_CHANNELS, GloveSample, GloveSource, Hand};
use gauntlet_signal::{ChannelRange, constraint_of};
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use rand_distr::StandardNormal;

/// Finger angles of one simulated hand, following their targets with a first-order lag
/// (human finger motion has a time constant of the order of 0.1 s).
#[derive(Debug, Clone)]
pub struct SimHand {
    angles: [f64; GLOVE_CHANNELS],
    targets: [f64; GLOVE_CHANNELS],
    tau_s: f64,
}

impl SimHand {
    /// A relaxed, straight hand.
    pub fn new(tau_s: f64) -> Self {
        Self {
            angles: [0.0; GLOVE_CHANNELS],
            targets: [0.0; GLOVE_CHANNELS],
            tau_s,
        }
    }

    /// Aim channel `i` at normalised flexion `n` (−1 straight … +1 fully bent, seed 000 Eq. 1).
    pub fn aim(&mut self, i: usize, n: f64) {
        let k = constraint_of(ALL_JOINTS[i % 4]);
        self.targets[i] = k.min_rad + (n.clamp(-1.0, 1.0) + 1.0) / 2.0 * (k.max_rad - k.min_rad);
    }

    /// Normalised flexion the hand is at now on channel `i` (the operator's proprioception).
    pub fn felt(&self, i: usize) -> f64 {
        let k = constraint_of(ALL_JOINTS[i % 4]);
        2.0 * (self.angles[i] - k.min_rad) / (k.max_rad - k.min_rad) - 1.0
    }

    /// Move the fingers for `dt` seconds.
    pub fn advance(&mut self, dt: f64) {
        let a = 1.0 - (-dt / self.tau_s).exp();
        for (x, t) in self.angles.iter_mut().zip(&self.targets) {
            *x += (t - *x) * a;
        }
    }

    /// Joint angles, rad.
    pub fn angles(&self) -> &[f64; GLOVE_CHANNELS] {
        &self.angles
    }
}

/// A simulated flex-sensor glove: raw counts of a 10-bit converter at `rate_hz`, with
/// Gaussian noise and a slow linear drift per channel.
#[derive(Debug, Clone)]
pub struct SimGlove {
    hand: Hand,
    period_s: f64,
    next_index: u64,
    ranges: [ChannelRange; GLOVE_CHANNELS],
    drift_per_s: [f64; GLOVE_CHANNELS],
    noise_sd: f64,
    rng: SmallRng,
    angles: [f64; GLOVE_CHANNELS],
    vanish_at: Option<f64>,
}

impl SimGlove {
    /// A glove whose channel `i` reads `ranges[i].raw_min` at the lower end of the joint's
    /// constraint and `raw_max` at the upper end; `noise_counts` is the noise standard
    /// deviation and `drift_counts_per_min` the largest drift rate.
    pub fn new(
        hand: Hand,
        rate_hz: f64,
        ranges: [ChannelRange; GLOVE_CHANNELS],
        noise_counts: f64,
        drift_counts_per_min: f64,
        seed: u64,
    ) -> Self {
        let mut rng = SmallRng::seed_from_u64(seed);
        let drift_per_s =
            std::array::from_fn(|_| rng.random_range(-1.0..=1.0) * drift_counts_per_min / 60.0);
        Self {
            hand,
            period_s: 1.0 / rate_hz,
            next_index: 0,
            ranges,
            drift_per_s,
            noise_sd: noise_counts.max(0.0),
            rng,
            angles: [0.0; GLOVE_CHANNELS],
            vanish_at: None,
        }
    }

    /// Wear the glove on `hand`: it now measures these finger angles.
    pub fn sense(&mut self, hand: &SimHand) {
        self.angles = *hand.angles();
    }

    /// From `t` on the glove is gone (cable pulled): `poll` fails.
    pub fn vanish_at(&mut self, t: f64) {
        self.vanish_at = Some(t);
    }
}

impl GloveSource for SimGlove {
    fn hand(&self) -> Hand {
        self.hand
    }

    fn poll(&mut self, now: f64) -> Result<Option<GloveSample>, DriverError> {
        if self.vanish_at.is_some_and(|t| now >= t) {
            return Err(DriverError::Disconnected {
                device: format!("{} glove", self.hand),
                reason: "no data".into(),
            });
        }
        // Sample k is taken at k·period; a caller that fell behind gets the newest one.
        let due = ((now + 1e-9) / self.period_s).floor();
        if due.is_nan() || due < self.next_index as f64 {
            return Ok(None);
        }
        let k = due as u64;
        self.next_index = k + 1;
        // Stamped on the nanosecond clock, and never later than the moment it is read
        // (rounding of k·period).
        let t = gauntlet_core::clock::on_clock(k as f64 * self.period_s).min(now);
        let mut raw = [0.0; GLOVE_CHANNELS];
        for (i, r) in raw.iter_mut().enumerate() {
            let k = constraint_of(ALL_JOINTS[i % 4]);
            let unit = (self.angles[i] - k.min_rad) / (k.max_rad - k.min_rad);
            let c = self.ranges[i];
            let x = c.raw_min
                + unit * (c.raw_max - c.raw_min)
                + self.drift_per_s[i] * t
                + self.noise_sd * self.rng.sample::<f64, _>(StandardNormal);
            *r = x.round().clamp(0.0, 1023.0);
        }
        Ok(Some(GloveSample::new(self.hand, t, raw)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_at_its_rate_and_reads_the_hand() {
        let ranges = [ChannelRange {
            raw_min: 100.0,
            raw_max: 900.0,
        }; GLOVE_CHANNELS];
        let mut g = SimGlove::new(Hand::Right, 90.0, ranges, 0.0, 0.0, 1);
        let mut hand = SimHand::new(0.05);
        hand.aim(6, 1.0);
        for _ in 0..100 {
            hand.advance(0.01);
        }
        g.sense(&hand);
        let mut n = 0;
        let mut last = None;
        for k in 0..500 {
            if let Some(s) = g.poll(k as f64 * 0.002).expect("present") {
                n += 1;
                last = Some(s);
            }
        }
        assert_eq!(n, 90);
        let s = last.expect("sampled");
        assert_eq!(s.raw[6], 900.0);
        assert_eq!(s.raw[5], 100.0);
        g.vanish_at(1.0);
        assert!(g.poll(1.0).is_err());
    }
}
