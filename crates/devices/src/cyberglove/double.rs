//! A CyberGlove II double on a pseudo-terminal pair: the driver opens the pair's device path as
//! it would open `/dev/ttyUSB0`, and this side answers as the glove's firmware does.

use std::collections::VecDeque;
use std::io::{ErrorKind, Read, Write};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use serialport::{SerialPort, TTYPort};

use super::protocol::{self, Format, MAX_SENSORS, Record};

/// Damage done to the next record the double sends.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Fault {
    /// These bytes go out before the record.
    Garbage(Vec<u8>),
    /// The record's byte at this index is not sent.
    DropByte(usize),
}

#[derive(Debug)]
struct Shared {
    posture: Mutex<[u8; MAX_SENSORS]>,
    faults: Mutex<VecDeque<Fault>>,
    unplugged: AtomicBool,
    too_fast: AtomicBool,
    wrist: AtomicBool,
    vanish: AtomicBool,
    records: AtomicU64,
    commands: Mutex<Vec<u8>>,
}

/// A simulated CyberGlove II answering on a pseudo-terminal.
pub struct GloveDouble {
    path: String,
    shared: Arc<Shared>,
    thread: Option<JoinHandle<()>>,
}

struct Firmware {
    sensors: usize,
    format: Format,
    streaming: bool,
    period: Duration,
    next: Instant,
    epoch: Instant,
    refuse: Option<u8>,
}

impl GloveDouble {
    /// A glove with `sensors` sensors (18 or 22) that answers `e ?` to the command byte
    /// `refuse`, if given (to test refusals).
    pub fn spawn(sensors: usize, refuse: Option<u8>) -> std::io::Result<Self> {
        let (mut master, slave) = TTYPort::pair()?;
        let path = slave
            .name()
            .ok_or_else(|| std::io::Error::other("the pseudo-terminal has no name"))?;
        drop(slave);
        master.set_timeout(Duration::from_millis(2))?;
        let shared = Arc::new(Shared {
            posture: Mutex::new([128; MAX_SENSORS]),
            faults: Mutex::default(),
            unplugged: AtomicBool::new(false),
            too_fast: AtomicBool::new(false),
            wrist: AtomicBool::new(false),
            vanish: AtomicBool::new(false),
            records: AtomicU64::new(0),
            commands: Mutex::default(),
        });
        let s = shared.clone();
        let thread = std::thread::Builder::new()
            .name("gauntlet-cyberglove-double".into())
            .spawn(move || {
                let now = Instant::now();
                let mut fw = Firmware {
                    sensors,
                    format: Format {
                        sensors,
                        timestamp: false,
                        status: false,
                    },
                    streaming: false,
                    period: Duration::from_millis(10),
                    next: now,
                    epoch: now,
                    refuse,
                };
                fw.run(&mut master, &s);
            })?;
        Ok(Self {
            path,
            shared,
            thread: Some(thread),
        })
    }

    /// The device path a driver opens.
    pub fn path(&self) -> &str {
        &self.path
    }

    /// The sensor bytes the glove reports from now on (1…254; others are clamped into it).
    pub fn set_posture(&self, sensors: &[u8]) {
        let mut p = self
            .shared
            .posture
            .lock()
            .unwrap_or_else(PoisonError::into_inner);
        for (d, s) in p.iter_mut().zip(sensors) {
            *d = (*s).clamp(1, 254);
        }
    }

    /// Damage the next record sent.
    pub fn inject(&self, fault: Fault) {
        self.shared
            .faults
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .push_back(fault);
    }

    /// Report the glove as unplugged from its interface (`e g`) or plugged in again.
    pub fn unplug(&self, unplugged: bool) {
        self.shared.unplugged.store(unplugged, Ordering::Relaxed);
    }

    /// Flag records `e s` (sampling too fast).
    pub fn too_fast(&self, on: bool) {
        self.shared.too_fast.store(on, Ordering::Relaxed);
    }

    /// Set the wrist switch (status bit 1).
    pub fn wrist_switch(&self, on: bool) {
        self.shared.wrist.store(on, Ordering::Relaxed);
    }

    /// The device goes away: its end of the pseudo-terminal closes.
    pub fn vanish(&mut self) {
        self.shared.vanish.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }

    /// Records sent so far.
    pub fn records_sent(&self) -> u64 {
        self.shared.records.load(Ordering::Relaxed)
    }

    /// Every command byte received so far.
    pub fn commands(&self) -> Vec<u8> {
        self.shared
            .commands
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .clone()
    }
}

impl Drop for GloveDouble {
    fn drop(&mut self) {
        self.vanish();
    }
}

impl Firmware {
    fn run(&mut self, port: &mut TTYPort, s: &Shared) {
        let mut input: VecDeque<u8> = VecDeque::new();
        let mut buf = [0u8; 64];
        while !s.vanish.load(Ordering::Relaxed) {
            match port.read(&mut buf) {
                Ok(n) => {
                    input.extend(&buf[..n]);
                    s.commands
                        .lock()
                        .unwrap_or_else(PoisonError::into_inner)
                        .extend(&buf[..n]);
                }
                Err(e) if e.kind() == ErrorKind::TimedOut => {}
                // Nobody has the other end open yet (EIO on a pty master): keep waiting.
                Err(_) => std::thread::sleep(Duration::from_millis(2)),
            }
            let mut out = Vec::new();
            while self.command(&mut input, &mut out, s) {}
            if self.streaming && Instant::now() >= self.next {
                self.next += self.period;
                if self.next < Instant::now() {
                    self.next = Instant::now() + self.period;
                }
                self.record(protocol::STREAM, &mut out, s);
            }
            if !out.is_empty() && port.write_all(&out).is_err() {
                std::thread::sleep(Duration::from_millis(2));
            }
        }
    }

    /// Act on one whole command at the front of `input`; false if there is none yet.
    fn command(&mut self, input: &mut VecDeque<u8>, out: &mut Vec<u8>, s: &Shared) -> bool {
        let Some(&c) = input.front() else {
            return false;
        };
        let need = match c {
            b'?' | b'N' | b'U' | b'D' => 2,
            protocol::PERIOD => 5,
            _ => 1,
        };
        if input.len() < need {
            return false;
        }
        let cmd: Vec<u8> = input.drain(..need).collect();
        if Some(c) == self.refuse || (c == b'?' && Some(cmd[1]) == self.refuse) {
            out.extend([b'e', b'?', 0]);
            return true;
        }
        match c {
            protocol::STOP => self.streaming = false,
            protocol::RESET => {
                self.streaming = false;
                self.format = Format {
                    sensors: self.sensors,
                    timestamp: false,
                    status: false,
                };
            }
            protocol::STREAM => {
                self.streaming = true;
                self.next = Instant::now();
            }
            protocol::POLL => self.record(protocol::POLL, out, s),
            b'?' => {
                let value = match cmd[1] {
                    protocol::SENSORS_TOTAL => Some(self.sensors as u8),
                    protocol::SENSORS_ENABLED => Some(self.format.sensors as u8),
                    protocol::STATUS => Some(u8::from(self.format.status)),
                    protocol::TIMESTAMP => Some(u8::from(self.format.timestamp)),
                    _ => None,
                };
                match value {
                    Some(v) => out.extend([b'?', cmd[1], v, 0]),
                    None => out.extend([b'e', b'?', 0]),
                }
            }
            b'N' => {
                if usize::from(cmd[1]) == self.sensors {
                    self.format.sensors = self.sensors;
                    out.extend([b'N', 0]);
                } else {
                    out.extend([b'e', b'?', 0]);
                }
            }
            b'U' => {
                self.format.status = cmd[1] != 0;
                out.extend([b'U', 0]);
            }
            b'D' => {
                self.format.timestamp = cmd[1] != 0;
                out.extend([b'D', 0]);
            }
            protocol::PERIOD => {
                let p = protocol::period_of([cmd[1], cmd[2], cmd[3], cmd[4]]);
                self.period = Duration::from_secs_f64(p.max(1e-4));
                out.extend([protocol::PERIOD, 0]);
            }
            _ => out.extend([b'e', b'?', 0]),
        }
        true
    }

    fn record(&mut self, start: u8, out: &mut Vec<u8>, s: &Shared) {
        let posture = *s.posture.lock().unwrap_or_else(PoisonError::into_inner);
        let plugged = !s.unplugged.load(Ordering::Relaxed);
        let status = u8::from(plugged)
            | if s.wrist.load(Ordering::Relaxed) {
                2
            } else {
                0
            };
        let ms = self.epoch.elapsed().as_millis() as u32;
        let record = Record::new(&posture[..self.sensors], Some(ms), Some(status))
            .with_errors(s.too_fast.load(Ordering::Relaxed), !plugged);
        let mut bytes = Vec::new();
        record.encode(start, self.format, &mut bytes);
        let fault = s
            .faults
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .pop_front();
        match fault {
            Some(Fault::Garbage(g)) => out.extend(g),
            Some(Fault::DropByte(i)) if i < bytes.len() => {
                bytes.remove(i);
            }
            Some(Fault::DropByte(_)) | None => {}
        }
        out.extend(bytes);
        s.records.fetch_add(1, Ordering::Relaxed);
    }
}
