//! Errors of the hands crate.

/// What went wrong, with the value and where it came from.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum HandError {
    /// A data file (model, mapping, preshapes) that does not parse or holds a bad value.
    #[error("{origin}: {message}")]
    Config {
        /// The file (or "embedded: NAME").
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
    /// A value that is not a finite number where one is needed.
    #[error("{what}[{index}] = {value} is not finite")]
    NonFinite {
        /// Which input.
        what: &'static str,
        /// Which element.
        index: usize,
        /// The value.
        value: f64,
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

pub(crate) fn config(origin: &str, message: impl Into<String>) -> HandError {
    HandError::Config {
        origin: origin.to_owned(),
        message: message.into(),
    }
}

/// The first non-finite element of `values`, as an error naming `what`.
pub(crate) fn check_finite(what: &'static str, values: &[f64]) -> Result<(), HandError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(HandError::NonFinite {
            what,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// The text of the shipped file `name` in `table`, or an error listing what is shipped.
pub(crate) fn shipped<'a>(
    table: &[(&str, &'a str)],
    name: &str,
    what: &str,
) -> Result<&'a str, HandError> {
    match table.iter().find(|(n, _)| *n == name) {
        Some((_, text)) => Ok(text),
        None => {
            let names: Vec<&str> = table.iter().map(|(n, _)| *n).collect();
            Err(config(
                name,
                format!("no such {what} (shipped: {})", names.join(", ")),
            ))
        }
    }
}
