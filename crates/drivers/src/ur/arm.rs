//! A UR arm over RTDE as an [`ArmDriver`]: state streamed at 500 Hz, joint velocities through
//! Gauntlet's `speedj` script, reconnection, and a stop when the link stalls — on both sides.
//!
//! A link thread owns the connection: it reads state packages into a sequence lock the control
//! loop reads without blocking, and writes the commands the loop hands it through a lock-free
//! ring. If the link drops it reconnects (every `retry_s`), sets the recipes up again and
//! re-sends the script. While it is down — or when no state has come for `stall_s` — every
//! `command` fails, so the supervisor's watchdog brings the loop to rest; on the robot, the
//! script stops the arm by itself once its sequence register stops changing (50 ms).

use std::io::Write;
use std::net::TcpStream;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use gauntlet_core::{ArmDriver, DriverError, JointState, JointVelocityCommand, SharedValues};

use super::client::RtdeClient;
use super::rtde::{Recipe, Reply, Value};
use super::script;

/// Where the robot is and how to drive it.
#[derive(Debug, Clone)]
pub struct UrOptions {
    /// Host name or address of the controller.
    pub host: String,
    /// RTDE port (30004).
    pub rtde_port: u16,
    /// Script port (30002).
    pub script_port: u16,
    /// State rate asked for, Hz (500 on an e-Series, 125 on a CB3).
    pub frequency: f64,
    /// `speedj` acceleration, rad/s².
    pub acceleration: f64,
    /// No state for this long and commands are refused, s.
    pub stall_s: f64,
    /// Time allowed for each step of the connection, s.
    pub timeout_s: f64,
    /// Wait between reconnection attempts, s.
    pub retry_s: f64,
}

impl UrOptions {
    /// The defaults for the controller at `host`.
    pub fn new(host: &str) -> Self {
        Self {
            host: host.to_owned(),
            rtde_port: super::rtde::PORT,
            script_port: 30_002,
            frequency: 500.0,
            acceleration: 2.0,
            stall_s: 0.1,
            timeout_s: 2.0,
            retry_s: 0.5,
        }
    }

    /// Options from a `ur://host[:rtde_port]` address.
    pub fn from_url(url: &str) -> Result<Self, String> {
        let rest = url
            .strip_prefix("ur://")
            .ok_or_else(|| format!("`{url}`: a UR robot is named ur://HOST[:RTDE_PORT]"))?;
        let (host, port) = match rest.rsplit_once(':') {
            Some((h, p)) => (
                h,
                p.parse::<u16>()
                    .map_err(|_| format!("`{url}`: port `{p}` is not a number 1…65535"))?,
            ),
            None => (rest, super::rtde::PORT),
        };
        if host.is_empty() {
            return Err(format!("`{url}`: no host"));
        }
        let mut o = Self::new(host);
        o.rtde_port = port;
        Ok(o)
    }
}

struct Link {
    /// t, q[6], qd[6] (one writer: the link thread).
    state: SharedValues<13>,
    connected: AtomicBool,
    /// Nanoseconds since the driver's epoch when the newest state arrived.
    last_state_ns: AtomicU64,
    connects: AtomicU64,
    stop: AtomicBool,
}

/// A UR robot driven over RTDE.
pub struct UrRtdeArm {
    name: String,
    link: Arc<Link>,
    commands: rtrb::Producer<[f64; 7]>,
    epoch: Instant,
    stall_s: f64,
    errors: rtrb::Consumer<String>,
    last_error: String,
    thread: Option<JoinHandle<()>>,
}

impl UrRtdeArm {
    /// Connect (waiting up to the options' time-out for the first state) and start the link
    /// thread. The first connection's failure is returned; later ones are retried.
    pub fn connect(options: UrOptions) -> Result<Self, DriverError> {
        let name = format!("ur://{}:{}", options.host, options.rtde_port);
        let stall_s = options.stall_s;
        let epoch = Instant::now();
        let mut session = Session::open(&options)?;
        let link = Arc::new(Link {
            state: SharedValues::default(),
            connected: AtomicBool::new(true),
            last_state_ns: AtomicU64::new(0),
            connects: AtomicU64::new(1),
            stop: AtomicBool::new(false),
        });
        // Wait for the first state so that `state()` is never the zero placeholder.
        let deadline = Instant::now() + Duration::from_secs_f64(options.timeout_s);
        loop {
            if session.pump(&link, epoch, None)? {
                break;
            }
            if Instant::now() > deadline {
                return Err(DriverError::Disconnected {
                    device: name,
                    reason: "connected, but no state package arrived".into(),
                });
            }
        }
        let (commands, mut rx) = rtrb::RingBuffer::new(64);
        let (mut etx, errors) = rtrb::RingBuffer::new(16);
        let l = link.clone();
        let thread = std::thread::Builder::new()
            .name(format!("gauntlet-ur {}", options.host))
            .spawn(move || {
                let mut session = Some(session);
                while !l.stop.load(Ordering::Relaxed) {
                    let Some(s) = session.as_mut() else {
                        std::thread::sleep(Duration::from_secs_f64(options.retry_s));
                        match Session::open(&options) {
                            Ok(s) => {
                                session = Some(s);
                                l.connects.fetch_add(1, Ordering::Relaxed);
                                l.connected.store(true, Ordering::Release);
                            }
                            Err(e) => {
                                let _ = etx.push(e.to_string());
                            }
                        }
                        continue;
                    };
                    if let Err(e) = s.pump(&l, epoch, Some(&mut rx)) {
                        l.connected.store(false, Ordering::Release);
                        let _ = etx.push(e.to_string());
                        session = None;
                    }
                }
                if let Some(s) = session.as_mut() {
                    // Mode 0: the script decelerates the arm now rather than in 50 ms.
                    let _ = s.write(&[0.0; 7], 0);
                }
            })
            .map_err(|e| DriverError::Disconnected {
                device: name.clone(),
                reason: format!("cannot start the link thread: {e}"),
            })?;
        Ok(Self {
            name,
            link,
            commands,
            epoch,
            stall_s,
            errors,
            last_error: String::new(),
            thread: Some(thread),
        })
    }

    /// Connections made so far (1 + reconnections).
    pub fn connections(&self) -> u64 {
        self.link.connects.load(Ordering::Relaxed)
    }

    /// Set how long without state before commands are refused, s.
    pub fn set_stall_s(&mut self, s: f64) {
        self.stall_s = s;
    }

    fn state_age_s(&self) -> f64 {
        let now = self.epoch.elapsed().as_nanos() as u64;
        now.saturating_sub(self.link.last_state_ns.load(Ordering::Acquire)) as f64 * 1e-9
    }
}

impl ArmDriver<6> for UrRtdeArm {
    fn state(&self) -> JointState<6> {
        JointState::from_packed(&self.link.state.read())
    }

    fn command(&mut self, command: &JointVelocityCommand<6>) -> Result<(), DriverError> {
        while let Ok(e) = self.errors.pop() {
            self.last_error = e;
        }
        if !self.link.connected.load(Ordering::Acquire) {
            return Err(DriverError::Disconnected {
                device: self.name.clone(),
                reason: format!("link down, reconnecting ({})", self.last_error),
            });
        }
        let age = self.state_age_s();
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
        let mut c = [0.0; 7];
        c[..6].copy_from_slice(command.velocity.as_slice());
        c[6] = 1.0;
        self.commands
            .push(c)
            .map_err(|_| DriverError::Disconnected {
                device: self.name.clone(),
                reason: "the link thread is not taking commands (64 queued)".into(),
            })
    }
}

impl Drop for UrRtdeArm {
    fn drop(&mut self) {
        self.link.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// One connection: the RTDE session, its recipes and the sequence counter.
struct Session {
    client: RtdeClient,
    outputs: Recipe,
    inputs: Recipe,
    acceleration: f64,
    seq: i32,
    values: Vec<Value>,
}

impl Session {
    fn open(o: &UrOptions) -> Result<Self, DriverError> {
        let timeout = Duration::from_secs_f64(o.timeout_s);
        let mut client = RtdeClient::connect(&format!("{}:{}", o.host, o.rtde_port), timeout)?;
        let outputs = client.setup_outputs(o.frequency, &["timestamp", "actual_q", "actual_qd"])?;
        let mut names = vec![script::seq_register(), script::mode_register()];
        names.extend((0..6).map(script::qd_register));
        names.push(script::acceleration_register());
        let inputs = client.setup_inputs(&names)?;
        let mut s = Self {
            client,
            outputs,
            inputs,
            acceleration: o.acceleration,
            seq: 0,
            values: Vec::new(),
        };
        // Stopped until the first command.
        s.write(&[0.0; 7], 0)?;
        s.client.start()?;
        let addr = format!("{}:{}", o.host, o.script_port);
        let mut script_port = TcpStream::connect_timeout(
            &addr
                .parse()
                .or_else(|_| {
                    std::net::ToSocketAddrs::to_socket_addrs(&addr)
                        .ok()
                        .and_then(|mut a| a.next())
                        .ok_or(())
                })
                .map_err(|()| DriverError::Disconnected {
                    device: addr.clone(),
                    reason: "cannot resolve the script port".into(),
                })?,
            timeout,
        )
        .map_err(|e| DriverError::Disconnected {
            device: addr.clone(),
            reason: format!("cannot connect to the script port: {e}"),
        })?;
        script_port
            .write_all(script::program().as_bytes())
            .map_err(|e| DriverError::Disconnected {
                device: addr,
                reason: format!("sending the script: {e}"),
            })?;
        Ok(s)
    }

    fn write(&mut self, c: &[f64; 7], mode: i32) -> Result<(), DriverError> {
        self.seq = self.seq.wrapping_add(1);
        let mut v = vec![Value::Int32(self.seq), Value::Int32(mode)];
        v.extend(c[..6].iter().map(|&x| Value::Double(x)));
        v.push(Value::Double(self.acceleration));
        self.client.send_inputs(&self.inputs, &v)
    }

    /// Read what has arrived (a few ms at most) and write what the loop queued; true if a state
    /// package was stored.
    fn pump(
        &mut self,
        link: &Link,
        epoch: Instant,
        commands: Option<&mut rtrb::Consumer<[f64; 7]>>,
    ) -> Result<bool, DriverError> {
        if let Some(rx) = commands {
            let mut newest = None;
            while let Ok(c) = rx.pop() {
                newest = Some(c);
            }
            if let Some(c) = newest {
                self.write(&c, 1)?;
            }
        }
        match self.client.recv(Duration::from_millis(1))? {
            Some(Reply::Data { recipe, payload }) if recipe == self.outputs.id => {
                self.outputs
                    .unpack(&payload, &mut self.values)
                    .map_err(|e| DriverError::BadData {
                        device: self.client.name().to_owned(),
                        reason: e,
                    })?;
                let mut v = [0.0; 13];
                if let [Value::Double(t), Value::Vector6d(q), Value::Vector6d(qd)] = self.values[..]
                {
                    v[0] = t;
                    v[1..7].copy_from_slice(&q);
                    v[7..13].copy_from_slice(&qd);
                }
                if v.iter().any(|x| !x.is_finite()) {
                    return Err(DriverError::BadData {
                        device: self.client.name().to_owned(),
                        reason: format!("non-finite state {v:?}"),
                    });
                }
                link.state.write(&v);
                link.last_state_ns
                    .store(epoch.elapsed().as_nanos() as u64, Ordering::Release);
                Ok(true)
            }
            _ => Ok(false),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn robot_urls_parse_or_say_what_is_wrong() {
        let o = UrOptions::from_url("ur://192.168.1.10").expect("host");
        assert_eq!((o.host.as_str(), o.rtde_port), ("192.168.1.10", 30_004));
        let o = UrOptions::from_url("ur://localhost:40004").expect("port");
        assert_eq!(o.rtde_port, 40_004);
        assert!(UrOptions::from_url("tcp://x").is_err());
        assert!(
            UrOptions::from_url("ur://x:port")
                .expect_err("bad")
                .contains("port")
        );
        assert!(UrOptions::from_url("ur://").is_err());
    }
}
