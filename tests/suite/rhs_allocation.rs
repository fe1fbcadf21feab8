//! The simulation's hot path allocates nothing: one right-hand-side evaluation (f64 and dual
//! numbers) of every built-in scenario, counted by a global allocator.
//!
//! The counter is per thread: libtest's main thread does its own bookkeeping (and allocates)
//! while the test thread runs, and on a loaded machine that overlaps the measured loop. Only
//! the allocations of the thread that evaluates the right-hand side are counted.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use deburr::scenario::{self, BUILTIN};
use num_dual::Dual64;

struct Counting;

thread_local! {
    /// Allocations made by this thread (a const initialiser, so reading it never allocates).
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// This thread's allocation count so far.
fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // `try_with`: the slot may already be gone while a thread is being torn down.
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn rhs_does_not_allocate() {
    // The counter sees this thread's allocations ...
    let before = allocations();
    std::hint::black_box(vec![0u8; 16]);
    assert_eq!(allocations() - before, 1, "one Vec, one allocation");
    // ... and not another thread's, which is what a global count would also have summed.
    let before = allocations();
    let other = std::thread::spawn(|| {
        let start = allocations();
        for _ in 0..10 {
            std::hint::black_box(vec![0u8; 16]);
        }
        allocations() - start
    });
    let seen_there = other.join().unwrap();
    assert_eq!(seen_there, 10, "the other thread counts its own ten");
    let spawn_cost = allocations() - before;
    assert!(
        spawn_cost < 10,
        "spawning and joining cost {spawn_cost} here, not the other thread's ten as well"
    );

    for (name, _) in BUILTIN {
        let sc = scenario::load(name).unwrap();
        let cl = &sc.closed_loop();
        let mut x = sc.x0();
        x[2] = 0.1;
        x[3] = -0.2;
        let xd: [Dual64; deburr::sim::STATES] = std::array::from_fn(|i| Dual64::new(x[i], 1.0));
        let before = allocations();
        for k in 0..100 {
            let t = 0.05 * k as f64;
            std::hint::black_box(cl.rhs(t, &x, 0).unwrap());
            std::hint::black_box(cl.rhs(t, &xd, 0).unwrap());
        }
        let after = allocations();
        assert_eq!(
            after - before,
            0,
            "{name}: {} allocations in 200 evaluations",
            after - before
        );
    }
}
