//! The default scenario end to end, and how it behaves under bad input.

use gauntlet_core::{ArmDriver, GLOVE_CHANNELS, GloveSample, Hand, NullTap};
use gauntlet_mapping::Fuzzy;
use gauntlet_scenarios::RunOptions;
use gauntlet_scenarios::config::{ControllerKind, Loaded};
use gauntlet_scenarios::glove_fuzzy_ur3e::{assemble, run};

fn opts(controller: ControllerKind, seed: u64) -> RunOptions {
    RunOptions {
        controller: Some(controller),
        seed: Some(seed),
        realtime: false,
        record: None,
        live: None,
        ..Default::default()
    }
}

#[test]
fn both_controllers_complete_the_grasp_experiment() {
    let loaded = Loaded::embedded().expect("embedded");
    for kind in [ControllerKind::Fuzzy, ControllerKind::Piecewise] {
        let s = run(&loaded, opts(kind, 5), &mut ()).expect("runs");
        assert!(s.task_success, "{kind:?}: {:?}", s.failure);
        assert!(
            s.placement_error_mm < loaded.scenario.task.success_radius_mm,
            "{kind:?}"
        );
        assert!(s.task_time_s > 5.0 && s.task_time_s < loaded.scenario.time_limit_s);
        // The measured speeds never exceed the speed scale by more than the joint loop's
        // tracking overshoot, and the joints the plan uses did move.
        for j in 0..6 {
            assert!(
                s.peak_joint_velocity_deg_s[j] <= loaded.scenario.robot.speed_scale_deg_s[j] * 1.05,
                "{kind:?} joint {j}"
            );
        }
        assert!(s.peak_joint_velocity_deg_s[0] > 5.0 && s.peak_joint_velocity_deg_s[2] > 2.0);
        assert_eq!(s.supervisor.non_finite, 0);
        assert_eq!(s.rejected_samples, 0);
        // The latency includes each step's wall-clock compute time: the median, not the tail,
        // so that a loaded machine does not fail the test (timing belongs in benchmarks).
        assert!(s.sample_to_command_latency_ms.p50 < 1000.0 / loaded.scenario.glove.rate_hz + 5.0);
    }
}

#[test]
fn same_seed_same_run_other_seed_other_run() {
    let loaded = Loaded::embedded().expect("embedded");
    let a = run(&loaded, opts(ControllerKind::Piecewise, 9), &mut ()).expect("runs");
    let b = run(&loaded, opts(ControllerKind::Piecewise, 9), &mut ()).expect("runs");
    let c = run(&loaded, opts(ControllerKind::Piecewise, 10), &mut ()).expect("runs");
    assert_eq!(a.placement_error_mm, b.placement_error_mm);
    assert_eq!(a.task_time_s, b.task_time_s);
    assert_ne!(a.placement_error_mm, c.placement_error_mm);
}

#[test]
fn a_vanished_glove_brings_the_arm_to_rest() {
    let loaded = Loaded::embedded().expect("embedded");
    let controller = Fuzzy::from_fll(&loaded.fll.0, &loaded.fll.1).expect("loads");
    let mut a = assemble(
        &loaded,
        controller,
        3,
        &Default::default(),
        &Default::default(),
    )
    .expect("assembles");
    let mut t = 0.0;
    // Run until the arm is moving fast, then pull the right glove.
    let mut k = 0;
    while a.joints.arm().state().velocity.amax() < 0.2 {
        t = k as f64 * a.dt;
        a.world_step(t);
        a.control_step(t, &mut NullTap).expect("arm accepts");
        a.physics_step(t, &mut NullTap);
        k += 1;
        assert!(t < 30.0, "the operator never got the arm moving");
    }
    a.gloves[1].inner_mut().vanish_at(t);
    // The next step is an error naming the glove; then the runtime brakes the arm to rest.
    k += 1;
    t = k as f64 * a.dt;
    a.world_step(t);
    let e = a
        .control_step(t, &mut NullTap)
        .expect_err("the glove is gone");
    assert!(e.to_string().contains("disconnected"), "{e}");
    let mut at_rest = false;
    for _ in 0..1000 {
        k += 1;
        t = k as f64 * a.dt;
        a.world_step(t);
        at_rest = gauntlet_runtime::Scenario::halt(&mut a, t, &mut NullTap).expect("arm accepts");
        a.physics_step(t, &mut NullTap);
        if at_rest {
            break;
        }
    }
    assert!(at_rest, "not commanded to rest within 2 s");
    // The arm's own joint loops settle on the zero command.
    for _ in 0..500 {
        k += 1;
        t = k as f64 * a.dt;
        gauntlet_runtime::Scenario::halt(&mut a, t, &mut NullTap).expect("arm accepts");
        a.physics_step(t, &mut NullTap);
    }
    assert!(
        a.joints.arm().state().velocity.amax() < 1e-3,
        "still moving: {}",
        a.joints.arm().state().velocity
    );
}

#[test]
fn nan_samples_never_reach_the_robot() {
    let loaded = Loaded::embedded().expect("embedded");
    let controller = Fuzzy::from_fll(&loaded.fll.0, &loaded.fll.1).expect("loads");
    let mut a = assemble(
        &loaded,
        controller,
        3,
        &Default::default(),
        &Default::default(),
    )
    .expect("assembles");
    let good = |hand, t| GloveSample::new(hand, t, [500.0; GLOVE_CHANNELS]);
    a.pipeline
        .on_sample(&good(Hand::Left, 0.0), &mut NullTap)
        .expect("finite");
    a.pipeline
        .on_sample(&good(Hand::Right, 0.0), &mut NullTap)
        .expect("finite");
    let before = a.pipeline.command(0.01, &mut NullTap).velocity;
    let mut bad = good(Hand::Right, 0.011);
    bad.raw[6] = f64::NAN;
    let e = a.pipeline.on_sample(&bad, &mut NullTap).unwrap_err();
    assert!(
        e.to_string().contains("index_pip") && e.to_string().contains("NaN"),
        "{e}"
    );
    let mut inf = good(Hand::Left, 0.012);
    inf.raw[0] = f64::INFINITY;
    assert!(a.pipeline.on_sample(&inf, &mut NullTap).is_err());
    let after = a.pipeline.command(0.013, &mut NullTap);
    assert_eq!(after.velocity, before);
    assert!(after.velocity.iter().all(|v| v.is_finite()));
    // A later good sample is still filtered from clean state.
    a.pipeline
        .on_sample(&good(Hand::Right, 0.022), &mut NullTap)
        .expect("finite");
    assert!(
        a.pipeline
            .normalised(Hand::Right)
            .iter()
            .all(|v| v.is_finite())
    );
    // Out of order is refused too.
    assert!(
        a.pipeline
            .on_sample(&good(Hand::Right, 0.001), &mut NullTap)
            .is_err()
    );
}

#[test]
fn the_collision_guard_brakes_an_arm_driven_into_the_pad() {
    use gauntlet_core::JointVelocityCommand;
    use nalgebra::SVector;
    let loaded = Loaded::embedded().expect("embedded");
    let controller = Fuzzy::from_fll(&loaded.fll.0, &loaded.fll.1).expect("rule base");
    let mut a = gauntlet_scenarios::glove_fuzzy_ur3e::assemble(
        &loaded,
        controller,
        1,
        &Default::default(),
        &Default::default(),
    )
    .expect("assembles");
    // Swing over the object, then lower the TCP as the plan's grasp does (elbow up, wrist 1
    // down) and keep going, into the pad under it.
    for k in 0..6000u64 {
        let t = k as f64 * a.dt;
        let q = a.joints.arm().state().position;
        let mut v = SVector::<f64, 6>::zeros();
        if q[0] < 45f64.to_radians() {
            v[0] = 0.5;
        } else {
            v[2] = 0.3;
            v[3] = -0.3;
        }
        a.send(
            JointVelocityCommand {
                t,
                input_t: t,
                velocity: v,
            },
            &mut NullTap,
        )
        .expect("sends");
        a.joints.arm_mut().inner_mut().inner_mut().advance(a.dt);
    }
    assert!(a.joints.counts().braked > 0, "the guard never had to act");
    assert_eq!(a.joints.counts().invalid_configurations_sent, 0);
    let q = a.joints.arm().state().position;
    assert!(
        a.guard.is_free(0, &q),
        "the arm ended in collision at {q:?}"
    );
}
