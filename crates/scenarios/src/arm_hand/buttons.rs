//! The SpaceMouse's buttons as seed 001 sets them — (1) full teleoperation ↔ autonomous, (2)
//! go to the selected preshape, (3) execute the autograsp — and (4) select the next preshape.

use gauntlet_hands::{Mode, Preshape};

use super::ArmHand;
use super::operator::{BUTTONS, SELECT};

impl ArmHand {
    /// The selected preshape.
    pub(super) fn preshape(&self) -> &Preshape {
        &self.preshapes[self.selected]
    }

    /// The SpaceMouse's buttons: act on each press (a released → pressed edge).
    pub(super) fn on_buttons(&mut self, t: f64, now: [bool; BUTTONS]) {
        for (k, (&was, &is)) in self.buttons.iter().zip(now.iter()).enumerate() {
            if was || !is {
                continue;
            }
            self.counts.presses[k] += 1;
            let teleop = self.control.mode() == Mode::Teleoperation;
            match k {
                0 if teleop => self.control.hold(self.scene.angles()),
                0 => self.control.teleoperate(),
                // Selecting moves nothing: it is taken in either mode.
                SELECT => {
                    self.selected = (self.selected + 1) % self.preshapes.len();
                    let name = format!("selected {:?}", self.preshape().name);
                    self.results.push((t, "selection", true, name));
                }
                _ if teleop => self.counts.ignored_presses += 1,
                1 => {
                    let p = &self.preshapes[self.selected];
                    self.control.preshape(p, self.scene.angles());
                }
                _ => {
                    let p = &self.preshapes[self.selected];
                    if let Err(e) = self.control.grasp(p, None) {
                        self.results.push((t, "grasp", false, e));
                    }
                }
            }
        }
        self.buttons = now;
    }
}
