//! Seed 001's cylindrical power grasp end to end in contact physics: the autograsp switches
//! its joints at τ_th, lifts the bottle and holds it with steadier torques than teleoperation;
//! its small precise grasp pinches a bar between level fingertips and holds it; its sphere
//! precise grasp holds a small ball in four fingertips.

use gauntlet_hands::{GraspParams, HandModel, Preshapes, SEED001_TAU_TH};
use gauntlet_physics::{HandMode, TrialSpec, run_trial};

/// The HIT/DLR hand and seed 001's trial `name`.
fn seed001_trial(name: &str) -> (HandModel, TrialSpec) {
    let model = HandModel::embedded("hit-dlr").expect("the shipped hand");
    let shapes = Preshapes::embedded(&model, "hit-dlr").expect("its preshapes");
    let spec = TrialSpec::seed001(&model, &shapes)
        .expect("seed 001's trials")
        .into_iter()
        .find(|s| s.name == name)
        .expect("the trial");
    (model, spec)
}

#[test]
fn the_bottle_is_lifted_and_held_and_the_autograsp_holds_steadier_torques() {
    let (model, spec) = seed001_trial("cylindrical power");
    let params = GraspParams::embedded();
    let auto = run_trial(&model, &params, &spec, HandMode::Autograsp, 1e-3).unwrap();
    let teleop = run_trial(
        &model,
        &params,
        &spec,
        HandMode::Teleop {
            tremor_rad: 0.02,
            seed: 1,
        },
        1e-3,
    )
    .unwrap();
    for r in [&auto, &teleop] {
        assert!(r.success, "{:?}: rise {}", r.mode, r.rise_m);
        assert_eq!(r.drops, 0);
    }
    // Every closing joint met the bottle and switched, each when its contact torque first
    // passed τ_th: the sample before the switch was below it, the one at it above.
    let closing = (0..model.dofs())
        .filter(|&d| spec.preshape.closing_sign(d) != 0.0)
        .count();
    assert_eq!(auto.switched.len(), closing);
    for (name, _) in &auto.switched {
        let d = model.dof(name).unwrap();
        let sign = spec.preshape.closing_sign(d);
        let k = auto.samples.iter().position(|s| s.torque_mode[d]).unwrap();
        // The controller reads the torque sensed after the previous step.
        let resist = |i: usize| -sign * auto.samples[i].tau_ext[d];
        assert!(
            resist(k - 1) > SEED001_TAU_TH,
            "{name}: switched at {} with {}",
            k,
            resist(k - 1)
        );
        assert!(
            k < 2 || resist(k - 2) <= SEED001_TAU_TH || auto.samples[k - 2].phase != "close",
            "{name}"
        );
    }
    // Holding, the autograsp regulates each joint's torque; teleoperation's tremor shakes it.
    assert!(
        auto.hold_torque_std < 0.25 * teleop.hold_torque_std,
        "{} vs {}",
        auto.hold_torque_std,
        teleop.hold_torque_std
    );
    // Same inputs, same run.
    let again = run_trial(&model, &params, &spec, HandMode::Autograsp, 1e-3).unwrap();
    assert_eq!(again.rise_m.to_bits(), auto.rise_m.to_bits());
}

#[test]
fn the_small_bar_is_pinched_from_above_between_level_fingertips_and_held() {
    let (model, spec) = seed001_trial("small precise");
    // The palm is tilted until the thumb's and the index's tips are level, 50 mm apart: the
    // 24 mm bar fits between them.
    let tips: Vec<_> = spec
        .preshape
        .fingers
        .iter()
        .map(|&f| {
            spec.grasp_pose
                * nalgebra::Point3::from(gauntlet_hands::kin::fingertip(
                    &model.fingers[f],
                    &spec.preshape.open,
                ))
        })
        .collect();
    assert!((tips[0].z - tips[1].z).abs() < 1e-9, "{tips:?}");
    assert!(
        ((tips[0] - tips[1]).norm() - 0.05).abs() < 0.003,
        "{tips:?}"
    );
    let r = run_trial(
        &model,
        &GraspParams::embedded(),
        &spec,
        HandMode::Autograsp,
        1e-3,
    )
    .unwrap();
    assert!(r.success, "rise {}", r.rise_m);
    assert_eq!(r.drops, 0);
    // Nothing touched the bar on the way down: it stood still until the fingers closed.
    let closing = r.samples.iter().position(|s| s.phase == "close").unwrap();
    let z0 = r.samples[0].object.translation.vector;
    let moved = (r.samples[closing].object.translation.vector - z0).norm();
    assert!(moved < 1e-4, "the bar moved {moved} m before the grasp");
    // Both fingers met it: a thumb and an index degree of freedom switched to torque control.
    for finger in ["thumb", "index"] {
        assert!(
            r.switched.iter().any(|(d, _)| d.starts_with(finger)),
            "{finger}: {:?}",
            r.switched
        );
    }
}

#[test]
fn the_small_ball_is_held_by_four_fingertips_from_above() {
    let (model, spec) = seed001_trial("sphere precise");
    let gauntlet_physics::Shape::Ball { radius } = spec.object.shape else {
        panic!("{:?}", spec.object.shape)
    };
    // The open fingertips lie on a circle around the ball's centre, 4 mm from its surface, 5 mm
    // below its centre, the thumb's opposite the middle's.
    let centre = nalgebra::Point3::new(0.0, 0.0, radius);
    let tips: Vec<_> = spec
        .preshape
        .fingers
        .iter()
        .map(|&f| {
            let tip = spec.grasp_pose
                * nalgebra::Point3::from(gauntlet_hands::kin::fingertip(
                    &model.fingers[f],
                    &spec.preshape.open,
                ));
            let rho = radius + model.fingers[f].joints.last().unwrap().radius + 0.004;
            let off = tip - centre;
            assert!((off.xy().norm() - rho).abs() < 1e-3, "{tip:?}");
            assert!((off.z + 0.005).abs() < 1e-3, "{tip:?}");
            off.xy()
        })
        .collect();
    let opposed = tips[0].normalize().dot(&tips[2].normalize());
    assert!(opposed < -0.99, "thumb·middle {opposed}");
    let params = GraspParams::embedded();
    for mode in [
        HandMode::Autograsp,
        HandMode::Teleop {
            tremor_rad: 0.02,
            seed: 1,
        },
    ] {
        let r = run_trial(&model, &params, &spec, mode, 1e-3).unwrap();
        assert!(r.success, "{mode:?}: rise {}", r.rise_m);
        assert_eq!(r.drops, 0, "{mode:?}");
        // The middle's outer phalanges meet the ball as the palm arrives; it rolls a little.
        let closing = r.samples.iter().position(|s| s.phase == "close").unwrap();
        let p0 = r.samples[0].object.translation.vector;
        let moved = (r.samples[closing].object.translation.vector - p0).norm();
        assert!(
            moved < 0.005,
            "{mode:?}: the ball moved {moved} m before the grasp"
        );
    }
}

#[test]
fn a_pinch_needs_two_fingers() {
    let model = HandModel::embedded("hit-dlr").unwrap();
    let shapes = Preshapes::embedded(&model, "hit-dlr").unwrap();
    let mut one = shapes.get("small-precision").unwrap().clone();
    one.fingers.truncate(1);
    let e = gauntlet_physics::pinch_from_above(&model, &one)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("small-precision") && e.contains("fewer than two"),
        "{e}"
    );
}
