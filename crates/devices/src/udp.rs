//! A glove or a wrist tracker streaming over UDP: one datagram per sample, numbered and stamped.
//!
//! This is the shape a MANUS, phone or motion-capture bridge can send from any language; every
//! number is little-endian.
//!
//! `GLV1` (20 + 4n bytes): magic `GLV1` · version `1` (u8) · hand (u8: 0 left, 1 right) ·
//! channel count n (u8, 1…20, in Gauntlet's channel order) · flags (u8, 0) · sequence (u32) ·
//! sender time (f64, s) · n values (f32, the glove's raw units).
//!
//! `TRK1` (76 bytes): magic `TRK1` · version `1` · tracker id (u8) · flags (u8: bit 0 clutch
//! held) · reserved (u8, 0) · sequence (u32) · sender time (f64, s) · x y z (f64, m) ·
//! qx qy qz qw (f64, a unit quaternion).
//!
//! The receiver keeps only what is newer than what it has: a duplicate or a datagram that
//! arrives after a later one is dropped and counted (a stale sample is never used after a fresh
//! one), and gaps in the sequence count as lost. A sequence that jumps back by more than
//! [`RESTART_GAP`] is a sender that restarted, and is followed.

use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};

use gauntlet_core::{DriverError, GLOVE_CHANNELS, GloveSample, Hand, TrackerSample};
use gauntlet_runtime::Device;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};

/// A backwards jump in sequence numbers larger than this is a sender's restart.
pub const RESTART_GAP: u32 = 1000;
/// Length of a `TRK1` datagram.
pub const TRACKER_LEN: usize = 76;
const HEADER: usize = 20;

/// A datagram that is not a valid sample.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PacketError {
    /// Shorter than its header or than its values need.
    #[error("{len} bytes: too short for a {kind} datagram of {need}")]
    Short {
        /// `GLV1` or `TRK1`.
        kind: &'static str,
        /// Bytes received.
        len: usize,
        /// Bytes needed.
        need: usize,
    },
    /// Wrong magic or version.
    #[error("not a {kind} datagram version 1 (starts {head:02x?})")]
    Header {
        /// `GLV1` or `TRK1`.
        kind: &'static str,
        /// Its first five bytes.
        head: [u8; 5],
    },
    /// A field out of range.
    #[error("{field} = {value}: {why}")]
    Field {
        /// Which field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        why: &'static str,
    },
}

/// A glove sample as it travels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlovePacket {
    /// Sequence number.
    pub seq: u32,
    /// Sender's time stamp, s.
    pub sent_s: f64,
    /// The hand.
    pub hand: Hand,
    /// Channels carried (the rest are 0).
    pub channels: usize,
    /// Values in channel order.
    pub values: [f64; GLOVE_CHANNELS],
}

/// A tracker pose as it travels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackerPacket {
    /// Sequence number.
    pub seq: u32,
    /// Sender's time stamp, s.
    pub sent_s: f64,
    /// Which tracker.
    pub id: u8,
    /// Clutch held.
    pub clutch: bool,
    /// The pose.
    pub pose: Isometry3<f64>,
}

fn header(bytes: &[u8], magic: &[u8; 4], kind: &'static str) -> Result<(u32, f64), PacketError> {
    if bytes.len() < HEADER {
        return Err(PacketError::Short {
            kind,
            len: bytes.len(),
            need: HEADER,
        });
    }
    if &bytes[..4] != magic || bytes[4] != 1 {
        let mut head = [0; 5];
        head.copy_from_slice(&bytes[..5]);
        return Err(PacketError::Header { kind, head });
    }
    let seq = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
    let sent_s = f64_at(bytes, 12);
    if !sent_s.is_finite() {
        return Err(PacketError::Field {
            field: "time",
            value: sent_s,
            why: "must be finite",
        });
    }
    Ok((seq, sent_s))
}

fn f64_at(b: &[u8], at: usize) -> f64 {
    let mut x = [0; 8];
    x.copy_from_slice(&b[at..at + 8]);
    f64::from_le_bytes(x)
}

/// Parse a `GLV1` datagram.
pub fn parse_glove(bytes: &[u8]) -> Result<GlovePacket, PacketError> {
    let (seq, sent_s) = header(bytes, b"GLV1", "GLV1")?;
    let hand = match bytes[5] {
        0 => Hand::Left,
        1 => Hand::Right,
        h => {
            return Err(PacketError::Field {
                field: "hand",
                value: f64::from(h),
                why: "must be 0 (left) or 1 (right)",
            });
        }
    };
    let n = usize::from(bytes[6]);
    if !(1..=GLOVE_CHANNELS).contains(&n) {
        return Err(PacketError::Field {
            field: "channel count",
            value: n as f64,
            why: "must be 1…20",
        });
    }
    let need = HEADER + 4 * n;
    if bytes.len() != need {
        return Err(PacketError::Short {
            kind: "GLV1",
            len: bytes.len(),
            need,
        });
    }
    let mut values = [0.0; GLOVE_CHANNELS];
    for (i, v) in values.iter_mut().take(n).enumerate() {
        let at = HEADER + 4 * i;
        let x = f32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
        if !x.is_finite() {
            return Err(PacketError::Field {
                field: "glove value",
                value: f64::from(x),
                why: "must be finite",
            });
        }
        *v = f64::from(x);
    }
    Ok(GlovePacket {
        seq,
        sent_s,
        hand,
        channels: n,
        values,
    })
}

/// Encode a `GLV1` datagram (what a bridge, or a test, sends).
pub fn encode_glove(p: &GlovePacket, out: &mut Vec<u8>) {
    out.clear();
    out.extend(b"GLV1");
    let n = p.channels.clamp(1, GLOVE_CHANNELS);
    out.extend([1, u8::from(p.hand == Hand::Right), n as u8, 0]);
    out.extend(p.seq.to_le_bytes());
    out.extend(p.sent_s.to_le_bytes());
    for v in &p.values[..n] {
        out.extend((*v as f32).to_le_bytes());
    }
}

/// Parse a `TRK1` datagram.
pub fn parse_tracker(bytes: &[u8]) -> Result<TrackerPacket, PacketError> {
    let (seq, sent_s) = header(bytes, b"TRK1", "TRK1")?;
    if bytes.len() != TRACKER_LEN {
        return Err(PacketError::Short {
            kind: "TRK1",
            len: bytes.len(),
            need: TRACKER_LEN,
        });
    }
    let v: [f64; 7] = std::array::from_fn(|i| f64_at(bytes, HEADER + 8 * i));
    if let Some(bad) = v.iter().find(|x| !x.is_finite()) {
        return Err(PacketError::Field {
            field: "pose",
            value: *bad,
            why: "must be finite",
        });
    }
    let q = Quaternion::new(v[6], v[3], v[4], v[5]);
    let norm = q.norm();
    if (norm - 1.0).abs() > 1e-3 {
        return Err(PacketError::Field {
            field: "quaternion norm",
            value: norm,
            why: "must be 1 (within 1e-3)",
        });
    }
    Ok(TrackerPacket {
        seq,
        sent_s,
        id: bytes[5],
        clutch: bytes[6] & 1 != 0,
        pose: Isometry3::from_parts(
            Translation3::new(v[0], v[1], v[2]),
            UnitQuaternion::new_normalize(q),
        ),
    })
}

/// Encode a `TRK1` datagram.
pub fn encode_tracker(p: &TrackerPacket, out: &mut Vec<u8>) {
    out.clear();
    out.extend(b"TRK1");
    out.extend([1, p.id, u8::from(p.clutch), 0]);
    out.extend(p.seq.to_le_bytes());
    out.extend(p.sent_s.to_le_bytes());
    let t = p.pose.translation.vector;
    let q = p.pose.rotation.coords;
    for x in [t.x, t.y, t.z, q.x, q.y, q.z, q.w] {
        out.extend(x.to_le_bytes());
    }
}

/// Counters of one UDP stream, readable from any thread.
#[derive(Debug, Default)]
pub struct LinkStats {
    /// Samples delivered.
    pub delivered: AtomicU64,
    /// Sequence numbers never seen (gaps).
    pub lost: AtomicU64,
    /// Datagrams seen twice.
    pub duplicates: AtomicU64,
    /// Datagrams that arrived after a newer one (dropped).
    pub reordered: AtomicU64,
    /// Datagrams that were not valid samples.
    pub malformed: AtomicU64,
    /// Sender restarts followed.
    pub restarts: AtomicU64,
    /// Datagrams from a sender other than the first one (ignored).
    pub foreign: AtomicU64,
    /// The newest malformed datagram's error, for a log line.
    pub last_error: Mutex<Option<String>>,
    /// The tracker's clutch in the newest pose.
    pub clutch: AtomicBool,
}

/// What to do with a sequence number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Newer than anything seen: use it (the count of numbers skipped is in the stats).
    Fresh,
    /// Seen before.
    Duplicate,
    /// Older than what was used.
    Late,
}

/// Sequence bookkeeping: only fresh samples pass.
#[derive(Debug, Clone, Copy, Default)]
pub struct Sequence {
    last: Option<u32>,
}

impl Sequence {
    /// Judge `seq`, updating `stats`.
    pub fn judge(&mut self, seq: u32, stats: &LinkStats) -> Verdict {
        let Some(last) = self.last else {
            self.last = Some(seq);
            return Verdict::Fresh;
        };
        let ahead = seq.wrapping_sub(last);
        if ahead == 0 {
            stats.duplicates.fetch_add(1, Ordering::Relaxed);
            Verdict::Duplicate
        } else if ahead < u32::MAX / 2 {
            stats
                .lost
                .fetch_add(u64::from(ahead - 1), Ordering::Relaxed);
            self.last = Some(seq);
            Verdict::Fresh
        } else if last.wrapping_sub(seq) > RESTART_GAP {
            stats.restarts.fetch_add(1, Ordering::Relaxed);
            self.last = Some(seq);
            Verdict::Fresh
        } else {
            stats.reordered.fetch_add(1, Ordering::Relaxed);
            Verdict::Late
        }
    }
}

/// Receiving end shared by the glove and the tracker.
struct Receiver {
    socket: UdpSocket,
    name: String,
    sender: Option<SocketAddr>,
    sequence: Sequence,
    stats: Arc<LinkStats>,
    last: Option<Instant>,
    silent_after_s: f64,
    buf: [u8; 512],
}

impl Receiver {
    fn bind(addr: &str, what: &str, silent_after_s: f64) -> Result<Self, DriverError> {
        let socket = UdpSocket::bind(addr)
            .and_then(|s| {
                s.set_read_timeout(Some(Duration::from_millis(50)))
                    .map(|()| s)
            })
            .map_err(|e| DriverError::Disconnected {
                device: format!("{what} udp://{addr}"),
                reason: format!("cannot bind: {e}"),
            })?;
        let local = socket
            .local_addr()
            .map_or_else(|_| addr.to_owned(), |a| a.to_string());
        Ok(Self {
            socket,
            name: format!("{what} udp://{local}"),
            sender: None,
            sequence: Sequence::default(),
            stats: Arc::default(),
            last: None,
            silent_after_s,
            buf: [0; 512],
        })
    }

    /// The next datagram's bytes from the stream's sender, or `None` after the socket's
    /// time-out; an error once a sender that had been heard falls silent.
    fn recv(&mut self) -> Result<Option<usize>, DriverError> {
        match self.socket.recv_from(&mut self.buf) {
            Ok((n, from)) => {
                if *self.sender.get_or_insert(from) != from {
                    self.stats.foreign.fetch_add(1, Ordering::Relaxed);
                    return Ok(None);
                }
                Ok(Some(n))
            }
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock
                        | std::io::ErrorKind::TimedOut
                        | std::io::ErrorKind::Interrupted
                ) =>
            {
                match self.last {
                    Some(t) if t.elapsed().as_secs_f64() > self.silent_after_s => {
                        Err(DriverError::Disconnected {
                            device: self.name.clone(),
                            reason: format!(
                                "no datagram for {:.2} s (limit {} s)",
                                t.elapsed().as_secs_f64(),
                                self.silent_after_s
                            ),
                        })
                    }
                    _ => Ok(None),
                }
            }
            Err(e) => Err(DriverError::Disconnected {
                device: self.name.clone(),
                reason: e.to_string(),
            }),
        }
    }

    fn malformed(&self, e: &PacketError) {
        self.stats.malformed.fetch_add(1, Ordering::Relaxed);
        *self
            .stats
            .last_error
            .lock()
            .unwrap_or_else(PoisonError::into_inner) = Some(format!("{}: {e}", self.name));
    }

    fn fresh(&mut self, seq: u32) -> bool {
        if self.sequence.judge(seq, &self.stats) == Verdict::Fresh {
            self.stats.delivered.fetch_add(1, Ordering::Relaxed);
            self.last = Some(Instant::now());
            true
        } else {
            false
        }
    }
}

/// A glove streaming `GLV1` datagrams to a local UDP port.
pub struct UdpGlove {
    rx: Receiver,
    hand: Hand,
}

impl UdpGlove {
    /// Listen on `addr` (e.g. `0.0.0.0:9870`) for the glove worn on `hand`; once heard, a
    /// sender silent for `silent_after_s` is reported gone.
    pub fn bind(addr: &str, hand: Hand, silent_after_s: f64) -> Result<Self, DriverError> {
        Ok(Self {
            rx: Receiver::bind(addr, &format!("{hand} glove"), silent_after_s)?,
            hand,
        })
    }

    /// The address it listens on.
    pub fn local_addr(&self) -> std::io::Result<SocketAddr> {
        self.rx.socket.local_addr()
    }

    /// The stream's counters.
    pub fn stats(&self) -> Arc<LinkStats> {
        self.rx.stats.clone()
    }
}

impl Device for UdpGlove {
    type Sample = GloveSample;

    fn name(&self) -> String {
        self.rx.name.clone()
    }

    fn read(&mut self, now: &dyn Fn() -> f64) -> Result<Option<GloveSample>, DriverError> {
        let Some(n) = self.rx.recv()? else {
            return Ok(None);
        };
        match parse_glove(&self.rx.buf[..n]) {
            Ok(p) if p.hand != self.hand => {
                self.rx.malformed(&PacketError::Field {
                    field: "hand",
                    value: f64::from(u8::from(p.hand == Hand::Right)),
                    why: "is not the hand this glove stream was opened for",
                });
                Ok(None)
            }
            Ok(p) => Ok(self
                .rx
                .fresh(p.seq)
                .then(|| GloveSample::new(self.hand, now(), p.values))),
            Err(e) => {
                self.rx.malformed(&e);
                Ok(None)
            }
        }
    }
}

/// A wrist tracker streaming `TRK1` datagrams to a local UDP port.
pub struct UdpTracker {
    rx: Receiver,
}

impl UdpTracker {
    /// Listen on `addr`; once heard, a sender silent for `silent_after_s` is reported gone.
    pub fn bind(addr: &str, silent_after_s: f64) -> Result<Self, DriverError> {
        Ok(Self {
            rx: Receiver::bind(addr, "tracker", silent_after_s)?,
        })
    }

    /// The address it listens on.
    pub fn local_addr(&self) -> std::io::Result<SocketAddr> {
        self.rx.socket.local_addr()
    }

    /// The stream's counters.
    pub fn stats(&self) -> Arc<LinkStats> {
        self.rx.stats.clone()
    }
}

impl Device for UdpTracker {
    type Sample = TrackerSample;

    fn name(&self) -> String {
        self.rx.name.clone()
    }

    fn read(&mut self, now: &dyn Fn() -> f64) -> Result<Option<TrackerSample>, DriverError> {
        let Some(n) = self.rx.recv()? else {
            return Ok(None);
        };
        match parse_tracker(&self.rx.buf[..n]) {
            Ok(p) => {
                if !self.rx.fresh(p.seq) {
                    return Ok(None);
                }
                self.rx.stats.clutch.store(p.clutch, Ordering::Relaxed);
                Ok(Some(TrackerSample {
                    t: now(),
                    pose: p.pose,
                    clutch: p.clutch,
                }))
            }
            Err(e) => {
                self.rx.malformed(&e);
                Ok(None)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn glove(seq: u32) -> GlovePacket {
        GlovePacket {
            seq,
            sent_s: f64::from(seq) * 0.01,
            hand: Hand::Left,
            channels: 20,
            values: std::array::from_fn(|i| i as f64 * 1.5),
        }
    }

    #[test]
    fn glove_and_tracker_datagrams_round_trip() {
        let mut b = Vec::new();
        encode_glove(&glove(7), &mut b);
        assert_eq!(b.len(), 100);
        assert_eq!(parse_glove(&b), Ok(glove(7)));
        let t = TrackerPacket {
            seq: u32::MAX,
            sent_s: 3.5,
            id: 2,
            clutch: true,
            pose: Isometry3::from_parts(
                Translation3::new(0.1, -0.2, 0.3),
                UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
            ),
        };
        encode_tracker(&t, &mut b);
        assert_eq!(b.len(), TRACKER_LEN);
        let back = parse_tracker(&b).expect("valid");
        assert_eq!((back.seq, back.id, back.clutch), (t.seq, 2, true));
        assert!((back.pose.translation.vector - t.pose.translation.vector).norm() < 1e-15);
        assert!(back.pose.rotation.angle_to(&t.pose.rotation) < 1e-12);
    }

    #[test]
    fn malformed_datagrams_are_refused_with_the_reason() {
        let mut b = Vec::new();
        encode_glove(&glove(1), &mut b);
        assert!(matches!(
            parse_glove(&b[..10]),
            Err(PacketError::Short { .. })
        ));
        assert!(matches!(
            parse_glove(&b[..99]),
            Err(PacketError::Short { .. })
        ));
        let mut bad = b.clone();
        bad[0] = b'X';
        assert!(matches!(parse_glove(&bad), Err(PacketError::Header { .. })));
        let mut bad = b.clone();
        bad[5] = 2;
        assert!(
            parse_glove(&bad)
                .expect_err("hand 2")
                .to_string()
                .contains("hand = 2")
        );
        let mut bad = b.clone();
        bad[6] = 21;
        assert!(parse_glove(&bad).is_err());
        let mut bad = b.clone();
        bad[HEADER..HEADER + 4].copy_from_slice(&f32::NAN.to_le_bytes());
        assert!(
            parse_glove(&bad)
                .expect_err("NaN")
                .to_string()
                .contains("finite")
        );
        let mut t = Vec::new();
        encode_tracker(
            &TrackerPacket {
                seq: 0,
                sent_s: 0.0,
                id: 0,
                clutch: false,
                pose: Isometry3::identity(),
            },
            &mut t,
        );
        t[HEADER + 48..HEADER + 56].copy_from_slice(&2.0f64.to_le_bytes());
        assert!(
            parse_tracker(&t)
                .expect_err("norm 2")
                .to_string()
                .contains("norm")
        );
    }

    #[test]
    fn sequence_numbers_pass_only_fresh_samples_and_count_the_rest() {
        let stats = LinkStats::default();
        let mut s = Sequence::default();
        let verdicts: Vec<Verdict> = [5, 6, 6, 9, 8, 10, 5000, 0]
            .iter()
            .map(|&q| s.judge(q, &stats))
            .collect();
        use Verdict::*;
        assert_eq!(
            verdicts,
            [Fresh, Fresh, Duplicate, Fresh, Late, Fresh, Fresh, Fresh]
        );
        assert_eq!(stats.lost.load(Ordering::Relaxed), 2 + 4989);
        assert_eq!(stats.duplicates.load(Ordering::Relaxed), 1);
        assert_eq!(stats.reordered.load(Ordering::Relaxed), 1);
        assert_eq!(stats.restarts.load(Ordering::Relaxed), 1);
        // Across the wrap: MAX-1, then 2 (MAX, 0 and 1 lost); then MAX is late, not a restart.
        let (stats, mut s) = (LinkStats::default(), Sequence::default());
        assert_eq!(s.judge(u32::MAX - 1, &stats), Fresh);
        assert_eq!(s.judge(2, &stats), Fresh);
        assert_eq!(stats.lost.load(Ordering::Relaxed), 3);
        assert_eq!(s.judge(u32::MAX, &stats), Late);
    }
}
