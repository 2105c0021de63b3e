//! Measures of a configuration (manipulability, condition number) and damped least-squares
//! inverse kinematics with adaptive damping. Fixed-size types throughout: nothing allocates.

use nalgebra::{Isometry3, SMatrix, SVector, Vector3, Vector6};

use crate::Chain;

/// The Jacobian's singular values, largest first (min(6, N) of them), from the eigenvalues of
/// the fixed-size 6×6 J Jᵀ. Allocates nothing.
pub fn singular_values<const N: usize>(j: &SMatrix<f64, 6, N>) -> ([f64; 6], usize) {
    let jjt = j * j.transpose();
    let mut ev = jjt.symmetric_eigenvalues();
    let mut out = [0.0; 6];
    for (o, e) in out.iter_mut().zip(ev.iter_mut()) {
        *o = e.max(0.0).sqrt();
    }
    out.sort_by(|a, b| b.total_cmp(a));
    (out, N.min(6))
}

/// Yoshikawa's manipulability, the product of the singular values (√det(J Jᵀ) for six or more
/// joints): 0 at a singularity.
pub fn manipulability<const N: usize>(j: &SMatrix<f64, 6, N>) -> f64 {
    let (sv, n) = singular_values(j);
    sv[..n].iter().product()
}

/// Condition number σ_max / σ_min of the Jacobian (∞ at a singularity), the measure MoveIt
/// Servo thresholds.
pub fn condition_number<const N: usize>(j: &SMatrix<f64, 6, N>) -> f64 {
    let (sv, n) = singular_values(j);
    let lo = sv[n.max(1) - 1];
    if lo <= 1e-300 {
        f64::INFINITY
    } else {
        sv[0] / lo
    }
}

/// The pose error from `current` to `target`: translation (m) and rotation (axis · angle, rad),
/// both in the base frame.
pub fn pose_error(current: &Isometry3<f64>, target: &Isometry3<f64>) -> Vector6<f64> {
    let dp = target.translation.vector - current.translation.vector;
    let dr = (target.rotation * current.rotation.inverse()).scaled_axis();
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

/// Damped least-squares IK settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DlsIk {
    /// Largest damping λ, used at a singularity.
    pub lambda_max: f64,
    /// Manipulability below which damping starts (w₀ of Nakamura and Hanafusa). The default,
    /// 1e-4, is about the 7th percentile of the UR3e's manipulability over random
    /// configurations.
    pub manipulability_threshold: f64,
    /// Iterations of [`DlsIk::solve`].
    pub max_iterations: usize,
    /// Position tolerance, m.
    pub tolerance_m: f64,
    /// Orientation tolerance, rad.
    pub tolerance_rad: f64,
    /// Largest joint change of one iteration, rad (keeps far targets stable).
    pub max_step_rad: f64,
    /// Iterations without a 1 % smaller error after which a solve gives up (stuck against a
    /// joint limit or in a local minimum).
    pub stall_iterations: usize,
    /// Pose error (m, or rad) below which the damping fades in proportion to it. Damping keeps
    /// steps bounded near a singularity but, at full strength, also stops the solver short of a
    /// target that lies near one (it crawls at 1e-4 m); scaled by the error, as in Sugihara's
    /// Levenberg–Marquardt damping, it vanishes as the solve converges, so convergence stays
    /// quadratic there too. 0 turns the fading off (full damping at any error).
    pub damping_fade_m: f64,
    /// Iterations of each restart of [`DlsIk::solve_multi`] after the first start (at most
    /// `max_iterations`): from a far start a solve that converges does so in about 20
    /// iterations, one that fails keeps creeping for 50 or more.
    pub restart_iterations: usize,
}

impl Default for DlsIk {
    fn default() -> Self {
        Self {
            lambda_max: 0.05,
            manipulability_threshold: 1e-4,
            max_iterations: 100,
            tolerance_m: 1e-5,
            tolerance_rad: 1e-4,
            // Measured on 2000 random UR3e targets (multi-start, the all-zero start): 0.3 rad
            // took 40 µs a solve, 0.8 rad 23 µs, at 100 % success either way.
            max_step_rad: 0.8,
            stall_iterations: 10,
            // Measured on the same targets from teleop starts (true q + N(0, 0.2 rad)): fading
            // the damping below 0.1–0.3 m made first attempts converge 98.7 % of the time
            // (97.7 % without damping, 93 % at full damping) and halved the mean solve time.
            damping_fade_m: 0.3,
            restart_iterations: 40,
        }
    }
}

/// What one solve found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution<const N: usize> {
    /// Joint values (within the chain's limits).
    pub q: SVector<f64, N>,
    /// Within both tolerances.
    pub converged: bool,
    /// Remaining position error, m.
    pub residual_m: f64,
    /// Remaining orientation error, rad.
    pub residual_rad: f64,
    /// Iterations used.
    pub iterations: usize,
}

impl DlsIk {
    /// One damped least-squares step from `q` toward `target`: Δq = Jᵀ(J Jᵀ + λ² I)⁻¹ e, with
    /// λ² = λ_max² (1 − w/w₀)² when the manipulability w = √det(J Jᵀ) is below w₀ and 0
    /// otherwise (Nakamura and Hanafusa's adaptive damping; w comes from the Cholesky factor,
    /// so no decomposition beyond the one that solves). Returns Δq and the error `e` it was
    /// computed from.
    pub fn delta<const N: usize>(
        &self,
        chain: &Chain,
        q: &SVector<f64, N>,
        target: &Isometry3<f64>,
    ) -> (SVector<f64, N>, Vector6<f64>) {
        let (pose, j) = chain.jacobian(q);
        let e = pose_error(&pose, target);
        let jjt = j * j.transpose();
        let eye = SMatrix::<f64, 6, 6>::identity();
        let w0 = self.manipulability_threshold;
        let undamped = (jjt + eye * 1e-12).cholesky();
        // √det(J Jᵀ) is the product of the Cholesky factor's diagonal.
        let w = undamped
            .as_ref()
            .map_or(0.0, |c| c.l_dirty().diagonal().iter().product::<f64>());
        let factor = if w >= w0 {
            undamped
        } else {
            let r = 1.0 - w / w0;
            let fade = if self.damping_fade_m > 0.0 {
                (e.norm() / self.damping_fade_m).min(1.0)
            } else {
                1.0
            };
            (jjt + eye * (self.lambda_max * self.lambda_max * r * r * fade).max(1e-12)).cholesky()
        };
        let dq = match factor {
            Some(c) => j.transpose() * c.solve(&e),
            None => SVector::zeros(),
        };
        (dq, e)
    }

    /// Solve for `target` from `q0`, respecting the chain's joint limits.
    pub fn solve<const N: usize>(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        q0: &SVector<f64, N>,
    ) -> IkSolution<N> {
        let limits = chain.limits();
        let clamp = |q: &mut SVector<f64, N>| {
            for (k, l) in limits.iter().enumerate().take(N) {
                q[k] = q[k].clamp(l.lower, l.upper);
            }
        };
        let mut q = *q0;
        clamp(&mut q);
        // Stop early when the error has not shrunk by 1 % in STALL_ITERATIONS iterations.
        let (mut best, mut best_at) = (f64::INFINITY, 0);
        for it in 0..self.max_iterations {
            let (mut dq, e) = self.delta(chain, &q, target);
            if self.within(&e) {
                return self.result(q, &e, true, it);
            }
            let size = e.norm();
            if size < best * 0.99 {
                (best, best_at) = (size, it);
            } else if it - best_at >= self.stall_iterations {
                return self.result(q, &e, false, it);
            }
            let biggest = dq.amax();
            if biggest > self.max_step_rad {
                dq *= self.max_step_rad / biggest;
            }
            q += dq;
            clamp(&mut q);
        }
        let e_final = pose_error(&chain.forward(q.as_slice()), target);
        self.result(q, &e_final, self.within(&e_final), self.max_iterations)
    }

    fn within(&self, e: &Vector6<f64>) -> bool {
        let (p, r) = split(e);
        p.norm() <= self.tolerance_m && r.norm() <= self.tolerance_rad
    }

    fn result<const N: usize>(
        &self,
        q: SVector<f64, N>,
        e: &Vector6<f64>,
        converged: bool,
        iterations: usize,
    ) -> IkSolution<N> {
        let (p, r) = split(e);
        IkSolution {
            q,
            converged,
            residual_m: p.norm(),
            residual_rad: r.norm(),
            iterations,
        }
    }

    /// One streaming step for teleoperation: the DLS step toward `target`, with the joint
    /// velocities that blow up near a singularity limited as seed 002 does — the whole step is
    /// scaled so that no joint exceeds `max_dq[k]` — and the joint limits respected. The pose
    /// this reaches may differ from the target; the caller (the supervisor) decides what that
    /// error means. Returns the new joint values and the remaining pose error.
    pub fn track<const N: usize>(
        &self,
        chain: &Chain,
        q: &SVector<f64, N>,
        target: &Isometry3<f64>,
        max_dq: &SVector<f64, N>,
    ) -> (SVector<f64, N>, Vector6<f64>) {
        let (mut dq, _) = self.delta(chain, q, target);
        let mut scale = 1.0f64;
        for k in 0..N {
            if dq[k].abs() > max_dq[k] {
                scale = scale.min(max_dq[k] / dq[k].abs());
            }
        }
        if !scale.is_finite() {
            scale = 0.0;
        }
        dq *= scale;
        let mut next = q + dq;
        for (k, l) in chain.limits().iter().enumerate().take(N) {
            next[k] = next[k].clamp(l.lower, l.upper);
        }
        let e = pose_error(&chain.forward(next.as_slice()), target);
        (next, e)
    }
}

/// Starts a multi-start solve tries after the caller's: the joints' mid-range (0 for ±2π
/// joints), then elbow-up / elbow-down / shoulder-left / shoulder-right shapes of a 6-axis arm
/// (values past a chain's joints are ignored, missing ones are 0).
pub fn fallback_starts<const N: usize>(chain: &Chain) -> [SVector<f64, N>; 5] {
    let mid = SVector::<f64, N>::from_fn(|k, _| {
        let l = chain.limits()[k];
        if l.lower.is_finite() && l.upper.is_finite() {
            (l.lower + l.upper) / 2.0
        } else {
            0.0
        }
    });
    let shape = |s: [f64; 6]| SVector::<f64, N>::from_fn(|k, _| s.get(k).copied().unwrap_or(0.0));
    [
        mid,
        shape([0.0, -1.2, 1.6, -1.6, -1.6, 0.0]),
        shape([0.0, -2.0, -1.6, -1.0, 1.6, 0.0]),
        shape([1.6, -1.0, 1.0, 0.0, 1.0, 0.0]),
        shape([-1.6, -1.0, 1.0, 0.0, -1.0, 0.0]),
    ]
}

/// A deterministic random configuration within the chain's limits (each joint within ±π of
/// the middle of its range, so ±2π joints start near their canonical range), from `state`.
fn random_start<const N: usize>(chain: &Chain, state: &mut u64) -> SVector<f64, N> {
    SVector::<f64, N>::from_fn(|k, _| {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        let u = (*state >> 11) as f64 / (1u64 << 53) as f64;
        let l = chain.limits()[k];
        let (lo, hi) = if l.lower.is_finite() && l.upper.is_finite() {
            let mid = (l.lower + l.upper) / 2.0;
            (
                l.lower.max(mid - std::f64::consts::PI),
                l.upper.min(mid + std::f64::consts::PI),
            )
        } else {
            (-std::f64::consts::PI, std::f64::consts::PI)
        };
        lo + u * (hi - lo)
    })
}

impl DlsIk {
    /// Solve for `target` from each of `starts` in turn, then from [`fallback_starts`], then
    /// from up to `random` deterministic random configurations (seeded by `seed`), until one
    /// converges; otherwise the attempt that came closest. A local solver's misses — a start
    /// on the wrong side of a singularity, a joint limit in the way — are what the restarts
    /// are for; a start that converges costs nothing more.
    pub fn solve_multi<const N: usize>(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        starts: &[SVector<f64, N>],
        random: usize,
        seed: u64,
    ) -> IkSolution<N> {
        let fallback = fallback_starts::<N>(chain);
        let mut state = seed | 1;
        let mut best: Option<IkSolution<N>> = None;
        let randoms = std::iter::repeat_with(|| random_start::<N>(chain, &mut state)).take(random);
        let mut tried: [Option<SVector<f64, N>>; 8] = [None; 8];
        for (i, q0) in starts
            .iter()
            .chain(&fallback)
            .copied()
            .chain(randoms)
            .enumerate()
        {
            // A fallback that repeats a start already tried (the mid-range of symmetric limits
            // is the all-zero start) would only fail the same way again.
            if tried.iter().flatten().any(|t| *t == q0) {
                continue;
            }
            if let Some(slot) = tried.get_mut(i) {
                *slot = Some(q0);
            }
            let s = if i == 0 {
                self.solve(chain, target, &q0)
            } else {
                let restart = DlsIk {
                    max_iterations: self.max_iterations.min(self.restart_iterations),
                    ..*self
                };
                restart.solve(chain, target, &q0)
            };
            if s.converged {
                return s;
            }
            if best.is_none_or(|b| s.residual_m + s.residual_rad < b.residual_m + b.residual_rad) {
                best = Some(s);
            }
        }
        best.unwrap_or_else(|| self.solve(chain, target, &fallback[0]))
    }
}

/// Position and orientation parts of a pose error.
pub fn split(e: &Vector6<f64>) -> (Vector3<f64>, Vector3<f64>) {
    (
        Vector3::new(e[0], e[1], e[2]),
        Vector3::new(e[3], e[4], e[5]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const URDF: &str = include_str!("../../../assets/robots/ur3e_gripper.urdf");

    fn ur3e() -> Chain {
        Chain::from_urdf(URDF, "base_link", "tcp").expect("chain")
    }

    proptest! {
        #[test]
        fn the_jacobian_matches_finite_differences(q in proptest::array::uniform6(-3.0f64..3.0)) {
            let c = ur3e();
            let q = SVector::<f64, 6>::from(q);
            let (pose, j) = c.jacobian(&q);
            let h = 1e-6;
            for k in 0..6 {
                let mut qp = q;
                qp[k] += h;
                let e = pose_error(&pose, &c.forward(qp.as_slice())) / h;
                for i in 0..6 {
                    prop_assert!((e[i] - j[(i, k)]).abs() < 1e-5, "J[{i},{k}] {} vs {}", j[(i, k)], e[i]);
                }
            }
        }

        #[test]
        fn a_tracking_step_never_exceeds_its_joint_limit(
            q in proptest::array::uniform6(-3.0f64..3.0),
            dx in -0.5f64..0.5, dz in -0.5f64..0.5,
        ) {
            let c = ur3e();
            let q = SVector::<f64, 6>::from(q);
            let mut target = c.forward(q.as_slice());
            target.translation.vector += Vector3::new(dx, 0.0, dz);
            let max = SVector::<f64, 6>::repeat(0.01);
            let (next, e) = DlsIk::default().track(&c, &q, &target, &max);
            prop_assert!(e.iter().all(|v| v.is_finite()));
            for k in 0..6 {
                prop_assert!((next[k] - q[k]).abs() <= 0.01 + 1e-12);
            }
        }
    }

    #[test]
    #[ignore = "prints the distribution of manipulability over random configurations"]
    fn manipulability_distribution() {
        let c = ur3e();
        let mut st = 7u64;
        let mut v: Vec<f64> = (0..2000)
            .map(|_| {
                let q = SVector::<f64, 6>::from_fn(|_, _| {
                    st ^= st << 13;
                    st ^= st >> 7;
                    st ^= st << 17;
                    ((st >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * 3.1
                });
                manipulability(&c.jacobian(&q).1)
            })
            .collect();
        v.sort_by(f64::total_cmp);
        for p in [0.01, 0.05, 0.1, 0.25, 0.5, 0.75, 0.9] {
            eprintln!("p{p}: {:.3e}", v[(p * v.len() as f64) as usize]);
        }
        for q in [
            [0.0, -1.57, 1.4, -1.4, -1.57, 0.0],
            [0.0, -1.2, 1.6, -1.9, -1.57, 0.0],
            [0.0, -0.8, 1.2, -1.9, -1.57, 0.0],
        ] {
            let j = c.jacobian(&SVector::<f64, 6>::from(q)).1;
            eprintln!(
                "{q:?}: condition {:.1}, manipulability {:.2e}, tcp {:?}",
                condition_number(&j),
                manipulability(&j),
                c.forward(&q).translation.vector.as_slice()
            );
        }
    }

    /// A local solver: from a start 0.1 rad off every joint it finds nearly every
    /// well-conditioned target; the rare miss converges toward the elbow singularity and stops.
    #[test]
    fn ik_reaches_reachable_targets_from_nearby() {
        let c = ur3e();
        let mut st = 11u64;
        let mut uniform = move || {
            st ^= st << 13;
            st ^= st >> 7;
            st ^= st << 17;
            (st >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut tried, mut reached) = (0, 0);
        while tried < 500 {
            let q = SVector::<f64, 6>::from_fn(|_, _| (uniform() * 2.0 - 1.0) * 2.5);
            if condition_number(&c.jacobian(&q).1) >= 50.0 {
                continue;
            }
            tried += 1;
            let target = c.forward(q.as_slice());
            let s = DlsIk::default().solve(&c, &target, &q.map(|v| v + 0.1));
            if s.converged {
                let back = pose_error(&c.forward(s.q.as_slice()), &target);
                assert!(split(&back).0.norm() < 2e-5);
                reached += 1;
            }
        }
        eprintln!("reached {reached} of {tried}");
        assert!(reached >= 490, "reached {reached} of {tried}");
    }

    #[test]
    fn measures_see_the_wrist_singularity() {
        let c = ur3e();
        // Wrist 2 at 0 aligns the wrist 1 and wrist 3 axes: a wrist singularity of the UR arms.
        let singular = SVector::<f64, 6>::from([0.3, -1.2, 1.5, -1.0, 0.0, 0.4]);
        let regular = SVector::<f64, 6>::from([0.3, -1.2, 1.5, -1.0, 1.2, 0.4]);
        let (_, js) = c.jacobian(&singular);
        let (_, jr) = c.jacobian(&regular);
        assert!(condition_number(&js) > 1e6, "{}", condition_number(&js));
        assert!(manipulability(&js) < 1e-8);
        assert!(condition_number(&jr) < 30.0, "{}", condition_number(&jr));
        assert!(manipulability(&jr) > 1e-4);
    }

    #[test]
    fn mimic_joints_follow_their_leader() {
        let urdf = r#"<robot name="m">
          <link name="a"/><link name="b"/><link name="c"/>
          <joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
            <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
          <joint name="j2" type="revolute"><parent link="b"/><child link="c"/>
            <origin xyz="1 0 0"/><axis xyz="0 0 1"/>
            <limit lower="-3" upper="3" velocity="1" effort="1"/>
            <mimic joint="j1" multiplier="2" offset="0.1"/></joint>
        </robot>"#;
        let c = Chain::from_urdf(urdf, "a", "c").expect("chain");
        assert_eq!(c.dof(), 1);
        let q = SVector::<f64, 1>::new(0.3);
        let (tip, j) = c.jacobian(&q);
        // Tip: rotation 0.3 + (2·0.3 + 0.1) = 1.0 rad about z, at (cos 0.3, sin 0.3, 0).
        assert!((tip.rotation.angle() - 1.0).abs() < 1e-12);
        assert!(
            (tip.translation.vector - Vector3::new(0.3f64.cos(), 0.3f64.sin(), 0.0)).norm() < 1e-12
        );
        assert!((j[(5, 0)] - 3.0).abs() < 1e-12, "dθ/dq = 1 + 2");
        let bad = urdf.replace(r#"mimic joint="j1""#, r#"mimic joint="nope""#);
        assert!(Chain::from_urdf(&bad, "a", "c").is_err());
    }
}
