//! `gauntlet inspect`: what a recording holds, whatever the scenario.

use std::collections::BTreeMap;

use anyhow::Result;
use gauntlet_core::clock::seconds;
use gauntlet_record::{Damage, JointStateMsg};
use serde::Serialize;

use gauntlet_runtime::replay::Recording;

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
    /// Largest measured joint speed, deg/s, per joint-state topic (`/joint_states`,
    /// `/a/joint_states`, …).
    pub peak_joint_speed_deg_s: BTreeMap<String, Vec<f64>>,
    /// Commands the supervisor altered, per supervisor topic (`/arm/supervisor`, `/a/supervisor`,
    /// …).
    pub supervised_commands_altered: BTreeMap<String, u64>,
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
    let mut peak: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    let mut altered: BTreeMap<String, u64> = BTreeMap::new();
    gauntlet_record::walk(&rec.bytes, |m| {
        let a = acc.entry(m.channel.topic.clone()).or_default();
        if a.n == 0 {
            a.first = m.log_time;
        } else if m.log_time.saturating_sub(a.last) > a.gap.0 {
            a.gap = (m.log_time - a.last, a.last);
        }
        a.last = m.log_time;
        a.n += 1;
        let t = m.channel.topic.as_str();
        if m.channel.schema == gauntlet_record::schema::JOINT_STATE
            && t.ends_with("joint_states")
            && let Ok(j) = JointStateMsg::decode(m.data)
        {
            let peak = peak.entry(t.to_owned()).or_default();
            peak.resize(peak.len().max(j.velocity.len()), 0.0);
            for (p, v) in peak.iter_mut().zip(&j.velocity) {
                *p = p.max(v.abs().to_degrees());
            }
        }
        if m.channel.schema == gauntlet_record::schema::DECISION
            && let Ok(d) = gauntlet_record::DecisionMsg::decode(m.data)
        {
            let n = altered.entry(t.to_owned()).or_default();
            *n += u64::from(d.flags.iter().any(|f| *f != 0));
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
