//! One 10-s closed-loop run of the shipped spacecraft's 7-joint arm on its free-flying base
//! (examples/spacecraft7-orbit.toml: fuzzy PID per joint, dt = 0.01 s, RK4 with one plant step
//! per period, 1001 samples; target ≤ 5 ms), and for scale the 6-joint arm on the ground.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use spacearm_scenario::{Case, Resources, Scenario};

fn case(example: &str, urdf: &str) -> Case {
    let path = format!("{}/../../examples/{example}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).unwrap();
    let scenario: Scenario = toml::from_str(&text).unwrap();
    let res = Resources {
        urdf: Some((urdf.to_string(), "model.urdf".into())),
        ..Resources::default()
    };
    scenario.build(example, &res).unwrap()
}

fn spatial_loop(c: &mut Criterion) {
    let orbit = case(
        "spacecraft7-orbit.toml",
        include_str!("../../spatial/models/spacecraft7.urdf"),
    );
    c.bench_function("closed_loop_10s/spacecraft7-orbit-fuzzy", |b| {
        b.iter(|| black_box(orbit.run().unwrap().final_state[0]));
    });
    let ground = case(
        "industrial6-ground.toml",
        include_str!("../../spatial/models/industrial6.urdf"),
    );
    c.bench_function("closed_loop_10s/industrial6-ground-pid-gravity", |b| {
        b.iter(|| black_box(ground.run().unwrap().final_state[0]));
    });
}

criterion_group!(benches, spatial_loop);
criterion_main!(benches);
