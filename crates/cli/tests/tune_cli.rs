//! `spacearm tune` end to end: a tuning problem whose answer physics gives, the files it
//! writes, and bad input.

use crate::common;

use common::spacearm;
use serde_json::Value;

/// A PD without gravity compensation or integral action: its steady error is about G(q)/kp.
const PD: &str = "[plant]\nbase = \"fixed\"\ng = G\n[controller]\nkind = \"pid\"\nki = 0.0\n";

fn write(dir: &std::path::Path, name: &str, g: f64) -> String {
    let path = dir.join(name);
    std::fs::write(&path, PD.replace("G", &format!("{g:?}"))).unwrap();
    path.to_str().unwrap().to_string()
}

fn json(path: &std::path::Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn tuning_kp_of_a_pd_against_gravity_runs_to_the_bound_and_follows_g_over_kp() {
    let dir = tempfile::tempdir().unwrap();
    let (earth, moon) = (
        write(dir.path(), "earth.toml", 9.8),
        write(dir.path(), "moon.toml", 1.62),
    );
    let out = dir.path().join("tuned");
    let (code, _, err) = spacearm(&[
        "tune",
        &earth,
        &moon,
        "--param",
        "controller.kp=100..800",
        "--cost",
        "final",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let t = json(&out.join("tune.json"));
    let kp = t["best"]["values"]["controller.kp"].as_f64().unwrap();
    assert_eq!(t["params"][0]["scenario_value"].as_f64(), Some(250.0));
    // The error falls as kp rises: the best kp is the upper bound.
    assert!((kp - 800.0).abs() < 1.0, "kp {kp}");
    let fin = |point: &str, run: usize| {
        t[point]["runs"][run]["metrics"]["final_joint_error"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .fold(0.0, f64::max)
    };
    // The cost is the worse environment (the Earth), and G/kp predicts the gain: 250/800.
    for point in ["start", "best"] {
        assert_eq!(
            t[point]["cost"].as_f64(),
            Some(fin(point, 0).max(fin(point, 1)))
        );
        assert!(fin(point, 0) > 4.0 * fin(point, 1), "g ratio 6: {point}");
    }
    let ratio = fin("best", 0) / fin("start", 0);
    assert!(
        (ratio - 250.0 / kp).abs() < 0.25 * 250.0 / kp,
        "ratio {ratio}"
    );
    // The history never gets worse, and the tuned scenario reproduces the reported run.
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let costs: Vec<f64> = history
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap().parse().unwrap())
        .collect();
    assert!(costs.len() > 2 && costs.windows(2).all(|w| w[1] <= w[0]));
    assert!(out.join("convergence.png").is_file() && out.join("convergence.svg").is_file());
    let rerun = dir.path().join("rerun");
    let best = out.join("best/earth.toml");
    let (code, _, err) = spacearm(&[
        "simulate",
        best.to_str().unwrap(),
        "--no-plots",
        "--out",
        rerun.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let s = json(&rerun.join("summary.json"));
    assert_eq!(
        s["cases"][0]["metrics"]["final_joint_error"],
        t["best"]["runs"][0]["metrics"]["final_joint_error"]
    );
}

#[test]
fn bad_tuning_requests_name_the_argument_and_leave_earlier_results_alone() {
    let dir = tempfile::tempdir().unwrap();
    let earth = write(dir.path(), "earth.toml", 9.8);
    let out = dir.path().join("tuned");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join(".spacearm-output"), "spacearm tune\n").unwrap();
    std::fs::write(out.join("keep.txt"), "earlier").unwrap();
    for (args, expect) in [
        (vec!["--param", "controller.kp"], "KEY=LO..HI"),
        (vec!["--param", "controller.kp=5..1"], "LO < HI"),
        (vec!["--param", "controller.kp=0..nan"], "finite"),
        (vec!["--param", "controller.fuzzy.k2=0..10"], "fuzzy"),
        (vec!["--param", "ik.mode=0..1"], "ik.mode"),
        (vec!["--param", "plant.nonsense=0..1"], "nonsense"),
        (
            vec![
                "--param",
                "controller.kp=1..9",
                "--param",
                "controller.kp=1..9",
            ],
            "twice",
        ),
        (
            vec!["--param", "controller.kp=1..9", "--iterations", "0"],
            "--iterations",
        ),
        (
            vec!["--param", "controller.kp=1..9", "--effort", "-1"],
            "--effort",
        ),
        // Bounded work: u64::MAX evaluations ran for ever.
        (
            vec![
                "--param",
                "controller.kp=1..9",
                "--method",
                "cma-es",
                "--evaluations",
                "18446744073709551615",
            ],
            "--evaluations 18446744073709551615: expected 1 to 100000",
        ),
        (
            vec!["--param", "controller.kp=1..9", "--evaluations", "0"],
            "--evaluations",
        ),
        (
            vec!["--param", "controller.kp=1..9", "--set", "plant.nonsense=1"],
            "--set plant.nonsense",
        ),
        (
            vec!["--param", "controller.kp=1..9", "--set", "plant.g"],
            "--set plant.g: expected KEY=VALUE",
        ),
        (
            vec!["--param", "controller.kp=1..9", "--set", "name=\"a/b\""],
            "--set name",
        ),
    ] {
        let mut all = vec!["tune", earth.as_str(), "--out", out.to_str().unwrap()];
        all.extend(args.iter().copied());
        let (code, _, err) = spacearm(&all);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(expect), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: one line: {err}");
    }
    assert_eq!(
        std::fs::read_to_string(out.join("keep.txt")).unwrap(),
        "earlier"
    );
    let (code, _, err) = spacearm(&["tune", "missing.toml", "--param", "controller.kp=1..9"]);
    assert_eq!(code, 2);
    assert!(err.contains("missing.toml"), "{err}");
}

#[test]
fn the_best_point_is_never_worse_than_the_start_and_history_starts_there() {
    // A bound of 1e300 made the sine change of variables round the start (kp = 250) onto 1:
    // the reported "best" was worse than the start.
    let dir = tempfile::tempdir().unwrap();
    let earth = write(dir.path(), "earth.toml", 9.8);
    let out = dir.path().join("tuned");
    let (code, _, err) = spacearm(&[
        "tune",
        &earth,
        "--param",
        "controller.kp=1..1e300",
        "--iterations",
        "5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let summary = json(&out.join("tune.json"));
    let (start, best) = (
        summary["start"]["cost"].as_f64().unwrap(),
        summary["best"]["cost"].as_f64().unwrap(),
    );
    assert!(best <= start, "best {best} worse than the start {start}");
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let row0: Vec<f64> = history
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(
        row0,
        vec![0.0, 0.0, start, 250.0],
        "row 0 is the start point"
    );
    // The summary line counts the points whose runs failed.
    assert!(err.contains("of them with a failed run"), "{err}");
    let failed = summary["evaluations_with_a_failed_run"].as_u64().unwrap();
    assert!(err.contains(&format!("{failed} of them")), "{err}");
}

#[test]
fn two_scenarios_of_one_name_are_refused_since_their_tuned_files_would_collide() {
    let dir = tempfile::tempdir().unwrap();
    let earth = write(dir.path(), "earth.toml", 9.8);
    let sub = dir.path().join("sub");
    std::fs::create_dir(&sub).unwrap();
    let twin = write(&sub, "earth.toml", 1.62);
    let (code, _, err) = spacearm(&["tune", &earth, &twin, "--param", "controller.kp=1..9"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("both named \"earth\""), "{err}");
}

#[test]
fn a_name_given_by_set_is_the_one_checked_for_collisions() {
    // Both files renamed "same" by --set would write one best/same.toml and lose the other.
    let dir = tempfile::tempdir().unwrap();
    let earth = write(dir.path(), "earth.toml", 9.8);
    let moon = write(dir.path(), "moon.toml", 1.62);
    let out = dir.path().join("tuned");
    let (code, _, err) = spacearm(&[
        "tune",
        &earth,
        &moon,
        "--param",
        "controller.kp=1..9",
        "--set",
        "name=\"same\"",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("both named \"same\""), "{err}");
    assert!(!out.exists());
    // One file renamed: its tuned scenario is written under the new name, and says so.
    let (code, _, err) = spacearm(&[
        "tune",
        &earth,
        "--param",
        "controller.kp=100..800",
        "--iterations",
        "1",
        "--set",
        "name=\"renamed\"",
        "--out",
        out.to_str().unwrap(),
        "--no-plots",
    ]);
    assert_eq!(code, 0, "{err}");
    let best = std::fs::read_to_string(out.join("best/renamed.toml")).unwrap();
    assert!(best.contains("name = \"renamed\""), "{best}");
    assert!(!out.join("best/earth.toml").exists());
}

#[test]
fn set_changes_every_scenario_before_tuning() {
    // The Earth's PD with --set plant.g=1.62 is the Moon's: its steady error G(q)/kp falls
    // with g, by 9.8/1.62 = 6.05 at the same kp, and the tuned scenario keeps the new g.
    let dir = tempfile::tempdir().unwrap();
    let earth = write(dir.path(), "earth.toml", 9.8);
    let start_error = |set: &[&str], out: &str| {
        let out = dir.path().join(out);
        let mut args = vec![
            "tune",
            earth.as_str(),
            "--param",
            "controller.kp=100..800",
            "--cost",
            "final",
            "--iterations",
            "1",
            "--no-plots",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(set);
        let (code, _, err) = spacearm(&args);
        assert_eq!(code, 0, "{err}");
        let best = std::fs::read_to_string(out.join("best/earth.toml")).unwrap();
        (
            json(&out.join("tune.json"))["start"]["cost"]
                .as_f64()
                .unwrap(),
            best,
        )
    };
    let (on_earth, _) = start_error(&[], "earth");
    let (on_moon, best) = start_error(&["--set", "plant.g=1.62"], "moon");
    let ratio = on_earth / on_moon;
    assert!(
        (ratio - 9.8 / 1.62).abs() < 0.15 * 9.8 / 1.62,
        "ratio {ratio}"
    );
    assert!(best.contains("g = 1.62"), "{best}");
}

/// `tune --method cma-es` on the PD against gravity: tune.json, and its history.
fn cma_es(dir: &std::path::Path, seed: &str, out: &str) -> (Value, String) {
    let earth = write(dir, "earth.toml", 9.8);
    let out = dir.join(out);
    let (code, _, err) = spacearm(&[
        "tune",
        &earth,
        "--param",
        "controller.kp=100..800",
        "--cost",
        "final",
        "--method",
        "cma-es",
        "--seed",
        seed,
        "--evaluations",
        "30",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("points tried"), "{err}");
    (
        json(&out.join("tune.json")),
        std::fs::read_to_string(out.join("history.csv")).unwrap(),
    )
}

#[test]
fn cma_es_goes_to_the_stiffest_kp_and_its_seed_decides_the_search() {
    let dir = tempfile::tempdir().unwrap();
    let (t, history) = cma_es(dir.path(), "1", "a");
    assert_eq!(t["method"], "cma-es");
    // The steady error G/kp falls as kp rises: the search heads for the upper bound and ends
    // well above the start (250), costing less by about the ratio of the gains.
    let kp = t["best"]["values"]["controller.kp"].as_f64().unwrap();
    assert!(kp > 600.0 && kp <= 800.0, "kp {kp}");
    let (start, best) = (
        t["start"]["cost"].as_f64().unwrap(),
        t["best"]["cost"].as_f64().unwrap(),
    );
    assert!(
        (start / best - kp / 250.0).abs() < 0.25 * kp / 250.0,
        "{start} -> {best}"
    );
    // At most the evaluations asked for; one generation is λ = 4 + ⌊3 ln 1⌋ = 4 points after
    // the start; the restarts are recorded.
    let evaluations = t["evaluations"].as_u64().unwrap();
    assert!(evaluations <= 30, "{evaluations}");
    assert_eq!(
        (evaluations - 1) % 4,
        0,
        "{evaluations}: the start, then generations of 4"
    );
    assert!(t["restarts"].as_u64().is_some(), "{t}");
    assert_eq!(
        history.lines().count(),
        2 + t["iterations"].as_u64().unwrap() as usize
    );
    // The same seed repeats the search; another seed searches elsewhere.
    let (again, history_again) = cma_es(dir.path(), "1", "b");
    assert_eq!(history_again, history);
    assert_eq!(again["best"], t["best"]);
    let (_, other) = cma_es(dir.path(), "2", "c");
    assert_ne!(other, history);
}

#[test]
fn cma_es_progress_counts_generations_of_the_solvers_population() {
    // Two parameters: λ = 4 + ⌊3 ln 2⌋ = 6, so 30 evaluations are the start and 4 generations
    // (4 + 3·2 = 10 per generation would have said 2).
    let dir = tempfile::tempdir().unwrap();
    let earth = write(dir.path(), "earth.toml", 9.8);
    let out = dir.path().join("tuned");
    let (code, _, err) = spacearm(&[
        "tune",
        &earth,
        "--param",
        "controller.kp=100..800",
        "--param",
        "controller.kd=10..100",
        "--method",
        "cma-es",
        "--evaluations",
        "30",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    for k in 1..=4 {
        assert!(err.contains(&format!("tune [{k}/4]")), "{err}");
    }
    let t = json(&out.join("tune.json"));
    assert_eq!(t["evaluations"], 25, "{t}");
    assert_eq!(t["iterations"], 4);
}
