//! Seed 002's actions — goals with feedback — for the hand: go to a preshape, execute the
//! autonomous grasp. Laid out as ROS 2 actions are on rmw_zenoh: per action a `send_goal`
//! service (goal id + goal → accepted, stamp), a `get_result` service (goal id → status +
//! result; answered when the goal ends) and a `feedback` topic (goal id + feedback), under
//! `/gauntlet/hand/preshape` and `/gauntlet/hand/grasp` (`ros2/gauntlet_msgs/action`). Not
//! served: `cancel_goal` and the `status` topic (a new goal replaces the one under way, which
//! ends aborted).
//!
//! Only the operator may send goals and ask for results; a viewer may watch the feedback
//! (`config::robot_config`).

use std::collections::{HashMap, VecDeque};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Duration;

use gauntlet_record::cdr::{DecodeError, Reader, Writer};
use zenoh::Wait;

use crate::NetError;
use crate::config::{self, Credentials};
use crate::msg::wall_ns;

/// A goal's id (`unique_identifier_msgs/UUID`).
pub type GoalId = [u8; 16];

pub use crate::keys::HandAction;

/// A goal.
#[derive(Debug, Clone, PartialEq)]
pub enum HandGoal {
    /// Go to the preshape of this name.
    Preshape {
        /// The preshape.
        name: String,
    },
    /// Execute the autonomous grasp from the selected preshape.
    Grasp {
        /// Contact torque to hold per joint, N·m (0: the robot's configured τ_d).
        torque_target: f64,
    },
}

impl HandGoal {
    /// Which action it is a goal of.
    pub fn action(&self) -> HandAction {
        match self {
            Self::Preshape { .. } => HandAction::Preshape,
            Self::Grasp { .. } => HandAction::Grasp,
        }
    }
}

/// Feedback while a goal runs (both actions).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HandFeedback {
    /// Fraction done, 0…1.
    pub progress: f64,
    /// Angles of the hand's degrees of freedom, rad.
    pub position: Vec<f64>,
    /// Contact torques, N·m.
    pub contact_torque: Vec<f64>,
    /// Degrees of freedom in torque control.
    pub torque_joints: u32,
}

/// How a goal ended (both actions).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HandResult {
    /// Reached / holding.
    pub success: bool,
    /// What happened.
    pub message: String,
    /// Angles at the end, rad.
    pub position: Vec<f64>,
    /// Contact torques at the end, N·m.
    pub contact_torque: Vec<f64>,
}

/// `action_msgs/GoalStatus` values used here.
pub mod status {
    /// No such goal.
    pub const UNKNOWN: i8 = 0;
    /// Ended well.
    pub const SUCCEEDED: i8 = 4;
    /// Ended otherwise (failed, or replaced by a newer goal).
    pub const ABORTED: i8 = 6;
}

fn encode_goal<'w>(id: &GoalId, goal: &HandGoal, w: &'w mut Writer) -> &'w [u8] {
    w.start().u8_array(id);
    match goal {
        HandGoal::Preshape { name } => w.string(name),
        HandGoal::Grasp { torque_target } => w.f64(*torque_target),
    };
    w.bytes()
}

fn decode_goal(action: HandAction, b: &[u8]) -> Result<(GoalId, HandGoal), DecodeError> {
    let mut r = Reader::new(b)?;
    let id = r.u8_array()?;
    let goal = match action {
        HandAction::Preshape => HandGoal::Preshape { name: r.string()? },
        HandAction::Grasp => HandGoal::Grasp {
            torque_target: r.f64()?,
        },
    };
    Ok((id, goal))
}

fn encode_feedback<'w>(id: &GoalId, f: &HandFeedback, w: &'w mut Writer) -> &'w [u8] {
    w.start()
        .u8_array(id)
        .f64(f.progress)
        .f64s(&f.position)
        .f64s(&f.contact_torque)
        .u32(f.torque_joints);
    w.bytes()
}

/// Decode a feedback message: the goal's id and the feedback.
pub fn decode_feedback(b: &[u8]) -> Result<(GoalId, HandFeedback), DecodeError> {
    let mut r = Reader::new(b)?;
    Ok((
        r.u8_array()?,
        HandFeedback {
            progress: r.f64()?,
            position: r.f64s()?,
            contact_torque: r.f64s()?,
            torque_joints: r.u32()?,
        },
    ))
}

fn encode_result<'w>(status: i8, res: &HandResult, w: &'w mut Writer) -> &'w [u8] {
    w.start()
        .u8(status as u8)
        .u8(u8::from(res.success))
        .string(&res.message)
        .f64s(&res.position)
        .f64s(&res.contact_torque);
    w.bytes()
}

fn decode_result(b: &[u8]) -> Result<(i8, HandResult), DecodeError> {
    let mut r = Reader::new(b)?;
    Ok((
        r.u8()? as i8,
        HandResult {
            success: r.u8()? != 0,
            message: r.string()?,
            position: r.f64s()?,
            contact_torque: r.f64s()?,
        },
    ))
}

fn encode_accepted(accepted: bool, w: &mut Writer) -> &[u8] {
    w.start().u8(u8::from(accepted)).stamp(wall_ns());
    w.bytes()
}

/// Results kept for late `get_result` requests.
const KEPT_RESULTS: usize = 64;

#[derive(Default)]
struct Board {
    /// Goals accepted and not yet ended.
    running: HashMap<GoalId, HandAction>,
    /// `get_result` requests waiting for their goal to end.
    waiting: Vec<(GoalId, zenoh::query::Query)>,
    /// Ended goals, oldest first.
    ended: VecDeque<(GoalId, Vec<u8>)>,
}

fn zerr(what: &str) -> impl Fn(zenoh::Error) -> NetError + '_ {
    move |e| NetError::Zenoh {
        what: what.to_owned(),
        why: e.to_string(),
    }
}

/// The robot's end: goals in, feedback and results out.
pub struct HandServer {
    goals: rtrb::Consumer<(GoalId, HandGoal)>,
    board: Arc<Mutex<Board>>,
    feedback: Vec<(HandAction, zenoh::pubsub::Publisher<'static>)>,
    _queryables: Vec<zenoh::query::Queryable<()>>,
    malformed: Arc<std::sync::atomic::AtomicU64>,
    w: Writer,
}

impl HandServer {
    /// Declare both actions on `session`.
    pub fn declare(session: &zenoh::Session) -> Result<Self, NetError> {
        let (tx, goals) = rtrb::RingBuffer::new(16);
        let tx = Arc::new(Mutex::new(tx));
        let board = Arc::new(Mutex::new(Board::default()));
        let malformed = Arc::new(std::sync::atomic::AtomicU64::new(0));
        let mut queryables = Vec::new();
        let mut feedback = Vec::new();
        for action in HandAction::ALL {
            let (tx, b, m) = (tx.clone(), board.clone(), malformed.clone());
            queryables.push(
                session
                    .declare_queryable(action.key("send_goal"))
                    .callback(move |query| {
                        let mut w = Writer::default();
                        let decoded = query.payload().map(|p| decode_goal(action, &p.to_bytes()));
                        let accepted = match decoded {
                            Some(Ok((id, goal))) => {
                                let mut tx = tx.lock().unwrap_or_else(PoisonError::into_inner);
                                let ok = tx.push((id, goal)).is_ok();
                                if ok {
                                    b.lock()
                                        .unwrap_or_else(PoisonError::into_inner)
                                        .running
                                        .insert(id, action);
                                }
                                ok
                            }
                            _ => {
                                m.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                                false
                            }
                        };
                        let answer = encode_accepted(accepted, &mut w).to_vec();
                        // A requester that has gone cannot be answered; nothing else to do.
                        let _ = query.reply(query.key_expr().clone(), answer).wait();
                    })
                    .wait()
                    .map_err(zerr("declaring a send_goal service"))?,
            );
            let b = board.clone();
            queryables.push(
                session
                    .declare_queryable(action.key("get_result"))
                    .callback(move |query| {
                        let id = query
                            .payload()
                            .and_then(|p| Reader::new(&p.to_bytes()).ok()?.u8_array().ok());
                        let mut board = b.lock().unwrap_or_else(PoisonError::into_inner);
                        let answer = match id {
                            Some(id) if board.running.contains_key(&id) => {
                                board.waiting.push((id, query));
                                return;
                            }
                            Some(id) => board
                                .ended
                                .iter()
                                .find(|(g, _)| *g == id)
                                .map(|(_, r)| r.clone()),
                            None => None,
                        };
                        let answer = answer.unwrap_or_else(|| {
                            encode_result(
                                status::UNKNOWN,
                                &HandResult {
                                    message: "no such goal".into(),
                                    ..HandResult::default()
                                },
                                &mut Writer::default(),
                            )
                            .to_vec()
                        });
                        drop(board);
                        let _ = query.reply(query.key_expr().clone(), answer).wait();
                    })
                    .wait()
                    .map_err(zerr("declaring a get_result service"))?,
            );
            feedback.push((
                action,
                session
                    .declare_publisher(action.key("feedback"))
                    .wait()
                    .map_err(zerr("declaring a feedback publisher"))?,
            ));
        }
        Ok(Self {
            goals,
            board,
            feedback,
            _queryables: queryables,
            malformed,
            w: Writer::default(),
        })
    }

    /// The next goal accepted and not yet taken.
    pub fn next_goal(&mut self) -> Option<(GoalId, HandGoal)> {
        self.goals.pop().ok()
    }

    /// Goal requests that did not decode.
    pub fn malformed(&self) -> u64 {
        self.malformed.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// Publish feedback on goal `id` of `action`.
    pub fn feedback(
        &mut self,
        action: HandAction,
        id: &GoalId,
        f: &HandFeedback,
    ) -> Result<(), NetError> {
        let bytes = encode_feedback(id, f, &mut self.w).to_vec();
        match self.feedback.iter().find(|(a, _)| *a == action) {
            Some((_, p)) => p.put(bytes).wait().map_err(zerr("publishing feedback")),
            None => Ok(()),
        }
    }

    /// End goal `id`: answer the `get_result` requests waiting for it and keep the result for
    /// later ones.
    pub fn finish(&mut self, id: &GoalId, res: &HandResult) {
        let st = if res.success {
            status::SUCCEEDED
        } else {
            status::ABORTED
        };
        let bytes = encode_result(st, res, &mut self.w).to_vec();
        let mut board = self.board.lock().unwrap_or_else(PoisonError::into_inner);
        board.running.remove(id);
        let (now, later): (Vec<_>, Vec<_>) = board.waiting.drain(..).partition(|(g, _)| g == id);
        board.waiting = later;
        board.ended.push_back((*id, bytes.clone()));
        if board.ended.len() > KEPT_RESULTS {
            board.ended.pop_front();
        }
        drop(board);
        for (_, q) in now {
            let _ = q.reply(q.key_expr().clone(), bytes.clone()).wait();
        }
    }
}

/// The operator's end: send goals, watch their feedback, wait for their results.
pub struct HandClient {
    session: zenoh::Session,
    feedback: Arc<Mutex<VecDeque<(GoalId, HandFeedback)>>>,
    _subscribers: Vec<zenoh::pubsub::Subscriber<()>>,
    next: u64,
}

/// A `get_result` request on its way.
pub struct PendingResult {
    replies: zenoh::handlers::FifoChannelHandler<zenoh::query::Reply>,
    waited_s: f64,
}

impl PendingResult {
    /// The result, if it has come; an error if the request ended without one.
    pub fn poll(&self) -> Option<Result<(i8, HandResult), NetError>> {
        let no_answer = || NetError::NoRobot {
            at: "the hand's result".into(),
            waited_s: self.waited_s,
        };
        match self.replies.try_recv() {
            Ok(None) => None,
            Ok(Some(reply)) => Some(match reply.result() {
                Ok(s) => decode_result(&s.payload().to_bytes()).map_err(|e| NetError::Zenoh {
                    what: "the hand's result".into(),
                    why: e.to_string(),
                }),
                Err(_) => Err(no_answer()),
            }),
            // The channel closed: the request timed out or was refused on the way.
            Err(_) => Some(Err(no_answer())),
        }
    }
}

impl HandClient {
    /// Connect to the robot at `connect` as `who`.
    pub fn connect(connect: &str, who: &Credentials) -> Result<Self, NetError> {
        let c = zenoh::Config::from_json5(&config::client_config(connect, who)).map_err(|e| {
            NetError::Zenoh {
                what: "hand client: configuration".into(),
                why: e.to_string(),
            }
        })?;
        let session = zenoh::open(c)
            .wait()
            .map_err(zerr("hand client: opening the session"))?;
        let feedback = Arc::new(Mutex::new(VecDeque::new()));
        let mut subscribers = Vec::new();
        for action in HandAction::ALL {
            let f = feedback.clone();
            subscribers.push(
                session
                    .declare_subscriber(action.key("feedback"))
                    .callback(move |sample| {
                        if let Ok(m) = decode_feedback(&sample.payload().to_bytes()) {
                            let mut f = f.lock().unwrap_or_else(PoisonError::into_inner);
                            f.push_back(m);
                            if f.len() > 1024 {
                                f.pop_front();
                            }
                        }
                    })
                    .wait()
                    .map_err(zerr("subscribing to the hand's feedback"))?,
            );
        }
        Ok(Self {
            session,
            feedback,
            _subscribers: subscribers,
            next: 0,
        })
    }

    fn new_id(&mut self) -> GoalId {
        self.next += 1;
        let mut id = [0; 16];
        id[..8].copy_from_slice(&wall_ns().to_le_bytes());
        id[8..12].copy_from_slice(&std::process::id().to_le_bytes());
        id[12..].copy_from_slice(&(self.next as u32).to_le_bytes());
        id
    }

    /// Send `goal`; its id once the robot accepted it. Refused goals and a robot that does not
    /// answer within `timeout` (no hand there, or credentials that may not send goals) are
    /// errors.
    pub fn send(&mut self, goal: &HandGoal, timeout: Duration) -> Result<GoalId, NetError> {
        let id = self.new_id();
        let mut w = Writer::default();
        let replies = self
            .session
            .get(goal.action().key("send_goal"))
            .payload(encode_goal(&id, goal, &mut w).to_vec())
            .timeout(timeout)
            .wait()
            .map_err(zerr("sending a goal"))?;
        let refused = |why: &str| NetError::Zenoh {
            what: format!("the goal {goal:?}"),
            why: why.into(),
        };
        match replies.recv() {
            Ok(reply) => match reply.result() {
                Ok(s) => {
                    let bytes = s.payload().to_bytes();
                    let mut r = Reader::new(&bytes).map_err(|e| refused(&e.to_string()))?;
                    match r.u8() {
                        Ok(1) => Ok(id),
                        Ok(_) => Err(refused("not accepted (the robot's goal queue is full)")),
                        Err(e) => Err(refused(&e.to_string())),
                    }
                }
                Err(_) => Err(refused("the robot answered with an error")),
            },
            Err(_) => Err(NetError::NoRobot {
                at: format!(
                    "{} (a robot without --hand, or credentials that may not send goals)",
                    goal.action().key("send_goal")
                ),
                waited_s: timeout.as_secs_f64(),
            }),
        }
    }

    /// Ask for goal `id`'s result, waiting up to `timeout` for it to end.
    pub fn result(
        &self,
        action: HandAction,
        id: &GoalId,
        timeout: Duration,
    ) -> Result<PendingResult, NetError> {
        let mut w = Writer::default();
        w.start().u8_array(id);
        let replies = self
            .session
            .get(action.key("get_result"))
            .payload(w.bytes().to_vec())
            .timeout(timeout)
            .wait()
            .map_err(zerr("asking for a result"))?;
        Ok(PendingResult {
            replies,
            waited_s: timeout.as_secs_f64(),
        })
    }

    /// The feedback received since the last call, oldest first.
    pub fn feedback(&self) -> Vec<(GoalId, HandFeedback)> {
        self.feedback
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .drain(..)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn goals_feedback_and_results_round_trip_and_garbage_is_refused() {
        let mut w = Writer::default();
        let id: GoalId = std::array::from_fn(|k| k as u8 * 7);
        for goal in [
            HandGoal::Preshape {
                name: "cylinder-power".into(),
            },
            HandGoal::Grasp { torque_target: 0.2 },
        ] {
            let b = encode_goal(&id, &goal, &mut w).to_vec();
            assert_eq!(decode_goal(goal.action(), &b), Ok((id, goal.clone())));
            assert!(decode_goal(goal.action(), &b[..b.len() - 1]).is_err());
        }
        let f = HandFeedback {
            progress: 0.5,
            position: vec![0.1, 0.2],
            contact_torque: vec![0.0, 0.01],
            torque_joints: 3,
        };
        assert_eq!(
            decode_feedback(encode_feedback(&id, &f, &mut w)),
            Ok((id, f))
        );
        let r = HandResult {
            success: true,
            message: "holding".into(),
            position: vec![1.0],
            contact_torque: vec![0.1],
        };
        assert_eq!(
            decode_result(encode_result(status::SUCCEEDED, &r, &mut w)),
            Ok((status::SUCCEEDED, r))
        );
        assert!(decode_result(&[0, 1, 0, 0, 4]).is_err());
    }

    #[test]
    fn keys_follow_rmw_zenohs_action_layout() {
        assert_eq!(
            HandAction::Grasp.key("send_goal"),
            "0/gauntlet/hand/grasp/_action/send_goal/gauntlet_msgs::action::dds_::Grasp_SendGoal_/TypeHashNotSupported"
        );
        for a in HandAction::ALL {
            for part in ["send_goal", "get_result", "feedback"] {
                zenoh::key_expr::KeyExpr::try_from(a.key(part)).expect("valid");
            }
        }
    }
}
