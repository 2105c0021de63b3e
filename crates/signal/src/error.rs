/// Errors from filter design, calibration and normalisation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SignalError {
    /// Filter order outside 1..=32.
    #[error("filter order {order} is out of range (1..=32)")]
    BadOrder {
        /// The order asked for.
        order: usize,
    },
    /// Sample rate not finite and positive.
    #[error("sample rate {rate_hz} Hz must be finite and positive")]
    BadRate {
        /// The rate asked for.
        rate_hz: f64,
    },
    /// Cut-off not strictly between 0 and the Nyquist frequency.
    #[error("cut-off {cutoff_hz} Hz must lie strictly between 0 and Nyquist ({nyquist_hz} Hz)")]
    BadCutoff {
        /// The cut-off asked for.
        cutoff_hz: f64,
        /// Half the sample rate.
        nyquist_hz: f64,
    },
    /// A calibration range that is not usable.
    #[error("calibration {place}: min {min} must be finite and below max {max}")]
    BadRange {
        /// Where in the calibration (hand and channel).
        place: String,
        /// Raw minimum.
        min: f64,
        /// Raw maximum.
        max: f64,
    },
    /// A calibration file that does not parse.
    #[error("calibration {source_name}: {message}")]
    BadFile {
        /// The file or text the calibration came from.
        source_name: String,
        /// The parser's message, with line and column.
        message: String,
    },
}
