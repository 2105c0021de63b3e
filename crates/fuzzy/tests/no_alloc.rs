//! `Engine::process` allocates nothing once warm: counted with a global allocator.
#![allow(unsafe_code)] // one GlobalAlloc impl that forwards to the system allocator

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use gauntlet_fuzzy::Engine;

struct Counting;

thread_local! {
    // Per thread: the test harness's own thread allocates while this one runs (a global
    // counter made the test fail on a loaded machine). A const-initialised `Cell` needs no
    // allocation and no destructor, so the allocator may touch it.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

fn count() {
    ALLOCATIONS.with(|c| c.set(c.get() + 1));
}

// SAFETY: forwards every call to `System` unchanged; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new: usize) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn process_allocates_nothing_once_warm() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for (file, exact, defuzzifier) in [
        ("assets/fuzzy/seed000_joint_velocity.fll", false, "Centroid"),
        ("assets/fuzzy/seed000_joint_velocity.fll", true, "Centroid"),
        ("assets/fuzzy/seed003_e_de.fll", false, "Centroid"),
        ("assets/fuzzy/seed003_e_de.fll", false, "Bisector"),
        ("assets/fuzzy/seed003_e_de.fll", false, "MeanOfMaximum"),
        ("crates/fuzzy/tests/fixtures/mixed.fll", false, "Centroid"),
        ("assets/fuzzy/bench_5in.fll", false, "Centroid"),
    ] {
        let text = std::fs::read_to_string(root.join(file))
            .expect("exists")
            .replace("Centroid 1000", &format!("{defuzzifier} 1000"));
        let mut e = Engine::from_fll(&text, file).expect("loads");
        if exact {
            e.set_exact().expect("piecewise linear");
        }
        let n = e.inputs.len();
        let mut y = vec![0.0; e.outputs.len()];
        let rows: Vec<Vec<f64>> = (0..200)
            .map(|k| {
                (0..n)
                    .map(|d| ((k * (d + 3)) as f64 * 0.37).sin() * 1.2)
                    .collect()
            })
            .collect();
        for x in &rows {
            e.process(x, &mut y).expect("arity"); // warm-up: scratch buffers reach their size
        }
        let before = allocations();
        for x in &rows {
            e.process(x, &mut y).expect("arity");
        }
        let after = allocations();
        assert_eq!(
            after - before,
            0,
            "{file} ({defuzzifier}, exact {exact}) allocated {} times in 200 evaluations",
            after - before
        );
    }
}
