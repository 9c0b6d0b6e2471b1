//! Count what a piece of code allocates: install the counting allocator as the program's global
//! allocator, then measure closures. A workspace test asserts zero the same way, in its own
//! `tests/no_alloc.rs` binary.
//!
//! `cargo run -p spacearm-testkit --example count_allocations`

use spacearm_testkit::{CountingAllocator, allocations_during, bytes_allocated_during};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

fn main() {
    let mut buffer = vec![0.0f64; 1000];
    // Writing into a buffer made beforehand allocates nothing...
    let in_place = allocations_during(|| {
        for (i, x) in buffer.iter_mut().enumerate() {
            *x = (i as f64).sqrt();
        }
    });
    // ...collecting into a new vector allocates once, 8 kB.
    let mut copy = Vec::new();
    let collecting = allocations_during(|| copy = buffer.iter().map(|x| 2.0 * x).collect());
    let bytes = bytes_allocated_during(|| copy = buffer.clone());
    println!("in place: {in_place} allocations; collect: {collecting}; clone: {bytes} bytes");
    assert_eq!(in_place, 0);
    assert_eq!(bytes, 8 * buffer.len());
}
