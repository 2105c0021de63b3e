//! Criterion benchmark of the Cartesian fingertip mapping: one step of a human hand (`human`: the
//! SAH's kinematics at human size with human finger ranges) → the HIT/DLR hand (four fingers, per-finger IK, warm-started) and
//! → the SDH (its thumb), over a recorded-like closing and opening of the fingers. Goal: ≤ 50 µs
//! per hand per step.

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{Criterion, criterion_group, criterion_main};
use gauntlet_hands::{FingertipRetarget, HandModel};
use std::hint::black_box;

/// Human postures: every flexion following a slow sine, 1 kHz.
fn postures(h: &HandModel, n: usize) -> Vec<Vec<f64>> {
    (0..n)
        .map(|k| {
            let s = 0.5 - 0.5 * (k as f64 * 2.0 * std::f64::consts::PI / n as f64).cos();
            h.dof_names
                .iter()
                .map(|name| {
                    if name.ends_with("proximal") || name.ends_with("medial") {
                        0.9 * s
                    } else {
                        0.1 * s
                    }
                })
                .collect()
        })
        .collect()
}

fn retarget(c: &mut Criterion) {
    let human = HandModel::embedded("human").expect("shipped");
    let q = postures(&human, 1000);
    for robot in ["hit-dlr", "sdh"] {
        let r = HandModel::embedded(robot).expect("shipped");
        let mut m =
            FingertipRetarget::new(&human, &r, &vec![0.0; r.dofs()], 10.0, 1e-3).expect("pairs");
        let mut k = 0;
        c.bench_function(&format!("fingertip retarget, human -> {robot}"), |b| {
            b.iter(|| {
                k = (k + 1) % q.len();
                black_box(m.step(black_box(&q[k])).expect("finite")[0])
            })
        });
    }
}

criterion_group!(benches, retarget);
criterion_main!(benches);
