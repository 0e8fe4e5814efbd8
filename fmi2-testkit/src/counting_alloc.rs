//! [`Counting`]: the system allocator, counting `alloc`, `alloc_zeroed` and `realloc` calls
//! per thread, for tests that prove a path allocates nothing (the controller's real-time
//! sample, the master's communication step). A test binary installs it with
//!
//! ```ignore
//! #[global_allocator]
//! static ALLOCATOR: fmi2_testkit::counting_alloc::Counting = fmi2_testkit::counting_alloc::Counting;
//! ```
//!
//! and compares [`allocations`] before and after the path. Per thread, because the test
//! harness runs other tests on other threads. A cdylib loaded with `dlopen` has its own
//! allocator: only the test binary's own code is counted.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// See the [module documentation](self).
#[derive(Debug)]
pub struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

fn count() {
    // `try_with`: an allocation during the thread's teardown is not the test's.
    let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
}

/// Allocations made by this thread so far (0 unless [`Counting`] is the global allocator).
pub fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

// SAFETY: forwards every call to `System` unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: the caller's contract, passed on.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: the caller's contract, passed on.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: the caller's contract, passed on.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract, passed on.
        unsafe { System.dealloc(ptr, layout) }
    }
}
