//! Criterion benchmarks: one fuzzy evaluation of seed 000's controller (sampled at
//! fuzzylite's resolution 1000, and exact), and one full control step.

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{Criterion, criterion_group, criterion_main};
use gauntlet_core::{ArmDriver, GLOVE_CHANNELS, GloveSample, Hand, NullTap, Stage, Tap};
use gauntlet_fuzzy::Engine;
use gauntlet_mapping::Fuzzy;
use gauntlet_record::{Overflow, Recorder};
use gauntlet_scenarios::config::Loaded;
use gauntlet_scenarios::glove_fuzzy_ur3e::assemble;
use std::hint::black_box;

/// 64 input rows spread over [−1, 1]ⁿ (a low-discrepancy sequence), as a stream of glove
/// values would be. `tools/bench_fuzzy.py` feeds pyfuzzylite the same rows.
fn inputs(n: usize) -> Vec<Vec<f64>> {
    const STEP: [f64; 5] = [0.618_033_988_75, 1.7, 2.3, 2.9, 3.7];
    (0..64)
        .map(|k| {
            let a = k as f64 * STEP[0];
            (0..n)
                .map(|d| (a * if d == 0 { 1.0 } else { STEP[d] }).fract() * 2.0 - 1.0)
                .collect()
        })
        .collect()
}

fn engine(name: &str) -> Engine {
    let path = format!(
        "{}/../../assets/fuzzy/{name}.fll",
        env!("CARGO_MANIFEST_DIR")
    );
    Engine::from_fll(
        &std::fs::read_to_string(&path).expect("asset exists"),
        &path,
    )
    .expect("loads")
}

/// One evaluation per engine: sampled centroid at resolution 1000 (as fuzzylite), exact
/// centroid, and the compiled lookup table (65 points per input).
fn fuzzy(c: &mut Criterion) {
    for (name, exact, compile) in [
        ("seed000_joint_velocity", true, true),
        ("seed003_e_de", true, true),
        ("bench_5in", true, false),
    ] {
        let mut sampled = engine(name);
        let xs = inputs(sampled.inputs.len());
        let mut y = vec![0.0; sampled.outputs.len()];
        let mut g = c.benchmark_group(format!("fuzzy_eval_{name}"));
        let mut k = 0;
        g.bench_function("centroid_resolution_1000", |b| {
            b.iter(|| {
                k = (k + 1) % xs.len();
                sampled.process(black_box(&xs[k]), &mut y).expect("arity");
                black_box(y[0])
            })
        });
        if exact {
            let mut e = engine(name);
            e.set_exact().expect("piecewise linear");
            g.bench_function("centroid_exact", |b| {
                b.iter(|| {
                    k = (k + 1) % xs.len();
                    e.process(black_box(&xs[k]), &mut y).expect("arity");
                    black_box(y[0])
                })
            });
        }
        if compile {
            let table = engine(name)
                .compile(&vec![65; xs[0].len()])
                .expect("compiles");
            g.bench_function("compiled_65", |b| {
                b.iter(|| {
                    k = (k + 1) % xs.len();
                    table.process(black_box(&xs[k]), &mut y).expect("arity");
                    black_box(y[0])
                })
            });
        }
        g.finish();
    }
}

fn control_step(c: &mut Criterion) {
    let loaded = Loaded::embedded().expect("embedded scenario");
    let controller = Fuzzy::from_fll(&loaded.fll.0, &loaded.fll.1).expect("loads");
    let mut a = assemble(
        &loaded,
        controller,
        1,
        &Default::default(),
        &Default::default(),
    )
    .expect("assembles");
    let mut g = c.benchmark_group("control_step");
    // Worst case: a fresh sample from both gloves (filter, normalise, six fuzzy evaluations
    // at resolution 1000), then the command through the supervisor.
    let mut t = 0.0;
    let mut k = 0u64;
    // The next pair of glove samples: 90 Hz, fingers sweeping through their range.
    let mut samples = move || {
        t += 1.0 / 90.0;
        k += 1;
        let bend = 200.0 + (k % 600) as f64;
        (
            t,
            GloveSample::new(Hand::Left, t, [bend; GLOVE_CHANNELS]),
            GloveSample::new(Hand::Right, t, [1000.0 - bend; GLOVE_CHANNELS]),
        )
    };
    g.bench_function("both_gloves_new_sample", |b| {
        b.iter(|| {
            let (t, left, right) = samples();
            a.pipeline.on_sample(&left, &mut NullTap).expect("finite");
            a.pipeline.on_sample(&right, &mut NullTap).expect("finite");
            let cmd = a.pipeline.command(t, &mut NullTap);
            a.joints
                .arm_mut()
                .command(black_box(&cmd))
                .expect("sim arm accepts");
        })
    });
    // The same with every stage going to the MCAP recorder (the loop's side copies into the
    // ring; the writer thread encodes and writes). Records the writer cannot keep up with at
    // this rate, far above 500 Hz, are dropped rather than waited for, as in a real-time run.
    let path = std::env::temp_dir().join(format!("gauntlet-bench-{}.mcap", std::process::id()));
    let info = gauntlet_scenarios::glove_fuzzy_ur3e::recording_info(
        &loaded,
        gauntlet_scenarios::config::ControllerKind::Fuzzy,
        1,
    )
    .expect("info");
    let mut tap = Recorder::create(&path, info, Overflow::Drop).expect("recorder");
    g.bench_function("both_gloves_new_sample_recorded", |b| {
        b.iter(|| {
            let (t, left, right) = samples();
            a.pipeline.on_sample(&left, &mut tap).expect("finite");
            a.pipeline.on_sample(&right, &mut tap).expect("finite");
            let cmd = a.pipeline.command(t, &mut tap);
            a.joints
                .arm_mut()
                .command(black_box(&cmd))
                .expect("sim arm accepts");
            tap.record(
                Stage::Command(0),
                t,
                a.joints.arm().inner().last_command().as_slice(),
            );
            tap.publish();
        })
    });
    let stats = tap.finish(None).expect("finishes");
    eprintln!(
        "recorded {} messages ({} records dropped by the benchmark's overload)",
        stats.messages, stats.dropped
    );
    std::fs::remove_file(&path).ok();
    // The common case at 500 Hz with 90 Hz gloves: no new sample, the request is re-sent.
    let (t, _, _) = samples();
    g.bench_function("no_new_sample", |b| {
        b.iter(|| {
            let cmd = a.pipeline.command(t, &mut NullTap);
            a.joints
                .arm_mut()
                .command(black_box(&cmd))
                .expect("sim arm accepts");
        })
    });
    g.finish();
}

criterion_group!(benches, fuzzy, control_step);
criterion_main!(benches);
