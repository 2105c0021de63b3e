//! The CyberGlove II binary protocol: commands, records, and a parser that re-synchronises.
//!
//! Facts from `REFERENCES.md` ("Data gloves") and the public asr-ros/asr_cyberglove_lib
//! (`gloveDevice.cc`, `gloveTypes.h`): a setter is the command byte and its value, answered by
//! the command byte and `0`; a query is `?` and the command byte, answered by `?`, the command
//! byte, the value and `0`. A record is the command that asked for it (`G` polled, `S`
//! streamed), one byte per enabled sensor (1…254: `0` never occurs), five time-stamp bytes when
//! enabled (`D 1`), the status byte when enabled (`U 1`), any error pairs (`e s` sampling too
//! fast, `e g` glove not plugged in) and a terminating `0`. Ctrl-C (`0x03`) stops a stream.

use thiserror::Error;

/// The most sensors a CyberGlove II reports.
pub const MAX_SENSORS: usize = 22;
/// Stops a stream (Ctrl-C).
pub const STOP: u8 = 0x03;
/// Restarts the glove's firmware (Ctrl-R).
pub const RESET: u8 = 0x12;
/// Asks for one record.
pub const POLL: u8 = b'G';
/// Starts streaming records.
pub const STREAM: u8 = b'S';
/// Time stamps on or off (`D 0|1`).
pub const TIMESTAMP: u8 = b'D';
/// Sensors enabled (`N n`).
pub const SENSORS_ENABLED: u8 = b'N';
/// Sensors the glove has (`? S`).
pub const SENSORS_TOTAL: u8 = b'S';
/// Sample period (`T` w1 w2: period = w1·w2 / 115 200 s, words little-endian).
pub const PERIOD: u8 = b'T';
/// Status byte on or off (`U 0|1`).
pub const STATUS: u8 = b'U';
/// The glove's serial clock the sample period counts in, Hz.
pub const PERIOD_CLOCK_HZ: f64 = 115_200.0;

/// Errors in what a glove sent or in how the protocol was asked to be used.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ProtocolError {
    /// A sensor count a CyberGlove II does not have.
    #[error("{0} sensors: a CyberGlove II has 18 or 22")]
    Sensors(usize),
    /// A sample period the glove's two 16-bit words cannot express.
    #[error("sample period {0} s is outside what the glove can time (1/115200 s … 37 000 s)")]
    Period(f64),
}

/// What a record holds, as set up by `N`, `D` and `U`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Format {
    /// Sensor bytes per record: 18 or 22.
    pub sensors: usize,
    /// Five time-stamp bytes follow the sensors.
    pub timestamp: bool,
    /// The status byte follows (the time stamp, if any).
    pub status: bool,
}

impl Format {
    /// Check the sensor count.
    pub fn validate(&self) -> Result<(), ProtocolError> {
        match self.sensors {
            18 | 22 => Ok(()),
            n => Err(ProtocolError::Sensors(n)),
        }
    }

    /// Bytes between the command byte and the terminator (without error pairs).
    pub fn body_len(&self) -> usize {
        self.sensors + if self.timestamp { 5 } else { 0 } + usize::from(self.status)
    }
}

/// One record from the glove.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Record {
    sensors: [u8; MAX_SENSORS],
    n: u8,
    timestamp: Option<u32>,
    status: Option<u8>,
    too_fast: bool,
    unplugged: bool,
}

impl Record {
    /// A record of `sensors` (what a double sends).
    pub fn new(sensors: &[u8], timestamp: Option<u32>, status: Option<u8>) -> Self {
        let mut s = [0; MAX_SENSORS];
        let n = sensors.len().min(MAX_SENSORS);
        s[..n].copy_from_slice(&sensors[..n]);
        Self {
            sensors: s,
            n: n as u8,
            timestamp,
            status,
            too_fast: false,
            unplugged: false,
        }
    }

    /// The sensor bytes, in the glove's order.
    pub fn sensors(&self) -> &[u8] {
        &self.sensors[..usize::from(self.n)]
    }
    /// The glove's time stamp (its own counter), if enabled.
    pub fn timestamp(&self) -> Option<u32> {
        self.timestamp
    }
    /// The status byte, if enabled.
    pub fn status(&self) -> Option<u8> {
        self.status
    }
    /// Status bit 0: the glove is plugged into its interface.
    pub fn glove_plugged(&self) -> Option<bool> {
        self.status.map(|s| s & 0x01 != 0)
    }
    /// Status bit 1: the wrist switch is on.
    pub fn wrist_switch(&self) -> Option<bool> {
        self.status.map(|s| s & 0x02 != 0)
    }
    /// The glove said `e s`: it cannot sample as fast as asked.
    pub fn too_fast(&self) -> bool {
        self.too_fast
    }
    /// The glove said `e g`: the glove is not plugged in (the values mean nothing).
    pub fn unplugged(&self) -> bool {
        self.unplugged
    }

    /// The record as the glove sends it, after `command` (`G` or `S`), in `format`.
    pub fn encode(&self, command: u8, format: Format, out: &mut Vec<u8>) {
        out.push(command);
        for i in 0..format.sensors {
            out.push(self.sensors.get(i).copied().unwrap_or(1).clamp(1, 254));
        }
        if format.timestamp {
            let b = self.timestamp.unwrap_or(0).to_le_bytes();
            // Zero bytes are sent as 1 with their bit set in the flag byte, so that a record
            // holds no 0 before its end (`gloveTypes.h`, `timeStamp_t`); bit 7 keeps the flag
            // byte itself non-zero.
            let flags = (0..4).fold(0x80u8, |f, i| if b[i] == 0 { f | 1 << i } else { f });
            out.push(flags);
            out.extend(b.iter().map(|&x| x.max(1)));
        }
        if format.status {
            out.push(self.status.unwrap_or(0));
        }
        if self.too_fast {
            out.extend([b'e', b's']);
        }
        if self.unplugged {
            out.extend([b'e', b'g']);
        }
        out.push(0);
    }

    /// Mark the record as carrying `e s` / `e g` (for doubles).
    pub fn with_errors(mut self, too_fast: bool, unplugged: bool) -> Self {
        self.too_fast = too_fast;
        self.unplugged = unplugged;
        self
    }
}

/// What the parser found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Event {
    /// A whole, valid record.
    Record(Record),
    /// An error reply outside a record: `e` and its code (`?` unknown command).
    ErrorReply(u8),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    /// Waiting for the record's command byte (or an `e` reply).
    Idle,
    /// Inside a record, `usize` body bytes read.
    Body(usize),
    /// After the body: error pairs or the terminator.
    Tail,
    /// After an `e` in the tail.
    TailError,
    /// After an `e` outside a record.
    ReplyCode,
    /// After an error reply's code: its terminator.
    ReplyEnd(u8),
}

/// Bytes in, records out; never panics and never allocates. After garbage, a dropped byte or a
/// record cut short it counts the damage and picks up again at the next record.
#[derive(Debug, Clone)]
pub struct StreamParser {
    format: Format,
    start: u8,
    state: State,
    body: [u8; MAX_SENSORS + 6],
    record: Record,
    garbage_bytes: u64,
    bad_records: u64,
}

impl StreamParser {
    /// A parser of records of `format` that begin with `start` (`G` or `S`).
    pub fn new(format: Format, start: u8) -> Self {
        Self {
            format,
            start,
            state: State::Idle,
            body: [0; MAX_SENSORS + 6],
            record: Record::new(&[], None, None),
            garbage_bytes: 0,
            bad_records: 0,
        }
    }

    /// Bytes skipped between records.
    pub fn garbage_bytes(&self) -> u64 {
        self.garbage_bytes
    }

    /// Records begun and abandoned (a sensor byte of 0 or 255, no terminator where one belongs).
    pub fn bad_records(&self) -> u64 {
        self.bad_records
    }

    /// Feed one byte; a whole record or reply comes out on the byte that ends it.
    pub fn push(&mut self, b: u8) -> Option<Event> {
        let f = self.format;
        match self.state {
            State::Idle => {
                if b == self.start {
                    self.state = State::Body(0);
                } else if b == b'e' {
                    self.state = State::ReplyCode;
                } else {
                    self.garbage_bytes += 1;
                }
                None
            }
            State::Body(i) => {
                if i < f.sensors && !(1..=254).contains(&b) {
                    // A 0 here is most likely the terminator of a record one byte short: the
                    // next byte starts the next record.
                    self.bad_records += 1;
                    self.state = State::Idle;
                    return None;
                }
                self.body[i] = b;
                if i + 1 == f.body_len() {
                    self.record = self.decode();
                    self.state = State::Tail;
                } else {
                    self.state = State::Body(i + 1);
                }
                None
            }
            State::Tail => match b {
                0 => {
                    self.state = State::Idle;
                    Some(Event::Record(self.record))
                }
                b'e' => {
                    self.state = State::TailError;
                    None
                }
                _ => {
                    self.bad_records += 1;
                    // A record one byte too long (garbage inside it) leaves this byte where
                    // the terminator belongs; if it is a record's start, start there.
                    self.state = if b == self.start {
                        State::Body(0)
                    } else {
                        State::Idle
                    };
                    None
                }
            },
            State::TailError => {
                match b {
                    b's' => self.record.too_fast = true,
                    b'g' => self.record.unplugged = true,
                    _ => {
                        self.bad_records += 1;
                        self.state = State::Idle;
                        return None;
                    }
                }
                self.state = State::Tail;
                None
            }
            State::ReplyCode => {
                self.state = State::ReplyEnd(b);
                None
            }
            State::ReplyEnd(code) => {
                self.state = State::Idle;
                if b == 0 {
                    Some(Event::ErrorReply(code))
                } else {
                    self.garbage_bytes += 3;
                    None
                }
            }
        }
    }

    fn decode(&self) -> Record {
        let f = self.format;
        let mut at = f.sensors;
        let timestamp = f.timestamp.then(|| {
            let flags = self.body[at];
            let mut b = [0u8; 4];
            for (i, x) in b.iter_mut().enumerate() {
                *x = if flags & (1 << i) != 0 {
                    0
                } else {
                    self.body[at + 1 + i]
                };
            }
            at += 5;
            u32::from_le_bytes(b)
        });
        let status = f.status.then(|| self.body[at]);
        Record::new(&self.body[..f.sensors], timestamp, status)
    }
}

/// A setter: the command byte and its one-byte value (`N 22`, `U 1`, `D 0`).
pub fn set(command: u8, value: u8) -> [u8; 2] {
    [command, value]
}

/// A one-byte query: `?` and the command byte (`? S` asks for the sensor count).
pub fn query(command: u8) -> [u8; 2] {
    [b'?', command]
}

/// The `T` command for a sample period in seconds: `T`, then two little-endian words whose
/// product over 115 200 is the period (`t 1152 1` is 100 Hz).
pub fn set_period(period_s: f64) -> Result<[u8; 5], ProtocolError> {
    let ticks = (period_s * PERIOD_CLOCK_HZ).round();
    if !(ticks >= 1.0 && ticks <= f64::from(u16::MAX) * f64::from(u16::MAX)) {
        return Err(ProtocolError::Period(period_s));
    }
    let ticks = ticks as u64;
    // The smallest second word that lets the first fit in 16 bits.
    let w2 = ticks.div_ceil(u64::from(u16::MAX)).max(1);
    let w1 = (ticks / w2) as u16;
    let (a, b) = (w1.to_le_bytes(), (w2 as u16).to_le_bytes());
    Ok([PERIOD, a[0], a[1], b[0], b[1]])
}

/// The period a `T` command's two words set, s.
pub fn period_of(words: [u8; 4]) -> f64 {
    let w1 = u16::from_le_bytes([words[0], words[1]]);
    let w2 = u16::from_le_bytes([words[2], words[3]]);
    f64::from(w1) * f64::from(w2) / PERIOD_CLOCK_HZ
}

#[cfg(test)]
mod tests {
    use super::*;

    const F22: Format = Format {
        sensors: 22,
        timestamp: true,
        status: true,
    };

    fn parse(format: Format, bytes: &[u8]) -> (Vec<Event>, StreamParser) {
        let mut p = StreamParser::new(format, b'S');
        let ev = bytes.iter().filter_map(|&b| p.push(b)).collect();
        (ev, p)
    }

    fn records(ev: &[Event]) -> Vec<Record> {
        ev.iter()
            .filter_map(|e| match e {
                Event::Record(r) => Some(*r),
                Event::ErrorReply(_) => None,
            })
            .collect()
    }

    #[test]
    fn a_record_round_trips_with_time_stamp_and_status() {
        let sensors: Vec<u8> = (10..32).collect();
        for ts in [0u32, 1, 0x0100_00FF, u32::MAX, 0x00FF_0000] {
            let r = Record::new(&sensors, Some(ts), Some(0x03)).with_errors(true, false);
            let mut bytes = Vec::new();
            r.encode(b'S', F22, &mut bytes);
            assert_eq!(bytes.len(), 1 + F22.body_len() + 2 + 1);
            assert!(!bytes[..bytes.len() - 1].contains(&0), "{bytes:?}");
            let (ev, p) = parse(F22, &bytes);
            assert_eq!(records(&ev), vec![r], "time stamp {ts:#x}");
            assert_eq!((p.garbage_bytes(), p.bad_records()), (0, 0));
        }
    }

    #[test]
    fn errors_in_the_tail_are_flags_of_the_record() {
        let mut bytes = Vec::new();
        Record::new(&[5; 18], None, Some(0))
            .with_errors(false, true)
            .encode(
                b'S',
                Format {
                    sensors: 18,
                    timestamp: false,
                    status: true,
                },
                &mut bytes,
            );
        let (ev, _) = parse(
            Format {
                sensors: 18,
                timestamp: false,
                status: true,
            },
            &bytes,
        );
        let r = records(&ev);
        assert!(r[0].unplugged() && !r[0].too_fast());
        assert_eq!(r[0].glove_plugged(), Some(false));
    }

    #[test]
    fn an_error_reply_outside_a_record_is_reported() {
        let (ev, _) = parse(F22, b"e?\0");
        assert_eq!(ev, vec![Event::ErrorReply(b'?')]);
    }

    fn stream(n: usize) -> Vec<u8> {
        let mut bytes = Vec::new();
        for k in 0..n {
            let s: Vec<u8> = (0..22).map(|i| (1 + (i * 7 + k * 3) % 250) as u8).collect();
            Record::new(&s, Some(k as u32 * 1000), Some(0x01)).encode(b'S', F22, &mut bytes);
        }
        bytes
    }

    #[test]
    fn a_dropped_byte_costs_one_record_and_no_more() {
        let len = 1 + F22.body_len() + 1;
        let whole = records(&parse(F22, &stream(10)).0);
        for cut in 0..len {
            let mut bytes = stream(10);
            bytes.remove(3 * len + cut);
            let (ev, _) = parse(F22, &bytes);
            let got = records(&ev);
            assert!(got.len() >= 8, "dropped byte {cut}: {} records", got.len());
            assert!(
                got.iter().all(|r| whole.contains(r)),
                "dropped byte {cut}: an invented record"
            );
        }
    }

    #[test]
    fn garbage_between_records_is_skipped_and_counted() {
        let mut bytes = stream(2);
        let one = bytes.len() / 2;
        bytes.splice(one..one, [0xFF, 0x00, 0x42, 0x99]);
        let (ev, p) = parse(F22, &bytes);
        assert_eq!(records(&ev).len(), 2);
        assert_eq!(p.garbage_bytes(), 4);
    }

    #[test]
    fn sample_periods_round_trip_through_the_two_words() {
        assert_eq!(set_period(0.01).expect("100 Hz"), [b'T', 0x80, 0x04, 1, 0]);
        for p in [1.0 / 115_200.0, 0.001, 0.011, 1.0, 600.0] {
            let c = set_period(p).expect("in range");
            // Within half a tick of the glove's clock (and the split into two words).
            let err = (period_of([c[1], c[2], c[3], c[4]]) - p).abs();
            assert!(err <= 0.5 / PERIOD_CLOCK_HZ + p * 1e-4, "{p}: {err}");
        }
        for bad in [0.0, -1.0, f64::NAN, 1e9] {
            assert!(set_period(bad).is_err(), "{bad}");
        }
    }
}
