//! Our answers against the answers of independent implementations (GNU Octave's
//! fuzzy-logic-toolkit with MATLAB's discrete centroid, and fuzzylite), stored as data in
//! `tests/data/reference/` (provenance in its README).

use std::path::{Path, PathBuf};

use spacearm_fuzzy::{Engine, EngineOptions, Resolution, parse_fis};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/reference")
        .join(name)
}

fn preset() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/fuzzy_pid.fis")
}

/// Largest |ours − theirs| over every row of `csv` (inputs, then expected outputs).
fn worst_difference(fis: &Path, csv: &str, resolution: Resolution) -> (f64, usize) {
    let system = parse_fis(&std::fs::read_to_string(fis).unwrap()).unwrap();
    let engine = Engine::new(
        &system,
        EngineOptions {
            resolution,
            ..EngineOptions::default()
        },
    )
    .unwrap();
    let n_in = system.inputs.len();
    let text = std::fs::read_to_string(data(csv)).unwrap();
    let (mut worst, mut rows) = (0.0f64, 0);
    for line in text.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|s| s.parse().unwrap()).collect();
        let (x, want) = v.split_at(n_in);
        let (y, ev) = engine.evaluate_once(x).unwrap();
        assert!(ev.no_rule_fired.is_empty(), "{csv}: {x:?}");
        for (a, b) in y.iter().zip(want) {
            worst = worst.max((a - b).abs());
        }
        rows += 1;
    }
    (worst, rows)
}

#[test]
fn the_papers_system_matches_octave_sampled_as_evalfis_and_fuzzylite_at_cell_midpoints() {
    for (csv, resolution) in [
        ("paper-octave-matlab101.csv", Resolution::Matlab(101)),
        ("paper-fuzzylite-midpoint100.csv", Resolution::Midpoint(100)),
    ] {
        let (d, rows) = worst_difference(&preset(), csv, resolution);
        assert_eq!(rows, 569);
        assert!(d < 1e-13, "{csv}: {d:e}");
    }
}

#[test]
fn smooth_membership_functions_prod_probor_sum_weights_negation_and_or_rules_match_octave() {
    for (fis, csv) in [
        ("mixed.fis", "mixed-octave-matlab101.csv"),
        ("mixed_probor.fis", "mixed-probor-octave-matlab101.csv"),
    ] {
        let (d, rows) = worst_difference(&data(fis), csv, Resolution::Matlab(101));
        assert_eq!(rows, 500);
        assert!(d < 1e-13, "{fis}: {d:e}");
    }
}

#[test]
fn sugeno_systems_match_octave() {
    for (fis, csv) in [
        ("sugeno.fis", "sugeno-wtaver-octave.csv"),
        ("sugeno_wtsum.fis", "sugeno-wtsum-octave.csv"),
    ] {
        let (d, rows) = worst_difference(&data(fis), csv, Resolution::Exact);
        assert_eq!(rows, 500);
        assert!(d < 1e-13, "{fis}: {d:e}");
    }
}
