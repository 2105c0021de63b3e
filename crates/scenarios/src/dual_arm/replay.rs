//! Replay of a dual-arm recording: both arms' servos rebuilt from the recorded scenario file and
//! seed, fed the recorded tracker readings (pose and clutch) and camera/scale changes in the
//! order they were recorded; every sent command of both arms compared bit for bit. A dual-hand
//! recording's hands are rebuilt too, fed the recorded glove readings, their physics stepped
//! with the palms on the replayed arms: every hand torque command compared as well.

use anyhow::{Context, Result, bail};
use gauntlet_core::clock::seconds;
use gauntlet_core::{NullTap, TrackerSample, pose_from_values};
use gauntlet_record::{ButtonsMsg, EventMsg, JointStateMsg, PoseMsg};

use super::hands::{HANDS, Hands};
use super::{ARMS, DualScenario, arm_topic};
use gauntlet_runtime::replay::{Recording, ReplayReport};

/// What the walk over the file found, in file order.
enum Event {
    Reading(usize, TrackerSample),
    Clutch(usize, bool),
    View(usize, f64, f64, f64),
    Command(usize, f64, Vec<f64>),
    Glove(usize, Vec<f64>),
    HandCommand(usize, f64, Vec<f64>),
}

/// Replay `rec`, a recording of the dual-arm scenario.
pub fn replay(rec: &Recording) -> Result<ReplayReport> {
    rec.check_format()?;
    let origin = format!("{} (recorded scenario)", rec.origin);
    let s = DualScenario::parse(rec.get("scenario_toml")?, &origin)?;
    let seed = rec.seed()?;
    let input = super::streams::input_topic(s.hands.is_some());
    let (raw, buttons) = (format!("{input}/raw"), format!("{input}/buttons"));
    let mut events = Vec::new();
    let mut bad = None;
    gauntlet_record::walk(&rec.bytes, |m| {
        if bad.is_some() {
            return;
        }
        let topic = m.channel.topic.as_str();
        let Some((k, what)) = arm_topic(topic) else {
            return;
        };
        let decoded = match what {
            w if w == raw => PoseMsg::decode(m.data).map(|p| {
                events.push(Event::Reading(
                    k,
                    TrackerSample {
                        t: seconds(p.stamp),
                        pose: pose_from_values(&p.pose),
                        clutch: false,
                    },
                ))
            }),
            w if w == buttons => ButtonsMsg::decode(m.data)
                .map(|b| events.push(Event::Clutch(k, b.buttons.first().is_some_and(|b| *b != 0)))),
            "events" => EventMsg::decode(m.data).map(|e| {
                if e.event == "view" {
                    events.push(Event::View(k, seconds(e.stamp), e.camera_yaw_deg, e.scale));
                }
            }),
            "command" => JointStateMsg::decode(m.data)
                .map(|j| events.push(Event::Command(k, seconds(j.stamp), j.velocity))),
            "glove/angles" => {
                JointStateMsg::decode(m.data).map(|j| events.push(Event::Glove(k, j.position)))
            }
            "hand/command" => JointStateMsg::decode(m.data)
                .map(|j| events.push(Event::HandCommand(k, seconds(j.stamp), j.effort))),
            _ => Ok(()),
        };
        if let Err(e) = decoded {
            bad = Some(format!("{topic} message at {} ns: {e}", m.log_time));
        }
    })?;
    if let Some(e) = bad {
        bail!("{}: {e}", rec.origin);
    }
    let (mut guard, mut servos, _) =
        super::assemble_arms(&s, seed, &Default::default(), &Default::default())?;
    let dt = 1.0 / s.control.rate_hz;
    let tcps = |servos: &[super::Servo]| [0, 1].map(|k| super::tcp_in_world(&servos[k]));
    let mut hands = match &s.hands {
        Some(h) => Some(Hands::new(&s, h, tcps(&servos), seed, &Default::default())?),
        None => None,
    };
    // The tick whose hand torques have been computed (both hands' at once, as the run does).
    let mut controlled_at = None;
    let mut pending: [Option<TrackerSample>; 2] = [None, None];
    let mut report = ReplayReport::new(rec, crate::recorded_kind(rec)?)?;
    // A run stopped early braked its arms from here on.
    let halt = rec.halt_started_s().unwrap_or(f64::INFINITY);
    for e in events {
        match e {
            Event::Reading(k, sample) => {
                pending[k] = Some(sample);
                report.samples += 1;
            }
            Event::Clutch(k, pressed) => {
                if let Some(p) = &mut pending[k] {
                    p.clutch = pressed;
                }
            }
            Event::View(k, t, yaw, scale) => servos[k].set_view(t, yaw, scale, &mut NullTap),
            Event::Command(k, t, recorded) => {
                let servo = &mut servos[k];
                if t >= halt {
                    servo.brake(t, &mut guard, &mut NullTap).map(drop)
                } else {
                    servo.step(t, pending[k].take(), &mut guard, &mut NullTap)
                }
                .with_context(|| format!("replayed command of arm {} at t = {t} s", ARMS[k]))?;
                let replayed = servo.arm().inner().last_command();
                report.compare(
                    &format!("/{}/command", ARMS[k]),
                    t,
                    &recorded,
                    replayed.as_slice(),
                );
                // The arm moves as it did: the servo's first reference is its measured state.
                servo.arm_mut().inner_mut().inner_mut().advance(dt);
            }
            Event::Glove(k, sensors) => {
                if let Some(h) = &mut hands {
                    h.replay_glove(k, &sensors);
                }
            }
            Event::HandCommand(k, t, recorded) => {
                let Some(h) = &mut hands else {
                    bail!("{}: hand commands in a recording without hands", rec.origin);
                };
                if controlled_at != Some(t) {
                    h.control(t, &mut NullTap);
                    controlled_at = Some(t);
                }
                report.compare(
                    &format!("/{}/hand/command", ARMS[k]),
                    t,
                    &recorded,
                    &h.arms[k].torque,
                );
                // After the last hand's command of the tick, the step's physics: both arms have
                // moved (above), the palms ride on them.
                if k + 1 == HANDS.len() {
                    h.physics(t, tcps(&servos), &mut NullTap);
                }
            }
        }
    }
    Ok(report)
}
