//! The simulated operator of the dual-arm scenario: scripted hand moves through the coupling,
//! clutch presses and camera changes, adapting when the coupling changes.

use gauntlet_core::ArmDriver;
use gauntlet_mapping::Coupling;
use gauntlet_servo::PoseServo;
use nalgebra::{Isometry3, Point3, Translation3, Vector3};

use super::config::DualScenario;

/// A step of the operator's plan for one arm.
#[derive(Debug, Clone, Copy)]
pub(super) enum Step {
    /// Bring the TCP to this world position (the operator aims there through the coupling).
    Move(Point3<f64>),
    /// Bring the object in the hand (its centre) to this world position: the operator sees
    /// where it sits in the hand and aims the TCP that much beside the goal.
    MoveObject(Point3<f64>),
    /// Close or open the gripper.
    Grip(bool),
    /// Wait.
    Pause(f64),
    /// Press the clutch, move the hand by this much (operator frame) to a more comfortable
    /// place, release.
    Clutch(Vector3<f64>),
    /// Switch to the camera of this yaw (deg) and this displacement scale.
    View(f64, f64),
}

/// The simulated operator of one arm: minimum-jerk hand moves toward the hand pose that the
/// current coupling maps onto the wanted TCP position; a move restarts from where the hand is
/// when the coupling changes (the operator sees the arm and adapts).
pub(super) struct HandOperator {
    pub(super) plan: Vec<(&'static str, Step)>,
    pub(super) at: usize,
    pub(super) hand: Isometry3<f64>,
    pub(super) from: Isometry3<f64>,
    pub(super) to: Isometry3<f64>,
    pub(super) t0: f64,
    pub(super) duration: f64,
    pub(super) started: bool,
    pub(super) version: u64,
    pub(super) clutch: bool,
    pub(super) grip: bool,
    /// A camera / scale change the operator asks for (taken by the loop).
    pub(super) view: Option<(f64, f64)>,
    pub(super) speed: f64,
    pub(super) finished_at: Option<f64>,
    /// Where the TCP is from the object in the hand (world), as the operator sees it.
    pub(super) tcp_from_object: Option<Vector3<f64>>,
}

pub(super) fn min_jerk(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

impl HandOperator {
    pub(super) fn new(plan: Vec<(&'static str, Step)>, hand: Isometry3<f64>, speed: f64) -> Self {
        Self {
            plan,
            at: 0,
            hand,
            from: hand,
            to: hand,
            t0: 0.0,
            duration: 0.0,
            started: false,
            version: 0,
            clutch: false,
            grip: false,
            view: None,
            speed,
            finished_at: None,
            tcp_from_object: None,
        }
    }

    fn begin_move(&mut self, t: f64, to: Isometry3<f64>) {
        self.from = self.hand;
        self.to = to;
        self.t0 = t;
        let d = (to.translation.vector - self.hand.translation.vector).norm();
        self.duration = (d / self.speed).max(0.3);
    }

    /// Move at `t`, watching `arm` (the coupling it is under, where it is).
    pub(super) fn advance<D: ArmDriver<6>>(&mut self, t: f64, arm: &PoseServo<D>) {
        let Some((_, step)) = self.plan.get(self.at).copied() else {
            self.finished_at.get_or_insert(t);
            return;
        };
        let coupling = arm.coupling().copied();
        let base = arm.base_in_world();
        let aim = |p: Point3<f64>, c: &Coupling| {
            let world = Isometry3::from_parts(
                Translation3::from(p.coords),
                base.rotation * arm.tcp_in_base(arm.reference()).rotation,
            );
            c.hand_for(&(base.inverse() * world))
        };
        let goal = match step {
            Step::Move(p) => Some(p),
            Step::MoveObject(p) => Some(p + self.tcp_from_object.unwrap_or_else(Vector3::zeros)),
            _ => None,
        };
        match step {
            Step::Move(_) | Step::MoveObject(_) => {
                let (Some(c), Some(p)) = (coupling, goal) else {
                    return;
                };
                if !self.started || arm.coupling_version() != self.version {
                    self.begin_move(t, aim(p, &c));
                    self.started = true;
                    self.version = arm.coupling_version();
                }
            }
            Step::Pause(d) => {
                if !self.started {
                    self.begin_move(t, self.hand);
                    self.duration = d;
                    self.started = true;
                }
            }
            Step::Grip(close) => {
                self.grip = close;
                self.next();
                return;
            }
            Step::View(yaw, scale) => {
                self.view = Some((yaw, scale));
                self.next();
                return;
            }
            Step::Clutch(shift) => {
                if !self.started {
                    self.clutch = true;
                    let to = Isometry3::from_parts(
                        Translation3::from(self.hand.translation.vector + shift),
                        self.hand.rotation,
                    );
                    self.begin_move(t, to);
                    self.duration = self.duration.max(1.0);
                    self.started = true;
                }
            }
        }
        let s = min_jerk((t - self.t0) / self.duration.max(1e-9));
        self.hand = Isometry3::from_parts(
            Translation3::from(
                self.from
                    .translation
                    .vector
                    .lerp(&self.to.translation.vector, s),
            ),
            self.from.rotation.slerp(&self.to.rotation, s),
        );
        if t - self.t0 >= self.duration {
            if matches!(step, Step::Clutch(_)) {
                self.clutch = false;
            }
            self.next();
        }
    }

    fn next(&mut self) {
        self.at += 1;
        self.started = false;
    }

    pub(super) fn step_name(&self) -> &'static str {
        self.plan.get(self.at).map_or("done", |p| p.0)
    }
}

/// The two operators' plans, in world TCP positions: arm A picks the prism, pushes into the
/// table, reaches past the workspace edge, clutches, switches camera and scale and places the
/// prism in the box; arm B moves toward the box and back (`b_home`: its TCP at home, world).
pub(super) fn operators(s: &DualScenario, b_home: Point3<f64>) -> [HandOperator; 2] {
    let sc = &s.scene;
    let prism = Point3::from(sc.prism);
    let over = |p: Point3<f64>| Point3::new(p.x, p.y, 0.15);
    let box_floor = Point3::from(sc.box_center);
    let place = Point3::new(
        box_floor.x,
        box_floor.y,
        box_floor.z + sc.box_wall_height * 0.75,
    );
    let o = &s.operator;
    let wa = &s.arm_a;
    let edge = Point3::new(wa.workspace_max[0] + o.reach_past_edge_m, prism.y, 0.15);
    let plan_a = if s.hands.is_some() {
        hand_plan(s, prism, box_floor, edge)
    } else {
        vec![
            ("pause", Step::Pause(o.pause_s)),
            ("move above the prism", Step::Move(over(prism))),
            ("descend to the prism", Step::Move(prism)),
            ("grasp", Step::Grip(true)),
            ("wait for the grip", Step::Pause(1.0)),
            ("lift", Step::Move(over(prism))),
            (
                "push into the table",
                Step::Move(Point3::new(prism.x, prism.y + 0.05, -o.overshoot_m)),
            ),
            ("notice the hold", Step::Pause(o.pause_s)),
            ("come back up", Step::Move(over(prism))),
            ("reach past the workspace edge", Step::Move(edge)),
            ("notice the hold", Step::Pause(o.pause_s)),
            ("come back", Step::Move(over(prism))),
            (
                "clutch: re-centre the hand",
                Step::Clutch(Vector3::new(-0.12, 0.0, -0.05)),
            ),
            ("switch to the side camera", Step::View(90.0, 1.0)),
            ("move above the box", Step::Move(over(box_floor))),
            ("fine scale for the placement", Step::View(90.0, 0.5)),
            ("lower into the box", Step::Move(place)),
            ("release", Step::Grip(false)),
            ("wait for the release", Step::Pause(1.0)),
            ("lift clear", Step::Move(over(box_floor))),
        ]
    };
    let b0 = b_home;
    let plan_b = match &s.hands {
        Some(h) => can_plan(h, b0),
        None => vec![
            ("pause", Step::Pause(2.0)),
            (
                "move toward the box",
                Step::Move(Point3::new(b0.x + 0.05, b0.y - 0.15, 0.2)),
            ),
            ("hold still", Step::Pause(5.0)),
            ("move back", Step::Move(Point3::new(b0.x, b0.y, b0.z))),
        ],
    };
    // The operator's hands start at the origin of their tracker workspaces, in the pose the
    // trackers read as identity.
    let [a, b] = hand_start();
    [
        HandOperator::new(plan_a, a, o.speed_m_s),
        HandOperator::new(plan_b, b, o.speed_m_s),
    ]
}

/// Arm A's plan in `dual-hand`, where the SAH takes the prism: Fig. 5's push into the table and
/// reach past the workspace edge come first, with the hand empty (the guard knows the hand, not
/// what it holds: a prism held in it would meet the table before the hand's boxes do), 0.18 m
/// beside the prism (the open thumb reaches 0.11 m sideways, over it); then the pick and place
/// as in `dual-arm`, the hand's grasp point (`tcp`) aimed at the prism's, and the prism — where
/// the operator sees it sit in the hand — carried over the box and set down on its floor (its
/// foot aimed 5 mm into it).
fn hand_plan(
    s: &DualScenario,
    prism: Point3<f64>,
    box_floor: Point3<f64>,
    edge: Point3<f64>,
) -> Vec<(&'static str, Step)> {
    let o = &s.operator;
    let over = |p: Point3<f64>| Point3::new(p.x, p.y, 0.15);
    let half = s.hands.as_ref().map_or(0.0, |h| h.a.height() / 2.0);
    // Carrying, the prism's foot clears the box's walls by `CLEAR_M`.
    let carry = box_floor.z + s.scene.box_wall_height + half + CLEAR_M;
    let aside = Point3::new(prism.x, prism.y + 0.18, prism.z);
    vec![
        ("pause", Step::Pause(o.pause_s)),
        ("move beside the prism", Step::Move(over(aside))),
        (
            "push into the table",
            Step::Move(Point3::new(aside.x, aside.y, -o.overshoot_m)),
        ),
        ("notice the hold", Step::Pause(o.pause_s)),
        ("come back up", Step::Move(over(aside))),
        ("reach past the workspace edge", Step::Move(edge)),
        ("notice the hold", Step::Pause(o.pause_s)),
        ("move above the prism", Step::Move(over(prism))),
        ("descend to the prism", Step::Move(prism)),
        // The arm follows the tracker through its filter: the operator waits for the palm to
        // come to rest on the prism before closing the hand.
        ("let the palm settle on the prism", Step::Pause(SETTLE_S)),
        ("grasp", Step::Grip(true)),
        ("wait for the grip", Step::Pause(1.0)),
        (
            "lift",
            Step::MoveObject(Point3::new(prism.x, prism.y, carry)),
        ),
        (
            "clutch: re-centre the hand",
            Step::Clutch(Vector3::new(-0.12, 0.0, -0.05)),
        ),
        ("switch to the side camera", Step::View(90.0, 1.0)),
        (
            "move above the box",
            Step::MoveObject(Point3::new(box_floor.x, box_floor.y, carry)),
        ),
        ("fine scale for the placement", Step::View(90.0, 0.5)),
        (
            "lower into the box",
            Step::MoveObject(Point3::new(
                box_floor.x,
                box_floor.y,
                box_floor.z + half - 0.005,
            )),
        ),
        ("let the prism settle on the floor", Step::Pause(SETTLE_S)),
        ("release", Step::Grip(false)),
        ("wait for the release", Step::Pause(1.0)),
        ("lift clear", Step::Move(over(box_floor))),
    ]
}

/// Arm B's plan in `dual-hand`, where the SDH takes the can from where it stands
/// (`hands.b.at`, its grasp point) to its mark (`hands.b.mark`) while arm A works: descend
/// onto it, wait for the arm to settle, close, lift, carry it over the mark with its foot
/// `CLEAR_M` off the table (the operator aims the can, not the hand, once it sees it held: the
/// lift starts before, aimed as if the can's centre were the grasp point), set it down, open,
/// lift clear, go back (`b0`: the TCP at home).
fn can_plan(h: &super::HandsConfig, b0: Point3<f64>) -> Vec<(&'static str, Step)> {
    let side = &h.b;
    let [x, y, z] = side.at.unwrap_or([b0.x, b0.y, 0.0]);
    let [mx, my] = side.mark.unwrap_or([x, y]);
    let can = Point3::new(x, y, z);
    let over = |p: Point3<f64>| Point3::new(p.x, p.y, z + 0.08);
    let half = side.height() / 2.0;
    let carry = half + CLEAR_M;
    vec![
        ("pause", Step::Pause(2.0)),
        ("move above the can", Step::Move(over(can))),
        ("descend to the can", Step::Move(can)),
        ("let the hand settle round the can", Step::Pause(SETTLE_S)),
        ("grasp", Step::Grip(true)),
        ("wait for the grip", Step::Pause(1.0)),
        ("lift", Step::MoveObject(Point3::new(x, y, carry))),
        (
            "carry it over its mark",
            Step::MoveObject(Point3::new(mx, my, carry)),
        ),
        (
            "set it down",
            Step::MoveObject(Point3::new(mx, my, half - 0.005)),
        ),
        ("let it settle on the table", Step::Pause(SETTLE_S)),
        ("release", Step::Grip(false)),
        ("wait for the release", Step::Pause(1.0)),
        ("lift clear", Step::Move(over(Point3::new(mx, my, z)))),
        ("move back", Step::Move(b0)),
    ]
}

/// How long an operator waits for the arm to settle — the hand on its object before closing,
/// the object on the floor or the table before opening — s.
const SETTLE_S: f64 = 0.5;

/// How far a carried object's foot clears what it is carried over (the prism: the box's walls;
/// the can: the table), m.
const CLEAR_M: f64 = 0.05;

/// Where the operator's hands start, tracker frames.
pub(super) fn hand_start() -> [Isometry3<f64>; 2] {
    [
        Isometry3::translation(0.3, 0.0, 1.0),
        Isometry3::translation(0.3, 0.6, 1.0),
    ]
}
