//! The SpaceMouse and the glove behind their fault plans (`--fault spacemouse:…`,
//! `--fault glove:…`): what the simulated operator's devices deliver, as a lab's would when they
//! stop, stutter, flood, send NaN or vanish. A replay reads what came through (the recorded
//! readings), so the faults are applied once, here, and never again.

use gauntlet_core::DriverError;
use gauntlet_runtime::{FaultKind, FaultPlan, Faults, Sample};

use super::operator::{BUTTONS, Readings};

/// The devices that deliver readings, as `--fault` names them.
pub const SPACEMOUSE: &str = "spacemouse";
/// See [`SPACEMOUSE`].
pub const GLOVE: &str = "glove";

/// One SpaceMouse report: axes (counts) and buttons.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PuckReading {
    axes: [f64; 6],
    buttons: [bool; BUTTONS],
}

impl Sample for PuckReading {
    // The scenario's readings carry no time stamp of their own (`check` refuses a time jump).
    fn shift(&mut self, _by: f64) {}
    fn poison(&mut self) {
        self.axes = [f64::NAN; 6];
    }
}

/// One glove report: its calibrated angles, rad.
#[derive(Debug, Clone, PartialEq)]
struct GloveReading(Vec<f64>);

impl Sample for GloveReading {
    fn shift(&mut self, _by: f64) {}
    fn poison(&mut self) {
        self.0.iter_mut().for_each(|a| *a = f64::NAN);
    }
}

/// The two devices' fault plans.
pub struct DeviceFaults {
    puck: FaultPlan<PuckReading>,
    glove: FaultPlan<GloveReading>,
}

impl DeviceFaults {
    /// The plans `faults` make for the SpaceMouse and the glove. A time jump is refused: the
    /// scenario's readings are stamped by the tick they arrive at, so there is no stamp to move.
    pub fn new(faults: &Faults) -> Result<Self, String> {
        if let Some(f) = faults.0.iter().find(|f| {
            matches!(f.kind, FaultKind::TimeJump(_)) && [SPACEMOUSE, GLOVE].contains(&&*f.device)
        }) {
            return Err(format!(
                "--fault `{f}`: the SpaceMouse's and the glove's readings in this scenario carry no time stamp of their own (they are stamped on arrival): a time jump cannot happen to them"
            ));
        }
        Ok(Self {
            puck: faults.plan(SPACEMOUSE),
            glove: faults.plan(GLOVE),
        })
    }

    /// What comes through at `t` of what the devices would deliver; an error names the device
    /// that is gone.
    pub fn apply(&mut self, t: f64, readings: Readings) -> Result<Readings, DriverError> {
        let puck = self.puck.apply(
            t,
            Ok(readings
                .puck
                .map(|(axes, buttons)| PuckReading { axes, buttons })),
        )?;
        let glove = self.glove.apply(t, Ok(readings.glove.map(GloveReading)))?;
        Ok(Readings {
            puck: puck.map(|p| (p.axes, p.buttons)),
            glove: glove.map(|g| g.0),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gauntlet_runtime::Fault;

    fn faults(specs: &[&str]) -> Faults {
        Faults(specs.iter().map(|s| Fault::parse(s).unwrap()).collect())
    }

    fn readings() -> Readings {
        Readings {
            puck: Some(([1.0; 6], [true, false, false, false])),
            glove: Some(vec![0.5; 22]),
        }
    }

    #[test]
    fn each_device_fails_as_its_plan_says_and_only_then() {
        let mut d =
            DeviceFaults::new(&faults(&["spacemouse:nan@1-2", "glove:silence@1.5"])).unwrap();
        assert_eq!(d.apply(0.5, readings()).unwrap(), readings());
        let r = d.apply(1.2, readings()).unwrap();
        assert!(r.puck.unwrap().0.iter().all(|a| a.is_nan()));
        // The buttons come through as they were; the scenario ignores a report it refuses.
        assert_eq!(r.puck.unwrap().1, [true, false, false, false]);
        assert_eq!(r.glove, readings().glove);
        let r = d.apply(1.6, readings()).unwrap();
        assert_eq!(r.glove, None);
        assert!(r.puck.unwrap().0.iter().all(|a| a.is_nan()));
        let r = d.apply(2.5, readings()).unwrap();
        assert_eq!((r.puck, r.glove), (readings().puck, None));
    }

    #[test]
    fn a_vanished_device_is_an_error_naming_it() {
        let mut d = DeviceFaults::new(&faults(&["glove:vanish@3"])).unwrap();
        assert!(d.apply(2.9, readings()).is_ok());
        let e = d.apply(3.0, readings()).unwrap_err().to_string();
        assert!(e.contains("glove"), "{e}");
    }

    #[test]
    fn a_time_jump_is_refused_by_name() {
        let Err(e) = DeviceFaults::new(&faults(&["spacemouse:jump=1@3"])) else {
            panic!("accepted");
        };
        assert!(
            e.contains("spacemouse:jump") && e.contains("time stamp"),
            "{e}"
        );
    }
}
