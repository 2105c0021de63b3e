//! The operator-side pipeline of seed 000: samples → Butterworth → normalisation (Eq. 1–2)
//! → Table 1 → controller → a velocity request for the supervisor. Every stage's output goes
//! to a [`Tap`].

use gauntlet_core::{
    GLOVE_CHANNELS, GloveSample, Hand, JointVelocityCommand, Stage, Tap, channel_name,
};
use gauntlet_mapping::{ARM_JOINTS, GestureMap, Gripper, IntentMapper, JointVelocityController};
use gauntlet_signal::{Butterworth, Calibration, LowPass};
use nalgebra::SVector;

/// A sample the pipeline refused; the robot keeps acting on the previous sample until the
/// watchdog stops it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SampleError {
    /// A channel (or the timestamp) held NaN or an infinity.
    #[error("{hand} glove sample at t = {t} s: {what} is {value}; sample dropped")]
    NonFinite {
        /// Which glove.
        hand: Hand,
        /// Sample time.
        t: f64,
        /// The channel name or "timestamp".
        what: String,
        /// The value.
        value: f64,
    },
    /// A sample older than the one before it.
    #[error(
        "{hand} glove sample at t = {t} s is older than the previous one ({previous} s); sample dropped"
    )]
    OutOfOrder {
        /// Which glove.
        hand: Hand,
        /// Sample time.
        t: f64,
        /// Previous sample time.
        previous: f64,
    },
}

#[derive(Debug, Clone)]
struct HandState {
    filter: LowPass,
    /// Time of the last accepted sample; −∞ until the first (the filter is primed then).
    t: f64,
    filtered: [f64; GLOVE_CHANNELS],
    normalised: [f64; GLOVE_CHANNELS],
}

/// The operator-side pipeline for two gloves and one 6-joint arm.
#[derive(Debug)]
pub struct Pipeline<C> {
    hands: [HandState; 2],
    calibration: Calibration,
    gestures: GestureMap,
    mapper: IntentMapper<C>,
    request: SVector<f64, ARM_JOINTS>,
    request_t: f64,
    fresh: bool,
    gripper: Gripper,
}

impl<C: JointVelocityController> Pipeline<C> {
    /// A pipeline filtering with `design`, normalising with `calibration`, mapping with `mapper`.
    pub fn new(design: &Butterworth, calibration: Calibration, mapper: IntentMapper<C>) -> Self {
        let hand = HandState {
            filter: LowPass::new(design, GLOVE_CHANNELS),
            t: f64::NEG_INFINITY,
            filtered: [0.0; GLOVE_CHANNELS],
            normalised: [0.0; GLOVE_CHANNELS],
        };
        Self {
            hands: [hand.clone(), hand],
            calibration,
            gestures: GestureMap::default(),
            mapper,
            request: SVector::zeros(),
            request_t: f64::NEG_INFINITY,
            fresh: false,
            gripper: Gripper::Open,
        }
    }

    /// Feed one glove sample. Non-finite or out-of-order samples are refused before they
    /// touch any filter state.
    pub fn on_sample(
        &mut self,
        sample: &GloveSample,
        tap: &mut impl Tap,
    ) -> Result<(), SampleError> {
        let bad = if !sample.t.is_finite() {
            Some(("timestamp".to_owned(), sample.t))
        } else {
            sample
                .first_non_finite()
                .map(|i| (channel_name(i), sample.raw[i]))
        };
        if let Some((what, value)) = bad {
            return Err(SampleError::NonFinite {
                hand: sample.hand,
                t: sample.t,
                what,
                value,
            });
        }
        let k = sample.hand as usize;
        let h = &mut self.hands[k];
        if sample.t <= h.t {
            return Err(SampleError::OutOfOrder {
                hand: sample.hand,
                t: sample.t,
                previous: h.t,
            });
        }
        if h.t == f64::NEG_INFINITY {
            // Start the filter at steady state on the first sample: no start-up transient
            // that would read as a finger bending.
            h.filter.prime(&sample.raw);
        }
        h.filter.step(&sample.raw, &mut h.filtered);
        self.calibration
            .hand(sample.hand)
            .normalise(&h.filtered, &mut h.normalised);
        h.t = sample.t;
        tap.record(Stage::GloveRaw(sample.hand), sample.t, &sample.raw);
        tap.record(Stage::GloveFiltered(sample.hand), sample.t, &h.filtered);
        tap.record(Stage::Normalised(sample.hand), sample.t, &h.normalised);
        self.fresh = true;
        Ok(())
    }

    /// The velocity request at `now`, stamped with the time of the samples it was computed
    /// from, for the supervisor's watchdog. The gestures are mapped and the controller
    /// evaluated at most once per call, and only when a sample arrived since the last one —
    /// however many gloves delivered in between.
    pub fn command(&mut self, now: f64, tap: &mut impl Tap) -> JointVelocityCommand<ARM_JOINTS> {
        if self.fresh && self.hands.iter().all(|h| h.t > f64::NEG_INFINITY) {
            let intent = self
                .gestures
                .read(&self.hands[0].normalised, &self.hands[1].normalised);
            self.request = self.mapper.velocities(&intent);
            self.gripper = intent.gripper;
            // The request is as old as the older of the two gloves' newest samples.
            self.request_t = self.hands[0].t.min(self.hands[1].t);
            self.fresh = false;
            tap.record(Stage::ControllerOutput, now, self.request.as_slice());
        }
        JointVelocityCommand {
            t: now,
            input_t: self.request_t,
            velocity: self.request,
        }
    }

    /// Time of the newer of the two gloves' newest samples.
    pub fn newest_sample_t(&self) -> f64 {
        self.hands[0].t.max(self.hands[1].t)
    }

    /// The gripper command.
    pub fn gripper(&self) -> Gripper {
        self.gripper
    }

    /// Normalised values of one hand.
    pub fn normalised(&self, hand: Hand) -> &[f64; GLOVE_CHANNELS] {
        &self.hands[hand as usize].normalised
    }
}
