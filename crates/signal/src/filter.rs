//! Streaming multi-channel filtering with a [`Butterworth`] design.

use crate::{Butterworth, Section};

/// A low-pass filter over `channels` independent signals, transposed direct form II per
/// section (the same arithmetic as `scipy.signal.sosfilt`).
///
/// State is allocated once by [`LowPass::new`]; [`LowPass::step`] allocates nothing.
#[derive(Debug, Clone)]
pub struct LowPass {
    sections: Vec<Section>,
    channels: usize,
    /// `state[channel * sections + section]` = the two delay registers.
    state: Vec<[f64; 2]>,
}

impl LowPass {
    /// A filter for `channels` signals, all starting from zero state (as `sosfilt`).
    pub fn new(design: &Butterworth, channels: usize) -> Self {
        let sections = design.sections().to_vec();
        Self {
            state: vec![[0.0; 2]; channels * sections.len()],
            sections,
            channels,
        }
    }

    /// Number of channels.
    pub fn channels(&self) -> usize {
        self.channels
    }

    /// Zero every channel's state.
    pub fn reset(&mut self) {
        self.state.fill([0.0; 2]);
    }

    /// Set each channel's state to the steady state for a constant input `x[channel]`, so a
    /// stream that starts at a non-zero value has no start-up transient (scipy's
    /// `sosfilt_zi(sos) * x0`).
    pub fn prime(&mut self, x: &[f64]) {
        let n = self.sections.len();
        for (ch, &x0) in x.iter().enumerate().take(self.channels) {
            let mut input = x0;
            for (si, s) in self.sections.iter().enumerate() {
                let output = input * s.dc_gain();
                let z1 = s.b[2] * input - s.a[1] * output;
                let z0 = output - s.b[0] * input;
                self.state[ch * n + si] = [z0, z1];
                input = output;
            }
        }
    }

    /// Filter one sample of every channel: `y[ch]` from `x[ch]`. Extra entries are ignored.
    pub fn step(&mut self, x: &[f64], y: &mut [f64]) {
        let n = self.sections.len();
        for (ch, (xi, yi)) in x.iter().zip(y.iter_mut()).enumerate().take(self.channels) {
            let mut v = *xi;
            for (s, z) in self
                .sections
                .iter()
                .zip(&mut self.state[ch * n..(ch + 1) * n])
            {
                let out = s.b[0] * v + z[0];
                z[0] = s.b[1] * v - s.a[0] * out + z[1];
                z[1] = s.b[2] * v - s.a[1] * out;
                v = out;
            }
            *yi = v;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primed_filter_holds_a_constant() {
        let d = Butterworth::lowpass(5, 5.0, 90.0).expect("valid");
        let mut f = LowPass::new(&d, 2);
        f.prime(&[3.0, -7.5]);
        let mut y = [0.0; 2];
        for _ in 0..50 {
            f.step(&[3.0, -7.5], &mut y);
            assert!(
                (y[0] - 3.0).abs() < 1e-9 && (y[1] + 7.5).abs() < 1e-9,
                "{y:?}"
            );
        }
    }

    #[test]
    fn attenuates_above_cutoff() {
        let d = Butterworth::lowpass(2, 5.0, 90.0).expect("valid");
        let mut f = LowPass::new(&d, 1);
        let mut peak: f64 = 0.0;
        let mut y = [0.0];
        for k in 0..900 {
            let x = (2.0 * std::f64::consts::PI * 30.0 * k as f64 / 90.0).sin();
            f.step(&[x], &mut y);
            if k > 400 {
                peak = peak.max(y[0].abs());
            }
        }
        // |H| of a 2nd-order Butterworth at 30 Hz with a 5 Hz cut-off (bilinear) is < 0.02.
        assert!(peak < 0.02, "peak {peak}");
    }

    #[test]
    fn reset_forgets() {
        let d = Butterworth::lowpass(3, 5.0, 90.0).expect("valid");
        let mut f = LowPass::new(&d, 1);
        let mut y = [0.0];
        f.step(&[10.0], &mut y);
        f.reset();
        f.step(&[0.0], &mut y);
        assert_eq!(y[0], 0.0);
    }
}
