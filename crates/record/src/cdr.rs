//! Plain CDR (OMG CDR, little endian, the encoding ROS 2 writes to its bags): just the types the
//! recorder's messages use. Alignment counts from the byte after the 4-byte encapsulation header.

/// Encapsulation header of little-endian plain CDR.
const HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// Writes one CDR message into a reusable buffer.
#[derive(Debug, Default)]
pub struct Writer {
    buf: Vec<u8>,
}

impl Writer {
    /// Start a new message, reusing the buffer.
    pub fn start(&mut self) -> &mut Self {
        self.buf.clear();
        self.buf.extend_from_slice(&HEADER);
        self
    }

    /// The message so far.
    pub fn bytes(&self) -> &[u8] {
        &self.buf
    }

    fn align(&mut self, n: usize) {
        while !(self.buf.len() - HEADER.len()).is_multiple_of(n) {
            self.buf.push(0);
        }
    }

    /// A `uint8`.
    pub fn u8(&mut self, v: u8) -> &mut Self {
        self.buf.push(v);
        self
    }

    /// A `uint32` (also `int32` stamps' seconds, sequence lengths).
    pub fn u32(&mut self, v: u32) -> &mut Self {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// A `float64`.
    pub fn f64(&mut self, v: f64) -> &mut Self {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// A `string`: length with the terminating NUL, bytes, NUL.
    pub fn string(&mut self, s: &str) -> &mut Self {
        self.u32(s.len() as u32 + 1);
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0);
        self
    }

    /// A `builtin_interfaces/Time` for `ns` nanoseconds.
    pub fn stamp(&mut self, ns: u64) -> &mut Self {
        self.u32((ns / 1_000_000_000) as u32)
            .u32((ns % 1_000_000_000) as u32)
    }

    /// A `string[]`.
    pub fn strings<S: AsRef<str>>(&mut self, v: &[S]) -> &mut Self {
        self.u32(v.len() as u32);
        for s in v {
            self.string(s.as_ref());
        }
        self
    }

    /// A `float64[]`.
    pub fn f64s(&mut self, v: &[f64]) -> &mut Self {
        self.u32(v.len() as u32);
        for x in v {
            self.f64(*x);
        }
        self
    }

    /// A fixed-size `uint8[N]` (no length: e.g. `unique_identifier_msgs/UUID`).
    pub fn u8_array(&mut self, v: &[u8]) -> &mut Self {
        self.buf.extend_from_slice(v);
        self
    }

    /// A `uint8[]`.
    pub fn u8s(&mut self, v: &[u8]) -> &mut Self {
        self.u32(v.len() as u32);
        self.buf.extend_from_slice(v);
        self
    }
}

/// A CDR message that does not decode as the expected type.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("CDR message: {what} at byte {at} of {len}")]
pub struct DecodeError {
    /// What was wrong.
    pub what: &'static str,
    /// Where in the message.
    pub at: usize,
    /// Message length.
    pub len: usize,
}

/// Reads one CDR message.
#[derive(Debug)]
pub struct Reader<'a> {
    buf: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    /// A reader of `buf`, which must start with the little-endian encapsulation header.
    pub fn new(buf: &'a [u8]) -> Result<Self, DecodeError> {
        if buf.len() < 4 || buf[..4] != HEADER {
            return Err(DecodeError {
                what: "not little-endian plain CDR (encapsulation header)",
                at: 0,
                len: buf.len(),
            });
        }
        Ok(Self { buf, at: 4 })
    }

    fn fail<T>(&self, what: &'static str) -> Result<T, DecodeError> {
        Err(DecodeError {
            what,
            at: self.at,
            len: self.buf.len(),
        })
    }

    fn take(&mut self, n: usize, align: usize) -> Result<&'a [u8], DecodeError> {
        let pad = (align - (self.at - 4) % align) % align;
        let start = self.at + pad;
        match self.buf.get(start..start.saturating_add(n)) {
            Some(s) => {
                self.at = start + n;
                Ok(s)
            }
            None => self.fail("message ends early"),
        }
    }

    /// A `uint8`.
    pub fn u8(&mut self) -> Result<u8, DecodeError> {
        Ok(self.take(1, 1)?[0])
    }

    /// A `uint32`.
    pub fn u32(&mut self) -> Result<u32, DecodeError> {
        let b = self.take(4, 4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }

    /// A `float64`.
    pub fn f64(&mut self) -> Result<f64, DecodeError> {
        let b = self.take(8, 8)?;
        let mut a = [0; 8];
        a.copy_from_slice(b);
        Ok(f64::from_le_bytes(a))
    }

    /// A sequence length, checked against the bytes left (each element takes at least `min`).
    fn len(&mut self, min: usize) -> Result<usize, DecodeError> {
        let n = self.u32()? as usize;
        if n.saturating_mul(min) > self.buf.len() - self.at {
            return self.fail("sequence longer than the message");
        }
        Ok(n)
    }

    /// A `string`.
    pub fn string(&mut self) -> Result<String, DecodeError> {
        let n = self.len(1)?;
        if n == 0 {
            return self.fail("string without its terminating NUL");
        }
        let b = self.take(n, 1)?;
        match std::str::from_utf8(&b[..n - 1]) {
            Ok(s) if b[n - 1] == 0 => Ok(s.to_owned()),
            _ => self.fail("string not UTF-8 or not NUL-terminated"),
        }
    }

    /// A `builtin_interfaces/Time` as nanoseconds.
    pub fn stamp(&mut self) -> Result<u64, DecodeError> {
        let s = u64::from(self.u32()?);
        let ns = u64::from(self.u32()?);
        if ns >= 1_000_000_000 {
            return self.fail("nanoseconds field of a time stamp ≥ 1e9");
        }
        Ok(s * 1_000_000_000 + ns)
    }

    /// A `string[]`.
    pub fn strings(&mut self) -> Result<Vec<String>, DecodeError> {
        let n = self.len(5)?;
        (0..n).map(|_| self.string()).collect()
    }

    /// A `float64[]`.
    pub fn f64s(&mut self) -> Result<Vec<f64>, DecodeError> {
        let n = self.len(8)?;
        (0..n).map(|_| self.f64()).collect()
    }

    /// A fixed-size `uint8[N]`.
    pub fn u8_array<const N: usize>(&mut self) -> Result<[u8; N], DecodeError> {
        let mut a = [0; N];
        a.copy_from_slice(self.take(N, 1)?);
        Ok(a)
    }

    /// A `uint8[]`.
    pub fn u8s(&mut self) -> Result<Vec<u8>, DecodeError> {
        let n = self.len(1)?;
        Ok(self.take(n, 1)?.to_vec())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn alignment_follows_the_encapsulation_header() {
        let mut w = Writer::default();
        w.start().u8(7).f64(1.5);
        // 4 header bytes, u8, 7 bytes of padding, 8 bytes of f64.
        assert_eq!(w.bytes().len(), 4 + 1 + 7 + 8);
        assert_eq!(&w.bytes()[12..], &1.5f64.to_le_bytes());
        let mut w = Writer::default();
        w.start().string("ab");
        assert_eq!(w.bytes(), &[0, 1, 0, 0, 3, 0, 0, 0, b'a', b'b', 0]);
    }

    proptest! {
        #[test]
        fn what_is_written_reads_back(
            ns in any::<u32>().prop_map(u64::from),
            names in proptest::collection::vec("[a-z_]{0,12}", 0..8),
            values in proptest::collection::vec(any::<f64>(), 0..8),
            flags in proptest::collection::vec(any::<u8>(), 0..8),
        ) {
            let mut w = Writer::default();
            w.start().stamp(ns).strings(&names).f64s(&values).u8s(&flags);
            let mut r = Reader::new(w.bytes()).expect("header");
            prop_assert_eq!(r.stamp().expect("stamp"), ns);
            prop_assert_eq!(r.strings().expect("names"), names);
            let back = r.f64s().expect("values");
            prop_assert_eq!(back.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                values.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
            prop_assert_eq!(r.u8s().expect("flags"), flags);
        }

        #[test]
        fn any_truncation_is_an_error_not_a_panic(cut in 0usize..64) {
            let mut w = Writer::default();
            w.start().stamp(5).strings(&["a", "bc"]).f64s(&[1.0, 2.0]);
            let b = &w.bytes()[..cut.min(w.bytes().len() - 1)];
            let decoded = Reader::new(b).and_then(|mut r| {
                r.stamp()?;
                r.strings()?;
                r.f64s()
            });
            prop_assert!(decoded.is_err());
        }
    }
}
