//! A damage-tolerant MCAP reader: walks the file record by record, delivers every message of
//! every intact chunk in file order, and names the byte offset where damage starts.

use std::collections::BTreeMap;

use mcap::records::Record;

use crate::cdr;

/// A channel of the file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ChannelInfo {
    /// Topic.
    pub topic: String,
    /// Schema name (empty: none).
    pub schema: String,
    /// Message encoding.
    pub encoding: String,
}

/// One message.
#[derive(Debug, Clone, Copy)]
pub struct Message<'a> {
    /// Its channel.
    pub channel: &'a ChannelInfo,
    /// Log time, ns.
    pub log_time: u64,
    /// Encoded message.
    pub data: &'a [u8],
}

/// Where a file stops being readable, and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Damage {
    /// Byte offset of the first record that could not be read.
    pub offset: u64,
    /// What was wrong there.
    pub what: String,
}

impl std::fmt::Display for Damage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "at byte {}: {}", self.offset, self.what)
    }
}

/// What a walk over a file found besides its messages.
#[derive(Debug, Clone, Default)]
pub struct Contents {
    /// Metadata records by name (a later record of the same name wins).
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// Channels by id.
    pub channels: BTreeMap<u16, ChannelInfo>,
    /// Messages delivered.
    pub messages: u64,
    /// The file ended properly (footer and closing magic).
    pub complete: bool,
    /// Where reading stopped early, if it did.
    pub damage: Option<Damage>,
    /// File size, bytes.
    pub bytes: u64,
}

/// A file that is not MCAP at all.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "not an MCAP file: it starts with {start:02x?}, an MCAP file starts with 89 4D 43 41 50 30 0D 0A"
)]
pub struct NotMcap {
    /// The file's first bytes.
    pub start: Vec<u8>,
}

const MAGIC: &[u8; 8] = b"\x89MCAP0\r\n";
const OP_FOOTER: u8 = 0x02;

/// Walk `file`, handing each message to `visit` in file order. Returns what was found; stops
/// at the first damage (recorded in [`Contents::damage`]). Only a file that does not start as
/// MCAP is an error.
pub fn walk(file: &[u8], mut visit: impl FnMut(Message<'_>)) -> Result<Contents, NotMcap> {
    if file.len() < MAGIC.len() || &file[..MAGIC.len()] != MAGIC {
        return Err(NotMcap {
            start: file[..file.len().min(8)].to_vec(),
        });
    }
    let mut c = Contents {
        bytes: file.len() as u64,
        ..Contents::default()
    };
    let mut schemas: BTreeMap<u16, String> = BTreeMap::new();
    let mut at = MAGIC.len();
    let damage = |offset: usize, what: String| {
        Some(Damage {
            offset: offset as u64,
            what,
        })
    };
    while at < file.len() {
        let rest = &file[at..];
        if rest.len() < 9 {
            c.damage = damage(
                at,
                format!(
                    "file ends inside a record header ({} bytes left): truncated",
                    rest.len()
                ),
            );
            return Ok(c);
        }
        let op = rest[0];
        let mut len = [0u8; 8];
        len.copy_from_slice(&rest[1..9]);
        let len = u64::from_le_bytes(len);
        if len > (rest.len() - 9) as u64 {
            c.damage = damage(
                at,
                format!(
                    "record (opcode {op:#04x}) claims {len} bytes, only {} are left: truncated or corrupted",
                    rest.len() - 9
                ),
            );
            return Ok(c);
        }
        let body = &rest[9..9 + len as usize];
        let next = at + 9 + len as usize;
        if !READ.contains(&op) {
            // Indexes, statistics, attachments: nothing a walk needs, and not parsed (less of
            // the parser exposed to damaged bytes; the `recording` fuzz target found a panic in
            // the attachment parser).
            at = next;
            continue;
        }
        if let Err(what) = lengths_fit(op, body) {
            c.damage = damage(at, format!("record (opcode {op:#04x}): {what}"));
            return Ok(c);
        }
        let record = match mcap::read::parse_record(op, body) {
            Ok(r) => r,
            Err(e) => {
                c.damage = damage(at, format!("record (opcode {op:#04x}) does not parse: {e}"));
                return Ok(c);
            }
        };
        match record {
            Record::Chunk { header, data } => {
                // Decode the whole chunk (its CRC checked) before delivering any of it: a
                // damaged chunk delivers nothing.
                let inner = match chunk_records(&header, &data) {
                    Ok(r) => r,
                    Err(what) => {
                        c.damage = damage(at, format!("chunk: {what}"));
                        return Ok(c);
                    }
                };
                for r in inner {
                    if let Err(what) = take(r, &mut schemas, &mut c, &mut visit) {
                        c.damage = damage(at, what);
                        return Ok(c);
                    }
                }
            }
            Record::Footer(_) => {
                if &file[next..] == MAGIC {
                    c.complete = true;
                } else {
                    c.damage = damage(next, "footer not followed by the closing magic".into());
                }
                return Ok(c);
            }
            r => {
                if let Err(what) = take(r, &mut schemas, &mut c, &mut visit) {
                    c.damage = damage(at, what);
                    return Ok(c);
                }
            }
        }
        debug_assert_ne!(op, OP_FOOTER);
        at = next;
    }
    c.damage = damage(
        at,
        "file ends without a footer: the recording was cut short".into(),
    );
    Ok(c)
}

/// The records a walk reads: header, footer, schema, channel, message, chunk, metadata.
const READ: [u8; 7] = [0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x0C];

/// Largest chunk Gauntlet decompresses, bytes: 64 MiB (its writer closes chunks at 1 MiB, the
/// `mcap` libraries' writers by default at 1–4 MiB). A larger claim is refused as damage, so a
/// corrupted size or a compression bomb cannot make the reader allocate more.
const MAX_CHUNK: u64 = 64 << 20;

/// A chunk's records, decompressed and CRC-checked, each record's lengths checked before it is
/// parsed. Reading the chunk here, not through the `mcap` crate's streaming chunk reader, lets
/// every length in it be checked against the bytes that are really there: a corrupted length
/// must be an error, not an allocation of gigabytes (found by the `recording` fuzz target).
fn chunk_records(
    header: &mcap::records::ChunkHeader,
    data: &[u8],
) -> Result<Vec<Record<'static>>, String> {
    let size = header.uncompressed_size;
    let plain: std::borrow::Cow<'_, [u8]> = match header.compression.as_str() {
        "" => std::borrow::Cow::Borrowed(data),
        "lz4" => {
            // LZ4 expands at most about 255-fold; a larger claim is damage.
            if size > MAX_CHUNK || size > (data.len() as u64 + 64) * 255 {
                return Err(format!(
                    "claims {size} uncompressed bytes from {} compressed",
                    data.len()
                ));
            }
            let mut out = Vec::with_capacity(size as usize);
            let decoder = lz4::Decoder::new(data).map_err(|e| format!("lz4: {e}"))?;
            std::io::Read::read_to_end(&mut std::io::Read::take(decoder, size + 1), &mut out)
                .map_err(|e| format!("lz4: {e}"))?;
            std::borrow::Cow::Owned(out)
        }
        "zstd" => {
            // Zstandard (the Python and C++ writers' default). Its ratio has no useful bound,
            // so the output is not reserved up front: it grows as it decodes, up to the
            // claimed size (itself at most MAX_CHUNK).
            if size > MAX_CHUNK {
                return Err(format!(
                    "claims {size} uncompressed bytes, more than the {MAX_CHUNK} Gauntlet reads"
                ));
            }
            let decoder =
                ruzstd::decoding::StreamingDecoder::new(data).map_err(|e| format!("zstd: {e}"))?;
            let mut out = Vec::new();
            std::io::Read::read_to_end(&mut std::io::Read::take(decoder, size + 1), &mut out)
                .map_err(|e| format!("zstd: {e}"))?;
            std::borrow::Cow::Owned(out)
        }
        other => {
            return Err(format!(
                "compressed with `{other}`, which Gauntlet does not read (it reads lz4, zstd and uncompressed chunks)"
            ));
        }
    };
    if plain.len() as u64 != size {
        return Err(format!(
            "{} bytes decompressed, the header says {size}",
            plain.len()
        ));
    }
    if header.uncompressed_crc != 0 && crc32fast::hash(&plain) != header.uncompressed_crc {
        return Err("CRC mismatch".into());
    }
    let mut records = Vec::new();
    let mut at = 0usize;
    while at < plain.len() {
        let rest = &plain[at..];
        if rest.len() < 9 {
            return Err(format!("a record header is cut at byte {at} of the chunk"));
        }
        let op = rest[0];
        let mut len = [0u8; 8];
        len.copy_from_slice(&rest[1..9]);
        let len = u64::from_le_bytes(len);
        if len > (rest.len() - 9) as u64 {
            return Err(format!(
                "record (opcode {op:#04x}) at byte {at} claims {len} bytes, {} are left",
                rest.len() - 9
            ));
        }
        let body = &rest[9..9 + len as usize];
        // A chunk holds schemas, channels and messages; anything else in one is skipped.
        if !matches!(op, 0x03..=0x05) {
            at += 9 + len as usize;
            continue;
        }
        lengths_fit(op, body)
            .map_err(|e| format!("record (opcode {op:#04x}) at byte {at}: {e}"))?;
        let record = mcap::read::parse_record(op, body)
            .map_err(|e| format!("record (opcode {op:#04x}) at byte {at}: {e}"))?;
        records.push(record.into_owned());
        at += 9 + len as usize;
    }
    Ok(records)
}

/// Checks that every length prefix inside a record's body fits in the body (MCAP's record
/// layouts), so that parsing it never reserves memory for bytes that are not there.
fn lengths_fit(op: u8, body: &[u8]) -> Result<(), String> {
    struct Fields<'a> {
        b: &'a [u8],
        at: usize,
    }
    impl Fields<'_> {
        fn skip(&mut self, n: u64, what: &str) -> Result<(), String> {
            let left = (self.b.len() - self.at) as u64;
            if n > left {
                return Err(format!("{what} of {n} bytes, {left} are left"));
            }
            self.at += n as usize;
            Ok(())
        }
        fn uint(&mut self, n: usize, what: &str) -> Result<u64, String> {
            let at = self.at;
            self.skip(n as u64, what)?;
            let mut v = [0u8; 8];
            v[..n].copy_from_slice(&self.b[at..at + n]);
            Ok(u64::from_le_bytes(v))
        }
        /// A `u32`-prefixed string or byte array.
        fn bytes32(&mut self, what: &str) -> Result<(), String> {
            let n = self.uint(4, what)?;
            self.skip(n, what)
        }
        /// A `u64`-prefixed byte array.
        fn bytes64(&mut self, what: &str) -> Result<(), String> {
            let n = self.uint(8, what)?;
            self.skip(n, what)
        }
        /// A map of strings to strings: a `u32` byte length, then the entries.
        fn string_map(&mut self, what: &str) -> Result<(), String> {
            let n = self.uint(4, what)?;
            let end = self.at as u64 + n;
            self.skip(n, what)?;
            let mut inner = Fields {
                b: &self.b[..end as usize],
                at: end as usize - n as usize,
            };
            while inner.at < inner.b.len() {
                inner.bytes32(what)?;
                inner.bytes32(what)?;
            }
            Ok(())
        }
    }
    let mut f = Fields { b: body, at: 0 };
    match op {
        0x01 => {
            f.bytes32("header profile")?;
            f.bytes32("header library")?;
        }
        0x03 => {
            f.uint(2, "schema id")?;
            f.bytes32("schema name")?;
            f.bytes32("schema encoding")?;
            f.bytes32("schema data")?;
        }
        0x04 => {
            f.uint(4, "channel ids")?;
            f.bytes32("channel topic")?;
            f.bytes32("channel encoding")?;
            f.string_map("channel metadata")?;
        }
        0x06 => {
            f.uint(8, "chunk start")?;
            f.uint(8, "chunk end")?;
            f.uint(8, "chunk size")?;
            f.uint(4, "chunk crc")?;
            f.bytes32("chunk compression")?;
            f.bytes64("chunk records")?;
        }
        0x07 => {
            f.uint(2, "message index channel")?;
            f.bytes32("message index entries")?;
        }
        0x08 => {
            for _ in 0..4 {
                f.uint(8, "chunk index")?;
            }
            f.bytes32("chunk index offsets")?;
            f.uint(8, "chunk index length")?;
            f.bytes32("chunk index compression")?;
        }
        0x09 => {
            f.uint(8, "attachment log time")?;
            f.uint(8, "attachment create time")?;
            f.bytes32("attachment name")?;
            f.bytes32("attachment media type")?;
            f.bytes64("attachment data")?;
            f.uint(4, "attachment crc")?;
        }
        0x0A => {
            for _ in 0..5 {
                f.uint(8, "attachment index")?;
            }
            f.bytes32("attachment index name")?;
            f.bytes32("attachment index media type")?;
        }
        0x0B => {
            f.skip(8 + 2 + 4 * 4 + 8 + 8, "statistics")?;
            f.bytes32("statistics channel counts")?;
        }
        0x0C => {
            f.bytes32("metadata name")?;
            f.string_map("metadata")?;
        }
        0x0D => {
            f.uint(8, "metadata index offset")?;
            f.uint(8, "metadata index length")?;
            f.bytes32("metadata index name")?;
        }
        _ => {}
    }
    Ok(())
}

fn take(
    r: Record<'_>,
    schemas: &mut BTreeMap<u16, String>,
    c: &mut Contents,
    visit: &mut impl FnMut(Message<'_>),
) -> Result<(), String> {
    match r {
        Record::Schema { header, .. } => {
            schemas.insert(header.id, header.name);
        }
        Record::Channel(ch) => {
            let schema = if ch.schema_id == 0 {
                String::new()
            } else {
                schemas.get(&ch.schema_id).cloned().ok_or_else(|| {
                    format!("channel {} names unknown schema {}", ch.topic, ch.schema_id)
                })?
            };
            c.channels.insert(
                ch.id,
                ChannelInfo {
                    topic: ch.topic,
                    schema,
                    encoding: ch.message_encoding,
                },
            );
        }
        Record::Message { header, data } => {
            let channel = c
                .channels
                .get(&header.channel_id)
                .ok_or_else(|| format!("message on unknown channel {}", header.channel_id))?;
            visit(Message {
                channel,
                log_time: header.log_time,
                data: &data,
            });
            c.messages += 1;
        }
        Record::Metadata(m) => {
            c.metadata.insert(m.name, m.metadata);
        }
        _ => {}
    }
    Ok(())
}

/// A decoded `sensor_msgs/msg/JointState`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JointStateMsg {
    /// Stamp, ns.
    pub stamp: u64,
    /// Entry names.
    pub name: Vec<String>,
    /// Positions.
    pub position: Vec<f64>,
    /// Velocities.
    pub velocity: Vec<f64>,
    /// Efforts.
    pub effort: Vec<f64>,
}

/// Start decoding a message that begins with a `std_msgs/Header`: the reader after it and the
/// stamp (the frame id is read and dropped).
fn after_header(data: &[u8]) -> Result<(cdr::Reader<'_>, u64), cdr::DecodeError> {
    let mut r = cdr::Reader::new(data)?;
    let stamp = r.stamp()?;
    r.string()?;
    Ok((r, stamp))
}

impl JointStateMsg {
    /// Decode CDR.
    pub fn decode(data: &[u8]) -> Result<Self, cdr::DecodeError> {
        let (mut r, stamp) = after_header(data)?;
        Ok(Self {
            stamp,
            name: r.strings()?,
            position: r.f64s()?,
            velocity: r.f64s()?,
            effort: r.f64s()?,
        })
    }
}

/// A decoded `gauntlet_msgs/msg/SupervisorDecision`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct DecisionMsg {
    /// Stamp, ns.
    pub stamp: u64,
    /// Joint names.
    pub name: Vec<String>,
    /// Flags per joint.
    pub flags: Vec<u8>,
}

impl DecisionMsg {
    /// Decode CDR.
    pub fn decode(data: &[u8]) -> Result<Self, cdr::DecodeError> {
        let (mut r, stamp) = after_header(data)?;
        Ok(Self {
            stamp,
            name: r.strings()?,
            flags: r.u8s()?,
        })
    }
}

/// A decoded `geometry_msgs/msg/PoseStamped`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PoseMsg {
    /// Stamp, ns.
    pub stamp: u64,
    /// Frame.
    pub frame_id: String,
    /// `x y z qx qy qz qw`.
    pub pose: [f64; 7],
}

impl PoseMsg {
    /// Decode CDR.
    pub fn decode(data: &[u8]) -> Result<Self, cdr::DecodeError> {
        let mut r = cdr::Reader::new(data)?;
        let stamp = r.stamp()?;
        let frame_id = r.string()?;
        let mut pose = [0.0; 7];
        for p in &mut pose {
            *p = r.f64()?;
        }
        Ok(Self {
            stamp,
            frame_id,
            pose,
        })
    }
}

/// A decoded `sensor_msgs/msg/Joy` (buttons only: Gauntlet writes no axes).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct ButtonsMsg {
    /// Stamp, ns.
    pub stamp: u64,
    /// Buttons.
    pub buttons: Vec<i32>,
}

impl ButtonsMsg {
    /// Decode CDR.
    pub fn decode(data: &[u8]) -> Result<Self, cdr::DecodeError> {
        let (mut r, stamp) = after_header(data)?;
        let axes = r.u32()?;
        for _ in 0..axes {
            r.u32()?;
        }
        let n = r.u32()?;
        let mut buttons = Vec::new();
        for _ in 0..n {
            buttons.push(r.u32()? as i32);
        }
        Ok(Self { stamp, buttons })
    }
}

/// A decoded `gauntlet_msgs/msg/ServoEvent`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct EventMsg {
    /// Stamp, ns.
    pub stamp: u64,
    /// Which event.
    pub event: String,
    /// Why, if a reason applies.
    pub reason: String,
    /// Camera yaw after a view event, deg.
    pub camera_yaw_deg: f64,
    /// Scale after a view event.
    pub scale: f64,
}

impl EventMsg {
    /// Decode CDR.
    pub fn decode(data: &[u8]) -> Result<Self, cdr::DecodeError> {
        let (mut r, stamp) = after_header(data)?;
        Ok(Self {
            stamp,
            event: r.string()?,
            reason: r.string()?,
            camera_yaw_deg: r.f64()?,
            scale: r.f64()?,
        })
    }
}

/// A decoded `gauntlet_msgs/msg/GuardVerdict`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VerdictMsg {
    /// Stamp, ns.
    pub stamp: u64,
    /// `valid`, or the reason of the refusal.
    pub verdict: String,
    /// One body of a contact.
    pub body_a: String,
    /// The other.
    pub body_b: String,
    /// Their distance, m.
    pub distance: f64,
    /// Condition number at the step.
    pub condition_number: f64,
}

impl VerdictMsg {
    /// Decode CDR.
    pub fn decode(data: &[u8]) -> Result<Self, cdr::DecodeError> {
        let (mut r, stamp) = after_header(data)?;
        Ok(Self {
            stamp,
            verdict: r.string()?,
            body_a: r.string()?,
            body_b: r.string()?,
            distance: r.f64()?,
            condition_number: r.f64()?,
        })
    }
}
