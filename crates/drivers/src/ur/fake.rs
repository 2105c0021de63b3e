//! A fake UR controller: dashboard server (29999), script port (30002) and RTDE (30004), backed
//! by the simulated UR3e, so that a driver — Gauntlet's or anyone's — can be tested end to end
//! without a robot.
//!
//! What it is and is not: RTDE is served in full (version 2 handshake, output recipes at any
//! frequency up to 500 Hz, input recipes with `IN_USE`, start/pause, data both ways). The
//! dashboard answers the common commands the way the real one words them. The script port takes
//! a program, but the fake does not interpret URScript: it recognises Gauntlet's own `speedj`
//! script by its first comment line and runs the same loop natively at 500 Hz (read the input
//! registers, `speedj` toward them with the requested acceleration, `stopj` when the sequence
//! register stops changing); any other program is logged and reported as running, and moves
//! nothing.

use std::collections::BTreeMap;
use std::f64::consts::FRAC_PI_2;
use std::io::{BufRead, BufReader, ErrorKind, Read, Write};
use std::net::{IpAddr, SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use gauntlet_core::{ArmDriver, JointVelocityCommand};
use gauntlet_sim::SimArm;
use nalgebra::SVector;

use super::rtde::{self, Recipe, Reply, Request, Value};
use super::script::{self, SCRIPT_MARKER};
use super::vars;

/// The controller's tick, s (an e-Series runs at 500 Hz).
pub const TICK_S: f64 = 0.002;

/// How to start a fake controller.
#[derive(Debug, Clone)]
pub struct FakeUrConfig {
    /// Address to listen on.
    pub ip: IpAddr,
    /// Dashboard port (29999 on a robot; 0 picks a free one).
    pub dashboard_port: u16,
    /// Script port (30002 on a robot).
    pub script_port: u16,
    /// RTDE port (30004 on a robot).
    pub rtde_port: u16,
    /// Joint positions at start, rad.
    pub q0: [f64; 6],
    /// Controller version reported by `v`.
    pub version: [u32; 4],
    /// Run the physics faster or slower than the wall clock (1 = real time).
    pub speed: f64,
}

impl Default for FakeUrConfig {
    fn default() -> Self {
        Self {
            ip: IpAddr::from([127, 0, 0, 1]),
            dashboard_port: 29_999,
            script_port: 30_002,
            rtde_port: rtde::PORT,
            q0: [0.0, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, 0.0],
            version: [5, 11, 1, 108_318],
            speed: 1.0,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Program {
    None,
    /// Gauntlet's speedj loop, run natively.
    Speedj,
    /// Some other program: reported running, moves nothing.
    Foreign,
}

struct World {
    arm: SimArm<6>,
    t: f64,
    program: Program,
    playing: bool,
    registers: BTreeMap<String, Value>,
    claimed_inputs: BTreeMap<String, u64>,
    qd_target: [f64; 6],
    qd_cmd: [f64; 6],
    last_seq: i32,
    stale_ticks: u32,
    stops: u64,
    log: Vec<String>,
}

struct Shared {
    world: Mutex<World>,
    stop: AtomicBool,
    /// Bumped to close every RTDE connection (a cable pull).
    generation: AtomicU64,
    next_client: AtomicU64,
    version: [u32; 4],
}

impl Shared {
    fn world(&self) -> MutexGuard<'_, World> {
        self.world.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

/// A running fake controller; dropped, it stops.
pub struct FakeUr {
    shared: Arc<Shared>,
    dashboard: SocketAddr,
    script: SocketAddr,
    rtde: SocketAddr,
    threads: Vec<JoinHandle<()>>,
}

impl FakeUr {
    /// Bind the three ports and start the controller.
    pub fn start(config: &FakeUrConfig) -> std::io::Result<Self> {
        let bind = |port: u16| {
            let l = TcpListener::bind((config.ip, port))?;
            l.set_nonblocking(true)?;
            Ok::<_, std::io::Error>(l)
        };
        let (dash, scr, rt) = (
            bind(config.dashboard_port)?,
            bind(config.script_port)?,
            bind(config.rtde_port)?,
        );
        let shared = Arc::new(Shared {
            world: Mutex::new(World {
                arm: SimArm::ur3e(SVector::from(config.q0)),
                t: 0.0,
                program: Program::None,
                playing: false,
                registers: BTreeMap::new(),
                claimed_inputs: BTreeMap::new(),
                qd_target: [0.0; 6],
                qd_cmd: [0.0; 6],
                last_seq: i32::MIN,
                stale_ticks: 0,
                stops: 0,
                log: Vec::new(),
            }),
            stop: AtomicBool::new(false),
            generation: AtomicU64::new(0),
            next_client: AtomicU64::new(1),
            version: config.version,
        });
        let addrs = (dash.local_addr()?, scr.local_addr()?, rt.local_addr()?);
        let mut threads = Vec::new();
        let spawn = |name: &str, f: Box<dyn FnOnce() + Send>| {
            std::thread::Builder::new()
                .name(format!("gauntlet-fake-ur {name}"))
                .spawn(f)
        };
        let s = shared.clone();
        let speed = config.speed.max(1e-3);
        threads.push(spawn("physics", Box::new(move || physics(&s, speed)))?);
        for (name, listener, serve) in [
            ("dashboard", dash, dashboard as fn(TcpStream, &Arc<Shared>)),
            ("script", scr, script_port),
            ("rtde", rt, rtde_client),
        ] {
            let s = shared.clone();
            threads.push(spawn(
                name,
                Box::new(move || accept(&listener, &s, serve, name)),
            )?);
        }
        Ok(Self {
            shared,
            dashboard: addrs.0,
            script: addrs.1,
            rtde: addrs.2,
            threads,
        })
    }

    /// Where the dashboard server listens.
    pub fn dashboard_addr(&self) -> SocketAddr {
        self.dashboard
    }
    /// Where the script port listens.
    pub fn script_addr(&self) -> SocketAddr {
        self.script
    }
    /// Where RTDE listens.
    pub fn rtde_addr(&self) -> SocketAddr {
        self.rtde
    }

    /// The simulated arm's joint positions and velocities now.
    pub fn joints(&self) -> ([f64; 6], [f64; 6]) {
        let w = self.shared.world();
        let s = w.arm.state();
        (s.position.into(), s.velocity.into())
    }

    /// The joint velocities the controller commands its joints now (`target_qd`), rad/s.
    pub fn commanded_qd(&self) -> [f64; 6] {
        self.shared.world().qd_cmd
    }

    /// Simulated seconds since start.
    pub fn time(&self) -> f64 {
        self.shared.world().t
    }

    /// Times the script's watchdog stopped the arm because its registers went stale.
    pub fn watchdog_stops(&self) -> u64 {
        self.shared.world().stops
    }

    /// What the controller logged (programs received, dashboard commands, refusals).
    pub fn log(&self) -> Vec<String> {
        self.shared.world().log.clone()
    }

    /// Close every RTDE connection now, as a pulled cable would; the listener stays up, so
    /// clients can reconnect.
    pub fn drop_rtde_clients(&self) {
        self.shared.generation.fetch_add(1, Ordering::Relaxed);
    }

    /// Whether a program is playing.
    pub fn playing(&self) -> bool {
        self.shared.world().playing
    }
}

impl Drop for FakeUr {
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::Relaxed);
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

fn accept(
    listener: &TcpListener,
    shared: &Arc<Shared>,
    serve: fn(TcpStream, &Arc<Shared>),
    name: &str,
) {
    let mut clients: Vec<JoinHandle<()>> = Vec::new();
    while !shared.stop.load(Ordering::Relaxed) {
        match listener.accept() {
            Ok((stream, _)) => {
                let s = shared.clone();
                let n = shared.next_client.fetch_add(1, Ordering::Relaxed);
                if let Ok(t) = std::thread::Builder::new()
                    .name(format!("gauntlet-fake-ur {name} {n}"))
                    .spawn(move || {
                        let _ = stream.set_nonblocking(false);
                        serve(stream, &s);
                    })
                {
                    clients.push(t);
                }
            }
            Err(e) if e.kind() == ErrorKind::WouldBlock => {
                std::thread::sleep(Duration::from_millis(5));
            }
            Err(_) => std::thread::sleep(Duration::from_millis(5)),
        }
        clients.retain(|t| !t.is_finished());
    }
    for t in clients {
        let _ = t.join();
    }
}

fn physics(shared: &Shared, speed: f64) {
    let start = Instant::now();
    let mut ticks: u64 = 0;
    while !shared.stop.load(Ordering::Relaxed) {
        let due = start + Duration::from_secs_f64(ticks as f64 * TICK_S / speed);
        let now = Instant::now();
        if now < due {
            std::thread::sleep(due - now);
            continue;
        }
        ticks += 1;
        let mut w = shared.world();
        if w.program == Program::Speedj && w.playing {
            w.speedj_tick();
        } else {
            w.qd_target = [0.0; 6];
            w.ramp(script::STOP_ACCELERATION);
        }
        let command = JointVelocityCommand {
            t: w.t,
            input_t: w.t,
            velocity: SVector::from(w.qd_cmd),
        };
        // The simulated arm refuses only non-finite commands, which the ramp never makes.
        let _ = w.arm.command(&command);
        w.arm.advance(TICK_S);
        w.t += TICK_S;
    }
}

impl World {
    fn reg_f64(&self, name: &str) -> f64 {
        match self.registers.get(name) {
            Some(Value::Double(x)) => *x,
            _ => 0.0,
        }
    }

    fn reg_i32(&self, name: &str) -> i32 {
        match self.registers.get(name) {
            Some(Value::Int32(x)) => *x,
            _ => 0,
        }
    }

    /// One tick of the script's loop: what Gauntlet's URScript does, natively.
    fn speedj_tick(&mut self) {
        let seq = self.reg_i32(&script::seq_register());
        if seq == self.last_seq {
            self.stale_ticks += 1;
        } else {
            self.stale_ticks = 0;
            self.last_seq = seq;
        }
        let run = self.reg_i32(&script::mode_register()) == 1;
        let stale = self.stale_ticks > script::STALE_TICKS;
        if stale && self.stale_ticks == script::STALE_TICKS + 1 {
            self.stops += 1;
        }
        let (target, a) = if run && !stale {
            let qd: [f64; 6] = std::array::from_fn(|j| self.reg_f64(&script::qd_register(j)));
            let a = self.reg_f64(&script::acceleration_register());
            if qd.iter().all(|v| v.is_finite()) && a.is_finite() && a > 0.0 {
                (qd, a)
            } else {
                ([0.0; 6], script::STOP_ACCELERATION)
            }
        } else {
            ([0.0; 6], script::STOP_ACCELERATION)
        };
        self.qd_target = target;
        self.ramp(a);
    }

    /// `speedj`/`stopj`: every joint's commanded velocity moves toward the target at `a`.
    fn ramp(&mut self, a: f64) {
        let dv = a * TICK_S;
        for j in 0..6 {
            let d = (self.qd_target[j] - self.qd_cmd[j]).clamp(-dv, dv);
            self.qd_cmd[j] += d;
        }
    }

    fn output(&self, name: &str, kind: rtde::ValueType) -> Value {
        let s = self.arm.state();
        let q: [f64; 6] = s.position.into();
        let qd: [f64; 6] = s.velocity.into();
        let running = self.playing && self.program != Program::None;
        match name {
            "timestamp" => Value::Double(self.t),
            "actual_q" | "target_q" => Value::Vector6d(q),
            "actual_qd" => Value::Vector6d(qd),
            "target_qd" => Value::Vector6d(self.qd_cmd),
            "robot_mode" => Value::Int32(7),
            "safety_mode" | "safety_status" => Value::Int32(1),
            "joint_mode" => Value::Vector6Int32([253; 6]),
            "runtime_state" => Value::Uint32(if running { 2 } else { 1 }),
            // Bit 0 powered on, bit 1 program running.
            "robot_status_bits" => Value::Uint32(1 | if running { 2 } else { 0 }),
            // Bit 0 normal mode.
            "safety_status_bits" => Value::Uint32(1),
            "speed_scaling" | "target_speed_fraction" => Value::Double(1.0),
            "actual_main_voltage" | "actual_robot_voltage" => Value::Double(48.0),
            "joint_temperatures" => Value::Vector6d([30.0; 6]),
            _ => self
                .registers
                .get(name)
                .copied()
                .unwrap_or_else(|| Value::zero(kind)),
        }
    }
}

/// One RTDE client.
fn rtde_client(mut stream: TcpStream, shared: &Arc<Shared>) {
    let id = shared.next_client.fetch_add(1, Ordering::Relaxed);
    // Non-blocking with short sleeps: a socket read time-out is rounded up to the kernel's
    // tick (4–8 ms here), far too coarse for a 500 Hz stream.
    let _ = stream.set_nonblocking(true);
    let _ = stream.set_nodelay(true);
    let mut buf: Vec<u8> = Vec::new();
    let mut chunk = [0u8; 4096];
    let mut out = Vec::new();
    let mut outputs: Option<(Recipe, f64)> = None;
    let mut inputs: Vec<Recipe> = Vec::new();
    let mut streaming = false;
    let mut next_send = Instant::now();
    let mut values = Vec::new();
    let mut payload = Vec::new();
    let generation = shared.generation.load(Ordering::Relaxed);
    'client: while !shared.stop.load(Ordering::Relaxed)
        && shared.generation.load(Ordering::Relaxed) == generation
    {
        match stream.read(&mut chunk) {
            Ok(0) => break,
            Ok(n) => buf.extend(&chunk[..n]),
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {
                let wait = next_send.saturating_duration_since(Instant::now());
                std::thread::sleep(
                    wait.clamp(Duration::from_micros(100), Duration::from_micros(500)),
                );
            }
            Err(_) => break,
        }
        loop {
            let (kind, body, used) = match rtde::split(&buf) {
                Ok(Some(p)) => p,
                Ok(None) => break,
                Err(e) => {
                    shared
                        .world()
                        .log
                        .push(format!("rtde client {id}: {e}; closing"));
                    break 'client;
                }
            };
            let request = Request::decode(kind, body);
            let reply = match request {
                Ok(r) => answer(
                    r,
                    shared,
                    id,
                    &mut outputs,
                    &mut inputs,
                    &mut streaming,
                    &mut values,
                ),
                Err(e) => {
                    shared.world().log.push(format!("rtde client {id}: {e}"));
                    Some(Reply::Text {
                        level: 0,
                        text: e.to_string(),
                        source: "fake-ur".into(),
                    })
                }
            };
            buf.drain(..used);
            if let Some(r) = reply {
                r.encode(&mut out);
                if stream.write_all(&out).is_err() {
                    break 'client;
                }
            }
        }
        if let (true, Some((recipe, hz))) = (streaming, &outputs) {
            let now = Instant::now();
            if now >= next_send {
                next_send += Duration::from_secs_f64(1.0 / hz);
                if next_send < now {
                    next_send = now + Duration::from_secs_f64(1.0 / hz);
                }
                {
                    let w = shared.world();
                    values.clear();
                    for (n, t) in recipe.names.iter().zip(&recipe.types) {
                        values.push(w.output(n, *t));
                    }
                }
                if recipe.pack(&values, &mut payload).is_ok() {
                    Reply::Data {
                        recipe: recipe.id,
                        payload: std::mem::take(&mut payload),
                    }
                    .encode(&mut out);
                    if stream.write_all(&out).is_err() {
                        break;
                    }
                }
            }
        }
    }
    let mut w = shared.world();
    w.claimed_inputs.retain(|_, c| *c != id);
}

#[allow(clippy::too_many_arguments)]
fn answer(
    request: Request,
    shared: &Shared,
    client: u64,
    outputs: &mut Option<(Recipe, f64)>,
    inputs: &mut Vec<Recipe>,
    streaming: &mut bool,
    values: &mut Vec<Value>,
) -> Option<Reply> {
    Some(match request {
        Request::ProtocolVersion(v) => Reply::ProtocolVersion(v == 2 || v == 1),
        Request::ControllerVersion => Reply::ControllerVersion(shared.version),
        Request::SetupOutputs { frequency, names } => {
            let types: Vec<String> = names
                .iter()
                .map(|n| {
                    vars::output_type(n)
                        .map_or("NOT_FOUND", |t| t.name())
                        .to_owned()
                })
                .collect();
            let missing: Vec<&String> = names
                .iter()
                .zip(&types)
                .filter(|(_, t)| *t == "NOT_FOUND")
                .map(|(n, _)| n)
                .collect();
            let ok = missing.is_empty() && frequency > 0.0 && frequency <= 500.0;
            if !missing.is_empty() {
                shared.world().log.push(format!(
                    "rtde client {client}: outputs not found: {missing:?}"
                ));
            }
            let recipe = if ok { 1 } else { 0 };
            if ok && let Ok(r) = Recipe::from_reply(recipe, &names, &types) {
                *outputs = Some((r, frequency));
            }
            Reply::SetupOutputs { recipe, types }
        }
        Request::SetupInputs(names) => {
            let mut w = shared.world();
            let types: Vec<String> = names
                .iter()
                .map(|n| match vars::input_type(n) {
                    None => "NOT_FOUND".to_owned(),
                    Some(_) if w.claimed_inputs.get(n).is_some_and(|c| *c != client) => {
                        "IN_USE".to_owned()
                    }
                    Some(t) => t.name().to_owned(),
                })
                .collect();
            let bad = types.iter().any(|t| t == "NOT_FOUND" || t == "IN_USE");
            if bad {
                let refused: Vec<String> = names
                    .iter()
                    .zip(&types)
                    .filter(|(_, t)| *t == "NOT_FOUND" || *t == "IN_USE")
                    .map(|(n, t)| format!("{n} {t}"))
                    .collect();
                w.log
                    .push(format!("rtde client {client}: inputs refused: {refused:?}"));
                return Some(Reply::SetupInputs { recipe: 0, types });
            }
            for n in &names {
                w.claimed_inputs.insert(n.clone(), client);
            }
            let id = 2 + inputs.len().min(250) as u8;
            match Recipe::from_reply(id, &names, &types) {
                Ok(r) => {
                    inputs.push(r);
                    Reply::SetupInputs { recipe: id, types }
                }
                Err(_) => Reply::SetupInputs { recipe: 0, types },
            }
        }
        Request::Start => {
            *streaming = outputs.is_some() || !inputs.is_empty();
            Reply::Start(*streaming)
        }
        Request::Pause => {
            *streaming = false;
            Reply::Pause(true)
        }
        Request::Data { recipe, payload } => {
            let Some(r) = inputs.iter().find(|r| r.id == recipe) else {
                shared.world().log.push(format!(
                    "rtde client {client}: data for unknown recipe {recipe}"
                ));
                return None;
            };
            match r.unpack(&payload, values) {
                Ok(()) => {
                    let mut w = shared.world();
                    for (n, v) in r.names.iter().zip(values.iter()) {
                        w.registers.insert(n.clone(), *v);
                    }
                }
                Err(e) => shared
                    .world()
                    .log
                    .push(format!("rtde client {client}: {e}")),
            }
            return None;
        }
        Request::Text(t) => {
            shared
                .world()
                .log
                .push(format!("rtde client {client} says: {t}"));
            return None;
        }
    })
}

/// The script port: a program arrives as text and runs when its `end` does.
fn script_port(stream: TcpStream, shared: &Arc<Shared>) {
    let _ = stream.set_read_timeout(Some(Duration::from_millis(50)));
    let mut text = String::new();
    let mut reader = BufReader::new(stream);
    while !shared.stop.load(Ordering::Relaxed) {
        let mut line = String::new();
        match reader.read_line(&mut line) {
            Ok(0) => break,
            Ok(_) => {
                text.push_str(&line);
                if line.trim_end() == "end" && text.trim_start().starts_with("def ") {
                    run_program(&std::mem::take(&mut text), shared);
                }
            }
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {}
            Err(_) => break,
        }
    }
    if !text.trim().is_empty() {
        run_program(&text, shared);
    }
}

fn run_program(text: &str, shared: &Shared) {
    let mut w = shared.world();
    let ours = text
        .lines()
        .nth(1)
        .is_some_and(|l| l.trim() == SCRIPT_MARKER);
    w.program = if ours {
        Program::Speedj
    } else {
        Program::Foreign
    };
    w.playing = true;
    w.last_seq = i32::MIN;
    w.stale_ticks = 0;
    let first = text.lines().next().unwrap_or_default().to_owned();
    w.log.push(if ours {
        format!(
            "script port: running Gauntlet's speedj loop ({} bytes)",
            text.len()
        )
    } else {
        format!(
            "script port: received `{first}` ({} bytes): not interpreted (the fake runs only \
             Gauntlet's speedj script); reported as running",
            text.len()
        )
    });
}

/// The dashboard server: one text command per line, one reply line each.
fn dashboard(stream: TcpStream, shared: &Arc<Shared>) {
    let _ = stream.set_read_timeout(Some(Duration::from_millis(50)));
    let Ok(mut writer) = stream.try_clone() else {
        return;
    };
    if writer
        .write_all(b"Connected: Universal Robots Dashboard Server\n")
        .is_err()
    {
        return;
    }
    let mut reader = BufReader::new(stream);
    while !shared.stop.load(Ordering::Relaxed) {
        let mut line = String::new();
        match reader.read_line(&mut line) {
            Ok(0) => break,
            Ok(_) => {
                let cmd = line.trim();
                let reply = dashboard_reply(cmd, shared);
                shared
                    .world()
                    .log
                    .push(format!("dashboard: `{cmd}` → `{reply}`"));
                if writer.write_all(format!("{reply}\n").as_bytes()).is_err() || cmd == "quit" {
                    break;
                }
            }
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {}
            Err(_) => break,
        }
    }
}

fn dashboard_reply(cmd: &str, shared: &Shared) -> String {
    let mut w = shared.world();
    let running = w.playing && w.program != Program::None;
    match cmd {
        "robotmode" => "Robotmode: RUNNING".into(),
        "power on" => "Powering on".into(),
        "power off" => "Powering off".into(),
        "brake release" => "Brake releasing".into(),
        "play" if w.program == Program::None => "Failed to execute: play".into(),
        "play" => {
            w.playing = true;
            "Starting program".into()
        }
        "stop" => {
            w.playing = false;
            "Stopped".into()
        }
        "pause" => {
            w.playing = false;
            "Pausing program".into()
        }
        "running" => format!("Program running: {running}"),
        "programState" if running => "PLAYING gauntlet".into(),
        "programState" => "STOPPED <unnamed>".into(),
        "is in remote control" => "true".into(),
        "safetystatus" => "Safetystatus: NORMAL".into(),
        "safetymode" => "Safetymode: NORMAL".into(),
        "PolyscopeVersion" => format!(
            "URSoftware {}.{}.{}.{} (fake-ur)",
            shared.version[0], shared.version[1], shared.version[2], shared.version[3]
        ),
        "get robot model" => "UR3".into(),
        "get serial number" => "20260000000".into(),
        "close popup" => "closing popup".into(),
        "close safety popup" => "closing safety popup".into(),
        "unlock protective stop" => "Protective stop releasing".into(),
        "quit" => "Disconnected".into(),
        other => format!("could not understand: '{other}'"),
    }
}
