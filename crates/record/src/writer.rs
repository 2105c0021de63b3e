//! The recorder: a [`Tap`] on the control thread that only copies into a lock-free ring, and a
//! thread that encodes and writes the MCAP file.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::thread::JoinHandle;

use gauntlet_core::clock::nanos;
use gauntlet_core::{GLOVE_CHANNELS, Stage, Tap, channel_name};
use gauntlet_kinematics::Chain;
use mcap::records::{MessageHeader, Metadata};

use crate::{FORMAT_VERSION, RecordError, cdr, schema, topic};

/// Values per record: the widest stage (a glove sample).
const WIDTH: usize = GLOVE_CHANNELS;
/// Ring capacity in `f64` words (512 KiB): a record takes two words (stage and count, time)
/// plus its values, so this is about 1.5 s of every stream of a 500 Hz loop.
const RING: usize = 1 << 16;
/// Staging buffer, words: a few loop iterations' records, hot in the L1 cache.
const STAGED: usize = 1 << 11;
/// A chunk is closed and flushed to the file after this many messages (≈ 0.3 s of a 500 Hz
/// run), after a second of wall time, or when it reaches 1 MiB uncompressed: a killed process
/// loses at most that.
pub const FLUSH_EVERY: u64 = 4096;
/// Largest uncompressed chunk.
const CHUNK_BYTES: u64 = 1 << 20;

/// The stages a recording carries, by their code in the ring.
const CODES: [Stage; 13] = [
    Stage::GloveRaw(gauntlet_core::Hand::Left),
    Stage::GloveFiltered(gauntlet_core::Hand::Left),
    Stage::Normalised(gauntlet_core::Hand::Left),
    Stage::GloveRaw(gauntlet_core::Hand::Right),
    Stage::GloveFiltered(gauntlet_core::Hand::Right),
    Stage::Normalised(gauntlet_core::Hand::Right),
    Stage::ControllerOutput,
    Stage::SupervisorDecision,
    Stage::Command,
    Stage::Gripper,
    Stage::RobotPosition,
    Stage::RobotVelocity,
    Stage::ObjectPosition,
];

/// A second destination for every encoded message, fed on the recorder thread (the live
/// view). Same topics, schemas and CDR bytes as the file.
pub trait Mirror: Send {
    /// A channel exists: `schema` is its `ros2msg` schema's name, `definition` its text.
    fn channel(&mut self, topic: &str, schema: &str, definition: &str);
    /// A message on `topic`, stamped `ns`.
    fn message(&mut self, topic: &str, ns: u64, data: &[u8]);
}

#[inline]
fn code_of(stage: Stage) -> Option<u64> {
    CODES.iter().position(|s| *s == stage).map(|c| c as u64)
}

/// What the control thread does when the ring is full (the writer has fallen behind).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Overflow {
    /// Wait for room: nothing is lost, the loop slows down. For simulation run as fast as
    /// the machine allows, where no deadline exists.
    Wait,
    /// Drop the record and count it: the loop never waits. For real-time runs.
    Drop,
}

/// What a recording is of.
#[derive(Debug, Clone, Default)]
pub struct RecordingInfo {
    /// Key–value metadata stored in the file's `gauntlet` metadata record (scenario text,
    /// rule base, calibration, seed, controller, …). `version` and `format` are added.
    pub metadata: BTreeMap<String, String>,
    /// Joint names of the arm, in chain order.
    pub joint_names: Vec<String>,
    /// The arm's chain, for the link poses on `/tf` (none: no `/tf`).
    pub chain: Option<Chain>,
    /// The arm's URDF, recorded once on `/robot_description`.
    pub urdf: Option<String>,
}

/// What a finished recording holds.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct RecordingStats {
    /// Messages written.
    pub messages: u64,
    /// Records dropped because the ring was full ([`Overflow::Drop`] only).
    pub dropped: u64,
    /// File size, bytes.
    pub bytes: u64,
}

/// Records every stage it is handed to an MCAP file. Create with [`Recorder::create`], pass as
/// the pipeline's tap, call [`Recorder::publish`] once per loop iteration, end with
/// [`Recorder::finish`].
///
/// Measured design: a tap that wrote each record straight into the shared ring cost the
/// control step 20 % at p99 (every write touched cache lines the writer thread's core had
/// just read); staging in a small local buffer and handing it over once per iteration, after
/// the command has left, keeps the cross-core copy out of the command path. Dropped without `finish`, the file is
/// still closed properly (without a summary).
#[derive(Debug)]
pub struct Recorder {
    producer: rtrb::Producer<f64>,
    staged: Vec<f64>,
    overflow: Overflow,
    dropped: u64,
    summary: mpsc::Sender<String>,
    thread: JoinHandle<Result<u64, RecordError>>,
    path: PathBuf,
}

impl Tap for Recorder {
    /// Append to the staging buffer (preallocated, hot in cache); [`Recorder::publish`] hands
    /// it to the writer thread.
    #[inline]
    fn record(&mut self, stage: Stage, t: f64, values: &[f64]) {
        let Some(code) = code_of(stage) else {
            return;
        };
        let n = values.len().min(WIDTH);
        if self.staged.len() + n + 2 > self.staged.capacity() {
            self.publish();
        }
        self.staged.push(f64::from_bits(code << 8 | n as u64));
        self.staged.push(t);
        self.staged.extend_from_slice(&values[..n]);
    }
}

/// Take one record off the ring: its stage, time and values (`None`: empty, or only part of
/// a record visible, which the producer's single commit per record rules out).
fn pop(c: &mut rtrb::Consumer<f64>, values: &mut [f64; WIDTH]) -> Option<(Stage, f64, usize)> {
    let head = c.peek().ok()?.to_bits();
    let (code, n) = ((head >> 8) as usize, (head & 0xff) as usize);
    let chunk = c.read_chunk(n + 2).ok()?;
    let (a, b) = chunk.as_slices();
    let mut words = a.iter().chain(b).skip(1);
    let t = words.next().copied().unwrap_or(f64::NAN);
    for (v, w) in values.iter_mut().zip(words) {
        *v = *w;
    }
    chunk.commit_all();
    Some((CODES[code.min(CODES.len() - 1)], t, n.min(WIDTH)))
}

impl Recorder {
    /// Start recording to `path` (created or truncated).
    pub fn create(
        path: &Path,
        info: RecordingInfo,
        overflow: Overflow,
    ) -> Result<Self, RecordError> {
        Self::start(Some(path), info, overflow, None)
    }

    /// Start recording to `path` (none: no file), mirroring every message to `mirror`.
    pub fn start(
        path: Option<&Path>,
        info: RecordingInfo,
        overflow: Overflow,
        mirror: Option<Box<dyn Mirror>>,
    ) -> Result<Self, RecordError> {
        let file = match path {
            Some(p) => Some(BufWriter::new(File::create(p).map_err(|e| {
                RecordError::Io {
                    path: p.to_owned(),
                    source: e,
                }
            })?)),
            None => None,
        };
        let path = path.map(Path::to_owned).unwrap_or_default();
        let path = path.as_path();
        let mut out = Output::start(file, info, mirror).map_err(|e| RecordError::Mcap {
            path: path.to_owned(),
            source: e,
        })?;
        let (producer, mut consumer) = rtrb::RingBuffer::<f64>::new(RING);
        let (summary, summary_rx) = mpsc::channel::<String>();
        let at = path.to_owned();
        let thread = std::thread::Builder::new()
            .name("gauntlet-recorder".into())
            .spawn(move || -> Result<u64, RecordError> {
                let wrap = |e| RecordError::Mcap {
                    path: at.clone(),
                    source: e,
                };
                let mut v = [0.0; WIDTH];
                loop {
                    match pop(&mut consumer, &mut v) {
                        Some((stage, t, n)) => out.write(stage, t, &v[..n]).map_err(wrap)?,
                        None if consumer.is_abandoned() => {
                            // The producer is gone: drain what it left, then close.
                            while let Some((stage, t, n)) = pop(&mut consumer, &mut v) {
                                out.write(stage, t, &v[..n]).map_err(wrap)?;
                            }
                            break;
                        }
                        None => {
                            // Idle: a slow (real-time) run still gets its data to disk
                            // within a second.
                            out.flush_if_older_than(std::time::Duration::from_secs(1))
                                .map_err(wrap)?;
                            std::thread::sleep(std::time::Duration::from_micros(500));
                        }
                    }
                }
                if let Ok(text) = summary_rx.try_recv() {
                    out.metadata("summary", [("json".to_owned(), text)].into())
                        .map_err(wrap)?;
                }
                if let Some(w) = &mut out.writer {
                    w.finish().map_err(wrap)?;
                }
                Ok(out.messages)
            })
            .map_err(|e| RecordError::Io {
                path: path.to_owned(),
                source: e,
            })?;
        Ok(Self {
            producer,
            staged: Vec::with_capacity(STAGED),
            overflow,
            dropped: 0,
            summary,
            thread,
            path: path.to_owned(),
        })
    }

    /// Records dropped so far.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    /// Hand everything recorded since the last call to the writer thread, in one commit. Call
    /// it once per loop iteration after the command has been sent, so that the cross-core
    /// copy never delays a command. If the ring is full, [`Overflow`] decides.
    pub fn publish(&mut self) {
        while !self.staged.is_empty() {
            let room = self.producer.slots().min(self.staged.len());
            // Whole records only: find the last record boundary that fits.
            let mut take = 0;
            while take < self.staged.len() {
                let n = (self.staged[take].to_bits() & 0xff) as usize + 2;
                if take + n > room {
                    break;
                }
                take += n;
            }
            if take > 0
                && let Ok(chunk) = self.producer.write_chunk_uninit(take)
            {
                chunk.fill_from_iter(self.staged.drain(..take));
                continue;
            }
            if self.overflow == Overflow::Drop || self.thread.is_finished() {
                let mut at = 0;
                while at < self.staged.len() {
                    at += (self.staged[at].to_bits() & 0xff) as usize + 2;
                    self.dropped += 1;
                }
                self.staged.clear();
                return;
            }
            std::thread::yield_now();
        }
    }

    /// Where the recording goes.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Write everything still queued, store `summary` (the run's figures, JSON) in a `summary`
    /// metadata record, and close the file.
    pub fn finish(mut self, summary: Option<String>) -> Result<RecordingStats, RecordError> {
        self.publish();
        let Self {
            producer,
            dropped,
            summary: tx,
            thread,
            path,
            ..
        } = self;
        if let Some(s) = summary {
            // The thread reads it after the ring is drained; a send fails only if it died.
            let _ = tx.send(s);
        }
        drop(producer);
        let messages = thread
            .join()
            .map_err(|_| RecordError::WriterPanicked { path: path.clone() })??;
        let bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
        Ok(RecordingStats {
            messages,
            dropped,
            bytes,
        })
    }
}

/// One channel of the output.
struct Stream {
    topic: &'static str,
    channel: u16,
    sequence: u32,
    names: Vec<String>,
    velocity: bool,
    decision: bool,
}

type McapOut = mcap::Writer<BufWriter<File>>;

/// The writing side, on the recorder thread: the MCAP file and the mirror.
struct Output {
    writer: Option<McapOut>,
    mirror: Option<Box<dyn Mirror>>,
    streams: Vec<(Stage, Stream)>,
    joint_states: Stream,
    tf: Stream,
    chain: Option<Chain>,
    pending_position: Option<(f64, [f64; WIDTH], usize)>,
    last_object: Option<([f64; 3], u64)>,
    cdr: cdr::Writer,
    messages: u64,
    since_flush: u64,
    flushed_at: std::time::Instant,
}

/// Sink-independent channel registration: the file's schema and channel records, the
/// mirror's channel.
struct Channels<'a> {
    writer: &'a mut Option<McapOut>,
    mirror: &'a mut Option<Box<dyn Mirror>>,
    schemas: BTreeMap<&'static str, u16>,
}

impl Channels<'_> {
    fn add(
        &mut self,
        topic: &'static str,
        ty: &'static str,
        names: Vec<String>,
    ) -> Result<Stream, mcap::McapError> {
        let text = schema::definition(ty).unwrap_or_default();
        let channel = match self.writer {
            Some(w) => {
                let id = match self.schemas.get(ty) {
                    Some(id) => *id,
                    None => {
                        let id = w.add_schema(ty, "ros2msg", text.as_bytes())?;
                        self.schemas.insert(ty, id);
                        id
                    }
                };
                w.add_channel(id, topic, "cdr", &BTreeMap::new())?
            }
            None => 0,
        };
        if let Some(m) = self.mirror {
            m.channel(topic, ty, &text);
        }
        Ok(Stream {
            topic,
            channel,
            sequence: 0,
            names,
            velocity: false,
            decision: false,
        })
    }
}

impl Output {
    fn start(
        file: Option<BufWriter<File>>,
        info: RecordingInfo,
        mirror: Option<Box<dyn Mirror>>,
    ) -> Result<Self, mcap::McapError> {
        let mut writer = match file {
            Some(f) => Some(
                mcap::WriteOptions::new()
                    .profile("ros2")
                    .library(format!("gauntlet {}", env!("CARGO_PKG_VERSION")))
                    .compression(Some(mcap::Compression::Lz4))
                    .chunk_size(Some(CHUNK_BYTES))
                    .create(f)?,
            ),
            None => None,
        };
        if let Some(w) = &mut writer {
            let mut meta = info.metadata;
            meta.insert("version".into(), env!("CARGO_PKG_VERSION").into());
            meta.insert("format".into(), FORMAT_VERSION.to_string());
            w.write_metadata(&Metadata {
                name: "gauntlet".into(),
                metadata: meta,
            })?;
        }
        let mut mirror = mirror;
        let mut ch = Channels {
            writer: &mut writer,
            mirror: &mut mirror,
            schemas: BTreeMap::new(),
        };
        let glove_names: Vec<String> = (0..GLOVE_CHANNELS).map(channel_name).collect();
        let mut streams = Vec::new();
        for stage in topic::STAGES {
            let Some((name, velocity)) = topic::of(stage) else {
                continue;
            };
            let decision = stage == Stage::SupervisorDecision;
            let ty = if decision {
                schema::DECISION
            } else {
                schema::JOINT_STATE
            };
            let names = match stage {
                Stage::GloveRaw(_) | Stage::GloveFiltered(_) | Stage::Normalised(_) => {
                    glove_names.clone()
                }
                Stage::Gripper => vec!["closure".into(), "holding".into()],
                _ => info.joint_names.clone(),
            };
            let mut s = ch.add(name, ty, names)?;
            s.velocity = velocity;
            s.decision = decision;
            streams.push((stage, s));
        }
        let joint_states = ch.add(topic::JOINT_STATES, schema::JOINT_STATE, info.joint_names)?;
        let tf = ch.add(topic::TF, schema::TF_MESSAGE, Vec::new())?;
        let description = match &info.urdf {
            Some(_) => Some(ch.add(topic::ROBOT_DESCRIPTION, schema::STRING, Vec::new())?),
            None => None,
        };
        let mut out = Self {
            writer,
            mirror,
            streams,
            joint_states,
            tf,
            chain: info.chain,
            pending_position: None,
            last_object: None,
            cdr: cdr::Writer::default(),
            messages: 0,
            since_flush: 0,
            flushed_at: std::time::Instant::now(),
        };
        if let (Some(urdf), Some(mut s)) = (info.urdf, description) {
            out.cdr.start().string(&urdf);
            Self::emit(&mut out.writer, &mut out.mirror, &mut s, 0, out.cdr.bytes())?;
            out.messages += 1;
        }
        Ok(out)
    }

    fn metadata(
        &mut self,
        name: &str,
        metadata: BTreeMap<String, String>,
    ) -> Result<(), mcap::McapError> {
        match &mut self.writer {
            Some(w) => w.write_metadata(&Metadata {
                name: name.into(),
                metadata,
            }),
            None => Ok(()),
        }
    }

    fn emit(
        w: &mut Option<McapOut>,
        mirror: &mut Option<Box<dyn Mirror>>,
        s: &mut Stream,
        ns: u64,
        data: &[u8],
    ) -> Result<(), mcap::McapError> {
        if let Some(w) = w {
            w.write_to_known_channel(
                &MessageHeader {
                    channel_id: s.channel,
                    sequence: s.sequence,
                    log_time: ns,
                    publish_time: ns,
                },
                data,
            )?;
        }
        if let Some(m) = mirror {
            m.message(s.topic, ns, data);
        }
        s.sequence = s.sequence.wrapping_add(1);
        Ok(())
    }

    fn joint_message(c: &mut cdr::Writer, s: &Stream, ns: u64, position: &[f64], velocity: &[f64]) {
        c.start()
            .stamp(ns)
            .string("")
            .strings(&s.names[..position.len().max(velocity.len()).min(s.names.len())])
            .f64s(position)
            .f64s(velocity)
            .f64s(&[]);
    }

    fn transform(c: &mut cdr::Writer, ns: u64, child: &str, p: [f64; 3], q: [f64; 4]) {
        c.stamp(ns).string("base_link").string(child);
        c.f64(p[0]).f64(p[1]).f64(p[2]);
        c.f64(q[0]).f64(q[1]).f64(q[2]).f64(q[3]);
    }

    fn write(&mut self, stage: Stage, t: f64, v: &[f64]) -> Result<(), mcap::McapError> {
        let ns = nanos(t);
        match stage {
            Stage::RobotPosition => {
                let mut p = [0.0; WIDTH];
                p[..v.len()].copy_from_slice(v);
                self.pending_position = Some((t, p, v.len()));
                return Ok(());
            }
            Stage::RobotVelocity => {
                let (position, n) = match self.pending_position.take() {
                    Some((tp, p, n)) if tp == t => (p, n),
                    _ => ([0.0; WIDTH], 0),
                };
                Self::joint_message(&mut self.cdr, &self.joint_states, ns, &position[..n], v);
                Self::emit(
                    &mut self.writer,
                    &mut self.mirror,
                    &mut self.joint_states,
                    ns,
                    self.cdr.bytes(),
                )?;
                self.count()?;
                if let Some(chain) = &self.chain
                    && n > 0
                {
                    let c = &mut self.cdr;
                    let mut links = 0u32;
                    chain.walk(&position[..n], |_, _| links += 1);
                    c.start().u32(links);
                    chain.walk(&position[..n], |name, pose| {
                        let (p, q) = (pose.translation.vector, pose.rotation.coords);
                        Self::transform(c, ns, name, [p.x, p.y, p.z], [q.x, q.y, q.z, q.w]);
                    });
                    Self::emit(
                        &mut self.writer,
                        &mut self.mirror,
                        &mut self.tf,
                        ns,
                        c.bytes(),
                    )?;
                    self.count()?;
                }
                return Ok(());
            }
            Stage::ObjectPosition if v.len() == 3 => {
                // Only when it moves (and once a second): the object rests most of a run.
                let p = [v[0], v[1], v[2]];
                if self
                    .last_object
                    .is_some_and(|(q, at)| q == p && ns < at + 1_000_000_000)
                {
                    return Ok(());
                }
                self.last_object = Some((p, ns));
                self.cdr.start().u32(1);
                Self::transform(
                    &mut self.cdr,
                    ns,
                    "object",
                    [v[0], v[1], v[2]],
                    [0.0, 0.0, 0.0, 1.0],
                );
                Self::emit(
                    &mut self.writer,
                    &mut self.mirror,
                    &mut self.tf,
                    ns,
                    self.cdr.bytes(),
                )?;
                return self.count();
            }
            _ => {}
        }
        let Some((_, s)) = self.streams.iter_mut().find(|(st, _)| *st == stage) else {
            return Ok(());
        };
        if s.decision {
            let flags: Vec<u8> = v.iter().map(|f| *f as u8).collect();
            self.cdr
                .start()
                .stamp(ns)
                .string("")
                .strings(&s.names[..v.len().min(s.names.len())])
                .u8s(&flags);
        } else if s.velocity {
            Self::joint_message(&mut self.cdr, s, ns, &[], v);
        } else {
            Self::joint_message(&mut self.cdr, s, ns, v, &[]);
        }
        Self::emit(&mut self.writer, &mut self.mirror, s, ns, self.cdr.bytes())?;
        self.count()
    }

    fn count(&mut self) -> Result<(), mcap::McapError> {
        self.messages += 1;
        self.since_flush += 1;
        if self.since_flush >= FLUSH_EVERY {
            self.flush()?;
        }
        Ok(())
    }

    fn flush(&mut self) -> Result<(), mcap::McapError> {
        self.since_flush = 0;
        self.flushed_at = std::time::Instant::now();
        match &mut self.writer {
            Some(w) => w.flush(),
            None => Ok(()),
        }
    }

    fn flush_if_older_than(&mut self, age: std::time::Duration) -> Result<(), mcap::McapError> {
        if self.since_flush > 0 && self.flushed_at.elapsed() >= age {
            self.flush()?;
        }
        Ok(())
    }
}
