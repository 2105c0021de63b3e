//! A hand from a [`HandModel`] as a rapier multibody: the palm a dynamic body welded to a
//! kinematic flange the arm moves, each finger link a dynamic body on a revolute joint with its limits, armature and
//! damping, coupled joints held to their degree of freedom by a DoF coupling constraint
//! (`q = ratio · q_dof + offset`, solved with the contacts), actuators as torques the caller
//! gives per degree of freedom. Sensing: angles and velocities per degree of freedom, and the
//! external torque on each from the contact forces the solver applied (what a link-side joint
//! torque sensor reads, less gravity and inertia), and each finger's contact force.

use gauntlet_hands::{Drive, HandModel};
use nalgebra::{Isometry3, Vector3};
use rapier3d_f64::prelude::*;

use crate::convert::{isometry, na_vector, pose, vector};

/// The speed an actuator's motor aims at, rad/s: never reached, so its force stays at its bound.
const UNREACHABLE_RAD_S: f64 = 1e4;

/// The motor's velocity gain: large, so any speed short of the target saturates it.
const MOTOR_FACTOR: f64 = 1e6;

/// One joint's bodies in the world.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LinkRef {
    /// The link's rigid body.
    pub body: RigidBodyHandle,
    /// The joint axis in the parent link's frame (and the child's: a revolute axis).
    pub axis: Vector3<f64>,
    /// Finger and joint index in the model.
    pub finger: usize,
    /// Joint index in the finger.
    pub joint: usize,
}

/// A simulated hand in a [`crate::Scene`].
#[derive(Debug, Clone)]
pub struct SimHand {
    pub(crate) model: HandModel,
    pub(crate) palm: RigidBodyHandle,
    wrist: RigidBodyHandle,
    pub(crate) links: Vec<LinkRef>,
    /// For each degree of freedom, the index in `links` of its actuated joint.
    dof_link: Vec<usize>,
    multibody: MultibodyIndex,
    /// Scratch: external torque per joint, N·m.
    joint_tau: Vec<f64>,
}

impl SimHand {
    /// Build `model` in `world` with its palm at `world_from_palm` and its degrees of freedom
    /// at `dofs` (clamped into their limits).
    pub(crate) fn build(
        world: &mut PhysicsWorld,
        model: &HandModel,
        world_from_palm: &Isometry3<f64>,
        dofs: &[f64],
        friction: f64,
    ) -> Self {
        let mut q = dofs.to_vec();
        model.clamp(&mut q);
        let palm_body = RigidBodyBuilder::dynamic()
            .can_sleep(false)
            .pose(pose(world_from_palm))
            .angular_damping(0.0);
        let palm_collider = ColliderBuilder::cuboid(
            model.palm.half_extents.x,
            model.palm.half_extents.y,
            model.palm.half_extents.z,
        )
        .translation(vector(&model.palm.centre))
        .friction(friction)
        .mass(model.palm.mass);
        let (palm, _) = world.insert(palm_body, palm_collider);
        // The arm's flange: a kinematic body the palm is welded to, so the hand moves with the
        // velocity the arm gives it (contacts see it) rather than jumping to each pose.
        let wrist = world
            .insert_body(RigidBodyBuilder::kinematic_position_based().pose(pose(world_from_palm)));
        world
            .impulse_joints
            .insert(wrist, palm, FixedJointBuilder::new().build(), true);
        let mut links = Vec::new();
        let mut dof_link = vec![usize::MAX; model.dofs()];
        let mut frames = [Isometry3::identity(); gauntlet_hands::kin::FINGER_JOINTS];
        let mut multibody = None;
        for (fi, f) in model.fingers.iter().enumerate() {
            let n = gauntlet_hands::kin::link_frames(f, &q, &mut frames);
            let mut parent = palm;
            for (ji, j) in f.joints.iter().enumerate().take(n) {
                let body = RigidBodyBuilder::dynamic()
                    .can_sleep(false)
                    .pose(pose(&(world_from_palm * frames[ji])))
                    .angular_damping(0.0)
                    .linear_damping(0.0);
                let half = 0.5 * j.length;
                let collider = if half > 0.0 {
                    ColliderBuilder::capsule_z(half, j.radius)
                        .translation(Vector::new(0.0, 0.0, half))
                } else {
                    ColliderBuilder::ball(j.radius)
                }
                .friction(friction)
                .mass(j.mass);
                let (handle, _) = world.insert(body, collider);
                // child = parent · base · T(origin) · R(axis, q), with `base` the finger's base
                // frame for its first joint: rapier's revolute turns about the x axis of its two
                // joint frames, so both carry x onto the model's axis.
                let base = if ji == 0 {
                    f.palm_from_base
                } else {
                    Isometry3::identity()
                };
                let axis = j.axis.into_inner();
                let mut joint = RevoluteJointBuilder::new(vector(&axis))
                    .contacts_enabled(false)
                    .limits([j.lower, j.upper])
                    .build();
                joint.data.local_frame1 = pose(&(base * joint_frame(&axis, &j.origin)));
                joint.data.local_frame2 = pose(&joint_frame(&axis, &Vector3::zeros()));
                let Some(jh) = world.multibody_joints.insert(parent, handle, joint, true) else {
                    continue;
                };
                multibody = Some(jh);
                if let Drive::Dof(d) = j.drive {
                    dof_link[d] = links.len();
                }
                links.push(LinkRef {
                    body: handle,
                    axis: j.axis.into_inner(),
                    finger: fi,
                    joint: ji,
                });
                parent = handle;
            }
        }
        let index = multibody
            .and_then(|jh| world.multibody_joints.get(jh).map(|_| ()))
            .and_then(|_| {
                world
                    .multibody_joints
                    .rigid_body_link(links[0].body)
                    .map(|l| l.multibody)
            });
        #[allow(clippy::expect_used)]
        let index = index.expect("a hand has at least one joint (HandModel checks)");
        let mut hand = Self {
            model: model.clone(),
            palm,
            wrist,
            links,
            dof_link,
            multibody: index,
            joint_tau: Vec::new(),
        };
        hand.joint_tau = vec![0.0; hand.links.len()];
        hand.couple(world, &q);
        hand
    }

    fn couple(&self, world: &mut PhysicsWorld, q: &[f64]) {
        let mut couplings = Vec::new();
        for l in &self.links {
            let j = &self.model.fingers[l.finger].joints[l.joint];
            if let Drive::Coupled { dof, ratio, offset } = j.drive {
                let master = self.links[self.dof_link[dof]].body;
                let (Some(m), Some(c)) = (
                    world.multibody_joints.rigid_body_link(master),
                    world.multibody_joints.rigid_body_link(l.body),
                ) else {
                    continue;
                };
                couplings.push(MultibodyDofCoupling {
                    link1: m.id,
                    dof1: 0,
                    axis1: 3,
                    link2: c.id,
                    dof2: 0,
                    axis2: 3,
                    coeff: ratio,
                    offset,
                });
            }
        }
        let mut angles = Vec::new();
        self.model.joint_angles(q, &mut angles);
        let PhysicsWorld {
            multibody_joints,
            bodies,
            ..
        } = world;
        let Some(mb) = multibody_joints.get_multibody_mut(self.multibody) else {
            return;
        };
        // Fingers do not collide with each other or the palm (see the crate docs).
        mb.set_self_contacts_enabled(false);
        for c in couplings {
            mb.add_dof_coupling(c);
        }
        // The root (the palm) is a dynamic body: the multibody's first six coordinates are its
        // free motion; then the joints take their angles.
        mb.forward_kinematics(bodies, true);
        let mut disp = vec![0.0; mb.ndofs()];
        for (l, a) in self.links.iter().zip(&angles) {
            let Some(id) = mb
                .links()
                .find(|k| k.rigid_body_handle() == l.body)
                .map(|k| k.assembly_id())
            else {
                continue;
            };
            let joint = &self.model.fingers[l.finger].joints[l.joint];
            disp[id] = *a;
            mb.armature_mut()[id] = joint.armature;
            mb.damping_mut()[id] = joint.damping;
        }
        mb.apply_displacements(&disp);
        mb.forward_kinematics(bodies, true);
        mb.update_rigid_bodies(bodies, false);
    }

    /// The model it was built from.
    pub fn model(&self) -> &HandModel {
        &self.model
    }

    /// Move the arm's flange, and the palm welded to it, to `world_from_palm` over the next step.
    pub(crate) fn set_palm(&self, world: &mut PhysicsWorld, world_from_palm: &Isometry3<f64>) {
        // q and −q are the same rotation, but the solver takes the kinematic body's angular
        // velocity from the quaternions as given: a target in the other hemisphere from where
        // the wrist is would be a full turn in one step (the hand explodes). Keep it in the
        // wrist's hemisphere.
        let now = isometry(world.bodies[self.wrist].position()).rotation;
        let mut target = *world_from_palm;
        if now.coords.dot(&target.rotation.coords) < 0.0 {
            target.rotation =
                nalgebra::UnitQuaternion::new_unchecked(-target.rotation.into_inner());
        }
        world.bodies[self.wrist].set_next_kinematic_position(pose(&target));
    }

    /// The palm's pose.
    pub(crate) fn palm(&self, world: &PhysicsWorld) -> Isometry3<f64> {
        isometry(world.bodies[self.palm].position())
    }

    /// Apply one torque per degree of freedom (N·m) for the next step. Each actuator is the
    /// joint's force-based velocity motor aimed at an unreachable speed with its force bound set
    /// to |τ|: the solver then applies exactly τ, together with the contacts and limits.
    /// (A body torque, +τ on the link and −τ on its parent, would be the textbook way; rapier
    /// 0.36.1 applies user torques on multibody links with the wrong weight — 3.5× a force that
    /// makes the same joint torque, measured — while motors agree with forces and gravity.)
    pub(crate) fn apply_torques(&self, world: &mut PhysicsWorld, torque: &[f64]) {
        let PhysicsWorld {
            multibody_joints, ..
        } = world;
        for (d, &li) in self.dof_link.iter().enumerate() {
            let body = self.links[li].body;
            let Some(id) = multibody_joints.rigid_body_link(body).copied() else {
                continue;
            };
            let Some(link) = multibody_joints
                .get_multibody_mut(id.multibody)
                .and_then(|mb| mb.link_mut(id.id))
            else {
                continue;
            };
            let tau = if torque[d].is_finite() {
                torque[d]
            } else {
                0.0
            };
            let data = &mut link.joint.data;
            data.set_motor_model(JointAxis::AngX, MotorModel::ForceBased);
            data.set_motor_velocity(
                JointAxis::AngX,
                UNREACHABLE_RAD_S.copysign(tau),
                MOTOR_FACTOR,
            );
            data.set_motor_max_force(JointAxis::AngX, tau.abs());
        }
    }

    /// Angles (rad) and velocities (rad/s) of the degrees of freedom.
    pub(crate) fn read(&self, world: &PhysicsWorld, angles: &mut [f64], velocities: &mut [f64]) {
        let Some(mb) = world.multibody_joints.get_multibody(self.multibody) else {
            return;
        };
        for (d, &li) in self.dof_link.iter().enumerate() {
            let body = self.links[li].body;
            let Some(link) = world
                .multibody_joints
                .rigid_body_link(body)
                .and_then(|id| mb.link(id.id))
            else {
                continue;
            };
            angles[d] = link.joint().coords()[3];
            velocities[d] = mb.joint_velocity(link)[0];
        }
    }

    /// Each joint's angle (rad), actuated or coupled, in model order.
    pub(crate) fn joint_angles(&self, world: &PhysicsWorld, out: &mut Vec<f64>) {
        out.clear();
        let Some(mb) = world.multibody_joints.get_multibody(self.multibody) else {
            return;
        };
        for l in &self.links {
            let a = world
                .multibody_joints
                .rigid_body_link(l.body)
                .and_then(|id| mb.link(id.id))
                .map_or(f64::NAN, |k| k.joint().coords()[3]);
            out.push(a);
        }
    }

    /// Each finger's tip in the world.
    pub(crate) fn fingertips(&self, world: &PhysicsWorld) -> Vec<Vector3<f64>> {
        self.model
            .fingers
            .iter()
            .enumerate()
            .map(|(fi, f)| {
                let last = self.links.iter().rfind(|l| l.finger == fi);
                last.map_or_else(Vector3::zeros, |l| {
                    let frame = isometry(world.bodies[l.body].position());
                    (frame * nalgebra::Point3::from(f.tip)).coords
                })
            })
            .collect()
    }

    /// The link (index into `links`) a rigid body is, if it is one of this hand's.
    pub(crate) fn link_of(&self, body: RigidBodyHandle) -> Option<usize> {
        self.links.iter().position(|l| l.body == body)
    }

    /// External torque per degree of freedom (N·m, in each joint's positive sense) and contact
    /// force per finger (N, world frame) from the contacts of the last step.
    pub(crate) fn sense(
        &mut self,
        world: &PhysicsWorld,
        dt: f64,
        tau: &mut [f64],
        finger_force: &mut [Vector3<f64>],
    ) {
        self.joint_tau.iter_mut().for_each(|t| *t = 0.0);
        finger_force.iter_mut().for_each(|f| *f = Vector3::zeros());
        for pair in world.narrow_phase.contact_pairs() {
            if !pair.has_any_active_contact() {
                continue;
            }
            let (Some(c1), Some(c2)) = (
                world.colliders.get(pair.collider1),
                world.colliders.get(pair.collider2),
            ) else {
                continue;
            };
            let (Some(b1), Some(b2)) = (c1.parent(), c2.parent()) else {
                continue;
            };
            for (body, collider, sign) in [(b1, c1, 1.0), (b2, c2, -1.0)] {
                let Some(li) = self.link_of(body) else {
                    continue;
                };
                let finger = self.links[li].finger;
                for m in pair.solver_manifolds() {
                    let normal = na_vector(m.data.normal);
                    for p in &m.points {
                        // What collider 2 receives (collider 1 the opposite): the normal impulse
                        // along the normal from 1 to 2, and the friction impulse rapier stores
                        // as applied to collider 1 (signs checked by static balance in tests).
                        let impulse = normal * p.data.impulse - friction_impulse(&normal, &p.data);
                        let force = -impulse * (sign / dt);
                        let local = if sign > 0.0 { p.local_p1 } else { p.local_p2 };
                        let at = na_vector(collider.position().transform_point(local));
                        finger_force[finger] += force;
                        self.add_contact_torque(world, li, &at, &force);
                    }
                }
            }
        }
        tau.iter_mut().for_each(|t| *t = 0.0);
        for (li, l) in self.links.iter().enumerate() {
            let (dof, ratio) = self.model.fingers[l.finger].joints[l.joint].follows();
            tau[dof] += ratio * self.joint_tau[li];
        }
    }

    /// Add the torque of `force` at `at` (world) on link `li` to every joint of its finger from
    /// the palm out to it.
    fn add_contact_torque(
        &mut self,
        world: &PhysicsWorld,
        li: usize,
        at: &Vector3<f64>,
        force: &Vector3<f64>,
    ) {
        let finger = self.links[li].finger;
        for (k, l) in self.links.iter().enumerate() {
            if l.finger != finger || l.joint > self.links[li].joint {
                continue;
            }
            let frame = isometry(world.bodies[l.body].position());
            let axis = frame.rotation * l.axis;
            let origin = frame.translation.vector;
            self.joint_tau[k] += axis.dot(&(at - origin).cross(force));
        }
    }
}

/// A contact's friction impulse over the whole step, world frame. rapier keeps it as two
/// components on a tangent basis it does not store, and the last substep's impulse both on that
/// basis and as a world vector: the pair gives the basis back (t₁ = (a·W − b·n×W)/(a² + b²)
/// for the last substep's components (a, b) and world vector W, t₂ = n × t₁).
fn friction_impulse(normal: &Vector3<f64>, data: &ContactData) -> Vector3<f64> {
    let (a, b) = (
        data.warmstart_tangent_impulse.x,
        data.warmstart_tangent_impulse.y,
    );
    let w = na_vector(data.warmstart_tangent_world);
    let norm2 = a * a + b * b;
    if norm2 < 1e-30 {
        return w;
    }
    let t1 = (w * a - normal.cross(&w) * b) / norm2;
    let t2 = normal.cross(&t1);
    t1 * data.tangent_impulse.x + t2 * data.tangent_impulse.y
}

fn joint_frame(axis: &Vector3<f64>, anchor: &Vector3<f64>) -> Isometry3<f64> {
    let rot =
        nalgebra::UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(|| {
            nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
        });
    Isometry3::from_parts(nalgebra::Translation3::from(*anchor), rot)
}
