//! Evaluate one engine many times (for `perf record`): `profile FILE [exact]`.
use gauntlet_fuzzy::Engine;
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let text = std::fs::read_to_string(&a[1]).expect("file");
    let mut e = Engine::from_fll(&text, "p").expect("loads");
    if a.get(2).is_some_and(|s| s == "exact") {
        e.set_exact().expect("exact");
    }
    let ni = e.inputs.len();
    let mut y = vec![0.0; e.outputs.len()];
    let mut s = 0.0;
    for k in 0..200_000u32 {
        let x: Vec<f64> = (0..ni).map(|i| ((k as f64 * 0.618 + i as f64 * 0.37) % 2.0) - 1.0).collect();
        e.process(&x, &mut y).expect("arity");
        s += y[0];
    }
    println!("{s}");
}
