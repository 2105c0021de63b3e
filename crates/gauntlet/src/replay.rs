//! Replay and inspection of recordings.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result, bail};
use gauntlet_core::clock::seconds;
use gauntlet_core::{ArmDriver, GLOVE_CHANNELS, GloveSample, NullTap};
use gauntlet_mapping::{Fuzzy, JointVelocityController, Piecewise};
use gauntlet_record::{Contents, Damage, FORMAT_VERSION, JointStateMsg, topic};
use serde::Serialize;

use crate::config::{ControllerKind, Loaded};
use crate::scenario::assemble;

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

    /// Rebuild the recorded scenario, refusing a recording of another format version.
    pub fn scenario(&self) -> Result<(Loaded, ControllerKind, u64)> {
        let m = self.gauntlet_metadata()?;
        let get = |k: &str| {
            m.get(k)
                .map(String::as_str)
                .with_context(|| format!("{}: the `gauntlet` metadata has no `{k}`", self.origin))
        };
        let format: u32 = get("format")?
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
        let seed = get("seed")?
            .parse()
            .with_context(|| format!("{}: `seed` is not a number", self.origin))?;
        Ok((loaded, kind, seed))
    }
}

/// The first command that did not reproduce.
#[derive(Debug, Clone, Serialize)]
pub struct Mismatch {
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
    /// Glove samples fed to the pipeline.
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
    /// Every command reproduced, and there was at least one.
    pub fn reproduced(&self) -> bool {
        self.commands > 0 && self.identical == self.commands
    }
}

enum Event {
    Sample(GloveSample),
    Command(u64, Vec<f64>),
}

/// Re-drive the recorded pipeline from the recorded glove samples and compare its commands
/// with the recorded ones, bit for bit.
pub fn replay(rec: &Recording) -> Result<ReplayReport> {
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
    let m = rec.gauntlet_metadata()?;
    let recorded_by = m.get("version").cloned().unwrap_or_default();
    let mut report = ReplayReport {
        recorded_by,
        samples: 0,
        commands: 0,
        identical: 0,
        first_mismatch: None,
        damage: rec.contents.damage.as_ref().map(Damage::to_string),
    };
    match kind {
        ControllerKind::Fuzzy => {
            let c = Fuzzy::from_fll(&loaded.fll.0, &loaded.fll.1)?;
            drive(&loaded, c, seed, &events, &mut report)?;
        }
        ControllerKind::Piecewise => drive(&loaded, Piecewise, seed, &events, &mut report)?,
    }
    Ok(report)
}

fn drive<C: JointVelocityController>(
    loaded: &Loaded,
    controller: C,
    seed: u64,
    events: &[Event],
    report: &mut ReplayReport,
) -> Result<()> {
    let mut a = assemble(loaded, controller, seed)?;
    for e in events {
        match e {
            Event::Sample(s) => {
                // A sample the pipeline refuses changes nothing, as in the run.
                let _ = a.pipeline.on_sample(s, &mut NullTap);
                report.samples += 1;
            }
            Event::Command(ns, recorded) => {
                let t = seconds(*ns);
                let command = a.pipeline.command(t, &mut NullTap);
                a.arm
                    .command(&command)
                    .with_context(|| format!("replayed command at t = {t} s"))?;
                let replayed = a.arm.inner().last_command().as_slice().to_vec();
                report.commands += 1;
                let same = recorded.len() == replayed.len()
                    && recorded
                        .iter()
                        .zip(&replayed)
                        .all(|(x, y)| x.to_bits() == y.to_bits());
                if same {
                    report.identical += 1;
                } else if report.first_mismatch.is_none() {
                    report.first_mismatch = Some(Mismatch {
                        t,
                        recorded: recorded.clone(),
                        replayed,
                    });
                }
            }
        }
    }
    Ok(())
}

/// One channel's figures.
#[derive(Debug, Clone, Serialize)]
pub struct ChannelStats {
    /// Topic.
    pub topic: String,
    /// Schema name.
    pub schema: String,
    /// Messages.
    pub messages: u64,
    /// First and last log time, s.
    pub span_s: (f64, f64),
    /// Mean rate, Hz.
    pub rate_hz: f64,
    /// Longest interval between two messages, s, and when it began.
    pub largest_gap_s: (f64, f64),
}

/// What `gauntlet inspect` prints.
#[derive(Debug, Clone, Serialize)]
pub struct Inspection {
    /// The file.
    pub file: String,
    /// Size, bytes.
    pub bytes: u64,
    /// Whether the file ended properly.
    pub complete: bool,
    /// Where reading stopped, if early.
    pub damage: Option<String>,
    /// The recording's metadata (long texts shortened to their first line and size).
    pub metadata: BTreeMap<String, String>,
    /// Per channel.
    pub channels: Vec<ChannelStats>,
    /// Largest measured joint speed, deg/s, from `/joint_states`.
    pub peak_joint_speed_deg_s: Vec<f64>,
    /// Commands the supervisor altered, from `/arm/supervisor`.
    pub supervised_commands_altered: u64,
    /// The run's own summary, if it finished.
    pub summary: Option<serde_json::Value>,
}

/// Summarise a recording: channels, rates, gaps and the run's figures.
pub fn inspect(rec: &Recording) -> Result<Inspection> {
    #[derive(Default)]
    struct Acc {
        n: u64,
        first: u64,
        last: u64,
        gap: (u64, u64),
    }
    let mut acc: BTreeMap<String, Acc> = BTreeMap::new();
    let mut peak: Vec<f64> = Vec::new();
    let mut altered = 0;
    gauntlet_record::walk(&rec.bytes, |m| {
        let a = acc.entry(m.channel.topic.clone()).or_default();
        if a.n == 0 {
            a.first = m.log_time;
        } else if m.log_time.saturating_sub(a.last) > a.gap.0 {
            a.gap = (m.log_time - a.last, a.last);
        }
        a.last = m.log_time;
        a.n += 1;
        if m.channel.topic == topic::JOINT_STATES
            && let Ok(j) = JointStateMsg::decode(m.data)
        {
            peak.resize(peak.len().max(j.velocity.len()), 0.0);
            for (p, v) in peak.iter_mut().zip(&j.velocity) {
                *p = p.max(v.abs().to_degrees());
            }
        }
        if m.channel.topic == "/arm/supervisor"
            && let Ok(d) = gauntlet_record::DecisionMsg::decode(m.data)
            && d.flags.iter().any(|f| *f != 0)
        {
            altered += 1;
        }
    })?;
    let c = &rec.contents;
    let channels = c
        .channels
        .values()
        .map(|ch| {
            let a = acc.remove(&ch.topic).unwrap_or_default();
            let span = seconds(a.last) - seconds(a.first);
            ChannelStats {
                topic: ch.topic.clone(),
                schema: ch.schema.clone(),
                messages: a.n,
                span_s: (seconds(a.first), seconds(a.last)),
                rate_hz: if a.n > 1 && span > 0.0 {
                    (a.n - 1) as f64 / span
                } else {
                    0.0
                },
                largest_gap_s: (seconds(a.gap.0), seconds(a.gap.1)),
            }
        })
        .collect();
    let metadata = c
        .metadata
        .get("gauntlet")
        .map(|m| {
            m.iter()
                .map(|(k, v)| {
                    let shown = if v.contains('\n') {
                        format!(
                            "{} … ({} lines, {} bytes)",
                            v.lines().next().unwrap_or(""),
                            v.lines().count(),
                            v.len()
                        )
                    } else {
                        v.clone()
                    };
                    (k.clone(), shown)
                })
                .collect()
        })
        .unwrap_or_default();
    let summary = c
        .metadata
        .get("summary")
        .and_then(|m| m.get("json"))
        .and_then(|j| serde_json::from_str(j).ok());
    Ok(Inspection {
        file: rec.origin.clone(),
        bytes: c.bytes,
        complete: c.complete,
        damage: c.damage.as_ref().map(Damage::to_string),
        metadata,
        channels,
        peak_joint_speed_deg_s: peak,
        supervised_commands_altered: altered,
        summary,
    })
}
