//! The checks of the `scenario` and `csv` fuzz targets (`fuzz/`), shared with the test that
//! replays their findings (`tests/fuzz_regressions.rs`): whatever the bytes, reading and
//! building end with a value or a typed error of bounded length, never a panic; a case that
//! builds runs to a finite record or a typed error; a resolved scenario reads back to itself.
#![allow(dead_code)]

use spacearm_sim::scenario::{Resources, Scenario};
use spacearm_sim::trajectory::Samples;

/// Runs longer than this many samples are built but not run: the fuzzer looks for panics and
/// runaway work, and a long legitimate run would only slow it down.
const MAX_RUN_SAMPLES: usize = 20_000;

/// An error message says what and where without echoing whole inputs.
fn short(message: &str) {
    assert!(message.len() < 2000, "a {}-byte message", message.len());
}

/// Any bytes as a scenario: TOML → Scenario → Case → Record.
pub fn scenario(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    // TOML's own errors may echo the input; the CLI shortens what it prints of them.
    let Ok(scenario) = toml::from_str::<Scenario>(&text) else {
        return;
    };
    // A CSV path gets two samples of a line, so a `csv` trajectory can be built too.
    let res = Resources {
        files: [(
            "controller.fuzzy.fis".to_string(),
            include_str!("../../../../presets/fuzzy_pid.fis").to_string(),
        )]
        .into(),
        samples: Samples::new(&[(0.0, 1.0, 0.5), (100.0, 1.2, 0.4)], "line.csv").ok(),
        // And a `joint-csv` trajectory two rows for a 2-joint arm.
        joint_waypoints: spacearm_sim::joint_trajectory::Waypoints::parse(
            "0, 0.1, 0.2
100, 0.3, 0.4
",
            "joints.csv",
        )
        .ok(),
        urdf: None,
    };
    let case = match scenario.build("fuzz", &res) {
        Ok(c) => c,
        Err(e) => return short(&e.to_string()),
    };
    // The resolved scenario is the same case written out: it reads back to itself.
    let written = toml::to_string(&case.resolved).expect("a resolved scenario serialises");
    let again: Scenario = toml::from_str(&written).expect("a resolved scenario reads back");
    let rebuilt = again
        .build("fuzz", &res)
        .expect("a resolved scenario builds");
    assert_eq!(rebuilt.resolved, case.resolved, "resolving is idempotent");
    if case.reference.t.len() > MAX_RUN_SAMPLES {
        return;
    }
    match case.run() {
        Ok(rec) => {
            let mut row = Vec::new();
            for k in 0..rec.len() {
                rec.row(k, &mut row);
                assert!(row.iter().all(|v| v.is_finite()), "sample {k}: {row:?}");
            }
        }
        Err(e) => short(&e.to_string()),
    }
}

/// Any bytes as a CSV trajectory: parsed samples are finite, increasing in time, and sampling
/// the path anywhere gives finite points.
pub fn csv(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let samples = match Samples::parse(&text, "fuzz.csv") {
        Ok(s) => s,
        Err(e) => return short(&e.to_string()),
    };
    let rows: Vec<(f64, f64, f64)> = samples.rows().collect();
    assert!(rows.len() >= 2);
    assert!(rows.windows(2).all(|w| w[1].0 > w[0].0), "times increase");
    let path = spacearm_sim::trajectory::Trajectory::Samples(samples);
    let (t0, t1) = (rows[0].0, rows[rows.len() - 1].0);
    for i in 0..=64 {
        let t = t0 + (t1 - t0) * (i as f64 / 64.0);
        let p = path.sample(t);
        assert!(p.p.x.is_finite() && p.p.y.is_finite(), "at t = {t}: {p:?}");
        assert!(p.v.x.is_finite() && p.v.y.is_finite(), "at t = {t}: {p:?}");
    }
}
