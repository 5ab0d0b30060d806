//! The counting global allocator of the allocation-free tests: the test binary counts every
//! allocation, per thread, and [`allocations`] tells how many a closure made on the calling
//! thread. Counting per thread lets these tests share the binary with tests that allocate
//! (the harness runs tests on several threads at once).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The system allocator, counting allocations per thread.
pub struct Counting;

std::thread_local! {
    // A `const` initialiser of a type without `Drop`: reading it never allocates and never
    // registers a destructor, so the allocator may touch it.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to `System`, only counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // `try_with`: a thread being torn down still allocates, uncounted.
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: the caller's contract, passed on.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract, passed on.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// How many allocations `f` makes on the calling thread.
pub fn allocations<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let count = || ALLOCATIONS.with(Cell::get);
    let before = count();
    let r = f();
    (count() - before, r)
}
