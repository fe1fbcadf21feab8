//! The simulation's hot path allocates nothing: one right-hand-side evaluation (f64 and dual
//! numbers) of every built-in scenario, counted by a global allocator.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use deburr::scenario::{self, BUILTIN};
use num_dual::Dual64;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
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
    // The counter sees allocations at all.
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    std::hint::black_box(vec![0u8; 16]);
    assert!(ALLOCATIONS.load(Ordering::SeqCst) > before);

    for (name, _) in BUILTIN {
        let sc = scenario::load(name).unwrap();
        let cl = &sc.closed_loop;
        let mut x = sc.x0;
        x[2] = 0.1;
        x[3] = -0.2;
        let xd: [Dual64; deburr::sim::STATES] = std::array::from_fn(|i| Dual64::new(x[i], 1.0));
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        for k in 0..100 {
            let t = 0.05 * k as f64;
            std::hint::black_box(cl.rhs(t, &x, 0).unwrap());
            std::hint::black_box(cl.rhs(t, &xd, 0).unwrap());
        }
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert_eq!(
            after - before,
            0,
            "{name}: {} allocations in 200 evaluations",
            after - before
        );
    }
}
