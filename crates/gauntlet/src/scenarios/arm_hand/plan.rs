//! The arm-hand task's waypoints and the plan the simulated operator follows: seed 001's pick
//! and place with the buttons, the autograsp, and the holds that compare holding torques.

use gauntlet_hands::Preshape;
use gauntlet_physics::{ObjectSpec, from_the_side, grasp_pose};
use nalgebra::{Isometry3, Vector3};

use super::config::ArmHandScenario;
use super::operator::{Action, Posture, Wait};

/// The task's waypoints and the plan the operator follows.
pub(super) struct Waypoints {
    pub(super) start: Isometry3<f64>,
    pub(super) plan: Vec<(&'static str, Action)>,
}

pub(super) fn waypoints(
    s: &ArmHandScenario,
    preshape: &Preshape,
    object: &ObjectSpec,
) -> Waypoints {
    let t = &s.task;
    let [ox, oy] = t.object.at;
    let rot = from_the_side();
    // The object sits `depth_m` deeper in the hand than the preshape's grasp centre (the
    // centroid of the open fingertips): a power grasp wraps it with the fingers' length.
    let deeper = rot * Vector3::new(0.0, 0.0, t.depth_m);
    let at = |x: f64, y: f64, z: f64| {
        let mut p = grasp_pose(preshape, rot, Vector3::new(x, y, z));
        p.translation.vector += deeper;
        p
    };
    let grasp = at(ox, oy, t.grasp_height_m).translation.vector;
    let back = Vector3::new(-t.approach_m, 0.0, 0.0);
    let up = Vector3::new(0.0, 0.0, t.lift_m);
    let [px, py] = t.place_at;
    // The object's centre over the mark, a millimetre below its resting height: the operator
    // arrives (within `tolerance_m`) only once it is down on the table, not hovering above it —
    // let go a few millimetres up, it would fall, a drop.
    let rest = object.shape.rest_height();
    let mark = Vector3::new(px, py, rest - 0.001);
    let approach = grasp + back;
    // The operator stops the palm short of the object (pressing it would push it away).
    let grasp = grasp - Vector3::new(t.standoff_m, 0.0, 0.0);
    let start = approach + Vector3::new(0.0, 0.0, t.start_above_m);
    let mut plan = vec![
        ("autonomous mode (button 1)", Action::Press(0, Wait::Pause)),
        ("preshape (button 2)", Action::Press(1, Wait::Preshape)),
        ("descend", Action::Steer(approach)),
        ("approach", Action::Steer(grasp)),
        ("autonomous grasp (button 3)", Action::Press(2, Wait::Grasp)),
        ("lift", Action::Steer(grasp + up)),
        ("carry", Action::Carry(mark + up)),
    ];
    if t.hold_s > 0.0 {
        // Seed 001's comparison in the same run, like for like: the object held still aloft
        // under the autonomous grasp; the operator closes the glove on it (the hand does not
        // follow it yet), takes the hand back into full teleoperation and holds it as long;
        // then sets it down and lets go by opening the glove.
        plan.extend([
            ("autonomous hold", Action::Keep(t.hold_s)),
            ("close the glove", Action::Glove(Posture::Closed, 0.0)),
            (
                "full teleoperation (button 1)",
                Action::Press(0, Wait::Pause),
            ),
            ("teleoperated hold", Action::Keep(t.hold_s)),
            ("set down", Action::Carry(mark)),
            ("let go: open the glove", Action::Glove(Posture::Open, 0.8)),
        ]);
    } else {
        plan.extend([
            ("set down", Action::Carry(mark)),
            (
                "let go: full teleoperation (button 1)",
                Action::Press(0, Wait::Open),
            ),
        ]);
    }
    plan.extend([
        ("withdraw", Action::Withdraw(back)),
        ("clear", Action::Withdraw(up)),
    ]);
    Waypoints {
        start: Isometry3::from_parts(start.into(), rot),
        plan,
    }
}
