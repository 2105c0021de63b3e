//! What goes wrong building a scene.

/// What went wrong building a scene.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PhysicsError {
    /// A bad value, named.
    #[error("{what} = {value} {why}")]
    Parameter {
        /// Which value.
        what: String,
        /// The value.
        value: f64,
        /// The rule it breaks.
        why: &'static str,
    },
    /// Slices of the wrong length.
    #[error("{what}: {got} values where {expected} are needed")]
    Length {
        /// Which slice.
        what: &'static str,
        /// Needed.
        expected: usize,
        /// Given.
        got: usize,
    },
}
