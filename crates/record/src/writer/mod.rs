//! The recorder: a [`Tap`] on the control thread that only copies into a lock-free ring, and a
//! thread that encodes and writes the MCAP file.

mod output;

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::thread::JoinHandle;

use gauntlet_core::{Stage, Tap};

use crate::RecordError;
use crate::stream::StreamSpec;
use output::Output;

/// Values per record, at most: a glove sample is 20, a robot's joint state twice its joints, a
/// dexterous hand's state three values per degree of freedom (39 for the 13-DOF HIT/DLR hand;
/// at 32 it was cut to 10 angles, 10 velocities and 12 torques without a word).
pub const WIDTH: usize = 64;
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
pub(crate) const CHUNK_BYTES: u64 = 1 << 20;

/// A second destination for every encoded message, fed on the recorder thread (the live
/// view). Same topics, schemas and CDR bytes as the file.
pub trait Mirror: Send {
    /// A channel exists: `schema` is its `ros2msg` schema's name, `definition` its text.
    fn channel(&mut self, topic: &str, schema: &str, definition: &str);
    /// A message on `topic`, stamped `ns`.
    fn message(&mut self, topic: &str, ns: u64, data: &[u8]);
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
    /// The streams: every tapped stage not listed here is not recorded.
    pub streams: Vec<StreamSpec>,
    /// Texts written once at the start as `std_msgs/msg/String`, transient-local like a latched
    /// topic (`/robot_description`): topic and text.
    pub latched: Vec<(String, String)>,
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
    /// The recorded stages, by their code in the ring.
    codes: Vec<Stage>,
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
        let Some(code) = self.codes.iter().position(|s| *s == stage) else {
            return;
        };
        let code = code as u64;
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
fn pop(c: &mut rtrb::Consumer<f64>, values: &mut [f64; WIDTH]) -> Option<(usize, f64, usize)> {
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
    Some((code, t, n.min(WIDTH)))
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
        Self::start_with_budget(path, info, overflow, mirror, None)
    }

    /// [`Recorder::start`], the disk full after `budget` bytes (fault injection: every later
    /// write fails as on a full disk, and the writer thread stops with that error).
    pub fn start_with_budget(
        path: Option<&Path>,
        info: RecordingInfo,
        overflow: Overflow,
        mirror: Option<Box<dyn Mirror>>,
        budget: Option<u64>,
    ) -> Result<Self, RecordError> {
        let file = match path {
            Some(p) => Some(BufWriter::new(output::Sink::new(
                File::create(p).map_err(|e| RecordError::Io {
                    path: p.to_owned(),
                    source: e,
                })?,
                budget,
            ))),
            None => None,
        };
        let path = path.map(Path::to_owned).unwrap_or_default();
        let path = path.as_path();
        let codes = info.streams.iter().map(|s| s.stage).collect();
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
                        Some((code, t, n)) => out.write(code, t, &v[..n]).map_err(wrap)?,
                        None if consumer.is_abandoned() => {
                            // The producer is gone: drain what it left, then close.
                            while let Some((code, t, n)) = pop(&mut consumer, &mut v) {
                                out.write(code, t, &v[..n]).map_err(wrap)?;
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
            codes,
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

    /// Whether the writer thread has stopped before being told to: it failed (a full disk, a
    /// file that cannot be written; [`Recorder::finish`] returns the error) and every record
    /// published from now on is dropped.
    pub fn writer_stopped(&self) -> bool {
        self.thread.is_finished()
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
