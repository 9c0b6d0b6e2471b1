//! The closed loop's step does not touch the heap: a run allocates what its record and state
//! need once, so a run twice as long makes exactly as many allocations — on the planar paper
//! case and on a spatial tree from URDF (plant, controller with its RNEA gravity model, record).

use spacearm_sim::scenario::{Resources, Scenario};
use spacearm_testkit::{CountingAllocator, allocations_during};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// Allocations of one run of `text` lasting `duration` seconds (the case built beforehand).
fn run_allocations(text: &str, res: &Resources, duration: f64) -> usize {
    let mut scenario: Scenario = toml::from_str(text).unwrap();
    scenario.simulation.duration = duration;
    let case = scenario.build("alloc", res).unwrap();
    allocations_during(|| {
        case.run().unwrap();
    })
}

fn example(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/../../examples/{name}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

#[test]
fn a_longer_run_allocates_no_more() {
    let planar = Resources::default();
    let fuzzy_space = example("fuzzy-space.toml");
    let short = run_allocations(&fuzzy_space, &planar, 1.0);
    assert_eq!(
        run_allocations(&fuzzy_space, &planar, 2.0),
        short,
        "planar fuzzy PID"
    );
    for (file, urdf) in [
        (
            "spacecraft7-orbit.toml",
            include_str!("../../spatial/models/spacecraft7.urdf"),
        ),
        (
            "industrial6-ground.toml",
            include_str!("../../spatial/models/industrial6.urdf"),
        ),
        (
            "spacecraft7-release.toml",
            include_str!("../../spatial/models/spacecraft7.urdf"),
        ),
    ] {
        let res = Resources {
            urdf: Some((urdf.to_string(), "model.urdf".into())),
            ..Resources::default()
        };
        let text = example(file);
        // The release example releases at 5 s: both runs go past it.
        let short = run_allocations(&text, &res, 6.0);
        assert_eq!(run_allocations(&text, &res, 8.0), short, "{file}");
    }
}
