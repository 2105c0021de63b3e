//! The hand of `gauntlet robot --hand`: its thread, which serves the preshape and grasp
//! actions from a simulated hand at its workstation, and `gauntlet hand`, the operator's
//! command that sends it a goal and prints the feedback and the result.

use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use gauntlet_net::action::{GoalId, status};
use gauntlet_net::{
    Credentials, HandAction, HandClient, HandFeedback, HandGoal, HandResult, HandServer,
};
use gauntlet_physics::{HandStation, TaskState};
use serde::Serialize;

/// The hands a robot node can simulate: seed 001's, at its workstation.
pub const HANDS: [&str; 1] = ["hit-dlr"];

/// What the hand's thread did.
#[derive(Debug, Default, Clone, Serialize)]
pub struct HandCounts {
    /// Goals taken (preshape and grasp).
    pub goals: u64,
    /// Goals that ended well.
    pub succeeded: u64,
    /// Goals refused, failed or replaced by a newer one.
    pub failed: u64,
    /// Physics steps.
    pub steps: u64,
    /// Steps that started after they were due (the physics is slower than real time).
    pub late_steps: u64,
}

/// The hand's physics period, s.
pub const HAND_PERIOD_S: f64 = 1e-3;
/// Feedback is published every this many hand steps (50 Hz).
const FEEDBACK_EVERY: u64 = 20;

fn snapshot(st: &HandStation) -> (Vec<f64>, Vec<f64>) {
    (st.angles().to_vec(), st.tau_ext().to_vec())
}

fn ended(st: &HandStation, success: bool, message: String) -> HandResult {
    let (position, contact_torque) = snapshot(st);
    HandResult {
        success,
        message,
        position,
        contact_torque,
    }
}

/// The hand's thread: goals from the link start the station's tasks (a new goal replaces the
/// one under way, which ends aborted); once a goal has come the station is stepped at its
/// period, as fast as the machine allows when that is slower, publishing feedback at 50 Hz and
/// each result as its task ends. Lines for the robot's log go to `log`.
pub(super) fn hand_loop(
    mut server: HandServer,
    mut st: HandStation,
    stop: &AtomicBool,
    log: &mpsc::Sender<String>,
) -> HandCounts {
    let mut c = HandCounts::default();
    let mut current: Option<(GoalId, HandAction)> = None;
    let mut paced: Option<(Instant, u64)> = None;
    let hex = |id: &GoalId| {
        id[..4]
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect::<String>()
    };
    // The log and the link are best effort here: a gone main thread or peer ends nothing.
    let say = |line: String| {
        let _ = log.send(line);
    };
    while !stop.load(Ordering::Relaxed) {
        while let Some((id, goal)) = server.next_goal() {
            c.goals += 1;
            if let Some((old, _)) = current.take() {
                c.failed += 1;
                server.finish(
                    &old,
                    &ended(&st, false, format!("replaced by goal {}", hex(&id))),
                );
            }
            let started = match &goal {
                HandGoal::Preshape { name } => st.preshape(name),
                HandGoal::Grasp { torque_target } => {
                    st.grasp((*torque_target != 0.0).then_some(*torque_target))
                }
            };
            match started {
                Ok(()) => {
                    say(format!("hand: goal {} {goal:?} started", hex(&id)));
                    current = Some((id, goal.action()));
                    paced.get_or_insert((Instant::now(), c.steps));
                }
                Err(why) => {
                    c.failed += 1;
                    say(format!("hand: goal {} {goal:?} refused: {why}", hex(&id)));
                    server.finish(&id, &ended(&st, false, why));
                }
            }
        }
        let Some((t0, k0)) = paced else {
            std::thread::sleep(Duration::from_millis(5));
            continue;
        };
        let due = t0 + Duration::from_secs_f64((c.steps - k0) as f64 * HAND_PERIOD_S);
        let now = Instant::now();
        match due.checked_duration_since(now) {
            Some(wait) => std::thread::sleep(wait),
            None => {
                c.late_steps += 1;
                // Behind by more than 10 periods: the physics is slower than real time here.
                // Go on from now rather than run flat out to catch up a backlog.
                if now - due > Duration::from_secs_f64(10.0 * HAND_PERIOD_S) {
                    paced = Some((now, c.steps));
                }
            }
        }
        let state = st.step();
        c.steps += 1;
        let Some((id, action)) = current else {
            continue;
        };
        match state {
            Some(TaskState::Running { progress }) if c.steps.is_multiple_of(FEEDBACK_EVERY) => {
                let (position, contact_torque) = snapshot(&st);
                let f = HandFeedback {
                    progress,
                    position,
                    contact_torque,
                    torque_joints: st.torque_joints() as u32,
                };
                let _ = server.feedback(action, &id, &f);
            }
            Some(TaskState::Done { success, message }) => {
                if success {
                    c.succeeded += 1;
                } else {
                    c.failed += 1;
                }
                say(format!("hand: goal {} ended: {message}", hex(&id)));
                server.finish(&id, &ended(&st, success, message));
                current = None;
            }
            _ => {}
        }
    }
    c
}

/// What `gauntlet hand` asks.
#[derive(Debug, Clone)]
pub struct HandGoalOptions {
    /// The robot's Zenoh endpoint.
    pub connect: String,
    /// The operator's credentials file.
    pub credentials: PathBuf,
    /// The goal.
    pub goal: HandGoal,
    /// How long to wait for the result, s.
    pub timeout_s: f64,
}

/// How a goal sent by `gauntlet hand` ended.
#[derive(Debug, Clone, Serialize)]
pub struct GoalOutcome {
    /// The goal, as sent.
    pub goal: String,
    /// `action_msgs/GoalStatus`: 4 succeeded, 6 aborted, 0 unknown.
    pub status: i8,
    /// Reached, or holding.
    pub success: bool,
    /// What the robot said.
    pub message: String,
    /// Feedback messages received.
    pub feedback: u64,
    /// Angles at the end, rad.
    pub position: Vec<f64>,
    /// Contact torques at the end, N·m.
    pub contact_torque: Vec<f64>,
    /// Wall time from sending to the result, s.
    pub took_s: f64,
}

/// Send `o.goal` to the robot's hand, print its feedback to `out` (5 lines a second), and
/// return how it ended.
pub fn hand_goal(o: &HandGoalOptions, out: &mut dyn Write) -> Result<GoalOutcome> {
    if !(o.timeout_s.is_finite() && o.timeout_s > 0.0) {
        anyhow::bail!("--timeout {}: a positive number of seconds", o.timeout_s);
    }
    let who = Credentials::from_file(&o.credentials)?;
    let mut client = HandClient::connect(&o.connect, &who)
        .with_context(|| format!("connecting to {}", o.connect))?;
    let began = Instant::now();
    let timeout = Duration::from_secs_f64(o.timeout_s);
    let action = o.goal.action();
    // A fresh session may not have learnt of the robot's services yet (the query then finds
    // no one at once): try again every half second, for up to 5 s of the timeout.
    let id = {
        let deadline = Instant::now() + timeout.min(Duration::from_secs(5));
        loop {
            match client.send(&o.goal, timeout.min(Duration::from_secs(2))) {
                Ok(id) => break id,
                Err(gauntlet_net::NetError::NoRobot { .. }) if Instant::now() < deadline => {
                    std::thread::sleep(Duration::from_millis(500));
                }
                Err(gauntlet_net::NetError::NoRobot { .. }) => anyhow::bail!(
                    "{:?}: no answer from {} within {:.1} s: the robot was not started with \
                     --hand, or {} may not send goals (only the operator may)",
                    o.goal,
                    o.connect,
                    timeout.min(Duration::from_secs(5)).as_secs_f64(),
                    o.credentials.display()
                ),
                Err(e) => return Err(e.into()),
            }
        }
    };
    writeln!(out, "goal {:?} accepted", o.goal)?;
    let pending = client.result(action, &id, timeout)?;
    let mut n = 0u64;
    let (status, res) = loop {
        for (g, f) in client.feedback() {
            if g != id {
                continue;
            }
            n += 1;
            if n.is_multiple_of(10) {
                let peak = f.contact_torque.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                writeln!(
                    out,
                    "[{:6.2} s] {:3.0} %   {} joints in torque control   peak contact torque {:.4} N·m",
                    began.elapsed().as_secs_f64(),
                    f.progress * 100.0,
                    f.torque_joints,
                    peak
                )?;
                out.flush()?;
            }
        }
        if let Some(r) = pending.poll() {
            break r?;
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    n += client.feedback().iter().filter(|(g, _)| *g == id).count() as u64;
    Ok(GoalOutcome {
        goal: format!("{:?}", o.goal),
        status,
        success: status == status::SUCCEEDED && res.success,
        message: res.message,
        feedback: n,
        position: res.position,
        contact_torque: res.contact_torque,
        took_s: began.elapsed().as_secs_f64(),
    })
}
