//! The step loop allocates nothing: a run twice as long makes exactly as
//! many heap allocations (all buffers are sized before the loop starts).
#![allow(unsafe_code)] // a counting global allocator needs `unsafe impl GlobalAlloc`
#![allow(clippy::unwrap_used)] // test helpers outside #[test] fns may unwrap too

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // Only allocations of the thread under test count (the test harness's
    // own threads allocate at any time). Const-initialised: no allocation.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

fn tick() {
    if COUNTING.with(Cell::get) {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
    }
}

// SAFETY: forwards every call to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        tick();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        tick();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn count(settle_s: f64) -> usize {
    let text = include_str!("../../../assets/presets/triple-flip.json");
    let mut cfg = aerobat_sim::RunConfig::from_json(text).unwrap();
    cfg.flight.settle_s = settle_s;
    let r = cfg.resolve().unwrap();
    let ctrl = r.controller.build(&r.vehicle).unwrap();
    let before = ALLOCS.load(Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    let run = aerobat_sim::simulate_with(&r, ctrl).unwrap();
    COUNTING.with(|c| c.set(false));
    let after = ALLOCS.load(Ordering::Relaxed);
    assert_eq!(run.exit, aerobat_sim::ExitStatus::Completed);
    after - before
}

#[test]
fn step_loop_does_not_allocate() {
    let _ = count(0.5); // warm any lazily initialised statics
    let short = count(0.5);
    let long = count(10.0);
    assert_eq!(
        short, long,
        "allocations grew with the number of steps: {short} vs {long}"
    );
}
