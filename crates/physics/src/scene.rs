//! A hand, a table and objects in one rapier world, stepped at the control period.

use gauntlet_hands::HandModel;
use nalgebra::{Isometry3, Vector3};
use rapier3d_f64::prelude::*;

use crate::convert::{isometry, na_vector};
use crate::drawer::{Drawer, DrawerSpec};
use crate::error::PhysicsError;
use crate::hand::SimHand;
use crate::objects::{GraspMonitor, ObjectEvents, ObjectSpec, Shape};

/// Gravity, m/s², along −z of the world.
pub const GRAVITY: f64 = 9.81;

/// rapier's length unit for a hand's scene, m.
pub const LENGTH_UNIT_M: f64 = 0.02;

/// rapier's substeps per step. Its default, 4, is made for 60 Hz steps (4 ms substeps); a
/// hand's scene steps at 1 kHz, already finer than that with one. Each substep rebuilds the
/// hand's mass matrix, most of the step's cost: with one, the HIT/DLR hand and the can of
/// `gauntlet run arm-hand` step in p50 255 µs instead of 812 µs (release build), and that task
/// (before its holds were added) succeeded for the same number of seeds, 9 of 1–12, either way.
pub const SOLVER_SUBSTEPS: usize = 1;

struct Object {
    spec: ObjectSpec,
    body: RigidBodyHandle,
    collider: ColliderHandle,
    monitor: GraspMonitor,
}

/// A hand, a table (its top at z = 0) and objects.
pub struct Scene {
    world: PhysicsWorld,
    hand: SimHand,
    table: ColliderHandle,
    objects: Vec<Object>,
    /// Fixed or jointed bodies something may stand on (a stand, the drawer's tray): supports.
    fixtures: Vec<RigidBodyHandle>,
    drawer: Option<Drawer>,
    dt: f64,
    angles: Vec<f64>,
    velocities: Vec<f64>,
    tau_ext: Vec<f64>,
    finger_force: Vec<Vector3<f64>>,
    /// Scratch: which fingers touch the object being watched.
    touched: Vec<bool>,
    steps: u64,
}

impl std::fmt::Debug for Scene {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Scene")
            .field("hand", &self.hand.model().name)
            .field("objects", &self.objects.len())
            .field("dt", &self.dt)
            .finish()
    }
}

impl Scene {
    /// A scene of `model` with its palm at `world_from_palm` and its degrees of freedom at
    /// `dofs`, `objects` on the table, stepped every `dt` s.
    pub fn new(
        model: &HandModel,
        world_from_palm: &Isometry3<f64>,
        dofs: &[f64],
        objects: &[ObjectSpec],
        dt: f64,
    ) -> Result<Self, PhysicsError> {
        if !(dt.is_finite() && dt > 0.0 && dt <= 0.01) {
            return Err(PhysicsError::Parameter {
                what: "dt".into(),
                value: dt,
                why: "must be a period in (0, 0.01] s",
            });
        }
        if dofs.len() != model.dofs() {
            return Err(PhysicsError::Length {
                what: "dofs",
                expected: model.dofs(),
                got: dofs.len(),
            });
        }
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -GRAVITY);
        world.integration_parameters.dt = dt;
        // Hands and their objects are centimetres across: rapier's allowed penetration and
        // contact prediction distance scale with this (0.1 mm and 0.4 mm instead of 5 and 20).
        world.integration_parameters.length_unit = LENGTH_UNIT_M;
        world.integration_parameters.num_solver_iterations = SOLVER_SUBSTEPS;
        let (_, table) = world.insert(
            RigidBodyBuilder::fixed().translation(Vector::new(0.0, 0.0, -0.05)),
            ColliderBuilder::cuboid(0.8, 0.8, 0.05).friction(0.6),
        );
        let hand = SimHand::build(&mut world, model, world_from_palm, dofs, 1.0);
        let mut out = Vec::new();
        for spec in objects {
            out.push(Self::insert_object(&mut world, spec)?);
        }
        let n = model.dofs();
        let mut scene = Self {
            world,
            hand,
            table,
            objects: out,
            fixtures: Vec::new(),
            drawer: None,
            dt,
            angles: vec![0.0; n],
            velocities: vec![0.0; n],
            tau_ext: vec![0.0; n],
            finger_force: vec![Vector3::zeros(); model.fingers.len()],
            touched: vec![false; model.fingers.len()],
            steps: 0,
        };
        scene
            .hand
            .read(&scene.world, &mut scene.angles, &mut scene.velocities);
        Ok(scene)
    }

    fn insert_object(world: &mut PhysicsWorld, spec: &ObjectSpec) -> Result<Object, PhysicsError> {
        let bad = |what: &str, value: f64| PhysicsError::Parameter {
            what: format!("object {:?} {what}", spec.name),
            value,
            why: "must be a positive number",
        };
        let positive = |what: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(bad(what, v))
            }
        };
        positive("mass", spec.mass)?;
        positive("friction", spec.friction)?;
        if !(spec.rolling_damping.is_finite() && spec.rolling_damping >= 0.0) {
            return Err(PhysicsError::Parameter {
                what: format!("object {:?} rolling_damping", spec.name),
                value: spec.rolling_damping,
                why: "must be zero or a positive number",
            });
        }
        let (collider, z) = match spec.shape {
            Shape::Ball { radius } => {
                positive("radius", radius)?;
                (ColliderBuilder::ball(radius), radius)
            }
            Shape::Cuboid {
                half_extents: [x, y, h],
            } => {
                for (w, v) in [
                    ("half_extents.x", x),
                    ("half_extents.y", y),
                    ("half_extents.z", h),
                ] {
                    positive(w, v)?;
                }
                (ColliderBuilder::cuboid(x, y, h), h)
            }
            Shape::Cylinder {
                radius,
                half_height,
            } => {
                positive("radius", radius)?;
                positive("half_height", half_height)?;
                // parry's cylinder stands along y; the block stands along z.
                let c = ColliderBuilder::cylinder(half_height, radius).rotation(Vector::new(
                    std::f64::consts::FRAC_PI_2,
                    0.0,
                    0.0,
                ));
                (c, half_height)
            }
            Shape::Prism { side, half_length } => {
                positive("side", side)?;
                positive("half_length", half_length)?;
                let h = side * 3f64.sqrt() / 2.0;
                let mut pts = Vec::new();
                for y in [-half_length, half_length] {
                    for (x, z) in [(-side / 2.0, 0.0), (side / 2.0, 0.0), (0.0, h)] {
                        pts.push(Vector::new(x, y, z));
                    }
                }
                let Some(c) = ColliderBuilder::convex_hull(&pts) else {
                    return Err(bad("side", side));
                };
                (c, 0.0)
            }
        };
        let [x, y] = spec.at;
        if !(x.is_finite() && y.is_finite() && spec.base_z.is_finite()) {
            return Err(PhysicsError::Parameter {
                what: format!("object {:?} at", spec.name),
                value: if x.is_finite() { y } else { x },
                why: "must be finite",
            });
        }
        let body = if spec.fixed {
            RigidBodyBuilder::fixed()
        } else {
            RigidBodyBuilder::dynamic()
                .can_sleep(false)
                .ccd_enabled(true)
                .angular_damping(spec.rolling_damping)
        }
        .translation(Vector::new(x, y, z + spec.base_z));
        let (body, collider) = world.insert(body, collider.mass(spec.mass).friction(spec.friction));
        Ok(Object {
            spec: spec.clone(),
            body,
            collider,
            monitor: GraspMonitor::default(),
        })
    }

    /// One period: the palm moves to `world_from_palm`, the actuators apply `torque` (N·m per
    /// degree of freedom; a non-finite one applies nothing), the world steps, the sensors read.
    pub fn step(&mut self, world_from_palm: &Isometry3<f64>, torque: &[f64]) {
        self.hand.set_palm(&mut self.world, world_from_palm);
        self.hand.apply_torques(&mut self.world, torque);
        self.world.step();
        self.steps += 1;
        self.hand
            .read(&self.world, &mut self.angles, &mut self.velocities);
        self.hand.sense(
            &self.world,
            self.dt,
            &mut self.tau_ext,
            &mut self.finger_force,
        );
        self.watch_objects();
    }

    fn watch_objects(&mut self) {
        let palm = self.hand.palm(&self.world);
        for i in 0..self.objects.len() {
            let o = &self.objects[i];
            self.touched.iter_mut().for_each(|t| *t = false);
            // Standing on the table or on another object (a tower's block on the one below).
            let (mut palm_touch, mut supported) = (false, false);
            for pair in self.world.narrow_phase.contact_pairs_with(o.collider) {
                if !pair.has_any_active_contact() {
                    continue;
                }
                let other = if pair.collider1 == o.collider {
                    pair.collider2
                } else {
                    pair.collider1
                };
                if other == self.table || self.objects.iter().any(|p| p.collider == other) {
                    supported = true;
                    continue;
                }
                let Some(body) = self.world.colliders.get(other).and_then(|c| c.parent()) else {
                    continue;
                };
                if self.fixtures.contains(&body) {
                    supported = true;
                } else if body == self.hand.palm {
                    palm_touch = true;
                } else if let Some(li) = self.hand.link_of(body) {
                    self.touched[self.hand.links[li].finger] = true;
                }
            }
            let at = na_vector(self.world.bodies[o.body].translation());
            let in_palm = palm
                .inverse_transform_point(&nalgebra::Point3::from(at))
                .coords;
            let n = self.touched.iter().filter(|t| **t).count();
            self.objects[i]
                .monitor
                .update(n, palm_touch, supported, in_palm, self.dt);
        }
    }

    /// Take the table away: nothing but the objects is left to touch (a hand whose arm is
    /// guarded by a model of another table).
    pub fn remove_table(&mut self) {
        let w = &mut self.world;
        w.colliders.remove(
            self.table,
            &mut w.islands,
            &mut w.bodies,
            &mut w.soft_bodies,
            true,
        );
    }

    /// Add a fixed object (a stand something rests on): not watched, a support like the table.
    pub fn add_fixture(&mut self, spec: &ObjectSpec) -> Result<(), PhysicsError> {
        let spec = ObjectSpec {
            fixed: true,
            ..spec.clone()
        };
        let o = Self::insert_object(&mut self.world, &spec)?;
        self.fixtures.push(o.body);
        Ok(())
    }

    /// Add seed 001's drawer (one per scene): its tray and cabinet are supports.
    pub fn add_drawer(&mut self, spec: &DrawerSpec) -> Result<(), PhysicsError> {
        if self.drawer.is_some() {
            return Err(PhysicsError::Parameter {
                what: "drawer".into(),
                value: 2.0,
                why: "a scene takes one drawer",
            });
        }
        let d = Drawer::insert(&mut self.world, spec)?;
        self.fixtures.extend([d.cabinet, d.tray]);
        self.drawer = Some(d);
        Ok(())
    }

    /// The drawer: its specification, how far it is drawn (m), and its tray's pose (the
    /// inside's centre on the floor, world).
    pub fn drawer(&self) -> Option<(&DrawerSpec, f64, Isometry3<f64>)> {
        self.drawer.as_ref().map(|d| {
            (
                &d.spec,
                d.opening(&self.world),
                isometry(self.world.bodies[d.tray].position()),
            )
        })
    }

    /// The hand's model.
    pub fn model(&self) -> &HandModel {
        self.hand.model()
    }

    /// Angles of the degrees of freedom, rad.
    pub fn angles(&self) -> &[f64] {
        &self.angles
    }

    /// Velocities of the degrees of freedom, rad/s.
    pub fn velocities(&self) -> &[f64] {
        &self.velocities
    }

    /// External (contact) torque on each degree of freedom, N·m, in its positive sense.
    pub fn tau_ext(&self) -> &[f64] {
        &self.tau_ext
    }

    /// Contact force on each finger, N, world frame (what the finger receives).
    pub fn finger_forces(&self) -> &[Vector3<f64>] {
        &self.finger_force
    }

    /// Every joint's angle (actuated and coupled), rad, in model order.
    pub fn joint_angles(&self, out: &mut Vec<f64>) {
        self.hand.joint_angles(&self.world, out);
    }

    /// Gravity in the palm frame, m/s² (for feed-forward).
    pub fn gravity_in_palm(&self) -> Vector3<f64> {
        let palm = self.hand.palm(&self.world);
        palm.rotation.inverse() * Vector3::new(0.0, 0.0, -GRAVITY)
    }

    /// Each finger's tip in the world, m (the model's tip point on the engine's last link).
    pub fn fingertips_world(&self) -> Vec<Vector3<f64>> {
        self.hand.fingertips(&self.world)
    }

    /// The palm's pose in the world.
    pub fn palm(&self) -> Isometry3<f64> {
        self.hand.palm(&self.world)
    }

    /// Object `i`'s pose in the world.
    pub fn object_pose(&self, i: usize) -> Option<Isometry3<f64>> {
        self.objects
            .get(i)
            .map(|o| isometry(self.world.bodies[o.body].position()))
    }

    /// What has happened to object `i`.
    pub fn object_events(&self, i: usize) -> Option<ObjectEvents> {
        self.objects.get(i).map(|o| o.monitor.events)
    }

    /// The objects' specifications.
    pub fn objects(&self) -> impl Iterator<Item = &ObjectSpec> {
        self.objects.iter().map(|o| &o.spec)
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Control period, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Bodies' positions as one vector (for determinism checks): every link and object.
    pub fn snapshot(&self) -> Vec<f64> {
        let mut out = Vec::new();
        for (_, b) in self.world.bodies.iter() {
            let p = b.position();
            out.extend([
                p.translation.x,
                p.translation.y,
                p.translation.z,
                p.rotation.x,
                p.rotation.y,
                p.rotation.z,
                p.rotation.w,
            ]);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 40 mm, 40 g ball at the origin with rolling damping `k`.
    fn ball(k: f64) -> ObjectSpec {
        ObjectSpec {
            name: "ball".into(),
            shape: Shape::Ball { radius: 0.02 },
            mass: 0.04,
            at: [0.0, 0.0],
            base_z: 0.0,
            friction: 0.8,
            fixed: false,
            rolling_damping: k,
        }
    }

    /// [`ball`] set rolling at 0.1 m/s along the table, the hand far above: its speed after
    /// `t` s and how far it has gone.
    fn roll(k: f64, t: f64) -> (f64, f64) {
        let model = HandModel::embedded("hit-dlr").unwrap();
        let ball = ball(k);
        let palm = Isometry3::translation(0.0, 0.0, 0.5);
        let dt = 1e-3;
        let mut scene = Scene::new(&model, &palm, &vec![0.0; model.dofs()], &[ball], dt).unwrap();
        let (v0, r) = (0.1, 0.02);
        let b = &mut scene.world.bodies[scene.objects[0].body];
        // Rolling without slipping: ω × (−r ẑ) = v x̂.
        b.set_linvel(Vector::new(v0, 0.0, 0.0), true);
        b.set_angvel(Vector::new(0.0, v0 / r, 0.0), true);
        let torque = vec![0.0; model.dofs()];
        for _ in 0..(t / dt).round() as usize {
            scene.step(&palm, &torque);
        }
        let b = &scene.world.bodies[scene.objects[0].body];
        (b.linvel().x, b.translation().x)
    }

    #[test]
    fn rolling_damping_slows_a_rolling_ball_as_its_documented_decay() {
        // Undamped, the engine keeps it rolling: no rolling resistance of its own.
        let (v, _) = roll(0.0, 0.5);
        assert!((v - 0.1).abs() < 0.005, "undamped: {v} m/s after 0.5 s");
        // k = 20: v = v0 e^(−2kt/7), and it rolls 3.5 v0 / k in all.
        let k = 20.0;
        let (v, _) = roll(k, 0.5);
        let want = 0.1 * (-2.0 * k * 0.5 / 7.0f64).exp();
        assert!(
            (v - want).abs() < 0.1 * want,
            "k = 20: {v} m/s, expected {want}"
        );
        let (v, x) = roll(k, 2.0);
        assert!(v.abs() < 1e-3, "still rolling at {v} m/s");
        let want = 3.5 * 0.1 / k;
        assert!(
            (x - want).abs() < 0.1 * want,
            "rolled {x} m, expected {want}"
        );
    }

    #[test]
    fn a_negative_rolling_damping_is_refused_by_name() {
        let model = HandModel::embedded("hit-dlr").unwrap();
        let ball = ball(-1.0);
        let palm = Isometry3::translation(0.0, 0.0, 0.5);
        let Err(err) = Scene::new(&model, &palm, &vec![0.0; model.dofs()], &[ball], 1e-3) else {
            panic!("a negative rolling damping was accepted");
        };
        let err = err.to_string();
        assert!(
            err.contains("rolling_damping") && err.contains("-1"),
            "{err}"
        );
    }
}
