//! What goes wrong running, replaying or reporting a scenario, as a caller can tell it apart.

/// An error of a scenario kind: its input's fault, or the machine's. Either carries the whole
/// chain of what went wrong, naming the value and where it came from (the scenario's file and
/// key, the recording, the device, the driver handed in).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// An input cannot be used: a scenario file or a file it names (malformed, an unknown key,
    /// a value out of range), a recording (not Gauntlet's, another format, damaged where it
    /// matters), an option the kind does not take, a fault on a device it does not have, a
    /// driver that is not at the home pose. Nothing was run, or the robot was held.
    #[error("{0:#}")]
    Input(anyhow::Error),
    /// Gauntlet or the machine failed: the runtime (a step that failed, a device thread), the
    /// recorder, an output that could not be written.
    #[error("{0:#}")]
    Internal(anyhow::Error),
}

impl From<anyhow::Error> for ScenarioError {
    /// The machine's when the chain holds the runtime's, the recorder's or an output's error;
    /// else the input's.
    fn from(e: anyhow::Error) -> Self {
        let internal = e.chain().any(|c| {
            c.is::<gauntlet_runtime::files::Internal>()
                || c.is::<gauntlet_runtime::RuntimeError>()
                || c.is::<gauntlet_record::RecordError>()
        });
        if internal {
            Self::Internal(e)
        } else {
            Self::Input(e)
        }
    }
}

impl From<gauntlet_runtime::replay::RecordingError> for ScenarioError {
    fn from(e: gauntlet_runtime::replay::RecordingError) -> Self {
        Self::Input(e.into())
    }
}

/// What the registry's calls return.
pub type Result<T, E = ScenarioError> = std::result::Result<T, E>;
