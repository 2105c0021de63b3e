//! Seed 001's cylindrical power grasp end to end in contact physics: the autograsp switches
//! its joints at τ_th, lifts the bottle and holds it with steadier torques than teleoperation.

use gauntlet_hands::{GraspParams, HandModel, Preshapes, SEED001_TAU_TH};
use gauntlet_physics::{HandMode, TrialSpec, run_trial};

#[test]
fn the_bottle_is_lifted_and_held_and_the_autograsp_holds_steadier_torques() {
    let model = HandModel::embedded("hit-dlr").unwrap();
    let shapes = Preshapes::embedded(&model, "hit-dlr").unwrap();
    let spec = TrialSpec::seed001(&shapes)
        .unwrap()
        .into_iter()
        .find(|s| s.name == "cylindrical power")
        .unwrap();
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
