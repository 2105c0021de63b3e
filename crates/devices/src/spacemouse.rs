//! The SpaceMouse, two ways: through spacenavd's socket, or raw hidraw reports.
//!
//! spacenavd (protocol v0): an AF_UNIX stream socket, `/var/run/spnav.sock` by default; each
//! event is eight native-endian `i32`: `[0, x, y, z, rx, ry, rz, period_ms]` for motion,
//! `[1 | 2, button, …]` for a press or a release. Raw HID (vendor 0x046D): little-endian
//! `i16`; report 1 is the translation (x, y, z) — or all six axes on newer devices —,
//! report 2 the rotation, report 3 the button bitmask (`REFERENCES.md`, "SpaceMouse").

use std::fs::File;
use std::io::{ErrorKind, Read, Write};
use std::os::unix::net::{UnixListener, UnixStream};
use std::path::{Path, PathBuf};
use std::time::Duration;

use gauntlet_core::{DriverError, SpaceMouseSample};
use gauntlet_runtime::Device;

/// spacenavd's default socket.
pub const SPACENAVD_SOCKET: &str = "/var/run/spnav.sock";
/// Bytes of one spacenavd event.
pub const EVENT_LEN: usize = 32;

/// One spacenavd event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpnavEvent {
    /// The puck moved: x, y, z, rx, ry, rz, and the time since the last motion event, ms.
    Motion {
        /// Translation and rotation counts.
        axes: [i32; 6],
        /// Milliseconds since the previous motion event.
        period_ms: i32,
    },
    /// A button went down.
    Press(i32),
    /// A button came up.
    Release(i32),
}

/// A malformed event or report.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum EventError {
    /// An event type spacenavd does not send.
    #[error("spacenavd event type {0} (expected 0 motion, 1 press, 2 release)")]
    Type(i32),
    /// A button number outside 0…31.
    #[error("button {0} (expected 0…31)")]
    Button(i32),
    /// A hidraw report id this driver does not know.
    #[error("hidraw report id {0} (expected 1 translation, 2 rotation, 3 buttons)")]
    Report(u8),
    /// A hidraw report shorter than its id needs.
    #[error("hidraw report {id}: {len} bytes, needs {need}")]
    Short {
        /// Report id.
        id: u8,
        /// Bytes there.
        len: usize,
        /// Bytes needed.
        need: usize,
    },
}

/// Decode one spacenavd event.
pub fn parse_event(bytes: &[u8; EVENT_LEN]) -> Result<SpnavEvent, EventError> {
    let v: [i32; 8] = std::array::from_fn(|i| {
        i32::from_ne_bytes([
            bytes[4 * i],
            bytes[4 * i + 1],
            bytes[4 * i + 2],
            bytes[4 * i + 3],
        ])
    });
    match v[0] {
        0 => Ok(SpnavEvent::Motion {
            axes: [v[1], v[2], v[3], v[4], v[5], v[6]],
            period_ms: v[7],
        }),
        1 | 2 if !(0..32).contains(&v[1]) => Err(EventError::Button(v[1])),
        1 => Ok(SpnavEvent::Press(v[1])),
        2 => Ok(SpnavEvent::Release(v[1])),
        t => Err(EventError::Type(t)),
    }
}

/// Encode one spacenavd event (what the daemon, or its double, sends).
pub fn encode_event(e: &SpnavEvent) -> [u8; EVENT_LEN] {
    let v: [i32; 8] = match *e {
        SpnavEvent::Motion { axes, period_ms } => [
            0, axes[0], axes[1], axes[2], axes[3], axes[4], axes[5], period_ms,
        ],
        SpnavEvent::Press(b) => [1, b, 0, 0, 0, 0, 0, 0],
        SpnavEvent::Release(b) => [2, b, 0, 0, 0, 0, 0, 0],
    };
    let mut out = [0; EVENT_LEN];
    for (i, x) in v.iter().enumerate() {
        out[4 * i..4 * i + 4].copy_from_slice(&x.to_ne_bytes());
    }
    out
}

/// The puck's state, updated event by event.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PuckState {
    /// The six axes, raw counts.
    pub axes: [f64; 6],
    /// Buttons held.
    pub buttons: u32,
}

impl PuckState {
    /// Apply a spacenavd event.
    pub fn apply(&mut self, e: &SpnavEvent) {
        match *e {
            SpnavEvent::Motion { axes, .. } => {
                for (d, s) in self.axes.iter_mut().zip(axes) {
                    *d = f64::from(s);
                }
            }
            SpnavEvent::Press(b) => self.buttons |= 1 << (b & 31),
            SpnavEvent::Release(b) => self.buttons &= !(1 << (b & 31)),
        }
    }

    /// Apply every hidraw report in `bytes` (one read of the device, or a run of reports from a
    /// file); returns how many were applied.
    pub fn apply_reports(&mut self, layout: HidLayout, bytes: &[u8]) -> Result<usize, EventError> {
        let mut at = 0;
        let mut n = 0;
        while at < bytes.len() {
            let id = bytes[at];
            let need = match id {
                1 if layout.six_axis_report1 => 12,
                1 | 2 => 6,
                3 => layout.button_bytes,
                other => return Err(EventError::Report(other)),
            };
            let body = &bytes[at + 1..];
            if body.len() < need {
                return Err(EventError::Short {
                    id,
                    len: body.len(),
                    need,
                });
            }
            let i16_at = |i: usize| f64::from(i16::from_le_bytes([body[2 * i], body[2 * i + 1]]));
            match id {
                1 => {
                    for i in 0..need / 2 {
                        self.axes[i] = i16_at(i);
                    }
                }
                2 => {
                    for i in 0..3 {
                        self.axes[3 + i] = i16_at(i);
                    }
                }
                _ => {
                    self.buttons = body[..need.min(4)]
                        .iter()
                        .enumerate()
                        .fold(0, |m, (i, &b)| m | u32::from(b) << (8 * i));
                }
            }
            at += 1 + need;
            n += 1;
        }
        Ok(n)
    }
}

/// What a device's hidraw reports look like.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HidLayout {
    /// Report 1 carries all six axes (newer devices) rather than the translation only.
    pub six_axis_report1: bool,
    /// Bytes of the button bitmask in report 3.
    pub button_bytes: usize,
}

impl Default for HidLayout {
    /// The classic SpaceNavigator: report 1 translation, 2 rotation, 3 two bytes of buttons.
    fn default() -> Self {
        Self {
            six_axis_report1: false,
            button_bytes: 2,
        }
    }
}

/// A SpaceMouse read through spacenavd.
pub struct Spacenav {
    stream: UnixStream,
    name: String,
    buf: [u8; EVENT_LEN],
    have: usize,
    state: PuckState,
}

impl Spacenav {
    /// Connect to spacenavd's socket at `path`.
    pub fn connect(path: &Path) -> Result<Self, DriverError> {
        let name = format!("spacenavd {}", path.display());
        let stream = UnixStream::connect(path)
            .and_then(|s| {
                s.set_read_timeout(Some(Duration::from_millis(50)))
                    .map(|()| s)
            })
            .map_err(|e| DriverError::Disconnected {
                device: name.clone(),
                reason: format!("cannot connect: {e} (is spacenavd running?)"),
            })?;
        Ok(Self {
            stream,
            name,
            buf: [0; EVENT_LEN],
            have: 0,
            state: PuckState::default(),
        })
    }
}

impl Device for Spacenav {
    type Sample = SpaceMouseSample;

    fn name(&self) -> String {
        self.name.clone()
    }

    fn read(&mut self, now: &dyn Fn() -> f64) -> Result<Option<SpaceMouseSample>, DriverError> {
        match self.stream.read(&mut self.buf[self.have..]) {
            Ok(0) => Err(DriverError::Disconnected {
                device: self.name.clone(),
                reason: "spacenavd closed the connection".into(),
            }),
            Ok(n) => {
                self.have += n;
                if self.have < EVENT_LEN {
                    return Ok(None);
                }
                self.have = 0;
                let e = parse_event(&self.buf).map_err(|e| DriverError::BadData {
                    device: self.name.clone(),
                    reason: e.to_string(),
                })?;
                self.state.apply(&e);
                Ok(Some(SpaceMouseSample {
                    t: now(),
                    axes: self.state.axes,
                    buttons: self.state.buttons,
                }))
            }
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => Ok(None),
            Err(e) => Err(DriverError::Disconnected {
                device: self.name.clone(),
                reason: e.to_string(),
            }),
        }
    }
}

/// A SpaceMouse read from its hidraw device (or from a file of reports).
pub struct HidRaw {
    file: File,
    name: String,
    layout: HidLayout,
    state: PuckState,
    buf: [u8; 256],
}

impl HidRaw {
    /// Open `path` (e.g. `/dev/hidraw3`) with the device's report `layout`.
    pub fn open(path: &Path, layout: HidLayout) -> Result<Self, DriverError> {
        let name = format!("hidraw {}", path.display());
        let file = File::open(path).map_err(|e| DriverError::Disconnected {
            device: name.clone(),
            reason: format!("cannot open: {e}"),
        })?;
        Ok(Self {
            file,
            name,
            layout,
            state: PuckState::default(),
            buf: [0; 256],
        })
    }
}

impl Device for HidRaw {
    type Sample = SpaceMouseSample;

    fn name(&self) -> String {
        self.name.clone()
    }

    fn read(&mut self, now: &dyn Fn() -> f64) -> Result<Option<SpaceMouseSample>, DriverError> {
        // A hidraw device blocks until the next report and returns exactly one; a file returns
        // what it holds, and its end is the device going away.
        let n = self
            .file
            .read(&mut self.buf)
            .map_err(|e| DriverError::Disconnected {
                device: self.name.clone(),
                reason: e.to_string(),
            })?;
        if n == 0 {
            return Err(DriverError::Disconnected {
                device: self.name.clone(),
                reason: "end of the report stream".into(),
            });
        }
        self.state
            .apply_reports(self.layout, &self.buf[..n])
            .map_err(|e| DriverError::BadData {
                device: self.name.clone(),
                reason: e.to_string(),
            })?;
        Ok(Some(SpaceMouseSample {
            t: now(),
            axes: self.state.axes,
            buttons: self.state.buttons,
        }))
    }
}

/// A spacenavd double: a Unix socket server that sends the events it is given.
pub struct SpacenavDouble {
    path: PathBuf,
    listener: UnixListener,
    client: Option<UnixStream>,
}

impl SpacenavDouble {
    /// Listen at `path` (removed first if it is a stale socket).
    pub fn bind(path: &Path) -> std::io::Result<Self> {
        let _ = std::fs::remove_file(path);
        Ok(Self {
            path: path.to_owned(),
            listener: UnixListener::bind(path)?,
            client: None,
        })
    }

    /// Send `event` to the connected client (accepting it first if need be).
    pub fn send(&mut self, event: &SpnavEvent) -> std::io::Result<()> {
        self.send_bytes(&encode_event(event))
    }

    /// Send raw bytes (for malformed-input tests).
    pub fn send_bytes(&mut self, bytes: &[u8]) -> std::io::Result<()> {
        if self.client.is_none() {
            self.client = Some(self.listener.accept()?.0);
        }
        match &mut self.client {
            Some(c) => c.write_all(bytes),
            None => Ok(()),
        }
    }

    /// Close the client's connection, as spacenavd does when it stops.
    pub fn hang_up(&mut self) {
        self.client = None;
    }
}

impl Drop for SpacenavDouble {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spacenavd_events_round_trip_and_bad_ones_are_refused() {
        for e in [
            SpnavEvent::Motion {
                axes: [1, -2, 350, -350, 0, i32::MIN],
                period_ms: 16,
            },
            SpnavEvent::Press(0),
            SpnavEvent::Release(31),
        ] {
            assert_eq!(parse_event(&encode_event(&e)), Ok(e));
        }
        let mut b = encode_event(&SpnavEvent::Press(1));
        b[..4].copy_from_slice(&7i32.to_ne_bytes());
        assert_eq!(parse_event(&b), Err(EventError::Type(7)));
        let b = encode_event(&SpnavEvent::Press(32));
        assert_eq!(parse_event(&b), Err(EventError::Button(32)));
    }

    #[test]
    fn hid_reports_update_the_axes_and_buttons() {
        let mut s = PuckState::default();
        let mut r = vec![1u8];
        for v in [100i16, -200, 350] {
            r.extend(v.to_le_bytes());
        }
        r.push(2);
        for v in [-1i16, 2, -3] {
            r.extend(v.to_le_bytes());
        }
        r.extend([3, 0b101, 0]);
        assert_eq!(s.apply_reports(HidLayout::default(), &r), Ok(3));
        assert_eq!(s.axes, [100.0, -200.0, 350.0, -1.0, 2.0, -3.0]);
        assert_eq!(s.buttons, 0b101);
        let six = HidLayout {
            six_axis_report1: true,
            button_bytes: 2,
        };
        let mut r = vec![1u8];
        for v in [1i16, 2, 3, 4, 5, 6] {
            r.extend(v.to_le_bytes());
        }
        assert_eq!(s.apply_reports(six, &r), Ok(1));
        assert_eq!(s.axes, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(s.apply_reports(six, &[9, 0, 0]), Err(EventError::Report(9)));
        assert!(matches!(
            s.apply_reports(six, &[1, 0, 0]),
            Err(EventError::Short { id: 1, .. })
        ));
    }
}
