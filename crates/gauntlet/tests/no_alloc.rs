//! The control step of every scenario allocates nothing once warm (docs/design.md: the loop never
//! allocates): seed 000's glove polling, filter, normalisation, mapping, six fuzzy evaluations,
//! guard, supervisor and command; seed 002's tracker polling, coupling, IK, guard — holds,
//! refusals and re-synchronisations included — limiter and watchdog for both arms.
#![allow(unsafe_code)] // one GlobalAlloc impl that forwards to the system allocator

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use gauntlet_core::NullTap;
use gauntlet_mapping::Fuzzy;
use gauntlet_runtime::Scenario;
use gauntlet_scenarios::config::Loaded;
use gauntlet_scenarios::dual_arm::{self, DUAL_SCENARIO, DualScenario};
use gauntlet_scenarios::glove_fuzzy_ur3e::assemble;

struct Counting;

thread_local! {
    // Per thread: the tests run in parallel. A const-initialised `Cell` needs no allocation
    // and no destructor, so the allocator may touch it.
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
fn control_step_allocates_nothing() {
    let loaded = Loaded::embedded().expect("embedded");
    let controller = Fuzzy::from_fll(&loaded.fll.0, &loaded.fll.1).expect("loads");
    let mut a = assemble(
        &loaded,
        controller,
        3,
        &Default::default(),
        &Default::default(),
    )
    .expect("assembles");
    let mut in_control = 0;
    for k in 0..6000 {
        let t = k as f64 * a.dt;
        a.world_step(t); // the simulated world may allocate; it is not the control loop
        let before = allocations();
        a.control_step(t, &mut NullTap).expect("arm accepts");
        let after = allocations();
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

#[test]
fn the_dual_arm_control_step_allocates_nothing_through_holds_and_resyncs() {
    // With grippers, and in `dual-hand` with the gloves paired to the trackers and both hands'
    // control (the hands' physics runs after the commands, outside the measured step).
    for text in [DUAL_SCENARIO, dual_arm::DUAL_HAND_SCENARIO] {
        let s = DualScenario::parse(text, "embedded").expect("parses");
        let mut a =
            dual_arm::assemble(&s, 7, &Default::default(), &Default::default()).expect("assembles");
        let dt = a.period_s();
        let mut in_control = 0;
        let mut k = 0u64;
        while !a.finished() && k < 20_000 {
            let t = gauntlet_core::clock::on_clock(k as f64 * dt);
            a.world(t, &mut NullTap);
            let before = allocations();
            a.control(t, &mut NullTap).expect("arms accept");
            in_control += allocations() - before;
            a.physics(t, &mut NullTap);
            k += 1;
        }
        assert!(
            a.finished(),
            "{}: the run did not finish in {k} steps",
            s.name
        );
        let c = a.servos[0].counts();
        // The run went through what could allocate: holds, re-syncs, the clutch, view changes.
        assert!(c.total_holds() >= 2 && c.automatic_resyncs >= 2 && c.manual_resyncs == 1);
        assert_eq!(
            in_control, 0,
            "{}: the control step allocated {in_control} times in {k} steps",
            s.name
        );
    }
}
