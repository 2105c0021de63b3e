//! Errors of the mining crate.

/// What went wrong, naming the value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MiningError {
    /// Data whose length is not a whole number of rows.
    #[error("{values} values do not make rows of {width}")]
    Shape {
        /// Values given.
        values: usize,
        /// Row width.
        width: usize,
    },
    /// Too few rows for what was asked.
    #[error("{rows} rows: {why}")]
    TooFew {
        /// Rows given.
        rows: usize,
        /// What needs more.
        why: String,
    },
    /// A NaN or infinite value.
    #[error("row {row}, column {column}: {value} is not a finite number")]
    NotFinite {
        /// Row (0-based).
        row: usize,
        /// Column (0-based).
        column: usize,
        /// The value.
        value: f64,
    },
    /// A parameter out of range.
    #[error("{what} = {value}: {why}")]
    Parameter {
        /// Which.
        what: &'static str,
        /// Its value.
        value: f64,
        /// Why not.
        why: &'static str,
    },
    /// A row of a table that cannot be used.
    #[error("row {row}: {why}")]
    Row {
        /// Row (1-based, after the header).
        row: usize,
        /// What is wrong.
        why: String,
    },
    /// The rule base does not have the (e, de) → du shape tuning needs.
    #[error("rule base: {0}")]
    RuleBase(String),
}

/// Check that `data` is whole rows of finite numbers; returns the row count.
pub(crate) fn rows(data: &[f64], width: usize) -> Result<usize, MiningError> {
    if width == 0 || !data.len().is_multiple_of(width) {
        return Err(MiningError::Shape {
            values: data.len(),
            width,
        });
    }
    if let Some(i) = data.iter().position(|v| !v.is_finite()) {
        return Err(MiningError::NotFinite {
            row: i / width,
            column: i % width,
            value: data[i],
        });
    }
    Ok(data.len() / width)
}
