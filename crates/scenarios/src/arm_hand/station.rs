//! The arm-hand station: the TX60's joint drives, its collision guard over the table (and a
//! drawer's cabinet), where its base stands, and what stands in the hand's scene besides the
//! objects (stands, the drawer).

use anyhow::{Context, Result, bail};
use gauntlet_kinematics::Chain;
use gauntlet_physics::{ObjectSpec, Scene, Shape};
use gauntlet_safety::collision::{CollisionChecker, SceneBox};
use gauntlet_safety::guard::{ConfigurationGuard, GuardConfig, Workspace};
use gauntlet_sim::SimArm;
use nalgebra::{Isometry3, SVector};

use super::{ArmHandScenario, BASE, MAX_POSE_ERROR_M, TIP, URDF};

/// Every how many steps the arm's clearance from a drawer's tray is measured (every pair, for
/// the summary: not in the guard's path).
const CLEARANCE_EVERY: u64 = 10;

/// A drawer's tray in the arm's guard: its parts, bodies of the guard's checker that follow the
/// physics' tray, and the nearest the arm came to them.
#[derive(Debug, Clone)]
pub(super) struct TrayInGuard {
    /// The parts' body indices in the checker (none: no drawer).
    pub(super) parts: Vec<usize>,
    /// The nearest the arm's links came to the tray (checked every [`CLEARANCE_EVERY`] steps):
    /// the distance, m, and the two bodies (link, tray part).
    pub(super) nearest: Option<(f64, usize, usize)>,
}

impl TrayInGuard {
    /// After physics step `step`: the parts to the physics' `tray` pose (the arm's next command
    /// is checked against the tray where it is now), and, every [`CLEARANCE_EVERY`] steps, the
    /// arm at `q`'s distance from them.
    pub(super) fn follow(
        &mut self,
        guard: &mut ConfigurationGuard<6>,
        tray: &Isometry3<f64>,
        step: u64,
        q: &[f64],
    ) {
        let checker = guard.checker_mut();
        for &i in &self.parts {
            checker.move_body(i, *tray);
        }
        if step.is_multiple_of(CLEARANCE_EVERY)
            && let Some(c) = checker.clearance_to(&[q], 0, &self.parts)
            && self.nearest.is_none_or(|(d, ..)| c.distance < d)
        {
            self.nearest = Some((c.distance, c.a, c.b));
        }
    }
}

/// The guard over the arm, the table and a drawer (its cabinet's top, and its tray's parts as
/// bodies the scenario moves with the physics' tray).
pub(super) fn guard(
    s: &ArmHandScenario,
    home: SVector<f64, 6>,
) -> Result<(ConfigurationGuard<6>, TrayInGuard)> {
    let a = &s.arm;
    let mut checker = CollisionChecker::new(a.collision_margin_m);
    checker
        .add_robot("arm", URDF, BASE, TIP, base_in_world(s))
        .context("robot model")?;
    for b in scene_boxes(s) {
        checker.add_box(b)?;
    }
    let mut tray = Vec::new();
    if let Some(d) = &s.task.drawer {
        for (name, center, [hx, hy, hz]) in d.tray_boxes() {
            let b = SceneBox {
                name,
                center,
                size: [2.0 * hx, 2.0 * hy, 2.0 * hz],
            };
            let i = checker.add_body(name, &[b])?;
            checker.move_body(i, Isometry3::translation(d.at[0], d.at[1], d.floor_z));
            tray.push(i);
        }
    }
    if let Some(c) = checker.check(&[home.as_slice()]) {
        bail!("the start configuration collides: {}", checker.describe(&c));
    }
    Ok((
        ConfigurationGuard::new(
            checker,
            vec![Workspace {
                min: a.workspace_min,
                max: a.workspace_max,
            }],
            vec![home],
            GuardConfig {
                joint_margin_rad: 3f64.to_radians(),
                max_pose_error_m: MAX_POSE_ERROR_M,
                ..GuardConfig::default()
            },
        ),
        TrayInGuard {
            parts: tray,
            nearest: None,
        },
    ))
}

/// The table the hand works on (its top at z = 0) and a drawer's cabinet top, for the arm's
/// collision guard. The hand, the objects and the drawer's moving tray are the physics'
/// business.
pub(crate) fn scene_boxes(s: &ArmHandScenario) -> Vec<SceneBox> {
    let mut boxes = vec![SceneBox {
        name: "table",
        center: [0.0, 0.0, -0.02],
        size: [0.8, 0.6, 0.04],
    }];
    if let Some(d) = &s.task.drawer {
        let (center, size) = d.cabinet_top();
        boxes.push(SceneBox {
            name: "cabinet top",
            center,
            size,
        });
    }
    boxes
}

/// What stands in the hand's scene besides the objects: each object's stand (a fixed post under
/// it, narrower than it, `task.stand_m` tall) and the drawer.
pub(super) fn furnish(
    s: &ArmHandScenario,
    objects: &[ObjectSpec],
    scene: &mut Scene,
) -> Result<()> {
    if s.task.stand_m > 0.0 {
        for o in objects {
            scene.add_fixture(&ObjectSpec {
                name: format!("{}'s stand", o.name),
                shape: Shape::Cylinder {
                    radius: 0.6 * o.shape.footprint_radius(),
                    half_height: s.task.stand_m / 2.0,
                },
                base_z: 0.0,
                fixed: true,
                ..o.clone()
            })?;
        }
    }
    if let Some(d) = &s.task.drawer {
        scene.add_drawer(d)?;
    }
    Ok(())
}

pub(super) fn base_in_world(s: &ArmHandScenario) -> Isometry3<f64> {
    let [x, y, z] = s.arm.base;
    Isometry3::translation(x, y, z)
}

pub(super) fn deg6(v: [f64; 6]) -> SVector<f64, 6> {
    SVector::from(v.map(f64::to_radians))
}

/// A TX60's joint drives: the published torque limits where REFERENCES.md has them (the URDF's
/// `effort`s, the rest assumed there), inertias assumed.
pub(super) fn tx60(q: SVector<f64, 6>, chain: &Chain) -> Result<SimArm> {
    SimArm::from_chain(q, [0.6, 0.6, 0.2, 0.02, 0.02, 0.01], chain)
        .context("the TX60's chain has not six joints")
}
