//! The Stäubli arms' URDFs (`assets/robots/staubli_tx90.urdf`, `staubli_tx60.urdf`, written from
//! the published joint origins): `Chain`'s forward kinematics against Pinocchio's on the same
//! files (`tools/gen_arm_fixtures.py`), and the published offsets at the zero configuration.

use gauntlet_kinematics::Chain;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

fn chain(arm: &str) -> Chain {
    let path = format!(
        "{}/../../assets/robots/{arm}.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).expect("the URDF is there");
    Chain::from_urdf(&text, "base_link", "tool0").expect("a six-joint chain")
}

#[test]
fn tool0_matches_pinocchio_and_the_published_offsets() {
    let fx: serde_json::Value =
        serde_json::from_str(include_str!("fixtures/staubli_pinocchio.json")).expect("JSON");
    for (arm, samples) in fx["arms"].as_object().expect("arms") {
        let c = chain(arm);
        assert_eq!(c.dof(), 6, "{arm}");
        let mut n = 0;
        for s in samples.as_array().expect("samples") {
            let num = |v: &serde_json::Value| -> Vec<f64> {
                v.as_array()
                    .expect("array")
                    .iter()
                    .map(|x| x.as_f64().expect("number"))
                    .collect()
            };
            let (q, p, r) = (num(&s["q"]), num(&s["xyz"]), num(&s["xyzw"]));
            let m = c.forward(&q);
            assert!(
                (m.translation.vector - Vector3::new(p[0], p[1], p[2])).norm() < 1e-9,
                "{arm} {q:?}"
            );
            let want = UnitQuaternion::from_quaternion(Quaternion::new(r[3], r[0], r[1], r[2]));
            assert!(m.rotation.angle_to(&want) < 1e-9, "{arm} {q:?}");
            n += 1;
        }
        assert!(n >= 20, "{arm}");
    }
    // Straight up: the offsets add (REFERENCES.md).
    let up = chain("staubli_tx90").forward(&[0.0; 6]).translation.vector;
    assert!((up - Vector3::new(0.05, 0.05, 0.478 + 0.425 + 0.425 + 0.1)).norm() < 1e-12);
    let up = chain("staubli_tx60").forward(&[0.0; 6]).translation.vector;
    assert!((up - Vector3::new(0.0, 0.2175 - 0.1975, 0.375 + 0.29 + 0.31 + 0.07)).norm() < 1e-12);
}

#[test]
fn the_tx90_with_its_gripper_is_the_tx90_with_the_grasp_point_14_cm_out() {
    let path = format!(
        "{}/../../assets/robots/staubli_tx90_gripper.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).expect("the URDF is there");
    let flange = Chain::from_urdf(&text, "base_link", "tool0").expect("to the flange");
    let tcp = Chain::from_urdf(&text, "base_link", "tcp").expect("to the grasp point");
    let bare = chain("staubli_tx90");
    for q in [
        [0.0; 6],
        [0.3, 0.9, 1.5, -0.4, 1.2, 2.0],
        [-1.0, -0.5, 2.0, 3.0, -1.5, -4.0],
    ] {
        let (f, b) = (flange.forward(&q), bare.forward(&q));
        assert!((f.translation.vector - b.translation.vector).norm() < 1e-12);
        assert!(f.rotation.angle_to(&b.rotation) < 1e-12);
        let t = tcp.forward(&q);
        let want = f * nalgebra::Point3::new(0.0, 0.0, 0.14);
        assert!((t.translation.vector - want.coords).norm() < 1e-12, "{q:?}");
    }
}
