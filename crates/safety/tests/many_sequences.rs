//! docs/design.md's supervisor and guard invariants over very many random command sequences: a
//! short run in the default tests, and the long one — 10⁶ sequences of each kind — with
//! `cargo test --release -p gauntlet-safety --test integration many_sequences -- --ignored --nocapture`
//! (`GAUNTLET_PROPERTY_CASES=N` changes the count). Plain random generation (no shrinking), so
//! a million sequences take minutes, not hours; a failure prints the seed that reproduces it.
//!
//! - Supervisor (invariants 1 and 3): random limits, start and command sequences — requests
//!   held for random times, NaN, ±∞, 1e300, stale and NaN input ages — on a 6-joint arm;
//!   nothing sent is non-finite or breaks a position, velocity or acceleration limit, and once
//!   the input is stale the arm slows monotonically and is at rest within v_max / (a·dt) + 1.
//! - Guard (invariants 2 and 4): random obstacles, configurations, steps and braking offsets
//!   on the UR3e; a passed step never has the step or its braking point in contact (checked by
//!   an independent collision checker of the same scene).

use gauntlet_core::{ArmDriver, DriverError, JointState, JointVelocityCommand};
use gauntlet_safety::guard::{ConfigurationGuard, GuardConfig, Verdict, Workspace};
use gauntlet_safety::{ArmLimits, Supervisor};
use nalgebra::{SVector, Vector6};
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};

const N: usize = 6;
const DT: f64 = 0.002;

use crate::common::{HOME, world};

fn cases(default: u64) -> u64 {
    std::env::var("GAUNTLET_PROPERTY_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// An arm that follows its commands exactly and checks each against the limits as it comes.
struct CheckingArm {
    state: JointState<N>,
    limits: ArmLimits<N>,
    previous: SVector<f64, N>,
    /// The first command at which the input was stale, and the velocities from then on.
    stale_from: Option<usize>,
    sent: usize,
    violation: Option<String>,
    stale_prev: SVector<f64, N>,
    stale: bool,
}

impl ArmDriver<N> for CheckingArm {
    fn state(&self) -> JointState<N> {
        self.state
    }
    fn command(&mut self, c: &JointVelocityCommand<N>) -> Result<(), DriverError> {
        let v = c.velocity;
        let l = &self.limits;
        let k = self.sent;
        for j in 0..N {
            let bad = if !v[j].is_finite() {
                Some(format!("joint {j} velocity {}", v[j]))
            } else if v[j].abs() > l.velocity_max[j] * (1.0 + 1e-12) {
                Some(format!("joint {j} speed {} > {}", v[j], l.velocity_max[j]))
            } else if (v[j] - self.previous[j]).abs()
                > l.acceleration_max[j] * DT * (1.0 + 1e-9) + 1e-12
            {
                Some(format!("joint {j} dv {}", v[j] - self.previous[j]))
            } else {
                let q = self.state.position[j] + v[j] * DT;
                (q > l.position_max[j] + 1e-9 || q < l.position_min[j] - 1e-9)
                    .then(|| format!("joint {j} position {q}"))
            };
            if self.stale {
                let from = self.stale_from.unwrap_or(k);
                if v[j].abs() > self.stale_prev[j].abs() + 1e-12 {
                    self.violation
                        .get_or_insert(format!("command {k}: stale, joint {j} sped up"));
                }
                let bound = (l.velocity_max[j] / (l.acceleration_max[j] * DT)).ceil() as usize + 1;
                if k - from >= bound && v[j] != 0.0 {
                    self.violation.get_or_insert(format!(
                        "command {k}: stale {} commands, joint {j} moving",
                        k - from
                    ));
                }
            }
            if let Some(b) = bad {
                self.violation.get_or_insert(format!("command {k}: {b}"));
            }
        }
        self.state.position += v * DT;
        self.state.velocity = v;
        self.state.t = c.t;
        self.previous = v;
        self.stale_prev = v;
        self.sent += 1;
        Ok(())
    }
}

impl CheckingArm {
    fn new(limits: ArmLimits<N>, start: SVector<f64, N>) -> Self {
        Self {
            state: JointState::at_rest(0.0, start),
            limits,
            previous: SVector::zeros(),
            stale_from: None,
            sent: 0,
            violation: None,
            stale_prev: SVector::zeros(),
            stale: false,
        }
    }
}

fn value(r: &mut SmallRng) -> f64 {
    match r.random_range(0..10) {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => f64::NEG_INFINITY,
        3 => 1e300,
        4 => 0.0,
        _ => r.random_range(-20.0..20.0),
    }
}

/// One random sequence on random limits; `None` if every invariant held.
fn supervisor_sequence(seed: u64) -> Option<String> {
    let r = &mut SmallRng::seed_from_u64(seed);
    let mut lo = SVector::zeros();
    let mut hi = SVector::zeros();
    let mut vmax = SVector::zeros();
    let mut amax = SVector::zeros();
    let mut start = SVector::zeros();
    for j in 0..N {
        let half: f64 = r.random_range(0.05..3.0);
        lo[j] = -half;
        hi[j] = half;
        vmax[j] = r.random_range(0.1..4.0);
        amax[j] = r.random_range(0.5..40.0);
        start[j] = r.random_range(-half..half);
    }
    let limits = ArmLimits::new(lo, hi, vmax, amax).expect("valid by construction");
    let arm = CheckingArm::new(limits, start);
    let mut sup = Supervisor::new(arm, limits, DT, 0.05).expect("valid supervisor");
    let mut k = 0u64;
    // A few held requests, then (half the time) input that stays stale for good.
    let holds = r.random_range(1..8);
    let stale_tail = r.random_bool(0.5);
    for h in 0..=holds {
        let last = h == holds;
        if last && !stale_tail {
            break;
        }
        let velocity = SVector::<f64, N>::from_fn(|_, _| value(r));
        let (age, n) = if last {
            (0.2, 3000)
        } else {
            let age = match r.random_range(0..10) {
                0 => f64::NAN,
                1 => r.random_range(0.05..1.0),
                _ => r.random_range(0.0..0.05),
            };
            (age, r.random_range(1..250))
        };
        if last {
            let inner = sup.inner_mut().inner_mut();
            inner.stale = true;
            inner.stale_from = Some(inner.sent);
        }
        for _ in 0..n {
            let t = k as f64 * DT;
            sup.command(&JointVelocityCommand {
                t,
                input_t: t - age,
                velocity,
            })
            .expect("the arm accepts");
            k += 1;
        }
    }
    sup.into_inner().into_inner().violation
}

/// `per_scene` random steps in each of `scenes` random scenes, from `seed`; the failures.
fn guard_sequences(seed: u64, scenes: u64, per_scene: u64) -> (u64, Vec<String>) {
    let r = &mut SmallRng::seed_from_u64(seed);
    let mut failures = Vec::new();
    let mut passed = 0;
    for scene in 0..scenes {
        let boxes: Vec<([f64; 3], [f64; 3])> = (0..r.random_range(0..4))
            .map(|_| {
                let c: [f64; 3] = std::array::from_fn(|_| r.random_range(-0.5..0.5));
                let s: [f64; 3] = std::array::from_fn(|_| r.random_range(0.02..0.3));
                ([c[0], c[1], c[2].abs()], s)
            })
            .collect();
        let home = SVector::<f64, 6>::from(HOME);
        let mut g = ConfigurationGuard::new(
            world(&boxes),
            vec![Workspace {
                min: [-1.0; 3],
                max: [1.0; 3],
            }],
            vec![home],
            GuardConfig::default(),
        );
        let mut check = world(&boxes);
        // A command sequence: the arm walks from home by random steps (each with a random
        // braking offset), moving on when the guard passes a step; now and then it is put at
        // a random configuration, valid or not.
        let mut now = home;
        for case in 0..per_scene {
            if r.random_ratio(1, 50) {
                now = home + SVector::<f64, 6>::from_fn(|_, _| r.random_range(-2.0..2.0));
            }
            let step = SVector::<f64, 6>::from_fn(|_, _| r.random_range(-0.15..0.15));
            let stop = SVector::<f64, 6>::from_fn(|_, _| r.random_range(-0.1..0.1));
            let new = now + step;
            if g.assess(0, &now, &new, &Vector6::zeros(), &stop) == Verdict::Valid {
                passed += 1;
                g.commit(0, new);
                now = new;
                for (what, q) in [("step", new), ("braking point", new + stop)] {
                    if let Some(c) = check.check(&[q.as_slice()]) {
                        failures.push(format!(
                            "seed {seed}, scene {scene}, case {case}: passed a {what} in contact ({})",
                            check.describe(&c)
                        ));
                    }
                }
            }
        }
    }
    (passed, failures)
}

fn supervisor_property(n: u64) {
    let started = std::time::Instant::now();
    let failed: Vec<String> = (0..n)
        .filter_map(|seed| supervisor_sequence(seed).map(|v| format!("seed {seed}: {v}")))
        .take(5)
        .collect();
    println!(
        "supervisor: {n} random command sequences in {:.1} s, {} violations",
        started.elapsed().as_secs_f64(),
        failed.len()
    );
    assert!(failed.is_empty(), "{failed:#?}");
}

fn guard_property(n: u64) {
    let started = std::time::Instant::now();
    let per_scene = 1000.min(n);
    let (passed, failed) = guard_sequences(7, n.div_ceil(per_scene), per_scene);
    println!(
        "guard: {n} random steps in {} scenes in {:.1} s ({passed} passed by the guard), {} in contact",
        n.div_ceil(per_scene),
        started.elapsed().as_secs_f64(),
        failed.len()
    );
    assert!(failed.is_empty(), "{:#?}", &failed[..failed.len().min(5)]);
}

#[test]
fn supervisor_invariants_hold_over_random_sequences() {
    supervisor_property(cases(300));
}

#[test]
fn guard_invariants_hold_over_random_steps() {
    guard_property(cases(3000));
}

#[test]
#[ignore = "long: 10⁶ sequences; run with --release -- --ignored"]
fn supervisor_invariants_hold_over_a_million_sequences() {
    supervisor_property(cases(1_000_000));
}

#[test]
#[ignore = "long: 10⁶ steps; run with --release -- --ignored"]
fn guard_invariants_hold_over_a_million_steps() {
    guard_property(cases(1_000_000));
}

#[test]
fn the_checking_arm_catches_what_the_supervisor_must_prevent() {
    let l = ArmLimits::new(
        SVector::repeat(-1.0),
        SVector::repeat(1.0),
        SVector::repeat(1.0),
        SVector::repeat(10.0),
    )
    .expect("limits");
    let mut arm = CheckingArm::new(l, SVector::zeros());
    // Straight to the driver, no supervisor: a jump in speed is caught.
    let c = JointVelocityCommand {
        t: 0.0,
        input_t: 0.0,
        velocity: SVector::repeat(0.5),
    };
    arm.command(&c).expect("accepts");
    assert!(arm.violation.expect("caught").contains("dv"));
}
