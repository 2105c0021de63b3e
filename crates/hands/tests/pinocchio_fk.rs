//! The hands' fingertip kinematics against Pinocchio: `tools/gen_hand_fixtures.py` loads each
//! shipped hand's URDF (`gauntlet kin hand-urdf`) into Pinocchio and stores fingertip positions
//! and linear Jacobians over the degrees of freedom for random postures; `kin::fingertip` and
//! `kin::tip_jacobian` must give the same.

use gauntlet_hands::{HandModel, kin};

#[test]
fn fingertips_and_jacobians_match_pinocchio() {
    let text = include_str!("fixtures/pinocchio_fk.json");
    let fx: serde_json::Value = serde_json::from_str(text).expect("fixture JSON");
    let hands = fx["hands"].as_object().expect("hands");
    assert_eq!(hands.len(), 3);
    let mut compared = 0;
    for (name, h) in hands {
        let m = HandModel::embedded(name).expect("shipped hand");
        let names: Vec<&str> = h["dof_names"]
            .as_array()
            .expect("names")
            .iter()
            .map(|v| v.as_str().expect("name"))
            .collect();
        assert_eq!(names, m.dof_names, "{name}: the URDF's degrees of freedom");
        for s in h["samples"].as_array().expect("samples") {
            let dofs: Vec<f64> = s["dofs"]
                .as_array()
                .expect("dofs")
                .iter()
                .map(|v| v.as_f64().expect("number"))
                .collect();
            for f in &m.fingers {
                let want = &s["tips"][&f.name];
                let tip = kin::fingertip(f, &dofs);
                for r in 0..3 {
                    let w = want[r].as_f64().expect("number");
                    assert!(
                        (tip[r] - w).abs() < 1e-9,
                        "{name} {}: tip {tip:?} vs {want}",
                        f.name
                    );
                }
                let jac = kin::tip_jacobian(f, &dofs);
                let want = &s["jacobians"][&f.name];
                for d in 0..m.dofs() {
                    let col = jac.dofs[..jac.n].iter().position(|&x| x == d);
                    for r in 0..3 {
                        let mine = col.map_or(0.0, |c| jac.m[(r, c)]);
                        let w = want[r][d].as_f64().expect("number");
                        assert!(
                            (mine - w).abs() < 1e-9,
                            "{name} {} d{d} r{r}: {mine} vs {w}",
                            f.name
                        );
                    }
                }
                compared += 1;
            }
        }
    }
    assert!(compared >= 10 * (4 + 4 + 3), "{compared} fingers compared");
}
