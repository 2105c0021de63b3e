//! The hand controller's safety property: whatever it is fed — any mode, any button order, NaN
//! or huge measurements and references — every torque it commands is finite and within the
//! actuator's limit, and a refused input changes nothing.

use gauntlet_hands::{GraspParams, HandControl, HandModel, Preshapes};
use proptest::prelude::*;

#[derive(Debug, Clone)]
enum Input {
    Teleoperate,
    Hold,
    Follow(Vec<f64>),
    Preshape(usize),
    Grasp(usize, Option<f64>),
    Step(Vec<f64>, Vec<f64>, Vec<f64>),
}

fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -3.0..3.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(-1e300),
    ]
}

fn input(n: usize) -> impl Strategy<Value = Input> {
    let v = move || prop::collection::vec(value(), n);
    prop_oneof![
        1 => Just(Input::Teleoperate),
        1 => Just(Input::Hold),
        2 => v().prop_map(Input::Follow),
        1 => (0..6usize).prop_map(Input::Preshape),
        1 => (0..6usize, prop::option::of(value())).prop_map(|(p, t)| Input::Grasp(p, t)),
        8 => (v(), v(), v()).prop_map(|(a, b, c)| Input::Step(a, b, c)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn every_commanded_torque_is_finite_and_within_its_limit(
        inputs in prop::collection::vec(input(13), 1..120)
    ) {
        let model = HandModel::embedded("hit-dlr").unwrap();
        let shapes = Preshapes::embedded(&model, "hit-dlr").unwrap();
        let n = model.dofs();
        let mut c = HandControl::new(&model, GraspParams::embedded(), 1e-3, &vec![0.1; n]).unwrap();
        let mut torque = vec![0.0; n];
        let gravity = vec![0.0; n];
        for i in inputs {
            match i {
                Input::Teleoperate => c.teleoperate(),
                Input::Hold => c.hold(&vec![0.2; n]),
                Input::Follow(p) => {
                    let finite = p.iter().all(|v| v.is_finite());
                    prop_assert_eq!(c.set_follow(&p).is_ok(), finite);
                }
                Input::Preshape(k) => c.preshape(&shapes.shapes[k], &vec![0.1; n]),
                Input::Grasp(k, tau) => {
                    let _ = c.grasp(&shapes.shapes[k], tau);
                }
                Input::Step(q, qd, tau) => {
                    let _ = c.step(&q, &qd, &tau, &gravity, &mut torque);
                    for (d, t) in torque.iter().enumerate() {
                        prop_assert!(t.is_finite(), "{} {}", model.dof_names[d], t);
                        prop_assert!(t.abs() <= model.dof_max_torque[d], "{} {}", model.dof_names[d], t);
                    }
                }
            }
        }
    }
}
