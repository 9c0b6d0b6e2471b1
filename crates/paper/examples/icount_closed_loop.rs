//! Twenty 10-s closed-loop runs of the paper's fuzzy PID on the free base, for instruction
//! counting when timers are too noisy (a shared machine):
//! `valgrind --tool=callgrind target/release/examples/icount_closed_loop [CASE]` and divide the total by 20
//! (CASE: any of the paper's case names, default fig13-fuzzy-space).

use spacearm_paper as paper;
use spacearm_scenario::Resources;

fn main() {
    let name = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "fig13-fuzzy-space".into());
    let scenario = paper::cases()
        .into_iter()
        .find(|s| s.name.as_deref() == Some(name.as_str()))
        .expect("one of the paper's case names");
    let case = scenario
        .build(&name, &Resources::default())
        .expect("builds");
    let mut checksum = 0.0;
    for _ in 0..20 {
        checksum += case.run().expect("runs").final_state[0];
    }
    println!("{checksum}");
}
