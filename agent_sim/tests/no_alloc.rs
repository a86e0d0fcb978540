//! The step allocates nothing once warm (issue 6: "no per-step allocation
//! in the hot loop"): a counting global allocator, counting only on the
//! thread under test, sees zero allocations over hundreds of steps.

use agent_sim::{presets, CheckedScenario, Stepper, SwarmState};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ON: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<u64> = const { Cell::new(0) };
}

// SAFETY: every call is forwarded unchanged to the system allocator; the
// counters are const-initialised thread-locals, touched without allocating.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if ON.with(Cell::get) {
            COUNT.with(|c| c.set(c.get() + 1));
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if ON.with(Cell::get) {
            COUNT.with(|c| c.set(c.get() + 1));
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Allocations made by `f` on this thread.
fn allocations(f: impl FnOnce()) -> u64 {
    COUNT.with(|c| c.set(0));
    ON.with(|o| o.set(true));
    f();
    ON.with(|o| o.set(false));
    COUNT.with(Cell::get)
}

fn steps_allocate(p: &CheckedScenario, warm: u64, counted: u64) -> u64 {
    let mut rng = agent_sim::repeat_rng(p.scenario().run.seed, 0);
    let mut state = SwarmState::new(p, &mut rng);
    let mut stepper = Stepper::new(p);
    for _ in 0..warm {
        stepper.step(p, &mut state, &mut rng, &mut ());
    }
    let before = state.task_changes;
    let n = allocations(|| {
        for _ in 0..counted {
            stepper.step(p, &mut state, &mut rng, &mut ());
        }
    });
    assert!(state.task_changes > before, "the counted steps did something");
    n
}

#[test]
fn a_warm_step_allocates_nothing() {
    // The counter works: a Vec allocates.
    assert!(allocations(|| drop(std::hint::black_box(vec![1u8; 16]))) >= 1);
    for (name, robots) in
        [("baseline", 50), ("kidnap-1000", 50), ("baseline", 1000), ("chain-3", 100), ("chain-4", 160)]
    {
        let p = presets::get(name).unwrap().scenario.density_preserving(robots).check().unwrap();
        // The kidnap preset's event (step 1000) falls inside the counted steps.
        let n = steps_allocate(&p, 900, 300);
        assert_eq!(n, 0, "{name} with {robots} robots: {n} allocations in 300 warm steps");
    }
}
