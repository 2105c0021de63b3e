//! The CyberGlove II driver: a serial port, the set-up handshake, polled or streamed records.

use std::io::{ErrorKind, Read, Write};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use gauntlet_core::{DriverError, GloveSample, Hand};
use gauntlet_runtime::Device;

use super::protocol::{self, Event, Format, StreamParser};
use super::{Record, layout};

/// How records are asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// `S`: the glove sends records at its sample period until told to stop.
    Stream,
    /// `G`: one record per request (the loop's own pace; slower: a round trip per sample).
    Poll,
}

/// How to set the glove up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// The hand it is worn on.
    pub hand: Hand,
    /// Streamed or polled records.
    pub mode: Mode,
    /// Sample period when streaming, s (`T`); the default 0.01 s is 100 Hz.
    pub period_s: f64,
    /// Ask for the glove's time stamp (`D 1`).
    pub timestamp: bool,
    /// Ask for the status byte (`U 1`: glove plugged in, wrist switch).
    pub status: bool,
    /// No record for this long means the glove has gone, s.
    pub silent_after_s: f64,
    /// Time allowed for each set-up reply, s.
    pub reply_timeout_s: f64,
}

impl Options {
    /// Streaming at 100 Hz with the status byte, as a teleoperation loop wants it.
    pub fn new(hand: Hand) -> Self {
        Self {
            hand,
            mode: Mode::Stream,
            period_s: 0.01,
            timestamp: false,
            status: true,
            silent_after_s: 1.0,
            reply_timeout_s: 0.5,
        }
    }
}

/// Counters a running driver keeps, readable from any thread.
#[derive(Debug, Default)]
pub struct GloveStats {
    /// Valid records delivered.
    pub records: AtomicU64,
    /// Bytes skipped between records.
    pub garbage_bytes: AtomicU64,
    /// Records abandoned part-way (a dropped or corrupted byte).
    pub bad_records: AtomicU64,
    /// Records flagged `e s` (sampling faster than the glove can).
    pub too_fast: AtomicU64,
    /// The wrist switch in the newest record's status byte.
    pub wrist_switch: AtomicBool,
}

/// A CyberGlove II on a serial port.
pub struct CyberGlove {
    port: Box<dyn serialport::SerialPort>,
    name: String,
    options: Options,
    format: Format,
    parser: StreamParser,
    buf: [u8; 256],
    at: usize,
    len: usize,
    last: Instant,
    stats: Arc<GloveStats>,
}

impl CyberGlove {
    /// Open `path` at 115 200 baud 8N1, ask the glove how many sensors it has, set it up and
    /// (when streaming) start the stream. Every failure names the port and the step.
    pub fn open(path: &str, options: Options) -> Result<Self, DriverError> {
        let port = serialport::new(path, 115_200)
            .data_bits(serialport::DataBits::Eight)
            .parity(serialport::Parity::None)
            .stop_bits(serialport::StopBits::One)
            .timeout(Duration::from_millis(20))
            .open()
            .map_err(|e| DriverError::Disconnected {
                device: path.to_owned(),
                reason: format!("cannot open the serial port: {e}"),
            })?;
        let format = Format {
            sensors: 22,
            timestamp: options.timestamp,
            status: options.status,
        };
        let start = match options.mode {
            Mode::Stream => protocol::STREAM,
            Mode::Poll => protocol::POLL,
        };
        let mut glove = Self {
            port,
            name: path.to_owned(),
            options,
            format,
            parser: StreamParser::new(format, start),
            buf: [0; 256],
            at: 0,
            len: 0,
            last: Instant::now(),
            stats: Arc::default(),
        };
        glove.set_up()?;
        Ok(glove)
    }

    fn set_up(&mut self) -> Result<(), DriverError> {
        // Stop a stream left running by an earlier program, and drop what it sent.
        self.send(&[protocol::STOP], "stop")?;
        std::thread::sleep(Duration::from_millis(30));
        let _ = self.port.clear(serialport::ClearBuffer::Input);
        self.len = 0;
        let total = self.ask_byte(protocol::SENSORS_TOTAL, "sensor count (? S)")?;
        self.format.sensors = usize::from(total);
        self.format
            .validate()
            .map_err(|e| self.bad(format!("{e} (it answered ? S)")))?;
        self.setter(&protocol::set(protocol::SENSORS_ENABLED, total), "N")?;
        self.setter(
            &protocol::set(protocol::STATUS, u8::from(self.format.status)),
            "U",
        )?;
        self.setter(
            &protocol::set(protocol::TIMESTAMP, u8::from(self.format.timestamp)),
            "D",
        )?;
        if self.options.mode == Mode::Stream {
            let t = protocol::set_period(self.options.period_s)
                .map_err(|e| self.bad(format!("option period_s: {e}")))?;
            self.setter(&t, "T")?;
            self.send(&[protocol::STREAM], "S")?;
        }
        let start = match self.options.mode {
            Mode::Stream => protocol::STREAM,
            Mode::Poll => protocol::POLL,
        };
        self.parser = StreamParser::new(self.format, start);
        self.last = Instant::now();
        Ok(())
    }

    /// The record format the glove was set up with.
    pub fn format(&self) -> Format {
        self.format
    }

    /// The driver's counters.
    pub fn stats(&self) -> Arc<GloveStats> {
        self.stats.clone()
    }

    fn bad(&self, reason: String) -> DriverError {
        DriverError::BadData {
            device: self.name.clone(),
            reason,
        }
    }

    fn gone(&self, reason: String) -> DriverError {
        DriverError::Disconnected {
            device: self.name.clone(),
            reason,
        }
    }

    fn send(&mut self, bytes: &[u8], what: &str) -> Result<(), DriverError> {
        self.port
            .write_all(bytes)
            .and_then(|()| self.port.flush())
            .map_err(|e| self.gone(format!("writing `{what}`: {e}")))
    }

    /// The next byte, waiting until `deadline`.
    fn byte(&mut self, deadline: Instant) -> Result<Option<u8>, DriverError> {
        loop {
            if self.at < self.len {
                self.at += 1;
                return Ok(Some(self.buf[self.at - 1]));
            }
            if Instant::now() >= deadline {
                return Ok(None);
            }
            match self.port.read(&mut self.buf) {
                Ok(0) => return Err(self.gone("the port reached end of file".into())),
                Ok(n) => (self.at, self.len) = (0, n),
                Err(e) if e.kind() == ErrorKind::TimedOut || e.kind() == ErrorKind::Interrupted => {
                }
                Err(e) => return Err(self.gone(format!("reading: {e}"))),
            }
        }
    }

    /// Read exactly `want.len()` reply bytes and compare; an `e` reply is a refusal.
    fn expect(&mut self, want: &[u8], what: &str) -> Result<(), DriverError> {
        let deadline = Instant::now() + Duration::from_secs_f64(self.options.reply_timeout_s);
        let mut got = Vec::with_capacity(want.len());
        while got.len() < want.len() {
            match self.byte(deadline)? {
                Some(b) => got.push(b),
                None => {
                    return Err(self.gone(format!(
                        "no answer to `{what}` within {} s (got {got:?})",
                        self.options.reply_timeout_s
                    )));
                }
            }
            if got.first() == Some(&b'e') && got.len() == 2 {
                return Err(DriverError::Refused {
                    device: self.name.clone(),
                    reason: format!("the glove answered `e {}` to `{what}`", got[1] as char),
                });
            }
        }
        if got != want {
            return Err(self.bad(format!("answer to `{what}` was {got:?}, expected {want:?}")));
        }
        Ok(())
    }

    fn setter(&mut self, command: &[u8], what: &str) -> Result<(), DriverError> {
        self.send(command, what)?;
        self.expect(&[command[0], 0], what)
    }

    fn ask_byte(&mut self, command: u8, what: &str) -> Result<u8, DriverError> {
        self.send(&protocol::query(command), what)?;
        self.expect(&[b'?', command], what)?;
        let deadline = Instant::now() + Duration::from_secs_f64(self.options.reply_timeout_s);
        let value = self
            .byte(deadline)?
            .ok_or_else(|| self.gone(format!("no value in the answer to `{what}`")))?;
        self.expect(&[0], what)?;
        Ok(value)
    }

    fn sample(&mut self, record: &Record, now: f64) -> Result<GloveSample, DriverError> {
        if record.unplugged() {
            return Err(
                self.gone("the glove is not plugged into its interface (it answered `e g`)".into())
            );
        }
        if record.too_fast() {
            self.stats.too_fast.fetch_add(1, Ordering::Relaxed);
        }
        if let Some(w) = record.wrist_switch() {
            self.stats.wrist_switch.store(w, Ordering::Relaxed);
        }
        self.stats.records.fetch_add(1, Ordering::Relaxed);
        self.last = Instant::now();
        Ok(GloveSample::new(
            self.options.hand,
            now,
            layout::channels(record),
        ))
    }
}

impl Device for CyberGlove {
    type Sample = GloveSample;

    fn name(&self) -> String {
        self.name.clone()
    }

    fn read(&mut self, now: &dyn Fn() -> f64) -> Result<Option<GloveSample>, DriverError> {
        if self.options.mode == Mode::Poll && self.at >= self.len {
            self.send(&[protocol::POLL], "G")?;
        }
        let deadline = Instant::now() + Duration::from_millis(50);
        while let Some(b) = self.byte(deadline)? {
            let event = self.parser.push(b);
            self.stats
                .garbage_bytes
                .store(self.parser.garbage_bytes(), Ordering::Relaxed);
            self.stats
                .bad_records
                .store(self.parser.bad_records(), Ordering::Relaxed);
            match event {
                Some(Event::Record(r)) => return self.sample(&r, now()).map(Some),
                Some(Event::ErrorReply(code)) => {
                    return Err(DriverError::Refused {
                        device: self.name.clone(),
                        reason: format!("the glove answered `e {}` while sampling", code as char),
                    });
                }
                None => {}
            }
        }
        if self.last.elapsed().as_secs_f64() > self.options.silent_after_s {
            return Err(self.gone(format!(
                "no record for {:.2} s (limit {} s)",
                self.last.elapsed().as_secs_f64(),
                self.options.silent_after_s
            )));
        }
        Ok(None)
    }
}

impl Drop for CyberGlove {
    fn drop(&mut self) {
        if self.options.mode == Mode::Stream {
            // Best effort: the port may already be gone, and nothing is left to tell.
            let _ = self.port.write_all(&[protocol::STOP]);
        }
    }
}
