//! The UR RTDE protocol, version 2 (port 30004): packages, recipes and values, both directions.
//!
//! Facts from `REFERENCES.md` ("UR RTDE"): every package is `u16 size` (header included),
//! `u8 type`, then its payload, all big-endian. The client asks `V` (protocol version, u16) →
//! u8 accepted; `v` → four u32 (major, minor, bugfix, build); `O` (output frequency f64 and a
//! comma-separated list of names) → u8 recipe id and the comma-separated types (`NOT_FOUND`
//! for an unknown name); `I` (names) → recipe id and types (`IN_USE` for an input another
//! client holds); `S` / `P` → u8 success; then `U` packages (u8 recipe id, packed values) flow
//! both ways. `M` carries a text message.

use thiserror::Error;

/// Package types.
pub mod kind {
    /// Protocol version request / reply.
    pub const PROTOCOL_VERSION: u8 = b'V';
    /// Controller version request / reply.
    pub const CONTROLLER_VERSION: u8 = b'v';
    /// Text message.
    pub const TEXT_MESSAGE: u8 = b'M';
    /// A data package.
    pub const DATA: u8 = b'U';
    /// Output recipe set-up.
    pub const SETUP_OUTPUTS: u8 = b'O';
    /// Input recipe set-up.
    pub const SETUP_INPUTS: u8 = b'I';
    /// Start streaming.
    pub const START: u8 = b'S';
    /// Pause streaming.
    pub const PAUSE: u8 = b'P';
}

/// The RTDE port.
pub const PORT: u16 = 30004;
/// Bytes of the package header.
pub const HEADER: usize = 3;

/// A value type of a recipe field.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueType {
    /// f64.
    Double,
    /// u32.
    Uint32,
    /// i32.
    Int32,
    /// u64.
    Uint64,
    /// u8.
    Uint8,
    /// A byte, 0 or 1.
    Bool,
    /// Six f64.
    Vector6d,
    /// Three f64.
    Vector3d,
    /// Six i32.
    Vector6Int32,
    /// Six u32.
    Vector6Uint32,
}

impl ValueType {
    /// The name RTDE uses.
    pub fn name(self) -> &'static str {
        match self {
            Self::Double => "DOUBLE",
            Self::Uint32 => "UINT32",
            Self::Int32 => "INT32",
            Self::Uint64 => "UINT64",
            Self::Uint8 => "UINT8",
            Self::Bool => "BOOL",
            Self::Vector6d => "VECTOR6D",
            Self::Vector3d => "VECTOR3D",
            Self::Vector6Int32 => "VECTOR6INT32",
            Self::Vector6Uint32 => "VECTOR6UINT32",
        }
    }

    /// The type of an RTDE type name.
    pub fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "DOUBLE" => Self::Double,
            "UINT32" => Self::Uint32,
            "INT32" => Self::Int32,
            "UINT64" => Self::Uint64,
            "UINT8" => Self::Uint8,
            "BOOL" => Self::Bool,
            "VECTOR6D" => Self::Vector6d,
            "VECTOR3D" => Self::Vector3d,
            "VECTOR6INT32" => Self::Vector6Int32,
            "VECTOR6UINT32" => Self::Vector6Uint32,
            _ => return None,
        })
    }

    /// Bytes on the wire.
    pub fn size(self) -> usize {
        match self {
            Self::Double | Self::Uint64 => 8,
            Self::Uint32 | Self::Int32 => 4,
            Self::Uint8 | Self::Bool => 1,
            Self::Vector6d => 48,
            Self::Vector3d => 24,
            Self::Vector6Int32 | Self::Vector6Uint32 => 24,
        }
    }
}

/// One field's value. Integers and vectors keep their width; `f64` holds doubles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// DOUBLE.
    Double(f64),
    /// UINT32.
    Uint32(u32),
    /// INT32.
    Int32(i32),
    /// UINT64.
    Uint64(u64),
    /// UINT8.
    Uint8(u8),
    /// BOOL.
    Bool(bool),
    /// VECTOR6D.
    Vector6d([f64; 6]),
    /// VECTOR3D.
    Vector3d([f64; 3]),
    /// VECTOR6INT32.
    Vector6Int32([i32; 6]),
    /// VECTOR6UINT32.
    Vector6Uint32([u32; 6]),
}

impl Value {
    /// Its type.
    pub fn kind(&self) -> ValueType {
        match self {
            Self::Double(_) => ValueType::Double,
            Self::Uint32(_) => ValueType::Uint32,
            Self::Int32(_) => ValueType::Int32,
            Self::Uint64(_) => ValueType::Uint64,
            Self::Uint8(_) => ValueType::Uint8,
            Self::Bool(_) => ValueType::Bool,
            Self::Vector6d(_) => ValueType::Vector6d,
            Self::Vector3d(_) => ValueType::Vector3d,
            Self::Vector6Int32(_) => ValueType::Vector6Int32,
            Self::Vector6Uint32(_) => ValueType::Vector6Uint32,
        }
    }

    /// The zero of a type.
    pub fn zero(kind: ValueType) -> Self {
        match kind {
            ValueType::Double => Self::Double(0.0),
            ValueType::Uint32 => Self::Uint32(0),
            ValueType::Int32 => Self::Int32(0),
            ValueType::Uint64 => Self::Uint64(0),
            ValueType::Uint8 => Self::Uint8(0),
            ValueType::Bool => Self::Bool(false),
            ValueType::Vector6d => Self::Vector6d([0.0; 6]),
            ValueType::Vector3d => Self::Vector3d([0.0; 3]),
            ValueType::Vector6Int32 => Self::Vector6Int32([0; 6]),
            ValueType::Vector6Uint32 => Self::Vector6Uint32([0; 6]),
        }
    }

    fn write(&self, out: &mut Vec<u8>) {
        match *self {
            Self::Double(x) => out.extend(x.to_be_bytes()),
            Self::Uint32(x) => out.extend(x.to_be_bytes()),
            Self::Int32(x) => out.extend(x.to_be_bytes()),
            Self::Uint64(x) => out.extend(x.to_be_bytes()),
            Self::Uint8(x) => out.push(x),
            Self::Bool(x) => out.push(u8::from(x)),
            Self::Vector6d(v) => v.iter().for_each(|x| out.extend(x.to_be_bytes())),
            Self::Vector3d(v) => v.iter().for_each(|x| out.extend(x.to_be_bytes())),
            Self::Vector6Int32(v) => v.iter().for_each(|x| out.extend(x.to_be_bytes())),
            Self::Vector6Uint32(v) => v.iter().for_each(|x| out.extend(x.to_be_bytes())),
        }
    }

    fn read(kind: ValueType, b: &[u8]) -> Self {
        let u32_at = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
        let u64_at = |i: usize| {
            let mut x = [0; 8];
            x.copy_from_slice(&b[i..i + 8]);
            u64::from_be_bytes(x)
        };
        let f64_at = |i: usize| f64::from_bits(u64_at(i));
        match kind {
            ValueType::Double => Self::Double(f64_at(0)),
            ValueType::Uint32 => Self::Uint32(u32_at(0)),
            ValueType::Int32 => Self::Int32(u32_at(0) as i32),
            ValueType::Uint64 => Self::Uint64(u64_at(0)),
            ValueType::Uint8 => Self::Uint8(b[0]),
            ValueType::Bool => Self::Bool(b[0] != 0),
            ValueType::Vector6d => Self::Vector6d(std::array::from_fn(|i| f64_at(8 * i))),
            ValueType::Vector3d => Self::Vector3d(std::array::from_fn(|i| f64_at(8 * i))),
            ValueType::Vector6Int32 => {
                Self::Vector6Int32(std::array::from_fn(|i| u32_at(4 * i) as i32))
            }
            ValueType::Vector6Uint32 => Self::Vector6Uint32(std::array::from_fn(|i| u32_at(4 * i))),
        }
    }
}

/// A package that is not valid RTDE.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum RtdeError {
    /// The size field is smaller than the header or larger than the bytes there.
    #[error("package size {size} with {len} bytes there")]
    Size {
        /// The size field.
        size: usize,
        /// Bytes available.
        len: usize,
    },
    /// A type this side does not expect.
    #[error("unexpected package type {0:#04x} ({c})", c = *.0 as char)]
    Type(u8),
    /// The payload does not fit its type.
    #[error("`{kind}` package: {why}", kind = *.kind as char)]
    Payload {
        /// Package type.
        kind: u8,
        /// What is wrong.
        why: String,
    },
}

/// What a client sends.
#[derive(Debug, Clone, PartialEq)]
pub enum Request {
    /// `V`: the protocol version the client speaks.
    ProtocolVersion(u16),
    /// `v`.
    ControllerVersion,
    /// `O`: output frequency, Hz, and variable names.
    SetupOutputs {
        /// Hz.
        frequency: f64,
        /// Variable names.
        names: Vec<String>,
    },
    /// `I`: input variable names.
    SetupInputs(Vec<String>),
    /// `S`.
    Start,
    /// `P`.
    Pause,
    /// `U`: an input recipe's values (raw, decoded against the recipe).
    Data {
        /// Recipe id.
        recipe: u8,
        /// Packed values.
        payload: Vec<u8>,
    },
    /// `M`: a text message from the client (v2: level, then text, source).
    Text(String),
}

/// What the controller sends.
#[derive(Debug, Clone, PartialEq)]
pub enum Reply {
    /// `V`: accepted or not.
    ProtocolVersion(bool),
    /// `v`: major, minor, bugfix, build.
    ControllerVersion([u32; 4]),
    /// `O`: recipe id and one type name per variable (`NOT_FOUND` for unknown ones).
    SetupOutputs {
        /// Recipe id (0 when a name was not found).
        recipe: u8,
        /// Type names.
        types: Vec<String>,
    },
    /// `I`: recipe id and types (`IN_USE` / `NOT_FOUND`).
    SetupInputs {
        /// Recipe id.
        recipe: u8,
        /// Type names.
        types: Vec<String>,
    },
    /// `S`: started.
    Start(bool),
    /// `P`: paused.
    Pause(bool),
    /// `U`: an output recipe's values.
    Data {
        /// Recipe id.
        recipe: u8,
        /// Packed values.
        payload: Vec<u8>,
    },
    /// `M`: a message (level, text, source).
    Text {
        /// Warning level (0 exception … 3 info).
        level: u8,
        /// The text.
        text: String,
        /// Where it came from.
        source: String,
    },
}

/// `t`'s first 255 bytes or fewer, ending on a character boundary (a text field's length is
/// one byte).
fn short(t: &str) -> &str {
    let mut n = t.len().min(255);
    while !t.is_char_boundary(n) {
        n -= 1;
    }
    &t[..n]
}

fn frame(kind: u8, payload: &[u8], out: &mut Vec<u8>) {
    out.clear();
    let size = (HEADER + payload.len()) as u16;
    out.extend(size.to_be_bytes());
    out.push(kind);
    out.extend(payload);
}

/// A whole package at the front of a buffer: its type, its payload, and the bytes it used.
pub type Split<'a> = (u8, &'a [u8], usize);

/// Split a whole package off the front of `buf`, or `None` when more bytes are needed.
pub fn split(buf: &[u8]) -> Result<Option<Split<'_>>, RtdeError> {
    if buf.len() < HEADER {
        return Ok(None);
    }
    let size = usize::from(u16::from_be_bytes([buf[0], buf[1]]));
    if size < HEADER {
        return Err(RtdeError::Size {
            size,
            len: buf.len(),
        });
    }
    if buf.len() < size {
        return Ok(None);
    }
    Ok(Some((buf[2], &buf[HEADER..size], size)))
}

fn payload_err(kind: u8, why: impl Into<String>) -> RtdeError {
    RtdeError::Payload {
        kind,
        why: why.into(),
    }
}

fn text(kind: u8, b: &[u8]) -> Result<String, RtdeError> {
    String::from_utf8(b.to_vec()).map_err(|_| payload_err(kind, "names are not UTF-8"))
}

fn names(kind: u8, b: &[u8]) -> Result<Vec<String>, RtdeError> {
    let t = text(kind, b)?;
    // ur_rtde ends its list with a comma; the controller takes trailing commas as the end.
    let t = t.trim_end_matches(',');
    if t.is_empty() {
        return Err(payload_err(kind, "no variable names"));
    }
    Ok(t.split(',').map(str::to_owned).collect())
}

impl Request {
    /// Encode into `out` (cleared first).
    pub fn encode(&self, out: &mut Vec<u8>) {
        let mut p = Vec::new();
        let kind = match self {
            Self::ProtocolVersion(v) => {
                p.extend(v.to_be_bytes());
                kind::PROTOCOL_VERSION
            }
            Self::ControllerVersion => kind::CONTROLLER_VERSION,
            Self::SetupOutputs { frequency, names } => {
                p.extend(frequency.to_be_bytes());
                p.extend(names.join(",").bytes());
                kind::SETUP_OUTPUTS
            }
            Self::SetupInputs(names) => {
                p.extend(names.join(",").bytes());
                kind::SETUP_INPUTS
            }
            Self::Start => kind::START,
            Self::Pause => kind::PAUSE,
            Self::Data { recipe, payload } => {
                p.push(*recipe);
                p.extend(payload);
                kind::DATA
            }
            Self::Text(t) => {
                let t = short(t);
                p.push(t.len() as u8);
                p.extend(t.as_bytes());
                p.push(0);
                p.push(3);
                kind::TEXT_MESSAGE
            }
        };
        frame(kind, &p, out);
    }

    /// Decode a package's type and payload (as [`split`] gives them).
    pub fn decode(kind: u8, p: &[u8]) -> Result<Self, RtdeError> {
        Ok(match kind {
            kind::PROTOCOL_VERSION => match p {
                [a, b] => Self::ProtocolVersion(u16::from_be_bytes([*a, *b])),
                _ => return Err(payload_err(kind, format!("{} bytes, needs 2", p.len()))),
            },
            kind::CONTROLLER_VERSION | kind::START | kind::PAUSE if !p.is_empty() => {
                return Err(payload_err(kind, format!("{} bytes, needs none", p.len())));
            }
            kind::CONTROLLER_VERSION => Self::ControllerVersion,
            kind::START => Self::Start,
            kind::PAUSE => Self::Pause,
            kind::SETUP_OUTPUTS => {
                if p.len() < 8 {
                    return Err(payload_err(kind, "no frequency"));
                }
                let mut f = [0; 8];
                f.copy_from_slice(&p[..8]);
                Self::SetupOutputs {
                    frequency: f64::from_be_bytes(f),
                    names: names(kind, &p[8..])?,
                }
            }
            kind::SETUP_INPUTS => Self::SetupInputs(names(kind, p)?),
            kind::DATA => match p.split_first() {
                Some((r, rest)) => Self::Data {
                    recipe: *r,
                    payload: rest.to_vec(),
                },
                None => return Err(payload_err(kind, "no recipe id")),
            },
            kind::TEXT_MESSAGE => {
                let n = usize::from(*p.first().ok_or_else(|| payload_err(kind, "empty"))?);
                let t = p
                    .get(1..1 + n)
                    .ok_or_else(|| payload_err(kind, "text cut short"))?;
                Self::Text(String::from_utf8_lossy(t).into_owned())
            }
            other => return Err(RtdeError::Type(other)),
        })
    }
}

impl Reply {
    /// Encode into `out` (cleared first).
    pub fn encode(&self, out: &mut Vec<u8>) {
        let mut p = Vec::new();
        let kind = match self {
            Self::ProtocolVersion(ok) => {
                p.push(u8::from(*ok));
                kind::PROTOCOL_VERSION
            }
            Self::ControllerVersion(v) => {
                v.iter().for_each(|x| p.extend(x.to_be_bytes()));
                kind::CONTROLLER_VERSION
            }
            Self::SetupOutputs { recipe, types } => {
                p.push(*recipe);
                p.extend(types.join(",").bytes());
                kind::SETUP_OUTPUTS
            }
            Self::SetupInputs { recipe, types } => {
                p.push(*recipe);
                p.extend(types.join(",").bytes());
                kind::SETUP_INPUTS
            }
            Self::Start(ok) => {
                p.push(u8::from(*ok));
                kind::START
            }
            Self::Pause(ok) => {
                p.push(u8::from(*ok));
                kind::PAUSE
            }
            Self::Data { recipe, payload } => {
                p.push(*recipe);
                p.extend(payload);
                kind::DATA
            }
            Self::Text {
                level,
                text,
                source,
            } => {
                let (text, source) = (short(text), short(source));
                p.push(text.len() as u8);
                p.extend(text.as_bytes());
                p.push(source.len() as u8);
                p.extend(source.as_bytes());
                p.push(*level);
                kind::TEXT_MESSAGE
            }
        };
        frame(kind, &p, out);
    }

    /// Decode a package's type and payload.
    pub fn decode(kind: u8, p: &[u8]) -> Result<Self, RtdeError> {
        let byte = || {
            p.first()
                .copied()
                .ok_or_else(|| payload_err(kind, "empty payload"))
        };
        Ok(match kind {
            kind::PROTOCOL_VERSION => Self::ProtocolVersion(byte()? != 0),
            kind::CONTROLLER_VERSION => {
                if p.len() != 16 {
                    return Err(payload_err(kind, format!("{} bytes, needs 16", p.len())));
                }
                Self::ControllerVersion(std::array::from_fn(|i| {
                    u32::from_be_bytes([p[4 * i], p[4 * i + 1], p[4 * i + 2], p[4 * i + 3]])
                }))
            }
            kind::SETUP_OUTPUTS | kind::SETUP_INPUTS => {
                let recipe = byte()?;
                let types = text(kind, &p[1..])?.split(',').map(str::to_owned).collect();
                if kind == kind::SETUP_OUTPUTS {
                    Self::SetupOutputs { recipe, types }
                } else {
                    Self::SetupInputs { recipe, types }
                }
            }
            kind::START => Self::Start(byte()? != 0),
            kind::PAUSE => Self::Pause(byte()? != 0),
            kind::DATA => Self::Data {
                recipe: byte()?,
                payload: p[1..].to_vec(),
            },
            kind::TEXT_MESSAGE => {
                let n = usize::from(byte()?);
                let t = p
                    .get(1..1 + n)
                    .ok_or_else(|| payload_err(kind, "text cut short"))?;
                let m = usize::from(*p.get(1 + n).unwrap_or(&0));
                let s = p.get(2 + n..2 + n + m).unwrap_or(&[]);
                Self::Text {
                    level: p.get(2 + n + m).copied().unwrap_or(3),
                    text: String::from_utf8_lossy(t).into_owned(),
                    source: String::from_utf8_lossy(s).into_owned(),
                }
            }
            other => return Err(RtdeError::Type(other)),
        })
    }
}

/// The layout of a recipe's values.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Recipe {
    /// Its id.
    pub id: u8,
    /// Field names.
    pub names: Vec<String>,
    /// Field types.
    pub types: Vec<ValueType>,
}

impl Recipe {
    /// A recipe from a set-up reply: every type must be a known one.
    pub fn from_reply(id: u8, names: &[String], types: &[String]) -> Result<Self, String> {
        if names.len() != types.len() {
            return Err(format!(
                "{} names but {} types in the reply",
                names.len(),
                types.len()
            ));
        }
        let mut t = Vec::with_capacity(types.len());
        for (n, ty) in names.iter().zip(types) {
            t.push(ValueType::from_name(ty).ok_or_else(|| format!("`{n}`: {ty}"))?);
        }
        Ok(Self {
            id,
            names: names.to_vec(),
            types: t,
        })
    }

    /// Bytes of the packed values.
    pub fn payload_len(&self) -> usize {
        self.types.iter().map(|t| t.size()).sum()
    }

    /// Pack `values` (one per field, of its type).
    pub fn pack(&self, values: &[Value], out: &mut Vec<u8>) -> Result<(), String> {
        out.clear();
        if values.len() != self.types.len() {
            return Err(format!(
                "{} values for {} fields",
                values.len(),
                self.types.len()
            ));
        }
        for ((v, t), n) in values.iter().zip(&self.types).zip(&self.names) {
            if v.kind() != *t {
                return Err(format!("`{n}` is {}, not {}", t.name(), v.kind().name()));
            }
            v.write(out);
        }
        Ok(())
    }

    /// Unpack a data package's payload (after the recipe id).
    pub fn unpack(&self, payload: &[u8], out: &mut Vec<Value>) -> Result<(), String> {
        out.clear();
        if payload.len() != self.payload_len() {
            return Err(format!(
                "recipe {}: {} bytes, needs {}",
                self.id,
                payload.len(),
                self.payload_len()
            ));
        }
        let mut at = 0;
        for t in &self.types {
            out.push(Value::read(*t, &payload[at..]));
            at += t.size();
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
