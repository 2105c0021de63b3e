//! The writing side of the recorder, on its thread: each declared stream's values encoded as
//! its ROS 2 message (CDR), written to the MCAP file in chunks and handed to the mirror.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, SeekFrom, Write};

use gauntlet_core::clock::nanos;
use mcap::records::{MessageHeader, Metadata};

use super::{CHUNK_BYTES, FLUSH_EVERY, Mirror, RecordingInfo};
use crate::stream::{JointField, Links, StreamKind};
use crate::{FORMAT_VERSION, cdr, schema, topic};

/// One channel of the output.
struct Channel {
    topic: String,
    id: u16,
    sequence: u32,
}

/// One declared stream on the writer thread: its channel (an index into the channels), its
/// encoding, and what it needs between messages.
struct Stream {
    channel: usize,
    kind: StreamKind,
    /// The `/tf` channel, for joint streams with links and points.
    tf: Option<usize>,
    /// A point's last written value and when.
    last_point: Option<([f64; 3], u64)>,
}

/// The recording's file, with an optional byte budget: past it every write fails as a full disk
/// does (`ENOSPC`), so that what a full disk does to a run can be tested anywhere.
pub(crate) struct Sink {
    file: File,
    budget: Option<u64>,
    written: u64,
}

impl Sink {
    pub(crate) fn new(file: File, budget: Option<u64>) -> Self {
        Self {
            file,
            budget,
            written: 0,
        }
    }
}

impl Write for Sink {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let room = self
            .budget
            .map_or(u64::MAX, |b| b.saturating_sub(self.written));
        if room == 0 && !buf.is_empty() {
            return Err(std::io::Error::new(
                std::io::ErrorKind::StorageFull,
                format!(
                    "no space left on device (a disk-full fault after {} bytes)",
                    self.written
                ),
            ));
        }
        let n = self.file.write(&buf[..buf.len().min(room as usize)])?;
        self.written += n as u64;
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

impl Seek for Sink {
    fn seek(&mut self, pos: SeekFrom) -> std::io::Result<u64> {
        self.file.seek(pos)
    }
}

type McapOut = mcap::Writer<BufWriter<Sink>>;

/// The writing side, on the recorder thread: the MCAP file and the mirror.
pub(crate) struct Output {
    pub(crate) writer: Option<McapOut>,
    mirror: Option<Box<dyn Mirror>>,
    channels: Vec<Channel>,
    streams: Vec<Stream>,
    cdr: cdr::Writer,
    pub(crate) messages: u64,
    since_flush: u64,
    flushed_at: std::time::Instant,
}

/// rosbag2's `offered_qos_profiles` for a publisher: reliable, keep-last, and volatile or
/// (latched topics) transient-local, so `ros2 bag play` republishes each topic as it was
/// offered.
fn qos_profile(transient_local: bool) -> String {
    const INFINITE: &str = "\n    sec: 2147483647\n    nsec: 4294967295";
    format!(
        "- history: 1\n  depth: {}\n  reliability: 1\n  durability: {}\n  deadline:{INFINITE}\n  lifespan:{INFINITE}\n  liveliness: 1\n  liveliness_lease_duration:{INFINITE}\n  avoid_ros_namespace_conventions: false",
        if transient_local { 1 } else { 10 },
        if transient_local { 1 } else { 2 },
    )
}

/// Sink-independent channel registration: the file's schema and channel records, the
/// mirror's channel.
struct Channels<'a> {
    writer: &'a mut Option<McapOut>,
    mirror: &'a mut Option<Box<dyn Mirror>>,
    schemas: BTreeMap<&'static str, u16>,
    list: Vec<Channel>,
}

impl Channels<'_> {
    /// The channel of `topic`, made on first use.
    fn get(
        &mut self,
        topic: &str,
        ty: &'static str,
        transient_local: bool,
    ) -> Result<usize, mcap::McapError> {
        if let Some(i) = self.list.iter().position(|c| c.topic == topic) {
            return Ok(i);
        }
        let text = schema::definition(ty).unwrap_or_default();
        let id = match self.writer {
            Some(w) => {
                let id = match self.schemas.get(ty) {
                    Some(id) => *id,
                    None => {
                        let id = w.add_schema(ty, "ros2msg", text.as_bytes())?;
                        self.schemas.insert(ty, id);
                        id
                    }
                };
                let meta = BTreeMap::from([(
                    "offered_qos_profiles".to_owned(),
                    qos_profile(transient_local),
                )]);
                w.add_channel(id, topic, "cdr", &meta)?
            }
            None => 0,
        };
        if let Some(m) = self.mirror {
            m.channel(topic, ty, &text);
        }
        self.list.push(Channel {
            topic: topic.to_owned(),
            id,
            sequence: 0,
        });
        Ok(self.list.len() - 1)
    }
}

impl Output {
    pub(crate) fn start(
        file: Option<BufWriter<Sink>>,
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
            list: Vec::new(),
        };
        let mut streams = Vec::new();
        for spec in info.streams {
            let channel = ch.get(&spec.topic, spec.kind.schema(), false)?;
            let tf = match &spec.kind {
                StreamKind::Joints { links: Some(_), .. }
                | StreamKind::Point { .. }
                | StreamKind::Pose {
                    child_frame: Some(_),
                    ..
                } => Some(ch.get(topic::TF, schema::TF_MESSAGE, false)?),
                _ => None,
            };
            streams.push(Stream {
                channel,
                kind: spec.kind,
                tf,
                last_point: None,
            });
        }
        let mut latched = Vec::new();
        for (t, text) in info.latched {
            latched.push((ch.get(&t, schema::STRING, true)?, text));
        }
        let channels = ch.list;
        let mut out = Self {
            writer,
            mirror,
            channels,
            streams,
            cdr: cdr::Writer::default(),
            messages: 0,
            since_flush: 0,
            flushed_at: std::time::Instant::now(),
        };
        for (c, text) in latched {
            out.cdr.start().string(&text);
            out.emit(c, 0)?;
        }
        Ok(out)
    }

    pub(crate) fn metadata(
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

    /// Write the message in the CDR buffer on channel `c`.
    fn emit(&mut self, c: usize, ns: u64) -> Result<(), mcap::McapError> {
        let ch = &mut self.channels[c];
        let data = self.cdr.bytes();
        if let Some(w) = &mut self.writer {
            w.write_to_known_channel(
                &MessageHeader {
                    channel_id: ch.id,
                    sequence: ch.sequence,
                    log_time: ns,
                    publish_time: ns,
                },
                data,
            )?;
        }
        if let Some(m) = &mut self.mirror {
            m.message(&ch.topic, ns, data);
        }
        ch.sequence = ch.sequence.wrapping_add(1);
        self.count()
    }

    fn joint_message(
        c: &mut cdr::Writer,
        names: &[String],
        ns: u64,
        position: &[f64],
        velocity: &[f64],
        effort: &[f64],
    ) {
        let n = position.len().max(velocity.len()).max(effort.len());
        c.start()
            .stamp(ns)
            .string("")
            .strings(&names[..n.min(names.len())])
            .f64s(position)
            .f64s(velocity)
            .f64s(effort);
    }

    fn transform(
        c: &mut cdr::Writer,
        ns: u64,
        parent: &str,
        child: &str,
        p: [f64; 3],
        q: [f64; 4],
    ) {
        c.stamp(ns).string(parent).string(child);
        c.f64(p[0]).f64(p[1]).f64(p[2]);
        c.f64(q[0]).f64(q[1]).f64(q[2]).f64(q[3]);
    }

    /// Link poses of a robot at `q`, and its base in the world if it has a world frame.
    fn links_message(c: &mut cdr::Writer, links: &Links, ns: u64, q: &[f64]) {
        let mut n = u32::from(links.base_in_world.is_some());
        links.chain.walk(q, |_, _| n += 1);
        c.start().u32(n);
        let base = format!("{}base_link", links.prefix);
        if let Some(b) = &links.base_in_world {
            let (p, r) = (b.translation.vector, b.rotation.coords);
            Self::transform(c, ns, "world", &base, [p.x, p.y, p.z], [r.x, r.y, r.z, r.w]);
        }
        let mut name = String::new();
        links.chain.walk(q, |link, pose| {
            let (p, r) = (pose.translation.vector, pose.rotation.coords);
            name.clear();
            name.push_str(&links.prefix);
            name.push_str(link);
            Self::transform(c, ns, &base, &name, [p.x, p.y, p.z], [r.x, r.y, r.z, r.w]);
        });
    }

    pub(crate) fn write(&mut self, code: usize, t: f64, v: &[f64]) -> Result<(), mcap::McapError> {
        let ns = nanos(t);
        let Some(s) = self.streams.get_mut(code) else {
            return Ok(());
        };
        let (channel, tf) = (s.channel, s.tf);
        let c = &mut self.cdr;
        // A name by code; a negative or non-finite code (none) is the empty string.
        let name = |names: &[String], code: f64| -> String {
            if !(code >= 0.0) || !code.is_finite() {
                return String::new();
            }
            names.get(code as usize).cloned().unwrap_or_default()
        };
        let at = |i: usize| v.get(i).copied().unwrap_or(f64::NAN);
        // Which channel gets the encoded message; joint streams with links add `/tf` after.
        let mut links_at = None;
        let mut pose_frame = false;
        let target = match &s.kind {
            StreamKind::Joints {
                names,
                field,
                links,
            } => {
                let none = &[][..];
                let (position, velocity, effort) = match field {
                    JointField::Position => (v, none, none),
                    JointField::Velocity => (none, v, none),
                    JointField::PositionVelocity => {
                        let (p, w) = v.split_at(v.len() / 2);
                        (p, w, none)
                    }
                    JointField::Effort => (none, none, v),
                    JointField::PositionVelocityEffort => {
                        let n = v.len() / 3;
                        (&v[..n], &v[n..2 * n], &v[2 * n..])
                    }
                };
                Self::joint_message(c, names, ns, position, velocity, effort);
                if links.is_some() && !position.is_empty() {
                    links_at = Some(position.len());
                }
                Some(channel)
            }
            StreamKind::Decision { names } => {
                let flags: Vec<u8> = v.iter().map(|f| *f as u8).collect();
                c.start()
                    .stamp(ns)
                    .string("")
                    .strings(&names[..v.len().min(names.len())])
                    .u8s(&flags);
                Some(channel)
            }
            StreamKind::Pose {
                frame_id,
                child_frame,
            } => {
                c.start().stamp(ns).string(frame_id);
                for i in 0..7 {
                    c.f64(at(i));
                }
                pose_frame = child_frame.is_some();
                Some(channel)
            }
            StreamKind::Buttons => {
                c.start().stamp(ns).string("").u32(0).u32(v.len() as u32);
                for b in v {
                    c.u32(*b as i32 as u32);
                }
                Some(channel)
            }
            StreamKind::Point { parent, child } => {
                // Only when it moves (and once a second): the object rests most of a run.
                let p = [at(0), at(1), at(2)];
                if v.len() != 3
                    || s.last_point
                        .is_some_and(|(q, at)| q == p && ns < at + 1_000_000_000)
                {
                    None
                } else {
                    c.start().u32(1);
                    Self::transform(c, ns, parent, child, p, [0.0, 0.0, 0.0, 1.0]);
                    s.last_point = Some((p, ns));
                    tf
                }
            }
            StreamKind::Verdict { reasons, bodies } => {
                c.start()
                    .stamp(ns)
                    .string("")
                    .string(&name(reasons, at(0)))
                    .string(&name(bodies, at(1)))
                    .string(&name(bodies, at(2)))
                    .f64(at(3))
                    .f64(at(4));
                Some(channel)
            }
            StreamKind::Event { events, reasons } => {
                c.start()
                    .stamp(ns)
                    .string("")
                    .string(&name(events, at(0)))
                    .string(&name(reasons, at(1)))
                    .f64(at(2))
                    .f64(at(3));
                Some(channel)
            }
        };
        if let Some(target) = target {
            self.emit(target, ns)?;
        }
        if pose_frame
            && let Some(tf) = tf
            && let StreamKind::Pose {
                frame_id,
                child_frame: Some(child),
            } = &self.streams[code].kind
        {
            let at = |i: usize| v.get(i).copied().unwrap_or(f64::NAN);
            self.cdr.start().u32(1);
            Self::transform(
                &mut self.cdr,
                ns,
                frame_id,
                child,
                [at(0), at(1), at(2)],
                [at(3), at(4), at(5), at(6)],
            );
            self.emit(tf, ns)?;
        }
        if let (Some(n), Some(tf)) = (links_at, tf)
            && let StreamKind::Joints {
                links: Some(links), ..
            } = &self.streams[code].kind
        {
            Self::links_message(&mut self.cdr, links, ns, &v[..n]);
            self.emit(tf, ns)?;
        }
        Ok(())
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

    pub(crate) fn flush_if_older_than(
        &mut self,
        age: std::time::Duration,
    ) -> Result<(), mcap::McapError> {
        if self.since_flush > 0 && self.flushed_at.elapsed() >= age {
            self.flush()?;
        }
        Ok(())
    }
}
