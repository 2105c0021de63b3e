/// Errors from loading or evaluating a fuzzy engine.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FuzzyError {
    /// The FLL text is malformed or refers to something that does not exist.
    #[error("{source_name}:{line}:{column}: {message}")]
    Parse {
        /// File (or other source) name.
        source_name: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong, naming the offending text.
        message: String,
    },
    /// The engine is structurally unusable (checked when it is loaded).
    #[error("engine `{engine}`: {message}")]
    Invalid {
        /// Engine name.
        engine: String,
        /// What is wrong.
        message: String,
    },
    /// `process` was given the wrong number of inputs or outputs.
    #[error("expected {expected} {what}, got {got}")]
    Arity {
        /// "inputs" or "outputs".
        what: &'static str,
        /// How many the engine has.
        expected: usize,
        /// How many were given.
        got: usize,
    },
    /// The exact defuzzifier cannot handle this engine.
    #[error("exact centroid needs {needs}; output `{output}` has {has}")]
    NotExact {
        /// Output variable.
        output: String,
        /// What the exact method requires.
        needs: &'static str,
        /// What the engine has.
        has: String,
    },
}
