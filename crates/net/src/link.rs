//! The two ends: the robot's link (commands in, states and status out, the collision-check
//! queryable) and the operator's arm (an [`ArmDriver`] whose robot is across the network).

use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};

use gauntlet_core::{ArmDriver, DriverError, JointState, JointVelocityCommand, SharedValues};
use gauntlet_record::cdr::Writer;
use zenoh::Wait;

use crate::config::{self, Credentials};
use crate::msg::{
    CommandMsg, JointStateMsg, StatusMsg, decode_check_reply, decode_check_request,
    encode_check_reply, encode_check_request, wall_ns,
};
use crate::{NetError, keys};

fn open(config: &str, what: &str) -> Result<zenoh::Session, NetError> {
    let c = zenoh::Config::from_json5(config).map_err(|e| NetError::Zenoh {
        what: format!("{what}: configuration"),
        why: e.to_string(),
    })?;
    zenoh::open(c).wait().map_err(|e| NetError::Zenoh {
        what: format!("{what}: opening the session"),
        why: e.to_string(),
    })
}

fn zerr(what: &str) -> impl Fn(zenoh::Error) -> NetError + '_ {
    move |e| NetError::Zenoh {
        what: what.to_owned(),
        why: e.to_string(),
    }
}

/// A command as the robot received it: the message, and when it arrived (wall ns).
pub type Received = (CommandMsg, u64);

/// The robot's end.
pub struct RobotLink {
    session: zenoh::Session,
    states: zenoh::pubsub::Publisher<'static>,
    status: zenoh::pubsub::Publisher<'static>,
    commands: rtrb::Consumer<Received>,
    malformed: Arc<AtomicU64>,
    overflow: Arc<AtomicU64>,
    _subscriber: zenoh::pubsub::Subscriber<()>,
    _queryable: zenoh::query::Queryable<()>,
    w: Writer,
}

impl RobotLink {
    /// Listen on `listen` (e.g. `tcp/0.0.0.0:7447`), peers authenticated against `dictionary`;
    /// `check` answers collision-check queries for a configuration (valid, and why not).
    pub fn open(
        listen: &str,
        dictionary: &std::path::Path,
        check: impl Fn(&[f64]) -> (bool, String) + Send + Sync + 'static,
    ) -> Result<Self, NetError> {
        if !dictionary.exists() {
            return Err(NetError::Credentials {
                path: dictionary.to_owned(),
                why: "no such file (make one with `gauntlet keys`)".into(),
            });
        }
        let session = open(&config::robot_config(listen, dictionary), "robot")?;
        let states = session
            .declare_publisher(keys::joint_states())
            .congestion_control(zenoh::qos::CongestionControl::Drop)
            .wait()
            .map_err(zerr("declaring the joint-state publisher"))?;
        let status = session
            .declare_publisher(keys::status())
            .wait()
            .map_err(zerr("declaring the status publisher"))?;
        let (tx, commands) = rtrb::RingBuffer::new(256);
        let tx = Mutex::new(tx);
        let malformed = Arc::new(AtomicU64::new(0));
        let overflow = Arc::new(AtomicU64::new(0));
        let (m, o) = (malformed.clone(), overflow.clone());
        let subscriber = session
            .declare_subscriber(keys::command())
            .callback(move |sample| {
                let at = wall_ns();
                match CommandMsg::decode(&sample.payload().to_bytes()) {
                    Ok(c) => {
                        let mut tx = tx.lock().unwrap_or_else(PoisonError::into_inner);
                        if tx.push((c, at)).is_err() {
                            o.fetch_add(1, Ordering::Relaxed);
                        }
                    }
                    Err(_) => {
                        m.fetch_add(1, Ordering::Relaxed);
                    }
                }
            })
            .wait()
            .map_err(zerr("declaring the command subscriber"))?;
        let queryable = session
            .declare_queryable(keys::check())
            .callback(move |query| {
                let mut w = Writer::default();
                let answer = match query.payload().map(|p| decode_check_request(&p.to_bytes())) {
                    Some(Ok(q)) => {
                        let (ok, why) = check(&q);
                        encode_check_reply(ok, &why, &mut w).to_vec()
                    }
                    Some(Err(e)) => {
                        encode_check_reply(false, &format!("bad request: {e}"), &mut w).to_vec()
                    }
                    None => {
                        encode_check_reply(false, "no configuration in the query", &mut w).to_vec()
                    }
                };
                // A requester that has gone cannot be answered; nothing else to do.
                let _ = query.reply(query.key_expr().clone(), answer).wait();
            })
            .wait()
            .map_err(zerr("declaring the collision-check queryable"))?;
        Ok(Self {
            session,
            states,
            status,
            commands,
            malformed,
            overflow,
            _subscriber: subscriber,
            _queryable: queryable,
            w: Writer::default(),
        })
    }

    /// The next command received and not yet taken.
    pub fn poll_command(&mut self) -> Option<Received> {
        self.commands.pop().ok()
    }

    /// Commands that did not decode.
    pub fn malformed(&self) -> u64 {
        self.malformed.load(Ordering::Relaxed)
    }

    /// Commands lost because the loop did not take them (256 queued).
    pub fn overflowed(&self) -> u64 {
        self.overflow.load(Ordering::Relaxed)
    }

    /// Publish the joint state.
    pub fn publish_state(&mut self, s: &JointStateMsg) -> Result<(), NetError> {
        let bytes = s.encode(&mut self.w).to_vec();
        self.states
            .put(bytes)
            .wait()
            .map_err(zerr("publishing the joint state"))
    }

    /// Publish the status.
    pub fn publish_status(&mut self, s: &StatusMsg) -> Result<(), NetError> {
        let bytes = s.encode(&mut self.w).to_vec();
        self.status
            .put(bytes)
            .wait()
            .map_err(zerr("publishing the status"))
    }

    /// Serve the hand's actions (preshape, grasp) on this link.
    pub fn hand_server(&self) -> Result<crate::HandServer, NetError> {
        crate::HandServer::declare(&self.session)
    }

    /// The session's own id, for logs.
    pub fn id(&self) -> String {
        self.session.zid().to_string()
    }
}

/// What the operator's end shares with its subscriber callbacks.
#[derive(Default)]
struct Seen {
    /// t (wall s), q[6], qd[6].
    state: SharedValues<13>,
    last_state_ns: AtomicU64,
    epoch: AtomicU32,
    halted: AtomicBool,
    states: AtomicU64,
}

/// The operator's end: an arm whose robot runs in another process, perhaps on another machine.
pub struct ZenohArm {
    session: zenoh::Session,
    commands: zenoh::pubsub::Publisher<'static>,
    seen: Arc<Seen>,
    _subs: [zenoh::pubsub::Subscriber<()>; 2],
    seq: u32,
    stall_s: f64,
    /// Wall ns minus scenario ns, fixed at the first command (the run is paced in real time).
    offset_ns: Option<i128>,
    name: String,
    w: Writer,
}

impl ZenohArm {
    /// Connect to the robot at `connect` (e.g. `tcp/192.168.1.20:7447`) as `who`, and wait up
    /// to `timeout` for its first state.
    pub fn connect(connect: &str, who: &Credentials, timeout: Duration) -> Result<Self, NetError> {
        let session = open(
            &config::client_config(connect, who),
            &format!("zenoh {connect}"),
        )?;
        let seen = Arc::new(Seen::default());
        let s1 = seen.clone();
        let states = session
            .declare_subscriber(keys::joint_states())
            .callback(move |sample| {
                if let Ok(m) = JointStateMsg::decode(&sample.payload().to_bytes())
                    && m.position.len() == 6
                    && m.velocity.len() == 6
                {
                    let mut v = [0.0; 13];
                    v[0] = m.stamp_ns as f64 * 1e-9;
                    v[1..7].copy_from_slice(&m.position);
                    v[7..13].copy_from_slice(&m.velocity);
                    s1.state.write(&v);
                    s1.last_state_ns.store(wall_ns(), Ordering::Release);
                    s1.states.fetch_add(1, Ordering::Relaxed);
                }
            })
            .wait()
            .map_err(zerr("subscribing to the joint states"))?;
        let s2 = seen.clone();
        let status = session
            .declare_subscriber(keys::status())
            .callback(move |sample| {
                if let Ok(m) = StatusMsg::decode(&sample.payload().to_bytes()) {
                    s2.epoch.store(m.epoch, Ordering::Release);
                    s2.halted.store(m.halted, Ordering::Release);
                }
            })
            .wait()
            .map_err(zerr("subscribing to the status"))?;
        let commands = session
            .declare_publisher(keys::command())
            .congestion_control(zenoh::qos::CongestionControl::Drop)
            .express(true)
            .wait()
            .map_err(zerr("declaring the command publisher"))?;
        let deadline = Instant::now() + timeout;
        while seen.states.load(Ordering::Relaxed) == 0 || seen.epoch.load(Ordering::Relaxed) == 0 {
            if Instant::now() > deadline {
                return Err(NetError::NoRobot {
                    at: connect.to_owned(),
                    waited_s: timeout.as_secs_f64(),
                });
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        Ok(Self {
            session,
            commands,
            seen,
            _subs: [states, status],
            seq: 0,
            stall_s: 0.1,
            offset_ns: None,
            name: format!("zenoh robot at {connect}"),
            w: Writer::default(),
        })
    }

    /// Ask the robot whether configuration `q` is valid (seed 002's collision-check service).
    pub fn check(&self, q: &[f64], timeout: Duration) -> Result<(bool, String), NetError> {
        let mut w = Writer::default();
        let replies = self
            .session
            .get(keys::check())
            .payload(encode_check_request(q, &mut w).to_vec())
            .timeout(timeout)
            .wait()
            .map_err(zerr("asking a collision check"))?;
        match replies.recv() {
            Ok(reply) => match reply.result() {
                Ok(sample) => {
                    decode_check_reply(&sample.payload().to_bytes()).map_err(|e| NetError::Zenoh {
                        what: "the collision-check answer".into(),
                        why: e.to_string(),
                    })
                }
                Err(e) => Err(NetError::Zenoh {
                    what: "the collision check".into(),
                    why: format!("{:?}", e.payload().to_bytes()),
                }),
            },
            Err(_) => Err(NetError::NoRobot {
                at: "collision check".into(),
                waited_s: timeout.as_secs_f64(),
            }),
        }
    }

    /// The robot's epoch and whether it is halted, as last seen.
    pub fn robot_status(&self) -> (u32, bool) {
        (
            self.seen.epoch.load(Ordering::Acquire),
            self.seen.halted.load(Ordering::Acquire),
        )
    }
}

impl ArmDriver<6> for ZenohArm {
    fn state(&self) -> JointState<6> {
        JointState::from_packed(&self.seen.state.read())
    }

    fn command(&mut self, command: &JointVelocityCommand<6>) -> Result<(), DriverError> {
        let now = wall_ns();
        let age = now.saturating_sub(self.seen.last_state_ns.load(Ordering::Acquire)) as f64 * 1e-9;
        if age > self.stall_s {
            return Err(DriverError::Disconnected {
                device: self.name.clone(),
                reason: format!("no state for {age:.3} s (limit {} s)", self.stall_s),
            });
        }
        if let Some(j) = command.first_non_finite() {
            return Err(DriverError::Refused {
                device: self.name.clone(),
                reason: format!("joint {} velocity {}", j + 1, command.velocity[j]),
            });
        }
        let offset = *self
            .offset_ns
            .get_or_insert(now as i128 - (command.t * 1e9).round() as i128);
        let input_ns = (offset + (command.input_t * 1e9).round() as i128).max(0) as u64;
        self.seq = self.seq.wrapping_add(1);
        let msg = CommandMsg {
            sent_ns: now,
            input_ns: input_ns.min(now),
            seq: self.seq,
            epoch: self.seen.epoch.load(Ordering::Acquire),
            velocity: command.velocity.iter().copied().collect(),
        };
        let bytes = msg.encode(&mut self.w).to_vec();
        self.commands
            .put(bytes)
            .wait()
            .map_err(|e| DriverError::Disconnected {
                device: self.name.clone(),
                reason: e.to_string(),
            })
    }
}
