//! `spacearm sweep` end to end: the grid, the table, physics the rows must show, failures.

use crate::common;

use common::spacearm;

const PID_NO_GRAVITY: &str = "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid\"\nki = 0.0\n";

/// The table as a CSV reader sees it: an error message may hold commas inside its quotes.
fn rows(path: &std::path::Path) -> Vec<Vec<String>> {
    csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_path(path)
        .unwrap()
        .records()
        .map(|r| r.unwrap().iter().map(String::from).collect())
        .collect()
}

/// Sweep the uncompensated PID over `args` (the --vary and other options) into `dir/sweep`:
/// exit code, stderr, the output folder.
fn sweep(dir: &std::path::Path, args: &[&str]) -> (i32, String, std::path::PathBuf) {
    let scenario = dir.join("pid.toml");
    std::fs::write(&scenario, PID_NO_GRAVITY).unwrap();
    let out = dir.join("sweep");
    let mut all = vec![
        "sweep",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    all.extend_from_slice(args);
    let (code, _, err) = spacearm(&all);
    (code, err, out)
}

#[test]
fn sweep_over_gravity_shows_the_uncompensated_load_growing_with_g() {
    let dir = tempfile::tempdir().unwrap();
    let (code, err, out) = sweep(
        dir.path(),
        &[
            "--vary",
            "plant.g=1.0,4.9,9.8",
            "--vary",
            "controller.kp=250,500",
        ],
    );
    assert_eq!(code, 0, "{err}");
    let table = rows(&out.join("sweep.csv"));
    assert_eq!(
        table[0][..3],
        ["plant.g", "controller.kp", "worst_rms_joint_error"]
    );
    assert_eq!(table.len(), 1 + 6, "one row per combination");
    let col = table[0]
        .iter()
        .position(|c| c == "worst_final_joint_error")
        .unwrap();
    let fin = |g: &str, kp: &str| -> f64 {
        table.iter().find(|r| r[0] == g && r[1] == kp).unwrap()[col]
            .parse()
            .unwrap()
    };
    // Without gravity compensation or integral action the steady error is about G(q)/kp: it
    // grows in proportion to g and halves when kp doubles.
    for kp in ["250", "500"] {
        let (e1, e49, e98) = (fin("1.0", kp), fin("4.9", kp), fin("9.8", kp));
        assert!(e1 < e49 && e49 < e98, "kp {kp}: {e1} {e49} {e98}");
        assert!(
            (e98 / e49 - 2.0).abs() < 0.4,
            "kp {kp}: ratio {}",
            e98 / e49
        );
    }
    assert!((fin("9.8", "250") / fin("9.8", "500") - 2.0).abs() < 0.4);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["runs"].as_array().unwrap().len(), 6);
    assert!(out.join("rms-joint-error.png").is_file() && out.join("rms-torque.svg").is_file());
}

#[test]
fn a_sweep_of_more_runs_than_bars_writes_its_table_without_bar_charts_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    // 61 completed runs: one more than MAX_CHART_RUNS.
    let kp: Vec<String> = (0..61).map(|i| format!("{}", 200 + i)).collect();
    let vary = format!("controller.kp={}", kp.join(","));
    let (code, err, out) = sweep(
        dir.path(),
        &["--vary", &vary, "--vary", "simulation.duration=2.0", "-q"],
    );
    assert_eq!(code, 0, "{err}");
    assert_eq!(rows(&out.join("sweep.csv")).len(), 1 + 61);
    assert!(
        err.contains("61 completed runs, more than 60 bars: no bar charts"),
        "{err}"
    );
    assert!(!out.join("rms-joint-error.png").exists());
    assert!(!out.join("rms-torque.svg").exists());
}

#[test]
fn a_run_that_fails_is_a_row_and_a_key_that_always_fails_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let (code, err, out) = sweep(
        dir.path(),
        &[
            "--vary",
            "controller.kp=-5000,250",
            "--vary",
            "controller.kd=0",
            "--no-plots",
        ],
    );
    assert_eq!(code, 0, "{err}");
    let table = rows(&out.join("sweep.csv"));
    let error = table[0].iter().position(|c| c == "error").unwrap();
    assert!(
        table[1].last().unwrap().contains("stopped at t"),
        "{:?}",
        table[1]
    );
    assert_eq!(table[1].len(), error + 1, "the message is one quoted field");
    assert_eq!(table[2].len(), error + 1);
    assert!(table[2][error].is_empty());

    let scenario = dir.path().join("pid.toml");
    for (vary, expect) in [
        ("controller.kp=high", "controller.kp"),
        ("plant.base.x=1", "plant.base"),
        ("plant.g", "KEY=V1"),
        ("nonsense=1", "nonsense"),
    ] {
        let (code, _, err) = spacearm(&[
            "sweep",
            scenario.to_str().unwrap(),
            "--vary",
            vary,
            "--out",
            dir.path().join("x").to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{vary}: {err}");
        assert!(err.contains(expect), "{vary}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
    assert!(!dir.path().join("x").exists());
}

#[test]
fn a_mistaken_grid_is_refused_before_any_run_and_names_the_vary_argument() {
    let dir = tempfile::tempdir().unwrap();
    // 2^64 combinations wrap to 0 in unchecked arithmetic.
    let many: Vec<String> = (0..64).map(|i| format!("k{i}=1,2")).collect();
    let mut args = Vec::new();
    for m in &many {
        args.extend(["--vary", m.as_str()]);
    }
    for (args, expect) in [
        (args, "combinations, at most 1000000"),
        (
            vec!["--vary", "plant.g=1,2", "--vary", "plant.g=3"],
            "given twice",
        ),
        (
            vec!["--vary", "plant.g=1,abc"],
            "--vary plant.g=abc: invalid type: string \"abc\"",
        ),
        (
            vec!["--vary", "plant.gravity=1,2"],
            "--vary plant.gravity=1: unknown field `gravity`",
        ),
        (vec!["--vary", "plant.g=1,-2"], "--vary plant.g=-2"),
        (
            vec!["--vary", "plant=1", "--vary", "plant.g=1"],
            "inside the other",
        ),
    ] {
        let (code, err, out) = sweep(dir.path(), &args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(expect), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(!out.exists(), "{args:?}: nothing written");
    }
}
