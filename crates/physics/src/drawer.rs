//! Seed 001's drawer (its Sec. V-A, Fig. 8): an open tray on a prismatic joint that slides out
//! of a cabinet toward −x, a vertical post in front of it for a handle, the cabinet's top over
//! the closed tray (what lies in the tray is out of reach until it is drawn). The slide's
//! friction is a velocity motor held at zero speed whose force is capped at the friction force
//! (it holds the tray still against anything weaker, and resists a pull or a push by that much);
//! its damping (`SLIDE_DAMPING`) is stiff enough that a force below the friction creeps it
//! less than 0.02 mm/s.

use nalgebra::{Isometry3, Vector3};
use rapier3d_f64::prelude::*;
use serde::Deserialize;

use crate::error::PhysicsError;

/// Wall and roof thickness, m.
const WALL_M: f64 = 0.005;
/// Floor thickness, m.
const FLOOR_M: f64 = 0.01;
/// Thickness of the plate the handle's post stands on, m.
const PLATE_M: f64 = 0.008;

/// The slide motor's damping, N·s/m (at 10³ a 1.5 N pull against 2 N of friction crept
/// 1.5 mm/s).
const SLIDE_DAMPING: f64 = 1e5;

/// The handle: a vertical post on a plate out of the tray's front wall.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandleSpec {
    /// The post's radius, m.
    pub radius: f64,
    /// Its height, m.
    pub height: f64,
    /// Height of its foot above the table, m (the plate is below it).
    pub foot_z: f64,
    /// Gap between the post and the front wall (the fingers go in it), m.
    pub gap_m: f64,
}

/// A drawer in its cabinet.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DrawerSpec {
    /// Centre of the closed tray's inside, on the table (x, y), m.
    pub at: [f64; 2],
    /// Height of the tray's floor (its top) above the table, m.
    pub floor_z: f64,
    /// Half the inside's length (x) and width (y), m.
    pub inner_half_m: [f64; 2],
    /// Height of the walls above the floor, m.
    pub wall_m: f64,
    /// How far it can be drawn (toward −x), m.
    pub travel_m: f64,
    /// Clear height under the cabinet's top, above the floor, m.
    pub roof_clearance_m: f64,
    /// The tray's mass, kg.
    pub mass: f64,
    /// Force the slide's friction resists with, N.
    pub friction_n: f64,
    /// The handle.
    pub handle: HandleSpec,
}

impl DrawerSpec {
    /// Every length checked; the first bad one named.
    pub fn check(&self) -> Result<(), PhysicsError> {
        let h = &self.handle;
        for (what, v) in [
            ("inner_half_m[0]", self.inner_half_m[0]),
            ("inner_half_m[1]", self.inner_half_m[1]),
            ("wall_m", self.wall_m),
            ("travel_m", self.travel_m),
            ("roof_clearance_m", self.roof_clearance_m),
            ("mass", self.mass),
            ("friction_n", self.friction_n),
            ("handle.radius", h.radius),
            ("handle.height", h.height),
            ("handle.gap_m", h.gap_m),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(what, v, "must be a positive number"));
            }
        }
        for (what, v) in [
            ("at[0]", self.at[0]),
            ("at[1]", self.at[1]),
            ("floor_z", self.floor_z),
            ("handle.foot_z", h.foot_z),
        ] {
            if !v.is_finite() {
                return Err(bad(what, v, "must be finite"));
            }
        }
        if self.floor_z < FLOOR_M {
            return Err(bad(
                "floor_z",
                self.floor_z,
                "must leave the tray's floor (10 mm) above the table",
            ));
        }
        if h.foot_z < PLATE_M {
            return Err(bad(
                "handle.foot_z",
                h.foot_z,
                "must leave the handle's plate (8 mm) above the table",
            ));
        }
        if self.roof_clearance_m <= self.wall_m {
            return Err(bad(
                "roof_clearance_m",
                self.roof_clearance_m,
                "must be above the walls (the tray slides under the cabinet's top)",
            ));
        }
        Ok(())
    }

    /// The cabinet's top, a box over the closed tray: its centre and its full size (world, m).
    pub fn cabinet_top(&self) -> ([f64; 3], [f64; 3]) {
        let [ix, iy] = self.inner_half_m;
        (
            [
                self.at[0],
                self.at[1],
                self.floor_z + self.roof_clearance_m + WALL_M / 2.0,
            ],
            [2.0 * (ix + WALL_M), 2.0 * (iy + WALL_M) + 0.02, WALL_M],
        )
    }

    /// The tray's boxes in its frame (the inside's centre on the floor): its floor, its four
    /// walls, the handle's plate, and the handle's post as the box round it (the physics'
    /// post is a cylinder). Each: what it is, its centre, its half extents, m.
    pub fn tray_boxes(&self) -> [(&'static str, [f64; 3], [f64; 3]); 7] {
        let [ix, iy] = self.inner_half_m;
        let (wall, h) = (self.wall_m, &self.handle);
        let (ox, oy) = (ix + WALL_M, iy + WALL_M);
        let reach = h.gap_m + 2.0 * h.radius;
        let foot = h.foot_z - self.floor_z;
        let side = |sx: f64| [sx * (ix + WALL_M / 2.0), 0.0, wall / 2.0];
        let end = |sy: f64| [0.0, sy * (iy + WALL_M / 2.0), wall / 2.0];
        [
            (
                "tray floor",
                [0.0, 0.0, -FLOOR_M / 2.0],
                [ox, oy, FLOOR_M / 2.0],
            ),
            (
                "tray front wall",
                side(-1.0),
                [WALL_M / 2.0, oy, wall / 2.0],
            ),
            ("tray back wall", side(1.0), [WALL_M / 2.0, oy, wall / 2.0]),
            ("tray -y wall", end(-1.0), [ix, WALL_M / 2.0, wall / 2.0]),
            ("tray +y wall", end(1.0), [ix, WALL_M / 2.0, wall / 2.0]),
            (
                "handle plate",
                [-ox - reach / 2.0, 0.0, foot - PLATE_M / 2.0],
                [reach / 2.0, h.radius, PLATE_M / 2.0],
            ),
            (
                "handle post",
                [-ox - h.gap_m - h.radius, 0.0, foot + h.height / 2.0],
                [h.radius, h.radius, h.height / 2.0],
            ),
        ]
    }

    /// The handle post's axis (x, y) when the tray is drawn `opening` m, world.
    pub fn handle_at(&self, opening: f64) -> [f64; 2] {
        let h = &self.handle;
        [
            self.at[0] - opening - self.inner_half_m[0] - WALL_M - h.gap_m - h.radius,
            self.at[1],
        ]
    }

    /// Whether an object whose centre is `p` (world) and whose centre rests `rest` above its
    /// base lies inside the tray whose inside's centre on the floor is `tray` (world): its
    /// centre within the walls (pressed against one, a ball's centre is still well inside),
    /// its base on the floor (within 5 mm).
    pub fn holds(&self, tray: &Isometry3<f64>, p: &Vector3<f64>, rest: f64) -> bool {
        let local = tray.inverse_transform_point(&(*p).into()).coords;
        let [ix, iy] = self.inner_half_m;
        local.x.abs() <= ix && local.y.abs() <= iy && (local.z - rest).abs() <= 0.005
    }
}

fn bad(what: &str, value: f64, why: &'static str) -> PhysicsError {
    PhysicsError::Parameter {
        what: format!("drawer.{what}"),
        value,
        why,
    }
}

/// The drawer in a world: its cabinet (fixed), its tray (the slide's body).
#[derive(Debug, Clone)]
pub(crate) struct Drawer {
    pub(crate) spec: DrawerSpec,
    pub(crate) cabinet: RigidBodyHandle,
    pub(crate) tray: RigidBodyHandle,
}

impl Drawer {
    /// Build `spec` (checked) into `world`.
    pub(crate) fn insert(
        world: &mut PhysicsWorld,
        spec: &DrawerSpec,
    ) -> Result<Self, PhysicsError> {
        spec.check()?;
        let [x, y] = spec.at;
        let z = spec.floor_z;
        // The cabinet: its top over the closed tray, from the tray's front wall back.
        let cabinet = world.insert_body(RigidBodyBuilder::fixed());
        let ([cx, cy, cz], [sx, sy, sz]) = spec.cabinet_top();
        let roof = ColliderBuilder::cuboid(sx / 2.0, sy / 2.0, sz / 2.0)
            .translation(Vector::new(cx, cy, cz))
            .friction(0.6);
        world.insert_collider(roof, Some(cabinet));
        // The tray, its frame at the inside's centre on the floor.
        let tray = world.insert_body(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(x, y, z))
                .can_sleep(false)
                .ccd_enabled(true),
        );
        let mut part = |c: ColliderBuilder, at: [f64; 3], mass: f64| {
            world.insert_collider(
                c.translation(Vector::new(at[0], at[1], at[2]))
                    .mass(mass)
                    .friction(0.6),
                Some(tray),
            );
        };
        // The floor carries the tray's mass; the walls, the handle's plate and its post are
        // massless parts of the same body. The post is a cylinder (parry's stands along y; the
        // post along z), the box round it only for the arm's guard.
        for (what, at, [hx, hy, hz]) in spec.tray_boxes() {
            let (shape, mass) = match what {
                "tray floor" => (ColliderBuilder::cuboid(hx, hy, hz), spec.mass),
                "handle post" => (
                    ColliderBuilder::cylinder(hz, hx).rotation(Vector::new(
                        std::f64::consts::FRAC_PI_2,
                        0.0,
                        0.0,
                    )),
                    0.0,
                ),
                _ => (ColliderBuilder::cuboid(hx, hy, hz), 0.0),
            };
            part(shape, at, mass);
        }
        // The slide: along x, drawn toward −x, its friction a zero-speed motor of capped force.
        let slide = PrismaticJointBuilder::new(Vector::X)
            .local_anchor1(Vector::new(x, y, z))
            .local_anchor2(Vector::ZERO)
            .limits([-spec.travel_m, 0.0])
            .motor_model(MotorModel::ForceBased)
            .motor_velocity(0.0, SLIDE_DAMPING)
            .motor_max_force(spec.friction_n);
        world.insert_impulse_joint(cabinet, tray, slide);
        Ok(Self {
            spec: spec.clone(),
            cabinet,
            tray,
        })
    }

    /// How far the tray is drawn, m.
    pub(crate) fn opening(&self, world: &PhysicsWorld) -> f64 {
        self.spec.at[0] - world.bodies[self.tray].translation().x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> DrawerSpec {
        DrawerSpec {
            at: [0.2, 0.0],
            floor_z: 0.02,
            inner_half_m: [0.08, 0.08],
            wall_m: 0.02,
            travel_m: 0.15,
            roof_clearance_m: 0.09,
            mass: 0.5,
            friction_n: 2.0,
            handle: HandleSpec {
                radius: 0.025,
                height: 0.11,
                foot_z: 0.015,
                gap_m: 0.045,
            },
        }
    }

    fn world() -> PhysicsWorld {
        let mut w = PhysicsWorld::new();
        w.gravity = Vector::new(0.0, 0.0, -crate::GRAVITY);
        w.integration_parameters.dt = 1e-3;
        w.integration_parameters.length_unit = crate::LENGTH_UNIT_M;
        w
    }

    /// Pull the tray toward −x with `force_n` for `s` seconds, then let it go for `then_s`:
    /// the opening when the pull ends and at the end.
    fn pull(force_n: f64, s: f64, then_s: f64) -> (f64, f64) {
        let mut w = world();
        let d = Drawer::insert(&mut w, &spec()).expect("drawer");
        let mut at_end_of_pull = 0.0;
        for k in 0..((s + then_s) * 1e3) as usize {
            let f = if (k as f64) < s * 1e3 { force_n } else { 0.0 };
            let tray = &mut w.bodies[d.tray];
            tray.reset_forces(true);
            tray.add_force(Vector::new(-f, 0.0, 0.0), true);
            w.step();
            if (k as f64) < s * 1e3 {
                at_end_of_pull = d.opening(&w);
            }
        }
        (at_end_of_pull, d.opening(&w))
    }

    #[test]
    fn the_slide_holds_below_its_friction_and_moves_above_it_up_to_its_travel() {
        let (a, b) = pull(1.5, 0.5, 0.2);
        assert!(
            a.abs() < 1e-4 && b.abs() < 1e-4,
            "{a} {b}: 1.5 N < 2 N of friction"
        );
        // 1 N net on 0.5 kg for 0.3 s: 9 cm (a = 2 m/s², s = a t²/2), then friction stops it
        // within 0.6 m/s / 4 m/s² = 0.15 s, 4.5 cm on.
        let (a, b) = pull(3.0, 0.3, 0.5);
        assert!((a - 0.09).abs() < 0.01, "{a}");
        assert!(b > a && (b - (a + 0.045)).abs() < 0.01, "{a} -> {b}");
        // Pulled hard and long it stops at its travel.
        let (a, b) = pull(20.0, 1.0, 0.2);
        assert!(
            (a - 0.15).abs() < 2e-3 && (b - 0.15).abs() < 2e-3,
            "{a} {b}"
        );
    }

    #[test]
    fn the_cabinet_top_covers_the_closed_tray_and_the_inside_is_where_a_ball_is_held() {
        let mut w = world();
        let s = spec();
        let d = Drawer::insert(&mut w, &s).expect("drawer");
        let r = 0.03;
        let (ball, _) = w.insert(
            RigidBodyBuilder::dynamic().translation(Vector::new(0.2, 0.0, 0.3)),
            ColliderBuilder::ball(r).mass(0.1),
        );
        for _ in 0..800 {
            w.step();
        }
        let z = w.bodies[ball].translation().z;
        let roof_top = s.floor_z + s.roof_clearance_m + WALL_M;
        assert!(
            (z - (roof_top + r)).abs() < 1e-3,
            "the ball rests on the top: {z}"
        );
        let tray = crate::convert::isometry(w.bodies[d.tray].position());
        let on_floor = Vector3::new(0.2, 0.0, s.floor_z + r);
        assert!(s.holds(&tray, &on_floor, r));
        assert!(!s.holds(&tray, &Vector3::new(0.2, 0.0, z), r), "on the top");
        // Against the back wall is inside; through it, or above the floor, is not.
        assert!(s.holds(&tray, &Vector3::new(0.2 + 0.04, 0.0, s.floor_z + r), r));
        assert!(!s.holds(&tray, &Vector3::new(0.2 + 0.09, 0.0, s.floor_z + r), r));
        assert!(!s.holds(&tray, &Vector3::new(0.2, 0.0, s.floor_z + r + 0.01), r));
        let [hx, hy] = s.handle_at(0.1);
        assert!((hx - (0.2 - 0.1 - 0.08 - 0.005 - 0.045 - 0.025)).abs() < 1e-12 && hy == 0.0);
        let mut bad = s.clone();
        bad.handle.gap_m = f64::NAN;
        let e = bad.check().expect_err("NaN gap").to_string();
        assert!(e.contains("drawer.handle.gap_m"), "{e}");
        bad = s.clone();
        bad.roof_clearance_m = 0.01;
        assert!(bad.check().is_err());
    }
}
