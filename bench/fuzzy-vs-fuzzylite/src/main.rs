//! Gauntlet and fuzzylite (C++) on the same engines and inputs, one process.

use std::ffi::{CString, c_char, c_void};
use std::time::Instant;

use gauntlet_fuzzy::Engine;

unsafe extern "C" {
    fn flp_load(fll: *const c_char, err: *mut c_char, errlen: usize) -> *mut c_void;
    fn flp_free(e: *mut c_void);
    fn flp_inputs(e: *mut c_void) -> usize;
    fn flp_outputs(e: *mut c_void) -> usize;
    fn flp_eval(e: *mut c_void, input: *const f64, rows: usize, out: *mut f64, repeats: usize) -> f64;
}

/// Rows of inputs across each input's range (and a little beyond), seeded.
fn rows(engine: &Engine, n: usize) -> Vec<f64> {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut out = Vec::with_capacity(n * engine.inputs.len());
    for _ in 0..n {
        for v in &engine.inputs {
            let span = v.range.1 - v.range.0;
            out.push(v.range.0 + span * (-0.05 + 1.1 * uniform()));
        }
    }
    out
}

fn main() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let engines = [
        ("seed 000 (2 in, 49 rules), centroid 1000", "assets/fuzzy/seed000_joint_velocity.fll", false),
        ("seed 000, Gauntlet's exact centroid", "assets/fuzzy/seed000_joint_velocity.fll", true),
        ("seed 003 (2 in, 25 rules), centroid 1000", "assets/fuzzy/seed003_e_de.fll", false),
        ("seed 003, Gauntlet's exact centroid", "assets/fuzzy/seed003_e_de.fll", true),
        ("bench_5in (5 in, 243 rules), centroid 1000", "assets/fuzzy/bench_5in.fll", false),
    ];
    println!("{:<46} {:>12} {:>14} {:>8} {:>12}", "engine", "Gauntlet", "fuzzylite 6", "ratio", "max |Δ|");
    for (name, file, exact) in engines {
        let text = std::fs::read_to_string(format!("{root}/{file}")).expect("engine file");
        let mut ours = Engine::from_fll(&text, file).expect("Gauntlet loads it");
        if exact {
            ours.set_exact().expect("exact centroid applies");
        }
        let n = 64;
        let x = rows(&ours, n);
        let (ni, no) = (ours.inputs.len(), ours.outputs.len());
        let c = CString::new(text).expect("no NUL");
        let mut err = vec![0 as c_char; 512];
        // SAFETY: the shim takes NUL-terminated text and a buffer of the stated length.
        let fl = unsafe { flp_load(c.as_ptr(), err.as_mut_ptr(), err.len()) };
        if fl.is_null() {
            let msg: String = err.iter().take_while(|c| **c != 0).map(|c| *c as u8 as char).collect();
            println!("{name}: fuzzylite refused it: {msg}");
            continue;
        }
        // SAFETY: `fl` is the live engine just loaded.
        assert_eq!(unsafe { (flp_inputs(fl), flp_outputs(fl)) }, (ni, no));
        let mut theirs = vec![0.0; n * no];
        // SAFETY: buffers hold `n` rows of inputs and outputs.
        let once = unsafe { flp_eval(fl, x.as_ptr(), n, theirs.as_mut_ptr(), 1) };
        let repeats = ((0.5 / once.max(1e-9)) as usize).clamp(1, 100_000);
        // SAFETY: as above.
        let t_fl = unsafe { flp_eval(fl, x.as_ptr(), n, theirs.as_mut_ptr(), repeats) } / (repeats * n) as f64;
        let mut y = vec![0.0; n * no];
        let start = Instant::now();
        let mut ours_reps = 0;
        while start.elapsed().as_secs_f64() < 0.5 || ours_reps < 3 {
            for (xr, yr) in x.chunks(ni).zip(y.chunks_mut(no)) {
                ours.process(xr, yr).expect("arity");
            }
            ours_reps += 1;
        }
        let t_ours = start.elapsed().as_secs_f64() / (ours_reps * n) as f64;
        let diff = y
            .iter()
            .zip(&theirs)
            .filter(|(a, b)| !(a.is_nan() && b.is_nan()))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        println!(
            "{name:<46} {:>9.3} µs {:>11.3} µs {:>7.1}× {diff:>12.2e}",
            t_ours * 1e6,
            t_fl * 1e6,
            t_fl / t_ours
        );
        // SAFETY: freed once, not used after.
        unsafe { flp_free(fl) };
    }
}
