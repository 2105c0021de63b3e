//! The simulated hand against its model: kinematics, actuation, couplings, contact torques,
//! J⁻ᵀτ against the engine's contact forces, determinism.

use gauntlet_hands::{HandModel, Pd, kin};
use gauntlet_physics::{ObjectSpec, Scene, Shape};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};

const DT: f64 = 1e-3;

/// Palm 0.4 m above the table, fingers pointing down (palm z → world −z), grasp side facing +x.
fn palm_down() -> Isometry3<f64> {
    Isometry3::from_parts(
        nalgebra::Translation3::new(0.0, 0.0, 0.4),
        UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::PI)
            * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2),
    )
}

/// Hold `target` with PD and gravity feed-forward for `steps`.
fn hold(scene: &mut Scene, palm: &Isometry3<f64>, target: &[f64], steps: usize) {
    let model = scene.model().clone();
    let n = model.dofs();
    let (mut torque, mut grav) = (vec![0.0; n], vec![0.0; n]);
    for _ in 0..steps {
        kin::gravity_torques(&model, scene.angles(), &scene.gravity_in_palm(), &mut grav);
        Pd { kp: 2.0, kd: 0.02 }.torques(
            &model,
            target,
            scene.angles(),
            scene.velocities(),
            &grav,
            &mut torque,
        );
        scene.step(palm, &torque);
    }
}

fn posture(model: &HandModel, frac: f64) -> Vec<f64> {
    model
        .dof_limits
        .iter()
        .map(|(lo, hi)| lo + frac * (hi - lo))
        .collect()
}

#[test]
fn the_simulated_hand_reaches_and_holds_commanded_angles_with_its_couplings() {
    for name in ["hit-dlr", "sah", "sdh"] {
        let model = HandModel::embedded(name).unwrap();
        let palm = palm_down();
        let start = posture(&model, 0.5);
        let mut scene = Scene::new(&model, &palm, &start, &[], DT).unwrap();
        let target = posture(&model, 0.3);
        hold(&mut scene, &palm, &target, 1500);
        for d in 0..model.dofs() {
            assert!(
                (scene.angles()[d] - target[d]).abs() < 0.01,
                "{name} {}: {} vs {}",
                model.dof_names[d],
                scene.angles()[d],
                target[d]
            );
        }
        // Every coupled joint sits at ratio · its degree of freedom (+ offset), and the link
        // frames agree with the model's kinematics.
        let mut joints = Vec::new();
        scene.joint_angles(&mut joints);
        let mut expected = Vec::new();
        model.joint_angles(scene.angles(), &mut expected);
        for (k, (a, e)) in joints.iter().zip(&expected).enumerate() {
            assert!((a - e).abs() < 2e-3, "{name} joint {k}: {a} vs coupled {e}");
        }
    }
}

#[test]
fn fingertips_in_the_engine_are_where_the_model_puts_them() {
    let model = HandModel::embedded("hit-dlr").unwrap();
    let palm = palm_down();
    let q = posture(&model, 0.4);
    let scene = Scene::new(&model, &palm, &q, &[], DT).unwrap();
    let tips = scene.fingertips_world();
    for (f, tip) in model.fingers.iter().zip(tips) {
        let expected = palm * nalgebra::Point3::from(kin::fingertip(f, &q));
        assert!(
            (expected.coords - tip).norm() < 1e-9,
            "{}: {tip} vs {expected}",
            f.name
        );
    }
}

#[test]
fn a_positive_torque_turns_a_joint_the_positive_way() {
    let model = HandModel::embedded("hit-dlr").unwrap();
    let palm = palm_down();
    let q = posture(&model, 0.5);
    let mut scene = Scene::new(&model, &palm, &q, &[], DT).unwrap();
    hold(&mut scene, &palm, &q, 300);
    let d = model.dof("index_proximal").unwrap();
    let before = scene.angles()[d];
    let n = model.dofs();
    let (mut torque, mut grav) = (vec![0.0; n], vec![0.0; n]);
    for _ in 0..50 {
        kin::gravity_torques(&model, scene.angles(), &scene.gravity_in_palm(), &mut grav);
        Pd { kp: 2.0, kd: 0.02 }.torques(
            &model,
            &q,
            scene.angles(),
            scene.velocities(),
            &grav,
            &mut torque,
        );
        torque[d] = grav[d] + 0.2;
        scene.step(&palm, &torque);
    }
    assert!(
        scene.angles()[d] > before + 0.02,
        "{} -> {}",
        before,
        scene.angles()[d]
    );
}

#[test]
fn contact_torques_balance_the_actuator_and_give_the_contact_force_through_j_inverse_transpose() {
    let model = HandModel::embedded("hit-dlr").unwrap();
    // Palm upright; a fixed wall in front of the index fingertip (the grasp side faces −y).
    let palm = Isometry3::translation(0.0, 0.0, 0.3);
    let mut q = vec![0.0; model.dofs()];
    let d_prox = model.dof("index_proximal").unwrap();
    let d_med = model.dof("index_medial").unwrap();
    q[d_prox] = 0.5;
    q[d_med] = 0.4;
    let index = model.finger("index").unwrap();
    let tip = palm * nalgebra::Point3::from(kin::fingertip(&model.fingers[index], &q));
    let wall = ObjectSpec {
        name: "wall".into(),
        shape: Shape::Cuboid {
            half_extents: [0.01, 0.01, 0.01],
        },
        mass: 1.0,
        at: [tip.x, tip.y - 0.006 - 0.01],
        base_z: tip.z - 0.01,
        friction: 0.8,
        fixed: true,
        rolling_damping: 0.0,
    };
    let mut scene = Scene::new(&model, &palm, &q, &[wall], DT).unwrap();
    // Push the index into the wall: the target is past it, the PD saturates nothing.
    let mut target = q.clone();
    target[d_prox] += 0.25;
    target[d_med] += 0.25;
    let n = model.dofs();
    let (mut torque, mut grav) = (vec![0.0; n], vec![0.0; n]);
    for _ in 0..1500 {
        kin::gravity_torques(&model, scene.angles(), &scene.gravity_in_palm(), &mut grav);
        Pd { kp: 0.5, kd: 0.02 }.torques(
            &model,
            &target,
            scene.angles(),
            scene.velocities(),
            &grav,
            &mut torque,
        );
        scene.step(&palm, &torque);
    }
    let tau = scene.tau_ext();
    // Static: the contact holds the actuator's torque beyond gravity.
    for d in [d_prox, d_med] {
        let actuator = torque[d] - grav[d];
        assert!(
            actuator > 0.02,
            "{}: the finger must press ({actuator})",
            model.dof_names[d]
        );
        assert!(
            (tau[d] + actuator).abs() < 0.05 * actuator.abs() + 2e-3,
            "{}: contact {} vs actuator {}",
            model.dof_names[d],
            tau[d],
            actuator
        );
    }
    // Seed 001's F = J⁻ᵀ τ from the sensed torques against the engine's contact force on the
    // finger (the fingertip pushes the wall with −that).
    let jac = kin::tip_jacobian(&model.fingers[index], scene.angles());
    let taus: Vec<f64> = (0..jac.n).map(|c| tau[jac.dofs[c]]).collect();
    let from_torques = palm.rotation * kin::tip_force(&jac, &taus);
    let engine = scene.finger_forces()[index];
    assert!(engine.norm() > 0.3, "contact force {engine}");
    // J_F⁻ᵀ takes the force at the tip point; the contact sits on the capsule's surface, up to
    // its radius (9.5 mm) off it, on a lever of about 80 mm: some 12 % at most (measured 11 %).
    assert!(
        (from_torques - engine).norm() < 0.15 * engine.norm(),
        "J⁻ᵀτ {from_torques} vs engine {engine}"
    );
}

#[test]
fn same_inputs_same_run() {
    let model = HandModel::embedded("hit-dlr").unwrap();
    let palm = palm_down();
    let ball = ObjectSpec {
        name: "ball".into(),
        shape: Shape::Ball { radius: 0.03 },
        mass: 0.1,
        at: [0.05, 0.0],
        base_z: 0.0,
        friction: 0.8,
        fixed: false,
        rolling_damping: 0.0,
    };
    let run = || {
        let mut scene = Scene::new(
            &model,
            &palm,
            &posture(&model, 0.2),
            std::slice::from_ref(&ball),
            DT,
        )
        .unwrap();
        hold(&mut scene, &palm, &posture(&model, 0.6), 400);
        scene.snapshot()
    };
    let (a, b) = (run(), run());
    assert_eq!(a.len(), b.len());
    assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
}
