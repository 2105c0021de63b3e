//! Seed 001's camera rule (telepresence): the world view while the SpaceMouse moves the arm, the
//! hand-eye view while the glove moves the hand; with neither moving, the view stays. Decided
//! each control step, recorded (`/camera`), and followed by the live view's `view` frame.

/// The glove moves the hand when its reference has moved this far on some joint since the last
/// time it did, rad (above the glove's noise: 0.3° a sample in the shipped scenario).
pub const HAND_MOVES_RAD: f64 = 0.035;

/// The camera the operator is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum View {
    /// The workcell, as the world camera sees it.
    #[default]
    World,
    /// The hand's surroundings, from the camera on the palm.
    HandEye,
}

/// The rule's state.
#[derive(Debug, Clone, Default)]
pub struct CameraRule {
    view: View,
    /// The hand's reference when the glove last moved it.
    anchor: Vec<f64>,
}

impl CameraRule {
    /// One control step: whether the SpaceMouse commands the arm a motion (its twist after the
    /// dead band is not zero), and the reference the glove gives the hand (`None` when the glove
    /// does not drive it: the autonomous modes). Returns the view.
    pub fn update(&mut self, arm_moves: bool, hand_reference: Option<&[f64]>) -> View {
        let hand_moves = hand_reference.is_some_and(|r| {
            let moved = self.anchor.len() != r.len()
                || self
                    .anchor
                    .iter()
                    .zip(r)
                    .any(|(a, b)| (a - b).abs() > HAND_MOVES_RAD);
            if moved {
                self.anchor.clear();
                self.anchor.extend_from_slice(r);
            }
            moved
        });
        if arm_moves {
            self.view = View::World;
        } else if hand_moves {
            self.view = View::HandEye;
        }
        self.view
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_view_follows_the_device_that_moves_and_stays_when_neither_does() {
        let mut c = CameraRule::default();
        assert_eq!(c.update(false, None), View::World);
        // The glove takes the hand (its first reference) and moves it.
        assert_eq!(c.update(false, Some(&[0.0, 0.0])), View::HandEye);
        // Noise below the threshold, and nothing moving: the view stays.
        assert_eq!(c.update(false, Some(&[0.01, -0.01])), View::HandEye);
        assert_eq!(c.update(false, None), View::HandEye);
        // The SpaceMouse moves the arm: the world view, even while the glove moves too.
        assert_eq!(c.update(true, Some(&[0.5, 0.0])), View::World);
        assert_eq!(c.update(false, Some(&[0.51, 0.0])), View::World);
        // The glove moves the hand past the threshold: hand-eye again.
        assert_eq!(c.update(false, Some(&[0.6, 0.0])), View::HandEye);
        // In an autonomous mode the glove does not move the hand, however it moves.
        assert_eq!(c.update(true, None), View::World);
        assert_eq!(c.update(false, None), View::World);
    }
}
