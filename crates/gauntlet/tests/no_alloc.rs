//! The control step — glove polling, filter, normalisation, mapping, six fuzzy evaluations,
//! supervisor, command — allocates nothing once warm (DESIGN.md: the loop never allocates).
#![allow(unsafe_code)] // one GlobalAlloc impl that forwards to the system allocator

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use gauntlet::config::Loaded;
use gauntlet::scenarios::glove_fuzzy_ur3e::assemble;
use gauntlet_core::NullTap;
use gauntlet_mapping::Fuzzy;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards every call to `System` unchanged; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn control_step_allocates_nothing() {
    let loaded = Loaded::embedded().expect("embedded");
    let controller = Fuzzy::from_fll(&loaded.fll.0, &loaded.fll.1).expect("loads");
    let mut a = assemble(&loaded, controller, 3).expect("assembles");
    let mut in_control = 0;
    for k in 0..6000 {
        let t = k as f64 * a.dt;
        a.world_step(t); // the simulated world may allocate; it is not the control loop
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        a.control_step(t, &mut NullTap).expect("arm accepts");
        let after = ALLOCATIONS.load(Ordering::Relaxed);
        if k >= 500 {
            in_control += after - before;
        }
        a.physics_step(t, &mut NullTap);
    }
    assert_eq!(
        in_control, 0,
        "the control step allocated {in_control} times in 5500 steps"
    );
}
