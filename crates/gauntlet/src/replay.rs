//! Replay of recordings: the recorded scenario rebuilt from the recording's own texts, fed the
//! recorded operator inputs, every command compared with the recorded one bit for bit.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result, bail};
use gauntlet_core::clock::seconds;
use gauntlet_core::{GLOVE_CHANNELS, GloveSample, NullTap};
use gauntlet_mapping::{Fuzzy, JointVelocityController, Piecewise};
use gauntlet_record::{Contents, Damage, FORMAT_VERSION, JointStateMsg, topic};
use serde::Serialize;

use crate::config::{ControllerKind, Loaded};
use crate::scenarios::glove_fuzzy_ur3e::assemble;
use crate::scenarios::{ARM_HAND, DUAL_ARM, DUAL_HAND, GLOVE_FUZZY_UR3E};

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
            .map_or(GLOVE_FUZZY_UR3E, String::as_str))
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

    /// Rebuild seed 000's recorded scenario, refusing a recording of another format version.
    pub fn scenario(&self) -> Result<(Loaded, ControllerKind, u64)> {
        self.check_format()?;
        let get = |k: &str| self.get(k);
        let loaded = Loaded::from_texts(
            get("scenario_toml")?,
            get("fll")?,
            get("urdf")?,
            get("calibration")?,
            &format!("{} (recorded scenario)", self.origin),
        )?;
        let kind = match get("controller")? {
            "fuzzy" => ControllerKind::Fuzzy,
            "piecewise" => ControllerKind::Piecewise,
            other => bail!("{}: unknown controller `{other}`", self.origin),
        };
        Ok((loaded, kind, self.seed()?))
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

enum Event {
    Sample(GloveSample),
    Command(u64, Vec<f64>),
}

/// Re-drive the recorded scenario from its recorded operator inputs and compare its commands
/// with the recorded ones, bit for bit.
pub fn replay(rec: &Recording) -> Result<ReplayReport> {
    match rec.kind()? {
        GLOVE_FUZZY_UR3E => replay_gloves(rec),
        DUAL_ARM | DUAL_HAND => crate::scenarios::dual_arm::replay(rec),
        ARM_HAND => crate::scenarios::arm_hand::replay(rec),
        other => bail!(
            "{}: recorded by scenario `{other}`, which this Gauntlet cannot replay",
            rec.origin
        ),
    }
}

/// Seed 000: the recorded glove samples through the rebuilt pipeline, guard and supervisor.
fn replay_gloves(rec: &Recording) -> Result<ReplayReport> {
    let (loaded, kind, seed) = rec.scenario()?;
    let mut events = Vec::new();
    let mut bad = None;
    gauntlet_record::walk(&rec.bytes, |m| {
        if bad.is_some() {
            return;
        }
        let raw = m.channel.topic.ends_with("/raw");
        let hand = topic::glove_hand(&m.channel.topic);
        if !(raw || m.channel.topic == "/arm/command") {
            return;
        }
        match JointStateMsg::decode(m.data) {
            Ok(j) => match hand {
                Some(hand) if raw => {
                    let mut v = [f64::NAN; GLOVE_CHANNELS];
                    v.iter_mut().zip(&j.position).for_each(|(a, b)| *a = *b);
                    events.push(Event::Sample(GloveSample::new(hand, seconds(j.stamp), v)));
                }
                _ => events.push(Event::Command(j.stamp, j.velocity)),
            },
            Err(e) => {
                bad = Some(format!(
                    "{} message at {} ns: {e}",
                    m.channel.topic, m.log_time
                ))
            }
        }
    })?;
    if let Some(e) = bad {
        bail!("{}: {e}", rec.origin);
    }
    let mut report = ReplayReport::new(rec)?;
    let halt = rec.halt_started_s();
    match kind {
        ControllerKind::Fuzzy => {
            let c = Fuzzy::from_fll(&loaded.fll.0, &loaded.fll.1)?;
            drive(&loaded, c, seed, &events, halt, &mut report)?;
        }
        ControllerKind::Piecewise => drive(&loaded, Piecewise, seed, &events, halt, &mut report)?,
    }
    Ok(report)
}

fn drive<C: JointVelocityController>(
    loaded: &Loaded,
    controller: C,
    seed: u64,
    events: &[Event],
    halt_started_s: Option<f64>,
    report: &mut ReplayReport,
) -> Result<()> {
    let mut a = assemble(loaded, controller, seed)?;
    let halt = halt_started_s.unwrap_or(f64::INFINITY);
    for e in events {
        match e {
            Event::Sample(s) => {
                // A sample the pipeline refuses changes nothing, as in the run.
                let _ = a.pipeline.on_sample(s, &mut NullTap);
                report.samples += 1;
            }
            Event::Command(ns, recorded) => {
                let t = seconds(*ns);
                if t >= halt {
                    a.joints
                        .brake(t, &mut a.guard, &mut NullTap)
                        .with_context(|| format!("replayed braking at t = {t} s"))?;
                } else {
                    let command = a.pipeline.command(t, &mut NullTap);
                    a.send(command, &mut NullTap)
                        .with_context(|| format!("replayed command at t = {t} s"))?;
                }
                let replayed = a.joints.arm().inner().last_command();
                report.compare("/arm/command", t, recorded, replayed.as_slice());
            }
        }
    }
    Ok(())
}
