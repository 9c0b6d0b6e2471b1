//! The closed loop's step does not touch the heap: a run allocates what its record and state
//! need once, so a run twice as long makes exactly as many allocations — on the planar paper
//! case and on a spatial tree from URDF (plant, controller with its RNEA gravity model, record).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use spacearm_sim::scenario::{Resources, Scenario};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // Only the measured thread counts: the test harness allocates on its own threads.
    static WATCHED: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if WATCHED.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    WATCHED.with(|w| w.set(true));
    f();
    WATCHED.with(|w| w.set(false));
    ALLOCATIONS.load(Ordering::SeqCst) - before
}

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
