//! The configuration guard of pose teleoperation (seed 002): a commanded configuration is sent
//! only if it is within the joint limits, keeps the TCP inside the workspace, is not at a
//! singularity the motion approaches, follows the commanded pose closely enough, and is free
//! of collisions — itself and the configuration the arm would stop at if it braked from there.
//! Otherwise the last valid configuration is held (docs/design.md invariants 2 and 4).

use nalgebra::{SVector, Vector6};

use crate::collision::{CollisionChecker, Contact, ContactKind};
use gauntlet_kinematics::{condition_number, split};

/// Thresholds of the guard.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuardConfig {
    /// Condition number of the Jacobian above which joint speeds are scaled down (MoveIt
    /// Servo: 17).
    pub slow_condition: f64,
    /// Condition number at which motion that approaches the singularity stops (MoveIt Servo:
    /// 30). Motion that lowers the condition number is always allowed.
    pub stop_condition: f64,
    /// Distance kept from each joint's position limits, rad.
    pub joint_margin_rad: f64,
    /// Largest position error between the commanded pose and the one the limited IK step
    /// reaches before the arm holds, m.
    pub max_pose_error_m: f64,
    /// Largest orientation error of that kind, rad.
    pub max_pose_error_rad: f64,
    /// The Jacobian's linear rows are divided by this length (the arm's reach, m) before its
    /// condition number is taken, so that the number does not depend on units and the arm's
    /// size. Raw, a UR3e at ordinary configurations shows 15–19, which MoveIt's 17 would
    /// already call near-singular.
    pub characteristic_length_m: f64,
    /// How far inside the workspace a held arm's commanded TCP must be before it resumes, m
    /// (hysteresis: no hold–resume chatter at the edge).
    pub resume_margin_m: f64,
}

impl Default for GuardConfig {
    fn default() -> Self {
        Self {
            slow_condition: 17.0,
            stop_condition: 30.0,
            joint_margin_rad: 0.05,
            max_pose_error_m: 0.03,
            max_pose_error_rad: 0.2,
            characteristic_length_m: 0.5,
            resume_margin_m: 0.01,
        }
    }
}

/// An axis-aligned box the TCP must stay in, world frame, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Workspace {
    /// Lower corner.
    pub min: [f64; 3],
    /// Upper corner.
    pub max: [f64; 3],
}

/// Steps to stop from `v` with coordinated braking: every joint slowed by the same fraction
/// each step, as fast as the most constrained joint (acceleration limits `a`, period `dt`)
/// allows.
pub fn braking_steps<const N: usize>(v: &SVector<f64, N>, a: &SVector<f64, N>, dt: f64) -> f64 {
    (0..N).fold(0.0f64, |n, k| n.max(v[k].abs() / (a[k] * dt)))
}

/// Where coordinated braking from `v` stops, relative to where it starts: along `v`, the sum of
/// the decreasing steps (an upper bound: n steps of linearly falling speed).
pub fn braking_offset<const N: usize>(
    v: &SVector<f64, N>,
    a: &SVector<f64, N>,
    dt: f64,
) -> SVector<f64, N> {
    let n = braking_steps(v, a, dt).ceil();
    v * (dt * (n + 1.0) / 2.0)
}

/// The next command of coordinated braking from the last one sent, `previous`: scaled down as
/// a whole, so the arm stops on the straight joint-space line whose end the guard validated
/// (and within the acceleration limits: no joint's speed drops by more than `a·dt`).
pub fn coordinated_brake<const N: usize>(
    previous: &SVector<f64, N>,
    a: &SVector<f64, N>,
    dt: f64,
) -> SVector<f64, N> {
    let n = braking_steps(previous, a, dt);
    if n <= 1.0 {
        SVector::zeros()
    } else {
        previous * (1.0 - 1.0 / n)
    }
}

/// Points of the braking path whose TCP is checked against the workspace.
const BRAKING_SAMPLES: usize = 16;

/// How far past a workspace edge a command may go, m.
pub const WORKSPACE_TOLERANCE_M: f64 = 0.002;

/// Why a configuration was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum HoldReason {
    /// Too close to another link, robot or the scene.
    Collision(ContactKind),
    /// The TCP would leave the workspace.
    Workspace,
    /// At a singularity and moving toward it.
    Singularity,
    /// Within the margin of a joint's position limit.
    JointLimit,
    /// The limited IK step cannot follow the commanded pose (near a singularity, or the
    /// operator moved faster than the arm may).
    TrackingError,
}

impl HoldReason {
    /// Every reason, in the order of their codes (1, 2, …; 0 is "valid").
    pub const ALL: [HoldReason; 7] = [
        HoldReason::Collision(ContactKind::SelfCollision),
        HoldReason::Collision(ContactKind::RobotRobot),
        HoldReason::Collision(ContactKind::Environment),
        HoldReason::Workspace,
        HoldReason::Singularity,
        HoldReason::JointLimit,
        HoldReason::TrackingError,
    ];

    /// The reason's code in recordings: its place in [`HoldReason::ALL`] plus one (0 is
    /// "valid").
    pub fn code(self) -> u8 {
        Self::ALL
            .iter()
            .position(|r| *r == self)
            .map_or(0, |i| i as u8 + 1)
    }

    /// A short name for summaries.
    pub fn name(self) -> &'static str {
        match self {
            HoldReason::Collision(ContactKind::SelfCollision) => "self_collision",
            HoldReason::Collision(ContactKind::RobotRobot) => "robot_robot_collision",
            HoldReason::Collision(ContactKind::Environment) => "environment_collision",
            HoldReason::Workspace => "workspace",
            HoldReason::Singularity => "singularity",
            HoldReason::JointLimit => "joint_limit",
            HoldReason::TrackingError => "tracking_error",
        }
    }
}

/// What was wrong with a refused configuration: enough to print it, nothing allocated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Detail {
    /// A joint value is NaN or infinite.
    NonFinite,
    /// Joint `joint` at `value` rad, inside its limit margin and moving further in.
    Joint {
        /// Joint index.
        joint: usize,
        /// Its value, rad.
        value: f64,
    },
    /// The TCP's coordinate `axis` (0 x, 1 y, 2 z) at `value` m, outside `[min, max]`.
    Workspace {
        /// Axis.
        axis: usize,
        /// The coordinate, m.
        value: f64,
        /// Lower edge, m.
        min: f64,
        /// Upper edge, m.
        max: f64,
    },
    /// The condition number at the step.
    Condition(f64),
    /// The pose error left by the limited IK step, m and rad.
    PoseError {
        /// Position error, m.
        m: f64,
        /// Orientation error, rad.
        rad: f64,
    },
    /// Two bodies closer than the margin (on the way to the stop point).
    Contact(Contact),
}

/// Why a step was refused: the reason and what was hit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Refusal {
    /// The reason.
    pub reason: HoldReason,
    /// What was wrong.
    pub detail: Detail,
}

/// The guard's answer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Verdict {
    /// Send it.
    Valid,
    /// Hold the last valid configuration; why, and what was hit.
    Invalid(Refusal),
}

impl Verdict {
    fn refuse(reason: HoldReason, detail: Detail) -> Self {
        Verdict::Invalid(Refusal { reason, detail })
    }
}

/// Validates commanded configurations of the robots of a [`CollisionChecker`].
#[derive(Debug, Clone)]
pub struct ConfigurationGuard<const N: usize> {
    checker: CollisionChecker,
    workspaces: Vec<Workspace>,
    committed: Vec<SVector<f64, N>>,
    config: GuardConfig,
}

impl<const N: usize> ConfigurationGuard<N> {
    /// A guard over `checker`'s robots, each starting at `start[r]` and confined to
    /// `workspaces[r]`.
    pub fn new(
        checker: CollisionChecker,
        workspaces: Vec<Workspace>,
        start: Vec<SVector<f64, N>>,
        config: GuardConfig,
    ) -> Self {
        Self {
            checker,
            workspaces,
            committed: start,
            config,
        }
    }

    /// The thresholds.
    pub fn config(&self) -> &GuardConfig {
        &self.config
    }

    /// The last accepted configuration of robot `r`.
    pub fn committed(&self, r: usize) -> &SVector<f64, N> {
        &self.committed[r]
    }

    /// The collision checker.
    pub fn checker_mut(&mut self) -> &mut CollisionChecker {
        &mut self.checker
    }

    /// The speed factor (0…1) for robot `r` at `q`: 1 below the slow threshold, falling
    /// linearly to 0 at the stop threshold.
    pub fn speed_scale(&self, r: usize, q: &SVector<f64, N>) -> f64 {
        self.speed_scale_for(self.condition(r, q))
    }

    /// The speed factor (0…1) at condition number `c` (see [`ConfigurationGuard::speed_scale`]).
    pub fn speed_scale_for(&self, c: f64) -> f64 {
        let (lo, hi) = (self.config.slow_condition, self.config.stop_condition);
        if c <= lo {
            1.0
        } else if c >= hi {
            0.0
        } else {
            (hi - c) / (hi - lo)
        }
    }

    /// Condition number of robot `r`'s Jacobian at `q`.
    pub fn condition(&self, r: usize, q: &SVector<f64, N>) -> f64 {
        let (_, mut j) = self.checker.robots()[r].chain().jacobian(q);
        let l = self.config.characteristic_length_m;
        for k in 0..N {
            for i in 0..3 {
                j[(i, k)] /= l;
            }
        }
        condition_number(&j)
    }

    /// Assess `q_new` for robot `r`, now at `q_now`, reached with pose error `pose_error`
    /// from the commanded pose; `stop_offset` is how far each joint travels if the arm brakes
    /// from the new command. The other robots are at their committed configurations.
    pub fn assess(
        &mut self,
        r: usize,
        q_now: &SVector<f64, N>,
        q_new: &SVector<f64, N>,
        pose_error: &Vector6<f64>,
        stop_offset: &SVector<f64, N>,
    ) -> Verdict {
        if !q_new.iter().all(|v| v.is_finite()) {
            return Verdict::refuse(HoldReason::JointLimit, Detail::NonFinite);
        }
        let robot = &self.checker.robots()[r];
        let limits = robot.chain().limits();
        let m = self.config.joint_margin_rad;
        for k in 0..N.min(limits.len()) {
            let (lo, hi) = (limits[k].lower + m, limits[k].upper - m);
            let moving_in =
                (q_new[k] > hi && q_new[k] > q_now[k]) || (q_new[k] < lo && q_new[k] < q_now[k]);
            if moving_in {
                return Verdict::refuse(
                    HoldReason::JointLimit,
                    Detail::Joint {
                        joint: k,
                        value: q_new[k],
                    },
                );
            }
        }
        // The TCP of the command and of where braking from it stops must stay inside (or, if
        // already outside, not move further out).
        let w = self.workspaces[r];
        let was = robot.tcp_in_world(q_now.as_slice()).translation.vector;
        // The braking path is a straight line in joint space and an arc in Cartesian space:
        // it is checked at 16 points (forward kinematics only, cheap).
        for i in 0..=BRAKING_SAMPLES {
            let q = q_new + stop_offset * (i as f64 / BRAKING_SAMPLES as f64);
            let tcp = robot.tcp_in_world(q.as_slice()).translation.vector;
            for i in 0..3 {
                let v = tcp[i];
                // Beyond the edge by more than the tolerance, or beyond it and moving out by
                // more than 0.1 mm in one step: a joint-space step that arcs through the
                // edge by a hair on its way back in is not a push outward.
                let t = WORKSPACE_TOLERANCE_M;
                let outward = v > w.max[i] + t
                    || v < w.min[i] - t
                    || (v > w.max[i] && v > was[i] + 1e-4)
                    || (v < w.min[i] && v < was[i] - 1e-4);
                if outward {
                    return Verdict::refuse(
                        HoldReason::Workspace,
                        Detail::Workspace {
                            axis: i,
                            value: v,
                            min: w.min[i],
                            max: w.max[i],
                        },
                    );
                }
            }
        }
        let c_new = self.condition(r, q_new);
        if c_new >= self.config.stop_condition && c_new >= self.condition(r, q_now) {
            return Verdict::refuse(HoldReason::Singularity, Detail::Condition(c_new));
        }
        let (ep, er) = split(pose_error);
        if ep.norm() > self.config.max_pose_error_m || er.norm() > self.config.max_pose_error_rad {
            return Verdict::refuse(
                HoldReason::TrackingError,
                Detail::PoseError {
                    m: ep.norm(),
                    rad: er.norm(),
                },
            );
        }
        // Collisions of the whole braking path at once: the command checked with each pair's
        // margin grown by how far the pair can close on the straight joint-space line to the
        // stop point (see `CollisionChecker::check_swept`), which covers every configuration on
        // the way — a thin wall between the command and the stop point cannot be missed, as
        // sampling could.
        let (qs, n) = configurations(&self.committed, r, q_new);
        if let Some(c) = self
            .checker
            .check_swept(&qs[..n], r, stop_offset.as_slice())
        {
            return Verdict::refuse(HoldReason::Collision(c.kind), Detail::Contact(c));
        }
        Verdict::Valid
    }

    /// A refusal in words, for messages and traces (names of joints and bodies; made only when
    /// printed).
    pub fn describe(&self, r: usize, refusal: &Refusal) -> String {
        match refusal.detail {
            Detail::NonFinite => "non-finite joint value".into(),
            Detail::Joint { joint, value } => {
                let names = self.checker.robots()[r].chain().joint_names();
                format!(
                    "{} at {value:.3} rad",
                    names.get(joint).map_or("?", String::as_str)
                )
            }
            Detail::Workspace {
                axis,
                value,
                min,
                max,
            } => format!(
                "TCP {} = {value:.3} m outside [{min}, {max}]",
                ["x", "y", "z"].get(axis).unwrap_or(&"?")
            ),
            Detail::Condition(c) => format!("condition number {c:.1}"),
            Detail::PoseError { m, rad } => {
                format!("{:.1} mm / {rad:.2} rad from the commanded pose", m * 1e3)
            }
            Detail::Contact(c) => format!(
                "{} ({:.1} mm apart)",
                self.checker.describe(&c),
                c.distance * 1e3
            ),
        }
    }

    /// The collision checker.
    pub fn checker(&self) -> &CollisionChecker {
        &self.checker
    }

    /// Whether a held robot `r` may resume toward `q`: `q` is valid (see
    /// [`ConfigurationGuard::assess`], from `q_now`) and its TCP is at least the resume margin
    /// inside the workspace.
    pub fn may_resume(&mut self, r: usize, q_now: &SVector<f64, N>, q: &SVector<f64, N>) -> bool {
        let tcp = self.checker.robots()[r]
            .tcp_in_world(q.as_slice())
            .translation
            .vector;
        let (w, m) = (self.workspaces[r], self.config.resume_margin_m);
        let inside = (0..3).all(|i| tcp[i] >= w.min[i] + m && tcp[i] <= w.max[i] - m);
        inside && self.assess(r, q_now, q, &Vector6::zeros(), &SVector::zeros()) == Verdict::Valid
    }

    /// Record `q` as robot `r`'s accepted configuration.
    pub fn commit(&mut self, r: usize, q: SVector<f64, N>) {
        self.committed[r] = q;
    }

    /// Whether robot `r` at `q` (the others at their committed configurations) is free of
    /// collision and inside its workspace: the audit of what was actually sent.
    pub fn is_free(&mut self, r: usize, q: &SVector<f64, N>) -> bool {
        let tcp = self.checker.robots()[r].tcp_in_world(q.as_slice());
        let w = self.workspaces[r];
        let t = WORKSPACE_TOLERANCE_M + 1e-9;
        let inside = (0..3).all(|i| {
            let v = tcp.translation.vector[i];
            v >= w.min[i] - t && v <= w.max[i] + t
        });
        let (qs, n) = configurations(&self.committed, r, q);
        inside && self.checker.check_involving(&qs[..n], Some(r)).is_none()
    }
}

pub use crate::collision::MAX_ROBOTS;

/// The committed configurations with robot `r`'s replaced by `q`, without allocating.
fn configurations<'a, const N: usize>(
    committed: &'a [SVector<f64, N>],
    r: usize,
    q: &'a SVector<f64, N>,
) -> ([&'a [f64]; MAX_ROBOTS], usize) {
    let mut qs: [&[f64]; MAX_ROBOTS] = [&[]; MAX_ROBOTS];
    let n = committed.len().min(MAX_ROBOTS);
    for (k, c) in committed.iter().take(n).enumerate() {
        qs[k] = if k == r { q.as_slice() } else { c.as_slice() };
    }
    (qs, n)
}
