//! docs/design.md invariants 1 and 3 as properties over random command sequences.

use gauntlet_core::{ArmDriver, DriverError, JointState, JointVelocityCommand};
use gauntlet_safety::{ArmLimits, Supervisor};
use nalgebra::SVector;
use proptest::prelude::*;

const N: usize = 3;
const DT: f64 = 0.002;

/// A simulated arm that follows its commands exactly and remembers what it was sent.
struct IdealArm {
    state: JointState<N>,
    sent: Vec<SVector<f64, N>>,
}

impl ArmDriver<N> for IdealArm {
    fn state(&self) -> JointState<N> {
        self.state
    }
    fn command(&mut self, c: &JointVelocityCommand<N>) -> Result<(), DriverError> {
        self.state.position += c.velocity * DT;
        self.state.velocity = c.velocity;
        self.state.t = c.t;
        self.sent.push(c.velocity);
        Ok(())
    }
}

fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -20.0f64..20.0,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e300),
        1 => Just(0.0),
    ]
}

#[derive(Debug, Clone)]
struct Step {
    velocity: [f64; N],
    /// Age of the operator sample behind this command, s.
    age: f64,
}

fn step() -> impl Strategy<Value = Step> {
    (
        proptest::array::uniform3(value()),
        prop_oneof![8 => 0.0f64..0.05, 1 => 0.05f64..1.0, 1 => Just(f64::NAN)],
    )
        .prop_map(|(velocity, age)| Step { velocity, age })
}

/// Requests held for a while, as an operator holds a gesture, so the arm can build up speed
/// and reach its position limits.
fn held_steps(max_len: usize) -> impl Strategy<Value = Vec<Step>> {
    proptest::collection::vec((step(), 1usize..250), 1..max_len).prop_map(|runs| {
        runs.into_iter()
            .flat_map(|(s, n)| std::iter::repeat_n(s, n))
            .collect()
    })
}

fn limits() -> impl Strategy<Value = (ArmLimits<N>, SVector<f64, N>)> {
    proptest::array::uniform3((0.05f64..3.0, 0.1f64..4.0, 0.5f64..40.0, 0.0f64..1.0)).prop_map(
        |j| {
            let mut lo = SVector::zeros();
            let mut hi = SVector::zeros();
            let mut v = SVector::zeros();
            let mut a = SVector::zeros();
            let mut start = SVector::zeros();
            for (k, (half, vel, acc, where_)) in j.iter().enumerate() {
                lo[k] = -half;
                hi[k] = *half;
                v[k] = *vel;
                a[k] = *acc;
                start[k] = -half + 2.0 * half * where_;
            }
            (
                ArmLimits::new(lo, hi, v, a).expect("valid by construction"),
                start,
            )
        },
    )
}

fn run(limits: ArmLimits<N>, start: SVector<f64, N>, steps: &[Step]) -> IdealArm {
    let arm = IdealArm {
        state: JointState::at_rest(0.0, start),
        sent: Vec::new(),
    };
    let mut sup = Supervisor::new(arm, limits, DT, 0.05).expect("valid supervisor");
    for (k, s) in steps.iter().enumerate() {
        let t = k as f64 * DT;
        sup.command(&JointVelocityCommand {
            t,
            input_t: t - s.age,
            velocity: SVector::from(s.velocity),
        })
        .expect("ideal arm accepts");
    }
    sup.into_inner().into_inner()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Invariant 1: nothing sent exceeds a position, velocity or acceleration limit or is
    /// non-finite, whatever is asked.
    #[test]
    fn no_command_breaks_a_limit((limits, start) in limits(), steps in held_steps(12)) {
        let arm = run(limits, start, &steps);
        let mut q = start;
        let mut prev = SVector::<f64, N>::zeros();
        for (k, v) in arm.sent.iter().enumerate() {
            prop_assert!(v.iter().all(|x| x.is_finite()), "step {k}: {v:?}");
            for j in 0..N {
                prop_assert!(v[j].abs() <= limits.velocity_max[j] * (1.0 + 1e-12), "step {k} joint {j}: v {}", v[j]);
                let dv = (v[j] - prev[j]).abs();
                prop_assert!(dv <= limits.acceleration_max[j] * DT * (1.0 + 1e-9) + 1e-12, "step {k} joint {j}: dv {dv}");
            }
            q += v * DT;
            for j in 0..N {
                prop_assert!(q[j] <= limits.position_max[j] + 1e-9 && q[j] >= limits.position_min[j] - 1e-9,
                    "step {k} joint {j}: q {} outside [{}, {}]", q[j], limits.position_min[j], limits.position_max[j]);
            }
            prev = *v;
        }
    }

    /// Invariant 3: once the input goes stale the arm decelerates monotonically and is at
    /// rest within v_max / (a·dt) + 1 commands.
    #[test]
    fn stale_input_brings_the_arm_to_rest((limits, start) in limits(),
                                          moving in held_steps(4),
                                          stale_for in 1usize..3000) {
        let mut steps = moving;
        let stale_from = steps.len();
        steps.extend((0..stale_for).map(|_| Step { velocity: [5.0, -5.0, 5.0], age: 0.2 }));
        let arm = run(limits, start, &steps);
        let mut prev = arm.sent[stale_from - 1];
        for (k, v) in arm.sent[stale_from..].iter().enumerate() {
            for j in 0..N {
                prop_assert!(v[j].abs() <= prev[j].abs() + 1e-12, "stale step {k} joint {j} sped up");
                let bound = (limits.velocity_max[j] / (limits.acceleration_max[j] * DT)).ceil() as usize + 1;
                if k >= bound {
                    prop_assert_eq!(v[j], 0.0, "stale step {} joint {} still moving", k, j);
                }
            }
            prev = *v;
        }
    }
}
