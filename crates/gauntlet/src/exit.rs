//! Exit statuses that scripts can rely on, the same for every command.

/// How a `gauntlet` command ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exit {
    /// It did what it was asked: the task succeeded, the check passed, the file was written.
    Success,
    /// It ran, and the answer is no: the task failed, the replay differs, the run stopped on a
    /// fault (a device that vanished, a robot that stopped).
    Failed,
    /// The command line is wrong (clap's own status: unknown option, missing value).
    // clap ends the process with it itself; listed so that the codes are all in one place.
    #[allow(dead_code)]
    Usage,
    /// It worked on part of its input only: the recording is damaged or cut short, and what
    /// was before the damage checked out.
    Partial,
    /// An input cannot be used: a file, a scenario, a calibration, a rule base, a URDF, a CSV
    /// row or an option value that is malformed or out of range (the message names it).
    BadInput,
    /// Gauntlet or the machine failed: an output that cannot be written, a full disk, a
    /// recorder that stopped, a bug.
    Internal,
    /// Stopped by Ctrl-C (SIGINT) or SIGTERM; the robot was brought to rest, the recording
    /// closed and the summary printed first.
    Interrupted,
}

impl Exit {
    /// Every status, in the order of their codes.
    #[cfg(test)]
    pub const ALL: [Exit; 7] = [
        Exit::Success,
        Exit::Failed,
        Exit::Usage,
        Exit::Partial,
        Exit::BadInput,
        Exit::Internal,
        Exit::Interrupted,
    ];

    /// The process exit code.
    pub fn code(self) -> i32 {
        match self {
            Exit::Success => 0,
            Exit::Failed => 1,
            Exit::Usage => 2,
            Exit::Partial => 3,
            Exit::BadInput => 4,
            Exit::Internal => 5,
            Exit::Interrupted => 130,
        }
    }

    /// End the process with this status.
    pub fn exit(self) -> ! {
        std::process::exit(self.code())
    }
}

pub use gauntlet_runtime::files::{Internal, write_file};

/// The status an error ends a command with: [`Exit::Internal`] if the machine or Gauntlet
/// failed (an [`Internal`] context, the runtime or the recorder), else [`Exit::BadInput`] —
/// every other error of a command is about what it was given.
pub fn status_of(e: &anyhow::Error) -> Exit {
    use gauntlet_scenarios::ScenarioError;
    // `downcast_ref` sees context layers (`.context(Internal(..))`), `chain` the sources; a
    // scenario's error says itself whose fault it was.
    let internal = e.downcast_ref::<Internal>().is_some()
        || e.downcast_ref::<gauntlet_runtime::RuntimeError>().is_some()
        || e.chain().any(|c| {
            c.is::<Internal>()
                || c.is::<gauntlet_runtime::RuntimeError>()
                || c.is::<gauntlet_record::RecordError>()
                || matches!(
                    c.downcast_ref::<ScenarioError>(),
                    Some(ScenarioError::Internal(_))
                )
        });
    if internal {
        Exit::Internal
    } else {
        Exit::BadInput
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use anyhow::Context;

    #[test]
    fn codes_are_distinct_and_errors_are_classified_by_their_cause() {
        let codes: std::collections::BTreeSet<i32> = Exit::ALL.iter().map(|e| e.code()).collect();
        assert_eq!(codes.len(), Exit::ALL.len());
        let input = anyhow::anyhow!("`loop.rate_hz` = 0").context("x.toml");
        assert_eq!(status_of(&input), Exit::BadInput);
        let output: anyhow::Result<()> = Err(std::io::Error::other("disk full"))
            .context(Internal("writing r.html".into()))
            .context("report");
        assert_eq!(status_of(&output.unwrap_err()), Exit::Internal);
        let e = anyhow::Error::new(
            write_file(std::path::Path::new("/nonexistent-dir/x.html"), "x").unwrap_err(),
        );
        assert_eq!(status_of(&e), Exit::Internal);
        assert!(e.to_string().contains("/nonexistent-dir/x.html"), "{e}");
    }
}
