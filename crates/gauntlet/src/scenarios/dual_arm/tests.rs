//! The dual-arm scenario's properties and examples.

use super::operator::{hand_start, min_jerk};
use super::*;
use gauntlet_core::clock::on_clock;
use gauntlet_core::{NullTap, TrackerSample};
use nalgebra::{Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

fn scenario() -> DualScenario {
    DualScenario::parse(DUAL_SCENARIO, "embedded").expect("parses")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(std::env::var("GAUNTLET_PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(8)))]
    /// DESIGN.md invariants 1, 2 and 4 for any operator: random hand jumps and sweeps
    /// (through the table, the other arm, the workspace edges), clutch presses and garbage
    /// readings; whatever the arms are commanded, no sent configuration collides or leaves
    /// the workspace.
    #[test]
    fn no_operator_input_makes_a_sent_configuration_invalid(
        moves in proptest::collection::vec(
            (proptest::array::uniform3(-0.6f64..0.6), proptest::array::uniform3(-1.5f64..1.5), 0.05f64..0.7, any::<bool>(), 0u8..20),
            1..7,
        ),
        seed in any::<u64>(),
    ) {
        let s = scenario();
        let (mut guard, mut arms, mut trackers) = build(&s, seed, &Default::default()).expect("builds");
        let dt = 1.0 / s.control.rate_hz;
        let start = hand_start();
        let mut hand = start;
        let mut k = 0u64;
        for (i, (dp, dr, duration, clutch, garbage)) in moves.iter().enumerate() {
            let which = i % 2;
            let from = hand[which];
            let to = Isometry3::from_parts(
                Translation3::from(start[which].translation.vector + Vector3::from(*dp)),
                UnitQuaternion::from_euler_angles(dr[0] * 0.3, dr[1] * 0.3, dr[2]),
            );
            let n = (duration / dt) as u64;
            for j in 0..n {
                let t = on_clock(k as f64 * dt);
                let u = min_jerk(j as f64 / n as f64);
                hand[which] = Isometry3::from_parts(
                    Translation3::from(from.translation.vector.lerp(&to.translation.vector, u)),
                    from.rotation.slerp(&to.rotation, u),
                );
                for (a, arm) in arms.iter_mut().enumerate() {
                    let mut sample = trackers[a].poll(t, &hand[a], *clutch && a == which && j < n / 2);
                    if *garbage == 0 && j == n / 3 {
                        sample = Some(TrackerSample { t, pose: Isometry3::translation(f64::NAN, 0.0, 0.0), clutch: false });
                    }
                    arm.step(t, sample, &mut guard, &mut NullTap).expect("steps");
                    arm.arm_mut().inner_mut().inner_mut().advance(dt);
                }
                k += 1;
            }
        }
        for arm in &arms {
            prop_assert_eq!(arm.counts().invalid_configurations_sent, 0);
            let q = arm.arm().state().position;
            prop_assert!(q.iter().all(|v| v.is_finite()));
        }
    }
}

/// The UR3e variant the README names (`gauntlet run dual-arm --config …`).
const UR3E_SCENARIO: &str = include_str!("../../../../../assets/scenarios/dual-arm-ur3e.toml");

#[test]
fn the_embedded_run_on_tx90s_and_the_ur3e_variant_hold_resync_and_place_the_prism() {
    for (text, robot) in [
        (DUAL_SCENARIO, DualRobot::Tx90),
        (UR3E_SCENARIO, DualRobot::Ur3e),
    ] {
        assert_eq!(DualScenario::parse(text, "x").expect("parses").robot, robot);
        let s = run(text, "embedded", RunOptions::default(), &mut ()).expect("runs");
        assert!(s.task_success, "{robot:?}: {:?}", s.failure);
        assert_eq!(s.invalid_configurations_sent, 0);
        // The push into the table holds once, and sometimes once more on the way back up.
        let table = s
            .arm_a
            .holds
            .get("environment_collision")
            .copied()
            .unwrap_or(0);
        assert!((1..=2).contains(&table), "{robot:?}: {:?}", s.arm_a.holds);
        assert_eq!(
            s.arm_a.holds.get("workspace"),
            Some(&1),
            "{robot:?}: {:?}",
            s.arm_a.holds
        );
        assert!(s.arm_a.automatic_resyncs >= 2);
        assert_eq!(s.arm_a.manual_resyncs, 1);
        assert_eq!(s.arm_a.view_recouplings, 2);
        assert!(s.placement_error_mm < 20.0, "{robot:?}");
    }
}

#[test]
fn bad_scenarios_are_refused_by_key() {
    // The error the embedded scenario edited from `from` to `to` is refused with.
    let refused = |from: &str, to: &str| {
        let text = DUAL_SCENARIO.replace(from, to);
        assert_ne!(text, DUAL_SCENARIO, "{from}");
        format!("{:#}", DualScenario::parse(&text, "x.toml").unwrap_err())
    };
    let e = refused("scale = 1.0", "scale = -1.0");
    assert!(e.contains("coupling.scale"), "{e}");
    let e = refused("[guard]", "[guard]\ntypo = 1");
    assert!(e.contains("typo"), "{e}");
    let e = refused("tracker = \"fastrak\"", "tracker = \"vive\"");
    assert!(e.contains("vive") && e.contains("arm_a.tracker"), "{e}");
    let e = refused("robot = \"staubli-tx90\"", "robot = \"kr6\"");
    assert!(
        e.contains("kr6") && e.contains("staubli-tx90") && e.contains("ur3e"),
        "{e}"
    );
    // A scenario without the key (recordings made before it existed) is the UR3e's.
    let old = DUAL_SCENARIO.replace("robot = \"staubli-tx90\"\n", "");
    assert_ne!(old, DUAL_SCENARIO);
    assert_eq!(
        DualScenario::parse(&old, "x.toml").expect("parses").robot,
        DualRobot::Ur3e
    );
}
