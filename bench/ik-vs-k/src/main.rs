//! Same targets, same start, same tolerances, same iteration budget: solve time per target and
//! success rate of Gauntlet's DLS IK and of `k::JacobianIkSolver`, and their ratio.

use std::time::Instant;

use gauntlet_kinematics::{Chain, DlsIk, pose_error, split};
use k::InverseKinematicsSolver;
use nalgebra::{Isometry3, SVector};

const URDF: &str = include_str!("../../../assets/robots/ur3e_gripper.urdf");
const TOL_M: f64 = 1e-5;
const TOL_RAD: f64 = 1e-4;
const ITERATIONS: usize = 100;
const HOME: [f64; 6] = [0.0, -1.57, 1.4, -1.4, -1.57, 0.0];

/// xorshift: the same targets on every run.
fn uniform(state: &mut u64) -> f64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

fn to_k(p: &Isometry3<f64>) -> k::Isometry3<f64> {
    let t = p.translation.vector;
    let q = p.rotation.coords;
    k::Isometry3::from_parts(
        k::Translation3::new(t.x, t.y, t.z),
        k::UnitQuaternion::from_quaternion(k::nalgebra::Quaternion::new(q.w, q.x, q.y, q.z)),
    )
}

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1000);
    let ours = Chain::from_urdf(URDF, "base_link", "tcp").expect("chain");
    let robot = urdf_rs_parse();
    let kchain = k::Chain::<f64>::from(&robot);
    let end = kchain.find("tcp_offset").expect("tcp joint");
    let arm = k::SerialChain::from_end(end);
    assert_eq!(arm.dof(), 6);

    // Targets: FK of random configurations within ±π on every joint (the elbow's range is ±π).
    let mut s = 0x9E37_79B9_7F4A_7C15u64;
    let targets: Vec<Isometry3<f64>> = (0..n)
        .map(|_| {
            let q: [f64; 6] = std::array::from_fn(|_| (uniform(&mut s) * 2.0 - 1.0) * 3.1);
            ours.forward(&q)
        })
        .collect();
    // The two kinematic models agree.
    arm.set_joint_positions(&HOME).expect("home");
    let kh = arm.end_transform();
    let oh = ours.forward(&HOME);
    let gap = (kh.translation.vector
        - k::Vector3::new(oh.translation.x, oh.translation.y, oh.translation.z))
    .norm();
    assert!(gap < 1e-9, "k and Gauntlet disagree on FK by {gap} m");

    let home = SVector::<f64, 6>::from(HOME);
    let ik = DlsIk {
        max_iterations: ITERATIONS,
        tolerance_m: TOL_M,
        tolerance_rad: TOL_RAD,
        ..DlsIk::default()
    };
    let verify = |q: &[f64], t: &Isometry3<f64>| {
        let (p, r) = split(&pose_error(&ours.forward(q), t));
        p.norm() <= TOL_M * 1.01 && r.norm() <= TOL_RAD * 1.01
    };
    let started = Instant::now();
    let mut ours_ok = 0;
    for t in &targets {
        let sol = ik.solve(&ours, t, &home);
        if sol.converged && verify(sol.q.as_slice(), t) {
            ours_ok += 1;
        }
    }
    let ours_s = started.elapsed().as_secs_f64();

    let solver = k::JacobianIkSolver::new(TOL_M, TOL_RAD, 0.5, ITERATIONS);
    let ktargets: Vec<_> = targets.iter().map(to_k).collect();
    let started = Instant::now();
    let mut k_ok = 0;
    for (t, kt) in targets.iter().zip(&ktargets) {
        arm.set_joint_positions_clamped(&HOME);
        if solver.solve(&arm, kt).is_ok() && verify(&arm.joint_positions(), t) {
            k_ok += 1;
        }
    }
    let k_s = started.elapsed().as_secs_f64();

    let per = |s: f64| s / n as f64 * 1e6;
    println!(
        "{n} UR3e targets (FK of random q in ±3.1 rad), start {HOME:?}, tolerance {TOL_M} m / {TOL_RAD} rad, {ITERATIONS} iterations"
    );
    println!("{:<34} {:>14} {:>10}", "solver", "time/target", "success");
    println!(
        "{:<34} {:>11.1} µs {:>9.1}%",
        "gauntlet DlsIk (adaptive damping)",
        per(ours_s),
        100.0 * ours_ok as f64 / n as f64
    );
    println!(
        "{:<34} {:>11.1} µs {:>9.1}%",
        "k 0.32 JacobianIkSolver",
        per(k_s),
        100.0 * k_ok as f64 / n as f64
    );
    println!(
        "ratio k / gauntlet: {:.1}× the time per target",
        k_s / ours_s
    );
}

fn urdf_rs_parse() -> urdf_rs_k::Robot {
    urdf_rs_k::read_from_string(URDF).expect("urdf")
}
