//! Recordings read back, and what a replay found: each scenario kind replays its own recordings
//! (its folder's `replay.rs`: the recorded scenario rebuilt from the recording's own texts, fed
//! the recorded operator inputs, every command compared with the recorded one bit for bit).

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result, bail};
use gauntlet_record::{Contents, Damage, FORMAT_VERSION};
use serde::Serialize;

/// The kind of a recording made before recordings named their kind (seed 000's scenario was
/// then the only one).
pub const KIND_OF_UNNAMED: &str = "glove-fuzzy-ur3e";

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
    pub fn open(path: &Path) -> Result<Self> {
        let origin = path.display().to_string();
        let bytes = std::fs::read(path).with_context(|| format!("reading {origin}"))?;
        Self::from_bytes(bytes, origin)
    }

    /// A recording already in memory; `origin` names it in messages.
    pub fn from_bytes(bytes: Vec<u8>, origin: String) -> Result<Self> {
        let contents = gauntlet_record::walk(&bytes, |_| {}).with_context(|| origin.clone())?;
        Ok(Self {
            bytes,
            contents,
            origin,
        })
    }

    /// The `gauntlet` metadata record, or an error saying the file is not a Gauntlet recording.
    pub fn gauntlet_metadata(&self) -> Result<&BTreeMap<String, String>> {
        let Some(m) = self.contents.metadata.get("gauntlet") else {
            bail!(
                "{}: not a Gauntlet recording (no `gauntlet` metadata record{})",
                self.origin,
                self.contents
                    .damage
                    .as_ref()
                    .map(|d| format!("; the file is damaged {d}"))
                    .unwrap_or_default()
            );
        };
        Ok(m)
    }

    /// A key of the `gauntlet` metadata, or an error naming it.
    pub fn get(&self, key: &str) -> Result<&str> {
        self.gauntlet_metadata()?
            .get(key)
            .map(String::as_str)
            .with_context(|| format!("{}: the `gauntlet` metadata has no `{key}`", self.origin))
    }

    /// When the recorded run began to brake its arms to rest (it was stopped early), from its
    /// summary: the replay brakes from there too.
    pub fn halt_started_s(&self) -> Option<f64> {
        let json = self.contents.metadata.get("summary")?.get("json")?;
        let v: serde_json::Value = serde_json::from_str(json).ok()?;
        v.get("halt_started_s")?.as_f64()
    }

    /// Which scenario made the recording (recordings from before there was more than one say
    /// nothing: seed 000's).
    pub fn kind(&self) -> Result<&str> {
        let m = self.gauntlet_metadata()?;
        Ok(m.get("scenario_kind")
            .map_or(KIND_OF_UNNAMED, String::as_str))
    }

    /// Refuse a recording of another format version, naming both.
    pub fn check_format(&self) -> Result<()> {
        let m = self.gauntlet_metadata()?;
        let format: u32 = self
            .get("format")?
            .parse()
            .with_context(|| format!("{}: `format` is not a number", self.origin))?;
        if format != FORMAT_VERSION {
            bail!(
                "{}: recorded by Gauntlet {} in recording format {format}; this Gauntlet ({}) replays format {FORMAT_VERSION} only",
                self.origin,
                m.get("version").map_or("?", String::as_str),
                env!("CARGO_PKG_VERSION")
            );
        }
        Ok(())
    }

    /// The recorded seed.
    pub fn seed(&self) -> Result<u64> {
        self.get("seed")?
            .parse()
            .with_context(|| format!("{}: `seed` is not a number", self.origin))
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
    /// An empty report for `rec`.
    pub fn new(rec: &Recording) -> Result<Self> {
        Ok(Self {
            recorded_by: rec.get("version").unwrap_or("?").to_owned(),
            scenario: rec.kind()?.to_owned(),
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
