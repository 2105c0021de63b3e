//! Text inputs and outputs of every command, with the errors that tell an input's fault
//! (a file too large or unreadable: bad input) from the machine's (an output that cannot be
//! written: [`Internal`]).

use std::path::Path;

/// Largest text input Gauntlet reads (a scenario, calibration, rule base or URDF), bytes: the
/// shipped ones are a few kB; a larger file is refused before it is read into memory.
pub const MAX_TEXT_BYTES: u64 = 16 << 20;

/// A text input that cannot be read, naming the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// It cannot be read (missing, not text, no permission).
    #[error("reading {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// It is larger than [`MAX_TEXT_BYTES`].
    #[error("{path}: {bytes} bytes; Gauntlet reads text inputs of at most {MAX_TEXT_BYTES} bytes")]
    TooLarge {
        /// The file.
        path: String,
        /// Its size.
        bytes: u64,
    },
}

/// An error of Gauntlet's own outputs or of the machine, not of the input (the command-line's
/// exit status 5): attach it as context or return it.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Internal(pub String);

/// Read a text input, refusing one over [`MAX_TEXT_BYTES`].
pub fn read_text(path: &Path) -> Result<String, ReadError> {
    let io = |source| ReadError::Io {
        path: path.display().to_string(),
        source,
    };
    let bytes = std::fs::metadata(path).map_err(io)?.len();
    if bytes > MAX_TEXT_BYTES {
        return Err(ReadError::TooLarge {
            path: path.display().to_string(),
            bytes,
        });
    }
    std::fs::read_to_string(path).map_err(io)
}

/// Write `bytes` to `path`; a failure is [`Internal`] (the output, not the input, failed).
pub fn write_file(path: &Path, bytes: impl AsRef<[u8]>) -> Result<(), Internal> {
    std::fs::write(path, bytes).map_err(|e| Internal(format!("writing {}: {e}", path.display())))
}
