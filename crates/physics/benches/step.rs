//! Criterion benchmarks of one physics step at 1 kHz: the HIT/DLR hand alone (13 DOF, 17
//! links, held by PD), and the hand wrapped around seed 001's bottle (contacts on every finger).

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{Criterion, criterion_group, criterion_main};
use gauntlet_hands::{HandModel, Pd, Preshapes, kin};
use gauntlet_physics::{Scene, TrialSpec};
use std::hint::black_box;

fn hold(
    scene: &mut Scene,
    palm: &nalgebra::Isometry3<f64>,
    target: &[f64],
    torque: &mut [f64],
    grav: &mut [f64],
) {
    let model = scene.model().clone();
    kin::gravity_torques(&model, scene.angles(), &scene.gravity_in_palm(), grav);
    Pd { kp: 2.0, kd: 0.02 }.torques(
        &model,
        target,
        scene.angles(),
        scene.velocities(),
        grav,
        torque,
    );
    scene.step(palm, torque);
}

fn steps(c: &mut Criterion) {
    let model = HandModel::embedded("hit-dlr").expect("shipped hand");
    let shapes = Preshapes::embedded(&model, "hit-dlr").expect("shipped preshapes");
    let specs = TrialSpec::seed001(&model, &shapes).expect("seed 001 trials");
    let bottle = specs
        .iter()
        .find(|s| s.name == "cylindrical power")
        .expect("the bottle trial");
    let n = model.dofs();
    let (mut torque, mut grav) = (vec![0.0; n], vec![0.0; n]);

    let palm = bottle.grasp_pose;
    let mut idle = Scene::new(&model, &palm, &bottle.preshape.open, &[], 1e-3).expect("scene");
    c.bench_function("physics step: HIT/DLR hand alone", |b| {
        b.iter(|| {
            hold(
                &mut idle,
                &palm,
                &bottle.preshape.open,
                &mut torque,
                &mut grav,
            )
        })
    });

    let mut wrapped = Scene::new(
        &model,
        &palm,
        &bottle.preshape.open,
        std::slice::from_ref(&bottle.object),
        1e-3,
    )
    .expect("scene");
    for _ in 0..1500 {
        hold(
            &mut wrapped,
            &palm,
            &bottle.preshape.close,
            &mut torque,
            &mut grav,
        );
    }
    c.bench_function("physics step: hand wrapped around the bottle", |b| {
        b.iter(|| {
            hold(
                black_box(&mut wrapped),
                &palm,
                &bottle.preshape.close,
                &mut torque,
                &mut grav,
            )
        })
    });
}

criterion_group!(benches, steps);
criterion_main!(benches);
