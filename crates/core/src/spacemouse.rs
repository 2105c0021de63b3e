//! The SpaceMouse: a 6-DOF puck and its buttons (seed 001's arm input).

/// One reading of a SpaceMouse: the puck's six axes and the buttons held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpaceMouseSample {
    /// Time of the reading, s (on the nanosecond clock).
    pub t: f64,
    /// Translation x, y, z and rotation rx, ry, rz in the device's raw counts (about ±350 at
    /// full deflection on most models; `REFERENCES.md`, "SpaceMouse").
    pub axes: [f64; 6],
    /// Buttons held: bit `i` is button `i`.
    pub buttons: u32,
}

impl SpaceMouseSample {
    /// Whether button `i` is held.
    pub fn pressed(&self, i: u32) -> bool {
        i < 32 && self.buttons & (1 << i) != 0
    }

    /// Whether the time and every axis are finite.
    pub fn is_finite(&self) -> bool {
        self.t.is_finite() && self.axes.iter().all(|v| v.is_finite())
    }
}
