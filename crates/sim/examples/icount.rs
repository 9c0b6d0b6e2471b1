//! Twenty 10-s closed-loop runs of the paper's fuzzy PID on the free base, for instruction
//! counting when timers are too noisy (a shared machine):
//! `valgrind --tool=callgrind target/release/examples/icount` and divide the total by 20.

use spacearm_sim::paper;
use spacearm_sim::scenario::Resources;

fn main() {
    let scenario = paper::cases()
        .into_iter()
        .find(|s| s.name.as_deref() == Some("fig13-fuzzy-space"))
        .expect("the paper's Fig. 13 case");
    let case = scenario
        .build("fig13-fuzzy-space", &Resources::default())
        .expect("builds");
    let mut checksum = 0.0;
    for _ in 0..20 {
        checksum += case.run().expect("runs").final_state[0];
    }
    println!("{checksum}");
}
