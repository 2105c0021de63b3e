//! Recordings read back, and what a replay found. A replay is the runtime fed a recording's
//! operator inputs: each scenario kind rebuilds its recorded scenario from the recording's own
//! texts, feeds it the recorded inputs and compares every command with the recorded one, bit
//! for bit, into a [`ReplayReport`].

use std::collections::BTreeMap;
use std::path::Path;

use gauntlet_record::{Contents, Damage, FORMAT_VERSION, NotMcap};
use serde::Serialize;

/// Why a recording cannot be read back, naming the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RecordingError {
    /// The file cannot be read.
    #[error("reading {origin}: {source}")]
    Read {
        /// The file.
        origin: String,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not MCAP.
    #[error("{origin}: {source}")]
    NotMcap {
        /// The file.
        origin: String,
        /// What its first bytes are.
        source: NotMcap,
    },
    /// An MCAP file without Gauntlet's metadata.
    #[error("{origin}: not a Gauntlet recording (no `gauntlet` metadata record{damage})")]
    NotGauntlet {
        /// The file.
        origin: String,
        /// `; the file is damaged …`, if it is.
        damage: String,
    },
    /// The metadata lacks a key.
    #[error("{origin}: the `gauntlet` metadata has no `{key}`")]
    Missing {
        /// The file.
        origin: String,
        /// The key.
        key: String,
    },
    /// A metadata value that should be a number is not.
    #[error("{origin}: `{key}` is not a number")]
    NotANumber {
        /// The file.
        origin: String,
        /// The key.
        key: String,
    },
    /// Recorded in another recording format.
    #[error(
        "{origin}: recorded by Gauntlet {version} in recording format {format}; this Gauntlet ({}) replays format {FORMAT_VERSION} only",
        env!("CARGO_PKG_VERSION")
    )]
    Format {
        /// The file.
        origin: String,
        /// The Gauntlet that recorded it.
        version: String,
        /// Its format.
        format: u32,
    },
}

/// A recording read into memory with its metadata checked.
pub struct Recording {
    /// The file's bytes.
    pub bytes: Vec<u8>,
    /// What a first walk found.
    pub contents: Contents,
    /// The file's name, for messages.
    pub origin: String,
}

impl Recording {
    /// Read `path` (the whole file; recordings are tens of MB at most).
    pub fn open(path: &Path) -> Result<Self, RecordingError> {
        let origin = path.display().to_string();
        match std::fs::read(path) {
            Ok(bytes) => Self::from_bytes(bytes, origin),
            Err(source) => Err(RecordingError::Read { origin, source }),
        }
    }

    /// A recording already in memory; `origin` names it in messages.
    pub fn from_bytes(bytes: Vec<u8>, origin: String) -> Result<Self, RecordingError> {
        match gauntlet_record::walk(&bytes, |_| {}) {
            Ok(contents) => Ok(Self {
                bytes,
                contents,
                origin,
            }),
            Err(source) => Err(RecordingError::NotMcap { origin, source }),
        }
    }

    /// The `gauntlet` metadata record, or an error saying the file is not a Gauntlet recording.
    pub fn gauntlet_metadata(&self) -> Result<&BTreeMap<String, String>, RecordingError> {
        self.contents
            .metadata
            .get("gauntlet")
            .ok_or_else(|| RecordingError::NotGauntlet {
                origin: self.origin.clone(),
                damage: self
                    .contents
                    .damage
                    .as_ref()
                    .map(|d| format!("; the file is damaged {d}"))
                    .unwrap_or_default(),
            })
    }

    /// A key of the `gauntlet` metadata, or an error naming it.
    pub fn get(&self, key: &str) -> Result<&str, RecordingError> {
        self.gauntlet_metadata()?
            .get(key)
            .map(String::as_str)
            .ok_or_else(|| RecordingError::Missing {
                origin: self.origin.clone(),
                key: key.to_owned(),
            })
    }

    fn number<T: std::str::FromStr>(&self, key: &str) -> Result<T, RecordingError> {
        self.get(key)?
            .parse()
            .map_err(|_| RecordingError::NotANumber {
                origin: self.origin.clone(),
                key: key.to_owned(),
            })
    }

    /// When the recorded run began to brake its arms to rest (it was stopped early), from its
    /// summary: the replay brakes from there too.
    pub fn halt_started_s(&self) -> Option<f64> {
        let json = self.contents.metadata.get("summary")?.get("json")?;
        let v: serde_json::Value = serde_json::from_str(json).ok()?;
        v.get("halt_started_s")?.as_f64()
    }

    /// Which scenario kind made the recording, as it says (`None`: a recording from before
    /// recordings named their kind; the scenarios' registry knows which that was).
    pub fn kind(&self) -> Result<Option<&str>, RecordingError> {
        Ok(self
            .gauntlet_metadata()?
            .get("scenario_kind")
            .map(String::as_str))
    }

    /// Refuse a recording of another format version, naming both.
    pub fn check_format(&self) -> Result<(), RecordingError> {
        let format: u32 = self.number("format")?;
        if format != FORMAT_VERSION {
            return Err(RecordingError::Format {
                origin: self.origin.clone(),
                version: self
                    .gauntlet_metadata()?
                    .get("version")
                    .map_or("?", String::as_str)
                    .to_owned(),
                format,
            });
        }
        Ok(())
    }

    /// The recorded seed.
    pub fn seed(&self) -> Result<u64, RecordingError> {
        self.number("seed")
    }
}

/// The first command that did not reproduce.
#[derive(Debug, Clone, Serialize)]
pub struct Mismatch {
    /// The command's topic.
    pub topic: String,
    /// Time of the command, s.
    pub t: f64,
    /// Recorded velocities, rad/s.
    pub recorded: Vec<f64>,
    /// Replayed velocities, rad/s.
    pub replayed: Vec<f64>,
}

/// What a replay found.
#[derive(Debug, Clone, Serialize)]
pub struct ReplayReport {
    /// Gauntlet version that recorded the file.
    pub recorded_by: String,
    /// The recorded scenario.
    pub scenario: String,
    /// Operator samples fed to the pipeline (glove samples, tracker readings).
    pub samples: u64,
    /// Commands compared.
    pub commands: u64,
    /// Commands identical to the last bit.
    pub identical: u64,
    /// The first command that differed.
    pub first_mismatch: Option<Mismatch>,
    /// Where the file stopped being readable (the replay covers what came before).
    pub damage: Option<String>,
}

impl ReplayReport {
    /// An empty report for `rec`, a recording of scenario kind `kind`.
    pub fn new(rec: &Recording, kind: &str) -> Result<Self, RecordingError> {
        Ok(Self {
            recorded_by: rec.get("version").unwrap_or("?").to_owned(),
            scenario: kind.to_owned(),
            samples: 0,
            commands: 0,
            identical: 0,
            first_mismatch: None,
            damage: rec.contents.damage.as_ref().map(Damage::to_string),
        })
    }

    /// Compare a replayed command with the recorded one, to the bit.
    pub fn compare(&mut self, topic: &str, t: f64, recorded: &[f64], replayed: &[f64]) {
        self.commands += 1;
        let same = recorded.len() == replayed.len()
            && recorded
                .iter()
                .zip(replayed)
                .all(|(x, y)| x.to_bits() == y.to_bits());
        if same {
            self.identical += 1;
        } else if self.first_mismatch.is_none() {
            self.first_mismatch = Some(Mismatch {
                topic: topic.to_owned(),
                t,
                recorded: recorded.to_vec(),
                replayed: replayed.to_vec(),
            });
        }
    }

    /// Every command reproduced, and there was at least one.
    pub fn reproduced(&self) -> bool {
        self.commands > 0 && self.identical == self.commands
    }
}
