//! The arm-hand task's waypoints and the plan the simulated operator follows: seed 001's pick
//! and place with the buttons, the autograsp, and the holds that compare holding torques; or
//! its tower, the same pick and place block after block, each set down on the one before; or
//! its drawer: draw it by the handle, put the ball in, push it closed.

use gauntlet_hands::{HandModel, Preshape};
use gauntlet_physics::{
    ObjectSpec, PhysicsError, from_above, from_the_side, grasp_pose, pinch_from_above,
};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use super::config::{ArmHandScenario, GraspFrom, MAX_BLOCKS, TaskKind};
use super::operator::{Action, Posture, Wait};

/// The step that turns the operator to a tower's next block.
const BLOCKS: [&str; MAX_BLOCKS] = [
    "block 1", "block 2", "block 3", "block 4", "block 5", "block 6", "block 7", "block 8",
    "block 9", "block 10", "block 11", "block 12",
];

/// The task's waypoints and the plan the operator follows.
pub(super) struct Waypoints {
    pub(super) start: Isometry3<f64>,
    pub(super) plan: Vec<(&'static str, Action)>,
}

/// The names of a take's last three steps (descend, approach, grasp) for an object.
const TAKE: [&str; 3] = ["descend", "approach", "autonomous grasp (button 3)"];

/// Taking an object as seed 001's operator does: button 1 (autonomous), button 4 until the
/// task's preshape (`select`, its index in the hand's file) is selected, button 2 (the
/// preshape), down to the approach, up to the grasp pose, button 3 (the autograsp), the last
/// three steps named `names`.
fn take(
    select: usize,
    approach: Vector3<f64>,
    grasp: Vector3<f64>,
    names: [&'static str; 3],
) -> [(&'static str, Action); 6] {
    [
        ("autonomous mode (button 1)", Action::Press(0, Wait::Pause)),
        ("select the preshape (button 4)", Action::Select(select)),
        ("preshape (button 2)", Action::Press(1, Wait::Preshape)),
        (names[0], Action::Steer(approach)),
        (names[1], Action::Steer(grasp)),
        (names[2], Action::Press(2, Wait::Grasp)),
    ]
}

/// Where each object should end: the mark, or for a tower's `k`-th block the top of the
/// `k` below it (the object's centre, world, m).
pub(super) fn goals(s: &ArmHandScenario, objects: &[ObjectSpec]) -> Vec<Vector3<f64>> {
    if let (Some(d), Some(draw), Some([px, py])) =
        (&s.task.drawer, s.task.draw_m, s.task.place_in_tray_m)
    {
        // In the tray drawn `draw_m`, on its floor.
        return objects
            .iter()
            .map(|o| {
                Vector3::new(
                    d.at[0] - draw + px,
                    d.at[1] + py,
                    d.floor_z + o.shape.rest_height(),
                )
            })
            .collect();
    }
    let [px, py] = s.task.place_at.unwrap_or_default();
    let mut floor = 0.0;
    objects
        .iter()
        .map(|o| {
            let at = Vector3::new(px, py, floor + o.shape.rest_height());
            floor += o.shape.stack_height().unwrap_or(0.0);
            at
        })
        .collect()
}

/// The palm's orientation for the task's grasps, and the direction it comes from (unit, world):
/// from the side along +x, or from above.
pub(super) fn grasp_frame(
    s: &ArmHandScenario,
    model: &HandModel,
    preshape: &Preshape,
) -> Result<(UnitQuaternion<f64>, Vector3<f64>), PhysicsError> {
    Ok(match s.task.grasp_from {
        GraspFrom::Side => (from_the_side(), -Vector3::x()),
        GraspFrom::Above => (pinch_from_above(model, preshape)?, Vector3::z()),
        GraspFrom::PalmDown => (from_above(), Vector3::z()),
    })
}

pub(super) fn waypoints(
    s: &ArmHandScenario,
    (preshape, select): (&Preshape, usize),
    objects: &[ObjectSpec],
    (rot, from): (UnitQuaternion<f64>, Vector3<f64>),
) -> Waypoints {
    let t = &s.task;
    // The object sits `depth_m` deeper in the hand than the preshape's grasp centre (the
    // centroid of the open fingertips): a power grasp wraps it with the fingers' length.
    let deeper = rot * Vector3::new(0.0, 0.0, t.depth_m);
    let at = |x: f64, y: f64, z: f64| {
        let mut p = grasp_pose(preshape, rot, Vector3::new(x, y, z));
        p.translation.vector += deeper;
        p
    };
    let back = from * t.approach_m;
    let up = Vector3::new(0.0, 0.0, t.lift_m);
    let above = Vector3::new(0.0, 0.0, t.start_above_m);
    let goals = goals(s, objects);
    if let (TaskKind::Drawer, Some(object), Some(goal)) = (t.kind, objects.first(), goals.first()) {
        return drawer(s, &at, select, (rot, from), object, goal);
    }
    let mut start = None;
    let mut plan = Vec::new();
    for (k, (object, goal)) in objects.iter().zip(&goals).enumerate() {
        let [ox, oy] = object.at;
        let grasp = at(ox, oy, t.grasp_height_m).translation.vector;
        // The object's centre over its goal, a millimetre below its resting height: the
        // operator arrives (within `tolerance_m`) only once it is down, not hovering above it —
        // let go a few millimetres up, it would fall, a drop. Set down above what it stands
        // on as the operator sees it (`SetDown`): a tower settles a little under its blocks.
        let mark = goal - Vector3::new(0.0, 0.0, 0.001);
        let down = Vector3::new(goal.x, goal.y, object.shape.rest_height() - 0.001);
        // Carried `lift_m` above where it goes (a tower's top block, the tower), lifted as high.
        let rise = Vector3::new(0.0, 0.0, goal.z - object.shape.rest_height()) + up;
        let approach = grasp + back;
        // The operator stops the palm short of the object (pressing it would push it away).
        let grasp = grasp + from * t.standoff_m;
        start.get_or_insert(approach + above);
        if objects.len() > 1 {
            plan.push((BLOCKS[k], Action::Focus(k)));
        }
        if k > 0 {
            // From over the last one, back over this one's approach (above the others).
            plan.push(("over the next", Action::Steer(approach + above)));
        }
        plan.extend(take(select, approach, grasp, TAKE));
        plan.extend([
            ("lift", Action::Steer(grasp + rise)),
            ("carry", Action::Carry(mark + up)),
        ]);
        if t.hold_s > 0.0 && k == 0 {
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
                ("set down", Action::SetDown(down)),
                ("let go: open the glove", Action::Glove(Posture::Open, 0.8)),
            ]);
        } else {
            plan.extend([
                ("set down", Action::SetDown(down)),
                (
                    "let go: full teleoperation (button 1)",
                    Action::Press(0, Wait::Open),
                ),
            ]);
        }
        if preshape.release.is_some() {
            // The open posture still cages it (four fingertips round a ball, which sits higher
            // in the hand than where it was taken): straighten the caging fingers.
            plan.push((
                "let go: straighten the caging fingers",
                Action::Glove(Posture::Release, 0.0),
            ));
        }
        plan.extend([
            ("withdraw", Action::Withdraw(back)),
            ("clear", Action::Withdraw(up)),
        ]);
    }
    Waypoints {
        start: Isometry3::from_parts(start.unwrap_or_default().into(), rot),
        plan,
    }
}

/// Seed 001 Sec. V-A: the handle grasped like any object and drawn; the ball picked, carried
/// over the tray, set down on its floor and let go; the palm behind the drawn handle pushes the
/// drawer closed.
fn drawer(
    s: &ArmHandScenario,
    at: &dyn Fn(f64, f64, f64) -> Isometry3<f64>,
    select: usize,
    (rot, from): (UnitQuaternion<f64>, Vector3<f64>),
    object: &ObjectSpec,
    goal: &Vector3<f64>,
) -> Waypoints {
    let t = &s.task;
    let (draw, h) = (t.draw_m.unwrap_or_default(), t.grasp_height_m);
    let back = from * t.approach_m;
    let short = -from * t.standoff_m;
    let up = Vector3::new(0.0, 0.0, t.lift_m);
    let above = Vector3::new(0.0, 0.0, t.start_above_m);
    let handle_at = |opening: f64| {
        let [x, y] = t.drawer.as_ref().map_or([0.0; 2], |d| d.handle_at(opening));
        at(x, y, h).translation.vector
    };
    let (handle, drawn) = (handle_at(0.0), handle_at(draw));
    let [ox, oy] = object.at;
    let grasp = at(ox, oy, h).translation.vector;
    let mark = goal - Vector3::new(0.0, 0.0, 0.001);
    let down = Vector3::new(goal.x, goal.y, object.shape.rest_height() - 0.001);
    let handle_names = [
        "descend to the handle",
        "approach the handle",
        "grasp the handle (button 3)",
    ];
    let mut plan = Vec::from(take(select, handle + back, handle - short, handle_names));
    plan.extend([
        ("draw the drawer", Action::Draw(draw)),
        (
            "let go of the handle: full teleoperation (button 1)",
            Action::Press(0, Wait::Open),
        ),
        ("withdraw", Action::Withdraw(back)),
        ("clear", Action::Withdraw(up)),
        ("over the ball", Action::Steer(grasp + back + above)),
    ]);
    plan.extend(take(select, grasp + back, grasp - short, TAKE));
    plan.extend([
        ("lift", Action::Steer(grasp - short + up)),
        ("carry over the tray", Action::Carry(mark + up)),
        ("set down in the tray", Action::SetDown(down)),
        (
            "let go: full teleoperation (button 1)",
            Action::Press(0, Wait::Open),
        ),
        // Up first: the palm is inside the tray's walls.
        ("clear", Action::Withdraw(up)),
        ("withdraw", Action::Withdraw(back)),
        ("behind the handle", Action::Steer(drawn + back + above)),
        ("down behind the handle", Action::Steer(drawn + back)),
        ("close the drawer", Action::Draw(0.0)),
        ("withdraw", Action::Withdraw(back)),
    ]);
    Waypoints {
        start: Isometry3::from_parts((handle + back + above).into(), rot),
        plan,
    }
}
