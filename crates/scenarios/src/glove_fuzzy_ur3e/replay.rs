//! Replay of a `glove-fuzzy-ur3e` recording: the recorded glove samples through the rebuilt
//! pipeline, guard and supervisor, every arm command compared with the recorded one bit for bit.

use anyhow::{Context, Result, bail};
use gauntlet_core::clock::seconds;
use gauntlet_core::{GLOVE_CHANNELS, GloveSample, NullTap};
use gauntlet_mapping::{Fuzzy, JointVelocityController, Piecewise};
use gauntlet_record::{JointStateMsg, topic};

use gauntlet_runtime::Faults;

use super::assemble;
use crate::ArmDrivers;
use crate::config::{ControllerKind, Loaded};
use gauntlet_runtime::replay::{Recording, ReplayReport};

/// Rebuild seed 000's recorded scenario, refusing a recording of another format version.
pub fn recorded_scenario(rec: &Recording) -> Result<(Loaded, ControllerKind, u64)> {
    rec.check_format()?;
    let get = |k: &str| rec.get(k);
    let loaded = Loaded::from_texts(
        get("scenario_toml")?,
        get("fll")?,
        get("urdf")?,
        get("calibration")?,
        &format!("{} (recorded scenario)", rec.origin),
    )?;
    let kind = match get("controller")? {
        "fuzzy" => ControllerKind::Fuzzy,
        "piecewise" => ControllerKind::Piecewise,
        other => bail!("{}: unknown controller `{other}`", rec.origin),
    };
    Ok((loaded, kind, rec.seed()?))
}

enum Event {
    Sample(GloveSample),
    Command(u64, Vec<f64>),
}

/// Seed 000: the recorded glove samples through the rebuilt pipeline, guard and supervisor.
pub fn replay(rec: &Recording) -> Result<ReplayReport> {
    let (loaded, kind, seed) = recorded_scenario(rec)?;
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
    let mut report = ReplayReport::new(rec, crate::recorded_kind(rec)?)?;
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
    let mut a = assemble(
        loaded,
        controller,
        seed,
        &Faults::default(),
        &ArmDrivers::default(),
    )?;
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
