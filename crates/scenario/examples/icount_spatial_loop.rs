//! Twenty 10-s closed-loop runs of the shipped spacecraft's 7-joint arm in orbit
//! (examples/spacecraft7-orbit.toml: fuzzy PID, dt = 0.01 s, RK4), printing the fastest run's
//! wall time, for a loaded machine where criterion's medians are inflated. The runs' instruction
//! count: `valgrind --tool=callgrind target/release/examples/icount_spatial_loop [RUNS]`, the
//! total with RUNS = 20 (the default) minus the total with RUNS = 0 (loading and the IK), over 20.

use std::time::Instant;

use spacearm_scenario::{Resources, Scenario};

fn main() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/spacecraft7-orbit.toml"
    );
    let text = std::fs::read_to_string(path).expect("the example scenario");
    let scenario: Scenario = toml::from_str(&text).expect("parses");
    let res = Resources {
        urdf: Some((
            include_str!("../../spatial/models/spacecraft7.urdf").to_string(),
            "spacecraft7.urdf".into(),
        )),
        ..Resources::default()
    };
    let case = scenario.build("spacecraft7-orbit", &res).expect("builds");
    let runs: usize = std::env::args()
        .nth(1)
        .map_or(20, |n| n.parse().expect("RUNS: a count"));
    let mut checksum = 0.0;
    let mut best = f64::INFINITY;
    for _ in 0..runs {
        let start = Instant::now();
        checksum += case.run().expect("runs").final_state[0];
        best = best.min(start.elapsed().as_secs_f64());
    }
    println!(
        "fastest of {runs} runs: {:.3} ms (checksum {checksum})",
        best * 1e3
    );
}
