//! The closed loop's step does not touch the heap: a run allocates what its record and state
//! need once, so a run twice as long makes exactly as many allocations — on the planar paper
//! case and on a spatial tree from URDF (plant, controller with its RNEA gravity model, record),
//! and for computed torque on both, fixed and free.

use spacearm_scenario::{Resources, Scenario};
use spacearm_testkit::{CountingAllocator, allocations_during, bytes_allocated_during};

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

/// One test: the counting allocator counts every thread's allocations, so two tests running
/// side by side would count each other's.
#[test]
fn a_longer_run_allocates_no_more() {
    existing_controllers();
    computed_torque();
    a_file_too_large_is_refused_without_reading_it();
}

/// A 1 GiB file (sparse: made in no time) of each kind is refused from its size, having
/// asked the allocator for a few hundred bytes (the message), not for the file; a pipe as
/// endless is read only to the bound.
fn a_file_too_large_is_refused_without_reading_it() {
    use spacearm_scenario::load::{ReadLimit, read_at_most, read_text};
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("huge.urdf");
    std::fs::File::create(&path)
        .unwrap()
        .set_len(1 << 30)
        .unwrap();
    for limit in [
        ReadLimit::TOML,
        ReadLimit::URDF,
        ReadLimit::FUZZY_SYSTEM,
        ReadLimit::TABLE,
    ] {
        let mut refused = false;
        let bytes = bytes_allocated_during(|| refused = read_text(&path, limit).is_err());
        assert!(
            refused && bytes < 64 << 10,
            "{} bytes for {}",
            bytes,
            limit.what
        );
    }
    let limit = ReadLimit::URDF;
    let bytes = bytes_allocated_during(|| {
        assert!(read_at_most(std::io::repeat(0), "<endless>", limit).is_err());
    });
    // A buffer doubling to hold the bound and one byte more: every size it took, in all
    // under five times the bound.
    assert!(
        bytes > limit.max_bytes && bytes < 5 * limit.max_bytes,
        "{bytes} bytes"
    );
}

fn existing_controllers() {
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

/// Computed torque (mass matrix, bias, the base's share solved on the stack) on the planar arm
/// on the ground and in orbit, on a URDF arm on the ground and on the free-flying spacecraft.
fn computed_torque() {
    let planar = Resources::default();
    for base in ["fixed", "free"] {
        let text =
            format!("[plant]\nbase = \"{base}\"\n[controller]\nkind = \"computed-torque\"\n");
        let short = run_allocations(&text, &planar, 1.0);
        assert_eq!(run_allocations(&text, &planar, 2.0), short, "planar {base}");
    }
    let industrial = Resources {
        urdf: Some((
            include_str!("../../spatial/models/industrial6.urdf").to_string(),
            "model.urdf".into(),
        )),
        ..Resources::default()
    };
    let text = example("industrial6-computed-torque.toml");
    let short = run_allocations(&text, &industrial, 2.0);
    assert_eq!(
        run_allocations(&text, &industrial, 4.0),
        short,
        "industrial6"
    );
    let spacecraft = Resources {
        urdf: Some((
            include_str!("../../spatial/models/spacecraft7.urdf").to_string(),
            "model.urdf".into(),
        )),
        ..Resources::default()
    };
    let orbit = example("spacecraft7-orbit.toml");
    let (i, j) = (
        orbit.find("[controller]").unwrap(),
        orbit.find("[simulation]").unwrap(),
    );
    let text = format!(
        "{}[controller]\nkind = \"computed-torque\"\n\n{}",
        &orbit[..i],
        &orbit[j..]
    );
    let short = run_allocations(&text, &spacecraft, 2.0);
    assert_eq!(
        run_allocations(&text, &spacecraft, 4.0),
        short,
        "spacecraft7 free"
    );
}
