//! Test support for the workspace's "allocates nothing" tests.
//!
//! A test binary installs [`CountingAllocator`] as its global allocator and wraps the code under
//! test in [`allocations_during`]. Only watched threads count: the test harness allocates on
//! its own threads meanwhile, and each test measures on its own thread. The counters are shared,
//! though: two tests watching at the same time each see the other's allocations, so a test that
//! must see zero is exact only while no other watched region allocates (a zero-allocation test
//! beside another zero-allocation test is safe).
#![warn(missing_docs)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The system allocator, counting every allocation and reallocation made by a watched thread.
pub struct CountingAllocator;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
/// Bytes asked for by those allocations (a reallocation counts its new size).
static BYTES: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    static WATCHED: Cell<bool> = const { Cell::new(false) };
}

fn count(bytes: usize) {
    // `try_with`: the allocator runs while thread-locals are torn down, too.
    if WATCHED.try_with(Cell::get).unwrap_or(false) {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        BYTES.fetch_add(bytes, Ordering::Relaxed);
    }
}

// SAFETY: every call is forwarded unchanged to the system allocator; counting touches only an
// atomic and a const-initialised thread-local, neither of which allocates.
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
    let before = (
        ALLOCATIONS.load(Ordering::Relaxed),
        BYTES.load(Ordering::Relaxed),
    );
    WATCHED.with(|w| w.set(true));
    f();
    WATCHED.with(|w| w.set(false));
    (
        ALLOCATIONS.load(Ordering::Relaxed) - before.0,
        BYTES.load(Ordering::Relaxed) - before.1,
    )
}
