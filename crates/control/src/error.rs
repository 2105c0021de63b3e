//! Errors of the control crate.

/// What went wrong, with the value and where it came from.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ControlError {
    /// A parameter file that does not parse or holds a bad value.
    #[error("{origin}: {message}")]
    Config {
        /// The file (or "embedded").
        origin: String,
        /// What is wrong, naming the key.
        message: String,
    },
    /// A controller parameter out of range.
    #[error("{what} = {value} {why}")]
    Parameter {
        /// The parameter.
        what: &'static str,
        /// Its value.
        value: f64,
        /// The rule it breaks.
        why: &'static str,
    },
    /// The fuzzy rule base could not be loaded or compiled.
    #[error("rule base: {0}")]
    Fuzzy(#[from] gauntlet_fuzzy::FuzzyError),
    /// Slices of different lengths where one per joint is needed.
    #[error("{what}: {got} values for {joints} joints")]
    Joints {
        /// Which slice.
        what: &'static str,
        /// Joints.
        joints: usize,
        /// Values given.
        got: usize,
    },
}
