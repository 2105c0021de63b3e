//! Replay of an arm-hand recording: the scenario rebuilt from the recorded file and seed, its
//! simulated operator replaced by the recorded SpaceMouse and glove readings, run on the runtime
//! as it ran — the same pipeline, hand control and contact physics (deterministic) — and every
//! arm and hand command compared with the recorded one, bit for bit.

use std::collections::{BTreeMap, VecDeque};

use anyhow::{Context, Result, bail};
use gauntlet_core::clock::{nanos, seconds};
use gauntlet_record::{ButtonsMsg, JointStateMsg};
use gauntlet_runtime::{Fault, Faults, Pacing, Stop};

use super::operator::{BUTTONS, Readings};
use super::streams::topics;
use super::{ArmHandScenario, Inputs, assemble_inputs};
use gauntlet_runtime::replay::{Recording, ReplayReport};

/// A recording's inputs and commands, as the replayed scenario consumes them.
pub(super) struct Recorded {
    readings: VecDeque<(u64, Readings)>,
    arm: VecDeque<(u64, Vec<f64>)>,
    hand: VecDeque<(u64, Vec<f64>)>,
    halt_at: Option<f64>,
    report: ReplayReport,
}

impl Recorded {
    /// The devices' readings of the tick at `t` (none if they did not report then).
    pub(super) fn readings_at(&mut self, t: f64) -> Readings {
        match self.readings.front() {
            Some((at, _)) if *at == nanos(t) => {
                self.report.samples += 1;
                self.readings.pop_front().map(|r| r.1).unwrap_or_default()
            }
            _ => Readings::default(),
        }
    }

    /// Whether the recorded run was braking its arm at `t`.
    pub(super) fn halted_by(&self, t: f64) -> bool {
        self.halt_at.is_some_and(|h| t >= h)
    }

    /// Whether the recorded run's step failed at `t` (a device that vanished): it sent no
    /// command then and its next is its halt's — a failed step sends nothing, and the runtime
    /// brakes from the next tick on.
    pub(super) fn failed_at(&self, t: f64) -> bool {
        let Some(h) = self.halt_at else {
            return false;
        };
        let (now, halt) = (nanos(t), nanos(h));
        now < halt && self.arm.front().is_none_or(|(at, _)| *at >= halt)
    }

    /// Compare the tick's commands with the recorded ones.
    pub(super) fn compare(&mut self, t: f64, arm: &[f64], hand: &[f64]) {
        for (topic, queue, replayed) in [
            (topics::ARM_COMMAND, &mut self.arm, arm),
            (topics::HAND_COMMAND, &mut self.hand, hand),
        ] {
            match queue.front() {
                Some((at, _)) if *at == nanos(t) => {
                    let (_, recorded) = queue.pop_front().expect("a front");
                    self.report.compare(topic, t, &recorded, replayed);
                }
                // The recording has no command for this tick, or ended: a mismatch.
                _ => self.report.compare(topic, t, &[], replayed),
            }
        }
    }

    /// Every recorded command has been compared, or one differed (the runs have parted: the
    /// rest is not worth simulating; it counts as not reproduced).
    pub(super) fn done(&self) -> bool {
        (self.arm.is_empty() && self.hand.is_empty()) || self.report.first_mismatch.is_some()
    }
}

/// Replay `rec`, a recording of the arm-hand scenario.
pub fn replay(rec: &Recording) -> Result<ReplayReport> {
    rec.check_format()?;
    let origin = format!("{} (recorded scenario)", rec.origin);
    let text = rec.get("scenario_toml")?;
    let s = ArmHandScenario::parse(text, &origin)?;
    let seed = rec.seed()?;
    // Faults injected into the arm are part of the run.
    let faults = Faults(
        rec.get("faults")
            .unwrap_or("")
            .split_whitespace()
            .map(Fault::parse)
            .collect::<Result<_, _>>()
            .map_err(anyhow::Error::msg)
            .context("the recording's `faults`")?,
    );
    let mut readings: BTreeMap<u64, Readings> = BTreeMap::new();
    let (mut arm, mut hand) = (VecDeque::new(), VecDeque::new());
    let mut bad = None;
    gauntlet_record::walk(&rec.bytes, |m| {
        if bad.is_some() {
            return;
        }
        let topic = m.channel.topic.as_str();
        let decoded = match topic {
            topics::PUCK_AXES => JointStateMsg::decode(m.data).map(|j| {
                let axes = std::array::from_fn(|k| j.position.get(k).copied().unwrap_or(f64::NAN));
                let r = readings.entry(j.stamp).or_default();
                let buttons = r.puck.map_or([false; BUTTONS], |p| p.1);
                r.puck = Some((axes, buttons));
            }),
            topics::PUCK_BUTTONS => ButtonsMsg::decode(m.data).map(|b| {
                let r = readings.entry(b.stamp).or_default();
                let axes = r.puck.map_or([0.0; 6], |p| p.0);
                let buttons = std::array::from_fn(|k| b.buttons.get(k).is_some_and(|v| *v != 0));
                r.puck = Some((axes, buttons));
            }),
            topics::GLOVE => JointStateMsg::decode(m.data)
                .map(|j| readings.entry(j.stamp).or_default().glove = Some(j.position)),
            topics::ARM_COMMAND => {
                JointStateMsg::decode(m.data).map(|j| arm.push_back((j.stamp, j.velocity)))
            }
            topics::HAND_COMMAND => {
                JointStateMsg::decode(m.data).map(|j| hand.push_back((j.stamp, j.effort)))
            }
            _ => Ok(()),
        };
        if let Err(e) = decoded {
            bad = Some(format!("{topic} message at {} ns: {e}", m.log_time));
        }
    })?;
    if let Some(e) = bad {
        bail!("{}: {e}", rec.origin);
    }
    if arm.is_empty() {
        bail!(
            "{}: no arm commands recorded: nothing to replay",
            rec.origin
        );
    }
    let recorded = Recorded {
        readings: readings.into_iter().collect(),
        arm,
        hand,
        halt_at: rec.halt_started_s(),
        report: ReplayReport::new(rec, crate::recorded_kind(rec)?)?,
    };
    let mut a = assemble_inputs(
        &s,
        seed,
        &faults,
        &Default::default(),
        Some(Box::new(recorded)),
    )?;
    let end = gauntlet_runtime::run(
        &mut a,
        Pacing::Simulated,
        None,
        &mut (),
        &Stop::new(),
        |_, r| r.end_s,
    )?;
    let Inputs::Recorded(r) = a.inputs else {
        unreachable!("a replay's inputs are recorded")
    };
    let mut report = r.report;
    // Commands the replay never reached (it ended early): each a mismatch.
    for (topic, left) in [
        (topics::ARM_COMMAND, &r.arm),
        (topics::HAND_COMMAND, &r.hand),
    ] {
        for (at, recorded) in left {
            report.compare(topic, seconds(*at).max(end.summary), recorded, &[]);
        }
    }
    Ok(report)
}
