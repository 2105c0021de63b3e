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

fn hand_scenario() -> DualScenario {
    DualScenario::parse(DUAL_HAND_SCENARIO, "embedded").expect("parses")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(std::env::var("GAUNTLET_PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(8)))]
    /// docs/design.md invariants 1, 2 and 4 for any operator: random hand jumps and sweeps
    /// (through the table, the other arm, the workspace edges), clutch presses and garbage
    /// readings; whatever the arms are commanded, no sent configuration collides or leaves
    /// the workspace — with grippers or with `dual-hand`'s SAH.
    #[test]
    fn no_operator_input_makes_a_sent_configuration_invalid(
        moves in proptest::collection::vec(
            (proptest::array::uniform3(-0.6f64..0.6), proptest::array::uniform3(-1.5f64..1.5), 0.05f64..0.7, any::<bool>(), 0u8..20),
            1..7,
        ),
        seed in any::<u64>(),
        hands in any::<bool>(),
    ) {
        // The grippers' guard, or dual-hand's (arm A's SAH as two boxes).
        let s = if hands { hand_scenario() } else { scenario() };
        let (mut guard, mut arms, mut trackers) = assemble_arms(&s, seed, &Default::default(), &Default::default()).expect("builds");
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
const UR3E_SCENARIO: &str = include_str!("../../../../assets/scenarios/dual-arm-ur3e.toml");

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

/// The error `base` edited from `from` to `to` is refused with.
fn refused_edit(base: &str, from: &str, to: &str) -> String {
    let text = base.replace(from, to);
    assert_ne!(text, base, "{from}");
    format!("{:#}", DualScenario::parse(&text, "x.toml").unwrap_err())
}

#[test]
fn bad_scenarios_are_refused_by_key() {
    let refused = |from: &str, to: &str| refused_edit(DUAL_SCENARIO, from, to);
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

#[test]
fn each_hand_mount_matches_the_hand_and_the_glove_postures_it_carries() {
    use gauntlet_hands::{HandModel, JointMap, kin};
    let s = hand_scenario();
    let h = s.hands.as_ref().expect("hands");
    let (_, servos, _) =
        assemble_arms(&s, 1, &Default::default(), &Default::default()).expect("builds");
    for (k, (hand, table, palm_link)) in hands::HANDS.iter().enumerate() {
        let model = HandModel::embedded(hand).expect("model");
        let (map, _) = JointMap::embedded(table).expect("table");
        let mut sensors = [0.0; 22];
        let mut posture = |closure: f64| {
            let mut q = vec![0.0; model.dofs()];
            map.apply(
                hands::glove_posture(h.side(k), closure, &mut sensors),
                &mut q,
            )
            .expect("maps");
            q
        };
        let (open, closed) = (posture(0.0), posture(1.0));
        let tip = |f: &str, q: &[f64]| kin::fingertip(&model.fingers[model.finger(f).expect(f)], q);
        // The grasp point. The SAH's: 20 mm toward the wrist from the midpoint of the thumb's
        // and the middle finger's tips, closed. The SDH's: halfway between the thumb's base and
        // the two fingers' (the three close alike) at the open fingertips' height.
        let grasp = if k == 0 {
            (tip("thumb", &closed) + tip("middle", &closed)) / 2.0 - Vector3::new(0.0, 0.0, 0.02)
        } else {
            let bases: Vec<f64> = model
                .fingers
                .iter()
                .map(|f| f.palm_from_base.translation.x)
                .collect();
            let z = model
                .fingers
                .iter()
                .map(|f| kin::fingertip(f, &open).z)
                .sum::<f64>()
                / 3.0;
            Vector3::new((bases[0] + bases[2]) / 2.0, 0.0, z)
        };
        let palm_in_tcp = hands::palm_in_tcp(s.urdf(k), palm_link).expect("mount");
        let tcp_in_palm = palm_in_tcp.inverse().translation.vector;
        assert!(
            (tcp_in_palm - grasp).norm() < 1e-3,
            "{hand}: {tcp_in_palm} vs {grasp}"
        );
        // The fingers' box (the palm link's second collision box) holds every link and
        // fingertip with its capsule radius closed (and, the SDH's, open too); the SAH's open
        // fingers lie above its floor, on the palm's grasp side.
        let robot = urdf_rs::read_from_string(s.urdf(k)).expect("parses");
        let palm = robot
            .links
            .iter()
            .find(|l| l.name == *palm_link)
            .expect("palm link");
        let urdf_rs::Geometry::Box { size } = &palm.collision[1].geometry else {
            panic!("the fingers' shape is not a box");
        };
        let c = Vector3::from(palm.collision[1].origin.xyz.0);
        let (lo, hi) = (
            c - Vector3::from(size.0) / 2.0,
            c + Vector3::from(size.0) / 2.0,
        );
        for (q, name) in [(&closed, "closed"), (&open, "open")] {
            for f in &model.fingers {
                let mut frames = [Isometry3::identity(); 6];
                let n = kin::link_frames(f, q, &mut frames);
                let r = f.joints.iter().map(|j| j.radius).fold(0.0, f64::max);
                let points = frames[..n]
                    .iter()
                    .map(|fr| fr.translation.vector)
                    .chain([kin::fingertip(f, q)]);
                for p in points {
                    if k == 0 && name == "open" {
                        assert!(
                            p.y - r >= lo.y - 1e-3,
                            "{hand} open {}: {p} under {lo}",
                            f.name
                        );
                    } else {
                        for i in 0..3 {
                            assert!(
                                p[i] - r >= lo[i] - 1e-3 && p[i] + r <= hi[i] + 1e-3,
                                "{hand} {name} {}: {p} outside {lo}..{hi}",
                                f.name
                            );
                        }
                    }
                }
            }
        }
        // At home the SAH's palm faces down, its fingers level toward the base; the SDH's
        // fingers point down.
        let palm_world = tcp_in_world(&servos[k]) * palm_in_tcp;
        let fingers = palm_world.rotation * Vector3::z();
        if k == 0 {
            let down = palm_world.rotation * -Vector3::y();
            assert!(down.z < -0.99, "{down}");
            assert!(fingers.x < -0.99, "{fingers}");
        } else {
            assert!(fingers.z < -0.99, "{fingers}");
        }
    }
}

#[test]
fn bad_hand_settings_are_refused_by_key() {
    let refused = |from: &str, to: &str| refused_edit(DUAL_HAND_SCENARIO, from, to);
    let e = refused("object = \"can\"", "object = \"cup\"");
    assert!(e.contains("cup") && e.contains("hands.b.object"), "{e}");
    let e = refused("mcp_deg = [-15.0, 10.0]", "mcp_deg = [-15.0, 400.0]");
    assert!(e.contains("hands.b.mcp_deg[1]"), "{e}");
    let e = refused(
        "mass_kg = 0.15\nfriction = 0.8\nat",
        "mass_kg = -1.0\nfriction = 0.8\nat",
    );
    assert!(e.contains("hands.b.mass_kg"), "{e}");
    let e = refused("mark = [0.45, 1.05]\n", "");
    assert!(e.contains("mark"), "{e}");
    // Arm A's prism is placed by `[scene]`: a place for it in `[hands.a]` would be ignored.
    let e = refused("[hands.a]\n", "[hands.a]\nmark = [0.5, 0.3]\n");
    assert!(
        e.contains("hands.a.mark") && e.contains("scene.prism"),
        "{e}"
    );
}

#[test]
fn dual_hand_is_refused_on_the_ur3e() {
    let text = DUAL_HAND_SCENARIO.replace("robot = \"staubli-tx90\"", "robot = \"ur3e\"");
    assert_ne!(text, DUAL_HAND_SCENARIO);
    let e = format!("{:#}", DualScenario::parse(&text, "x.toml").unwrap_err());
    assert!(e.contains("[hands]") && e.contains("staubli-tx90"), "{e}");
}
