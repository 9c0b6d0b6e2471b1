//! Test support for the workspace's "allocates nothing" tests.
//!
//! A test binary installs [`CountingAllocator`] as its global allocator and wraps the code under
//! test in [`allocations_during`]. Each thread counts its own allocations while it is watched:
//! the test harness allocates on its own threads meanwhile, and two tests measuring at the same
//! time on their own threads never see each other's allocations.
#![warn(missing_docs)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The system allocator, counting every allocation and reallocation made by a watched thread.
pub struct CountingAllocator;

thread_local! {
    static WATCHED: Cell<bool> = const { Cell::new(false) };
    /// This thread's allocations (and reallocations) while watched.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
    /// Bytes asked for by those allocations (a reallocation counts its new size).
    static BYTES: Cell<usize> = const { Cell::new(0) };
}

fn count(bytes: usize) {
    // `try_with`: the allocator runs while thread-locals are torn down, too.
    if WATCHED.try_with(Cell::get).unwrap_or(false) {
        let _ = ALLOCATIONS.try_with(|a| a.set(a.get() + 1));
        let _ = BYTES.try_with(|b| b.set(b.get().saturating_add(bytes)));
    }
}

// SAFETY: every call is forwarded unchanged to the system allocator; counting touches only
// const-initialised thread-locals without destructors, which do not allocate.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count(layout.size());
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count(layout.size());
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count(new_size);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// The number of allocations (and reallocations) `f` makes on the calling thread; zero unless
/// the binary's global allocator is a [`CountingAllocator`].
pub fn allocations_during(f: impl FnOnce()) -> usize {
    watched(f).0
}

/// The bytes `f` asks the allocator for on the calling thread (every allocation's size and
/// every reallocation's new size, freed or not); zero unless the binary's global allocator is
/// a [`CountingAllocator`].
pub fn bytes_allocated_during(f: impl FnOnce()) -> usize {
    watched(f).1
}

/// Allocations and bytes while `f` runs on this thread.
fn watched(f: impl FnOnce()) -> (usize, usize) {
    let before = (ALLOCATIONS.with(Cell::get), BYTES.with(Cell::get));
    WATCHED.with(|w| w.set(true));
    f();
    WATCHED.with(|w| w.set(false));
    (
        ALLOCATIONS.with(Cell::get) - before.0,
        BYTES.with(Cell::get) - before.1,
    )
}
