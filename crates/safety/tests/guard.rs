//! docs/design.md invariants 2 and 4 as properties over random scenes and configurations: the guard
//! never passes a configuration (or a braking point) the collision checker finds in contact,
//! and at a singularity it passes only motion that leaves it.

use gauntlet_safety::guard::{ConfigurationGuard, GuardConfig, Verdict, Workspace};
use nalgebra::{SVector, Vector6};
use proptest::prelude::*;

use crate::common::{HOME, world};

fn guard(boxes: &[([f64; 3], [f64; 3])]) -> ConfigurationGuard<6> {
    ConfigurationGuard::new(
        world(boxes),
        vec![Workspace {
            min: [-1.0, -1.0, -1.0],
            max: [1.0, 1.0, 1.0],
        }],
        vec![SVector::from(HOME)],
        GuardConfig::default(),
    )
}

fn obstacle() -> impl Strategy<Value = ([f64; 3], [f64; 3])> {
    (
        proptest::array::uniform3(-0.5f64..0.5),
        proptest::array::uniform3(0.02f64..0.3),
    )
        .prop_map(|(c, s)| ([c[0], c[1], c[2].abs()], s))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn nothing_in_contact_is_ever_passed(
        boxes in proptest::collection::vec(obstacle(), 0..4),
        now in proptest::array::uniform6(-3.1f64..3.1),
        step in proptest::array::uniform6(-0.3f64..0.3),
        brake in proptest::array::uniform6(-0.2f64..0.2),
    ) {
        let mut g = guard(&boxes);
        let mut check = world(&boxes);
        let now = SVector::<f64, 6>::from(now);
        let new = now + SVector::<f64, 6>::from(step);
        let stop = SVector::<f64, 6>::from(brake);
        if g.assess(0, &now, &new, &Vector6::zeros(), &stop) == Verdict::Valid {
            prop_assert_eq!(check.check(&[new.as_slice()]), None, "passed a configuration in contact");
            let braked = new + stop;
            prop_assert_eq!(check.check(&[braked.as_slice()]), None, "passed a braking point in contact");
        }
    }

    #[test]
    fn at_a_singularity_only_motion_that_leaves_it_passes(
        q in proptest::array::uniform6(-2.5f64..2.5),
        step in proptest::array::uniform6(-0.05f64..0.05),
    ) {
        let mut g = guard(&[]);
        // Wrist 2 near 0: the UR wrist singularity.
        let mut now = SVector::<f64, 6>::from(q);
        now[4] = 1e-4;
        let new = now + SVector::<f64, 6>::from(step);
        let (c_now, c_new) = (g.condition(0, &now), g.condition(0, &new));
        prop_assume!(c_now >= GuardConfig::default().stop_condition);
        let verdict = g.assess(0, &now, &new, &Vector6::zeros(), &SVector::zeros());
        if c_new >= c_now {
            prop_assert!(verdict != Verdict::Valid, "approaching: {c_now} → {c_new}");
        }
        if c_new < GuardConfig::default().stop_condition {
            // Out of the stop zone: nothing about the singularity may refuse it.
            prop_assert!(!matches!(verdict, Verdict::Invalid(r) if r.reason == gauntlet_safety::guard::HoldReason::Singularity));
        }
        // The speed factor there is at or near 0, never negative.
        prop_assert!((0.0..=1.0).contains(&g.speed_scale(0, &now)));
    }
}

#[test]
fn leaving_a_singularity_is_always_possible() {
    let mut g = guard(&[]);
    let mut q = SVector::<f64, 6>::from([3.0, -1.2, 1.5, -1.0, 1e-4, 0.4]);
    assert!(g.condition(0, &q) > 30.0);
    // Opening wrist 2 step by step: every step lowers the condition number and passes.
    for _ in 0..200 {
        let next = q + SVector::<f64, 6>::from([0.0, 0.0, 0.0, 0.0, 0.01, 0.0]);
        assert_eq!(
            g.assess(0, &q, &next, &Vector6::zeros(), &SVector::zeros()),
            Verdict::Valid
        );
        q = next;
    }
    assert!(g.condition(0, &q) < 17.0, "{}", g.condition(0, &q));
}
