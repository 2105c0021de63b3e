//! `gauntlet robot`: the robot's half of seed 000's scenario as its own process — the arm
//! (simulated, or a UR over RTDE) behind the configuration guard and the supervisor — taking
//! commands from an operator over Zenoh (`gauntlet run --robot zenoh://…` on the operator's
//! machine) and publishing its state.
//!
//! Link safety: a command is taken only if it is newer than the last one taken (reordered and
//! repeated ones are dropped) and carries the robot's current epoch. When no command has come
//! for the watchdog period the robot halts — the supervisor brings the arm to rest within its
//! limits — and starts a new epoch; it moves again only on commands that carry the new epoch,
//! that is, from an operator that has seen the robot's state since the halt (re-synchronised).

use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use gauntlet_core::{ArmDriver, JointVelocityCommand, NullTap};
use gauntlet_net::msg::{JointStateMsg, StatusMsg, wall_ns};
use gauntlet_net::{HandAction, RobotLink, denials};
use gauntlet_physics::HandStation;
use gauntlet_runtime::{Distribution, Faults, Percentiles};
use nalgebra::SVector;
use serde::Serialize;

use crate::robots::RobotTarget;
use gauntlet_scenarios::ArmDrivers;
use gauntlet_scenarios::config::Loaded;
use gauntlet_scenarios::glove_fuzzy_ur3e::{RobotSide, robot_side};

mod hand;

use hand::hand_loop;
pub use hand::{HAND_PERIOD_S, HANDS, HandCounts, HandGoalOptions, hand_goal};

/// How to run the robot node.
pub struct RobotNodeOptions {
    /// Zenoh endpoint to listen on, e.g. `tcp/0.0.0.0:7447`.
    pub listen: String,
    /// The users dictionary (`gauntlet keys`).
    pub users: PathBuf,
    /// A UR to drive instead of the simulated arm.
    pub robot: Option<String>,
    /// Stop after this long, s.
    pub duration_s: Option<f64>,
    /// Print a status line this often, s (0: never).
    pub status_every_s: f64,
    /// Simulate this hand and serve its actions (preshape, grasp): `hit-dlr`.
    pub hand: Option<String>,
}

/// What the robot node saw.
#[derive(Debug, Serialize)]
pub struct RobotNodeSummary {
    /// Control steps run.
    pub steps: u64,
    /// Commands taken.
    pub accepted: u64,
    /// Commands dropped: older than the last, of an old epoch, or not six finite numbers.
    pub dropped: u64,
    /// Commands that did not decode.
    pub malformed: u64,
    /// Halts (no fresh command within the watchdog period).
    pub halts: u64,
    /// Resumptions after a halt, each on a re-synchronised command.
    pub resumed: u64,
    /// Messages zenoh's access control refused (a peer without the right).
    pub refused_unauthorized: u64,
    /// Peers refused at authentication.
    pub refused_unauthenticated: u64,
    /// Operator's send → robot's receipt, µs (wall clocks: meaningful on one machine or with
    /// synchronised clocks).
    pub link_us: Percentiles,
    /// Robot's receipt → the command applied (its control step), µs.
    pub receipt_to_apply_us: Percentiles,
    /// The operator's oldest input sample behind the command (the older glove's, what the
    /// watchdog judges) → the command applied on the robot, ms.
    pub input_to_apply_ms: Percentiles,
    /// Control steps that started after the next was due.
    pub deadline_misses: u64,
    /// The hand's actions, with --hand.
    pub hand: Option<HandCounts>,
}

struct Halt {
    epoch: u32,
    halted: bool,
    reason: String,
}

/// Run until `stop` or the duration; print status lines and refusals to `out`.
pub fn robot_node(
    o: &RobotNodeOptions,
    stop: &gauntlet_runtime::Stop,
    out: &mut dyn Write,
) -> Result<RobotNodeSummary> {
    let refusals = denials::install();
    let loaded = Loaded::embedded()?;
    let watchdog_s = loaded.scenario.control.watchdog_s;
    let arms = o.robot.as_ref().map_or_else(ArmDrivers::default, |u| {
        RobotTarget::Ur(u.clone()).drivers()
    });
    let RobotSide {
        mut joints,
        mut guard,
        dt,
        ..
    } = robot_side(&loaded, &Faults::default(), &arms)?;
    // The collision-check service answers with its own copy of the guard's collision model.
    let checker = std::sync::Mutex::new(guard.clone());
    let mut link = RobotLink::open(&o.listen, &o.users, move |q| {
        let Ok(q) = <[f64; 6]>::try_from(q) else {
            return (false, format!("{} joint positions, expected 6", q.len()));
        };
        let mut g = checker
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        let hit = g.checker_mut().check(&[q.as_slice()]);
        match hit {
            None => (true, String::new()),
            Some(c) => (false, format!("in collision: {}", g.checker().describe(&c))),
        }
    })
    .with_context(|| format!("listening on {}", o.listen))?;
    writeln!(
        out,
        "robot {} listening on {} ({}; users from {})",
        link.id(),
        o.listen,
        o.robot.as_deref().unwrap_or("simulated UR3e"),
        o.users.display()
    )?;
    out.flush()?;
    let names: Vec<String> = (1..=6).map(|j| format!("joint_{j}")).collect();
    let mut h = Halt {
        epoch: 1,
        halted: false,
        reason: String::new(),
    };
    let mut s = RobotNodeSummary {
        steps: 0,
        accepted: 0,
        dropped: 0,
        malformed: 0,
        halts: 0,
        resumed: 0,
        refused_unauthorized: 0,
        refused_unauthenticated: 0,
        link_us: Percentiles::of(&mut []),
        receipt_to_apply_us: Percentiles::of(&mut []),
        input_to_apply_ms: Percentiles::of(&mut []),
        deadline_misses: 0,
        hand: None,
    };
    let hand_stop = Arc::new(AtomicBool::new(false));
    let (log_tx, log_rx) = mpsc::channel::<String>();
    let hand = match &o.hand {
        None => None,
        Some(name) if HANDS.contains(&name.as_str()) => {
            let station = HandStation::seed001(HAND_PERIOD_S)?;
            let server = link.hand_server()?;
            writeln!(
                out,
                "hand {name}: preshapes {}; goals on {} and {}",
                station.preshape_names().join(", "),
                HandAction::Preshape.key("send_goal"),
                HandAction::Grasp.key("send_goal")
            )?;
            let stop = hand_stop.clone();
            Some(
                std::thread::Builder::new()
                    .name("hand".into())
                    .spawn(move || hand_loop(server, station, &stop, &log_tx))?,
            )
        }
        Some(name) => anyhow::bail!(
            "--hand {name}: the robot node simulates {} (seed 001's hand at its workstation)",
            HANDS.join(", ")
        ),
    };
    let (mut link_us, mut input_ms) = (Distribution::new(), Distribution::new());
    let mut apply_us = Distribution::new();
    let mut latest: Option<gauntlet_net::msg::CommandMsg> = None;
    let (mut last_seq, mut last_rx_t) = (None::<u32>, 0.0);
    let start = Instant::now();
    let mut next_status = o.status_every_s;
    while !stop.is_requested() && o.duration_s.is_none_or(|d| (s.steps as f64) * dt < d) {
        let due = start + Duration::from_secs_f64(s.steps as f64 * dt);
        match due.checked_duration_since(Instant::now()) {
            Some(wait) => std::thread::sleep(wait),
            None if s.steps > 0 && Instant::now() - due > Duration::from_secs_f64(dt) => {
                s.deadline_misses += 1;
            }
            None => {}
        }
        let t = s.steps as f64 * dt;
        while let Some((c, rx_ns)) = link.poll_command() {
            if c.velocity.len() != 6 || c.velocity.iter().any(|v| !v.is_finite()) {
                s.dropped += 1;
                continue;
            }
            let newer = last_seq.is_none_or(|l| (c.seq.wrapping_sub(l) as i32) > 0);
            if c.epoch != h.epoch || !newer {
                s.dropped += 1;
                continue;
            }
            let now_ns = wall_ns();
            link_us.add(rx_ns.saturating_sub(c.sent_ns) as f64 * 1e-3, t);
            apply_us.add(now_ns.saturating_sub(rx_ns) as f64 * 1e-3, t);
            input_ms.add(now_ns.saturating_sub(c.input_ns) as f64 * 1e-6, t);
            last_seq = Some(c.seq);
            last_rx_t = t;
            latest = Some(c);
            s.accepted += 1;
            if h.halted {
                h.halted = false;
                h.reason.clear();
                s.resumed += 1;
                writeln!(
                    out,
                    "[{t:8.3} s] resumed: a command of epoch {} (re-synchronised)",
                    h.epoch
                )?;
            }
        }
        if latest.is_some() && !h.halted && t - last_rx_t > watchdog_s {
            h.halted = true;
            h.epoch += 1;
            s.halts += 1;
            h.reason = format!(
                "no fresh command for {:.3} s (watchdog {watchdog_s} s)",
                t - last_rx_t
            );
            writeln!(
                out,
                "[{t:8.3} s] halted: {}; epoch {} — waiting for re-synchronisation",
                h.reason, h.epoch
            )?;
        }
        let velocity = match (&latest, h.halted) {
            (Some(c), false) => SVector::from_fn(|j, _| c.velocity[j]),
            _ => SVector::zeros(),
        };
        let command = JointVelocityCommand {
            t,
            input_t: if latest.is_some() { last_rx_t } else { t },
            velocity,
        };
        if let Err(e) = joints.send(command, &mut guard, &mut NullTap) {
            writeln!(out, "[{t:8.3} s] the arm refused: {e}")?;
            break;
        }
        joints.arm_mut().inner_mut().inner_mut().advance(dt);
        let st = joints.arm().state();
        link.publish_state(&JointStateMsg {
            stamp_ns: wall_ns(),
            names: names.clone(),
            position: st.position.iter().copied().collect(),
            velocity: st.velocity.iter().copied().collect(),
        })?;
        if s.steps.is_multiple_of(10) {
            link.publish_status(&StatusMsg {
                stamp_ns: wall_ns(),
                epoch: h.epoch,
                halted: h.halted,
                accepted: s.accepted as u32,
                dropped: s.dropped as u32,
                reason: h.reason.clone(),
            })?;
        }
        for line in refusals.take() {
            writeln!(out, "[{t:8.3} s] {line}")?;
        }
        for line in log_rx.try_iter() {
            writeln!(out, "[{t:8.3} s] {line}")?;
        }
        if o.status_every_s > 0.0 && t >= next_status {
            next_status += o.status_every_s;
            writeln!(
                out,
                "[{t:8.3} s] q = [{}] deg; {} commands taken, {} dropped; {}",
                st.position
                    .iter()
                    .map(|v| format!("{:7.2}", v.to_degrees()))
                    .collect::<Vec<_>>()
                    .join(" "),
                s.accepted,
                s.dropped,
                if h.halted { "halted" } else { "following" }
            )?;
        }
        out.flush()?;
        s.steps += 1;
    }
    hand_stop.store(true, Ordering::Relaxed);
    if let Some(h) = hand {
        s.hand = Some(
            h.join()
                .map_err(|_| anyhow::anyhow!("the hand's thread panicked"))?,
        );
    }
    for line in log_rx.try_iter() {
        writeln!(out, "{line}")?;
    }
    s.malformed = link.malformed();
    s.refused_unauthorized = refusals
        .unauthorized
        .load(std::sync::atomic::Ordering::Relaxed);
    s.refused_unauthenticated = refusals
        .unauthenticated
        .load(std::sync::atomic::Ordering::Relaxed);
    s.link_us = link_us.percentiles();
    s.receipt_to_apply_us = apply_us.percentiles();
    s.input_to_apply_ms = input_ms.percentiles();
    Ok(s)
}
