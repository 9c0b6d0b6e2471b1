//! `spacearm reproduce` and `spacearm simulate` end to end: the summary.json and CSV schemas, the
//! report's figures, every example scenario, every bad scenario value, and output folders that
//! survive failed runs.

use crate::common;

use std::path::Path;

use common::spacearm;

use serde_json::Value;

fn examples() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

const CASES: [&str; 6] = [
    "fig09-pid-ground",
    "fig10-pid-space",
    "fig12-fuzzy-ground",
    "fig13-fuzzy-space",
    "fig14-fuzzy-ground-g4.9",
    "fig15-fuzzy-ground-g1.0",
];

fn check_csv(path: &Path, free: bool) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let mut expected = vec!["t".to_string()];
    for j in 1..=2 {
        for c in ["q{}_des", "q{}", "e{}", "tau{}", "kp{}", "ki{}", "kd{}"] {
            expected.push(c.replace("{}", &j.to_string()));
        }
    }
    expected.extend(["x_des", "y_des", "x", "y"].map(String::from));
    if free {
        expected.extend(["base_x", "base_y", "base_angle"].map(String::from));
    }
    assert_eq!(header, expected, "{}", path.display());
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 1001, "10 s at 0.01 s, both ends");
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), header.len());
        assert!((r[0] - k as f64 * 0.01).abs() < 1e-9);
        // e = q_d − q, exactly as recorded.
        assert!((r[3] - (r[1] - r[2])).abs() < 1e-12);
        assert!(r.iter().all(|v| v.is_finite()));
    }
}

/// The study beyond the paper in a `reproduce` folder: its tables (seven controllers × ground,
/// orbit, release), its figure, its report section with the answer, its numbers in summary.json.
fn check_study(out: &Path, summary: &Value, report: &str) {
    let study = out.join("study");
    let table = std::fs::read_to_string(study.join("table.csv")).unwrap();
    assert!(
        table.starts_with("controller,model-free,environment,"),
        "{table}"
    );
    let robustness = std::fs::read_to_string(study.join("robustness.csv")).unwrap();
    assert!(
        robustness.starts_with("controller,environment,nominal,"),
        "{robustness}"
    );
    for csv in [&table, &robustness] {
        assert_eq!(csv.lines().count(), 1 + 7 * 3, "{csv}");
        for env in ["ground", "orbit", "release"] {
            assert_eq!(csv.matches(&format!(",{env},")).count(), 7, "{env}: {csv}");
        }
    }
    for ext in ["png", "svg"] {
        assert!(
            study
                .join(format!("errors-through-release.{ext}"))
                .is_file(),
            "{ext}"
        );
    }
    let answer = summary["study"]["answer"].as_str().unwrap();
    let section = std::fs::read_to_string(study.join("study.md")).unwrap();
    for md in [report, section.as_str()] {
        assert!(md.contains("Which controller tracks in both worlds?"));
        assert!(
            md.contains("### Robustness") && md.contains(answer),
            "{answer}"
        );
    }
    assert!(report.contains("](study/errors-through-release.png)"));
    assert_eq!(summary["study"]["verdicts"].as_array().unwrap().len(), 7);
    assert_eq!(
        summary["study"]["runs"].as_array().unwrap().len(),
        7 * 3 * 6
    );
}

#[test]
fn reproduce_writes_the_summary_csvs_report_and_figures() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let (code, _, err) = spacearm(&["reproduce", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("reproduce ["), "a progress line: {err}");
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let cases = summary["cases"].as_array().unwrap();
    let names: Vec<&str> = cases.iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert_eq!(names, CASES);
    for c in cases {
        let free = c["base"] == "free";
        assert!(c["base"] == "fixed" || free);
        assert!(["pid", "pid-gravity", "fuzzy-pid"].contains(&c["controller"].as_str().unwrap()));
        assert!(c["g"].is_number() && c["elbow"].is_string() && c["ik"].is_string());
        assert!(c.get("gravity_model_g").is_some());
        let m = &c["metrics"];
        for key in [
            "rms_joint_error",
            "max_joint_error",
            "final_joint_error",
            "max_abs_torque",
            "rms_torque",
        ] {
            assert_eq!(m[key].as_array().unwrap().len(), 2, "{key}");
        }
        assert!(m["rms_task_error"].as_f64().unwrap() >= 0.0);
        let csv = out.join(c["csv"].as_str().unwrap());
        check_csv(&csv, free);
        let case_dir = csv.parent().unwrap();
        for fig in ["joints", "errors", "torques", "gains", "path"] {
            for ext in ["png", "svg"] {
                assert!(
                    case_dir.join(format!("{fig}.{ext}")).is_file(),
                    "{fig}.{ext} of {}",
                    c["name"]
                );
            }
        }
        assert_eq!(case_dir.join("base.png").is_file(), free);
        assert!(case_dir.join("scenario.toml").is_file());
    }
    let claims = summary["claims"].as_array().unwrap();
    let ids: Vec<&str> = claims.iter().map(|c| c["id"].as_str().unwrap()).collect();
    for id in ["C1", "C2", "C3", "C4", "C5"] {
        assert!(ids.contains(&id), "{id}");
    }
    for c in claims {
        assert!(c["holds"].is_boolean() && c["statement"].is_string());
        assert!(
            c["evidence"].as_str().unwrap().contains("hreshold"),
            "evidence states its threshold: {c}"
        );
    }
    assert!(summary["ablation"].as_array().unwrap().len() > 5);
    // Runs beyond the paper: same entry schema; the adaptive controller's CSV ends with g_hat.
    let beyond = summary["beyond"].as_array().unwrap();
    assert!(beyond.len() >= 3);
    for b in beyond {
        let csv = out.join(b["csv"].as_str().unwrap());
        let header = std::fs::read_to_string(&csv)
            .unwrap()
            .lines()
            .next()
            .unwrap()
            .to_string();
        let adaptive = b["controller"] == "pid-adaptive-gravity";
        assert_eq!(header.ends_with(",g_hat"), adaptive, "{header}");
        assert!(b["metrics"]["final_gravity_estimate"].is_number() == adaptive);
        assert!(b["release_at"].is_null() || b["release_at"].as_f64() == Some(10.0));
    }
    // The report links only figures that exist.
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    let mut links = 0;
    for part in report.split("](").skip(1) {
        let target = &part[..part.find(')').unwrap()];
        if target.ends_with(".png") {
            assert!(out.join(target).is_file(), "report links missing {target}");
            links += 1;
        }
    }
    assert!(links >= 30, "{links} figures linked");
    assert!(report.contains("C3") && report.contains("Ablation"));
    check_study(&out, &summary, &report);
    // Same inputs, same bytes out.
    let again = dir.path().join("again");
    assert_eq!(
        spacearm(&["reproduce", "--no-plots", "--out", again.to_str().unwrap()]).0,
        0
    );
    let a = std::fs::read(out.join("fig13-fuzzy-space/fig13-fuzzy-space.csv")).unwrap();
    let b = std::fs::read(again.join("fig13-fuzzy-space/fig13-fuzzy-space.csv")).unwrap();
    assert_eq!(a, b);
}

#[test]
fn every_example_scenario_runs_and_its_resolved_scenario_reproduces_it() {
    let dir = tempfile::tempdir().unwrap();
    let mut ran = 0;
    for entry in std::fs::read_dir(examples()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml")
            || path.file_name().unwrap() == "arm-model.toml"
        {
            continue;
        }
        let out = dir.path().join(path.file_stem().unwrap());
        let (code, _, err) = spacearm(&[
            "simulate",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{}: {err}", path.display());
        let summary: Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        let csv = out.join(summary["cases"][0]["csv"].as_str().unwrap());
        // Running the resolved scenario gives the same time series.
        let again = dir.path().join(format!(
            "{}-again",
            path.file_stem().unwrap().to_string_lossy()
        ));
        let resolved = out.join("scenario.toml");
        let (code, _, err) = spacearm(&[
            "simulate",
            resolved.to_str().unwrap(),
            "--no-plots",
            "--out",
            again.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "resolved {}: {err}", path.display());
        assert_eq!(
            std::fs::read(&csv).unwrap(),
            std::fs::read(again.join(csv.file_name().unwrap())).unwrap(),
            "{}",
            path.display()
        );
        ran += 1;
    }
    assert!(ran >= 5, "{ran} examples");
}

const GOOD: &str = r#"
[plant]
base = "fixed"
g = 9.8

[controller]
kind = "pid-gravity"
"#;

#[test]
#[allow(clippy::too_many_lines)] // a table of bad values and the keys they must name
fn bad_scenario_values_name_their_key() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("short.csv"), "t,x,y\n0,0.9,0.1\n").unwrap();
    std::fs::write(dir.path().join("bad.csv"), "t,x,y\n0,0.9,0.1\n1,zero,0.2\n").unwrap();
    let cases: &[(&str, &[&str])] = &[
        (
            "foo = 1\n[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid\"\n",
            &["foo", "unknown field"],
        ),
        (
            "[plant]\nbase = \"fixed\"\nmass = 3\n[controller]\nkind = \"pid\"\n",
            &["plant.mass", "unknown field"],
        ),
        (
            "[plant]\nbase = \"orbit\"\n[controller]\nkind = \"pid\"\n",
            &["plant.base", "unknown variant"],
        ),
        (
            "[plant]\nbase = \"fixed\"\ng = -1.0\n[controller]\nkind = \"pid\"\n",
            &["plant.g", "-1"],
        ),
        (
            "[plant]\nbase = \"free\"\ng = 9.8\n[controller]\nkind = \"pid\"\n",
            &["plant.g", "free-floating"],
        ),
        (
            "[plant]\nbase = \"fixed\"\npreset = \"puma\"\n[controller]\nkind = \"pid\"\n",
            &["plant.preset", "puma"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[plant.arm]\n[[plant.arm.links]]\na = 0.5\nb = 0.5\nmass = -4.0\ninertia = 0.3\n[[plant.arm.links]]\na = 0.5\nb = 0.5\nmass = 3.0\ninertia = 0.25\n[controller]\nkind = \"pid\"\n",
            &["plant.arm.links[0].mass", "positive"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"lqr\"\n",
            &["controller.kind", "unknown controller"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid\"\nkp = [1.0, 2.0, 3.0]\n",
            &["controller.kp", "3 values"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid\"\nkp = \"high\"\n",
            &["controller.kp"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid\"\ngravity_model_g = 9.8\n",
            &["controller.gravity_model_g", "pid-gravity"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid-gravity\"\n[controller.fuzzy]\nke = 1.0\n",
            &["controller.fuzzy", "fuzzy-pid"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"fuzzy-pid\"\n[controller.fuzzy]\ntables = \"rotated\"\n",
            &["controller.fuzzy.tables", "unknown variant"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"fuzzy-pid\"\n[controller.fuzzy]\nresolution = \"matlab:1\"\n",
            &["controller.fuzzy.resolution"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"fuzzy-pid\"\n[controller.fuzzy]\nfiring_threshold = 2.0\n",
            &["controller.fuzzy.firing_threshold", "[0, 1]"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"fuzzy-pid\"\n[controller.fuzzy]\nmaxima = \"first\"\n",
            &["controller.fuzzy.maxima", "matlab or fuzzylite"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"fuzzy-pid\"\n[controller.fuzzy]\nfis = \"missing.fis\"\n",
            &["missing.fis"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"fuzzy-pid\"\n[controller.fuzzy]\nfis = \"preset:nope\"\n",
            &["controller.fuzzy.fis", "nope"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"fuzzy-pid\"\n[controller.fuzzy]\nke = nan\n",
            &["controller.fuzzy.ke", "finite"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid\"\n[simulation]\ndt = 0.0\n",
            &["simulation.dt", "positive"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid\"\n[simulation]\nduration = 10.005\n",
            &["simulation.duration", "whole number"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid\"\n[simulation]\nsubsteps = 0\n",
            &["simulation.substeps"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid\"\n[simulation]\nintegrator = \"euler\"\n",
            &["simulation.integrator", "unknown variant"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[trajectory]\nkind = \"circle\"\nradius = -0.1\n[controller]\nkind = \"pid\"\n",
            &["trajectory.radius", "positive"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[trajectory]\nkind = \"circle\"\ncenter = [3.0, 0.0]\n[controller]\nkind = \"pid\"\n",
            &["trajectory", "unreachable", "annulus"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[trajectory]\nkind = \"spiral\"\n[controller]\nkind = \"pid\"\n",
            &["trajectory", "spiral"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[trajectory]\nkind = \"circle\"\nradius = 0.2\nspeed = 1.0\n[controller]\nkind = \"pid\"\n",
            &["trajectory", "speed"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[trajectory]\nkind = \"point-to-point\"\nfrom = [0.9, 0.0]\nto = [0.5, 0.5]\nduration = 0.0\n[controller]\nkind = \"pid\"\n",
            &["trajectory.duration"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[trajectory]\nkind = \"csv\"\nfile = \"short.csv\"\n[controller]\nkind = \"pid\"\n",
            &["short.csv", "at least 2"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[trajectory]\nkind = \"csv\"\nfile = \"bad.csv\"\n[controller]\nkind = \"pid\"\n",
            &["bad.csv:3", "column 2"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[ik]\nelbow = \"up\"\n[controller]\nkind = \"pid\"\n",
            &["ik.elbow", "unknown variant"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[ik]\nmode = \"generalized-jacobian\"\n[controller]\nkind = \"pid\"\n",
            &["ik.mode", "free"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid\"\n[initial]\nq = [0.1]\n",
            &["initial.q", "1 values"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid\"\n[initial]\nbase = [0.0, 0.0, 0.0]\n",
            &["initial.base"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller\nkind = \"pid\"\n",
            &[":3:", "expected"],
        ),
        ("[plant]\nbase = \"fixed\"\n", &["controller", "missing"]),
        (
            "[plant]\nbase = \"free\"\n[controller]\nkind = \"pid\"\n[release]\nat = 5.0\n",
            &["release", "fixed"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid\"\n[release]\nat = 10.0\n",
            &["release.at", "before the end"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid\"\n[release]\nat = 2.005\n",
            &["release.at", "whole number"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid\"\n[release]\nwhen = 2.0\n",
            &["release", "when"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid-adaptive-gravity\"\n[controller.adaptive]\ngain = -1.0\n",
            &["controller.adaptive.gain", ">= 0"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid\"\n[controller.adaptive]\ngain = 1.0\n",
            &["controller.adaptive", "pid-adaptive-gravity"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid-adaptive-gravity\"\ngravity_model_g = 9.8\n",
            &["controller.gravity_model_g", "kind = \"pid-gravity\""],
        ),
    ];
    for (i, (text, expect)) in cases.iter().enumerate() {
        let path = dir.path().join(format!("bad{i}.toml"));
        std::fs::write(&path, text).unwrap();
        let out = dir.path().join(format!("out{i}"));
        let (code, stdout, err) = spacearm(&[
            "simulate",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "case {i} {text}: {err}");
        assert!(stdout.is_empty());
        assert_eq!(
            err.trim().lines().count(),
            1,
            "case {i}: one line, got {err}"
        );
        assert!(
            err.contains(&format!("bad{i}.toml")),
            "case {i}: names the file: {err}"
        );
        for e in *expect {
            assert!(err.contains(e), "case {i}: expected {e:?} in {err}");
        }
        assert!(!out.exists(), "case {i}: nothing written");
    }
}

#[test]
fn a_failed_run_leaves_an_existing_output_folder_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("good.toml");
    std::fs::write(&good, GOOD).unwrap();
    let out = dir.path().join("results");
    assert_eq!(
        spacearm(&[
            "simulate",
            good.to_str().unwrap(),
            "--no-plots",
            "--out",
            out.to_str().unwrap()
        ])
        .0,
        0
    );
    let before = std::fs::read(out.join("good.csv")).unwrap();
    // A controller that destabilises the arm: the run stops when the state overflows.
    let diverging = dir.path().join("diverging.toml");
    std::fs::write(
        &diverging,
        format!("name = \"good\"\n{GOOD}kp = -5000.0\nkd = 0.0\n"),
    )
    .unwrap();
    let (code, _, err) = spacearm(&[
        "simulate",
        diverging.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("stopped at t ="), "{err}");
    assert_eq!(std::fs::read(out.join("good.csv")).unwrap(), before);
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|n| n.to_string_lossy().starts_with('.'))
        .collect();
    assert!(
        leftovers.is_empty(),
        "temporary folders left behind: {leftovers:?}"
    );
}

/// Run `spacearm ARGS`, killed if still running after `limit`: the exit code (`None` when it had
/// to be killed) and stderr. Lets a test of "this no longer hangs" end either way.
fn spacearm_within(args: &[&str], limit: std::time::Duration) -> (Option<i32>, String) {
    use std::io::Read;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_spacearm"))
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run spacearm");
    let deadline = std::time::Instant::now() + limit;
    let code = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status.code();
        }
        if std::time::Instant::now() > deadline {
            child.kill().unwrap();
            child.wait().unwrap();
            break None;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    (code, err)
}

#[test]
fn runaway_work_and_absurd_physics_fail_fast_naming_the_cause() {
    let dir = tempfile::tempdir().unwrap();
    let light = "[plant]\nbase = \"fixed\"\n[plant.arm]\n[[plant.arm.links]]\na = 0.5\nb = 0.5\nmass = 4.0\ninertia = 0.333\n\
                 [[plant.arm.links]]\na = 0.5\nb = 0.5\nmass = 1e-12\ninertia = 1e-12\n\
                 [controller]\nkind = \"pid\"\n[simulation]\nintegrator = \"dopri5\"\n";
    let cases: &[(String, &[&str])] = &[
        // 5e9 RK4 steps: this ran for about half an hour.
        (
            format!("{GOOD}[simulation]\ndt = 2e-5\nsubsteps = 10000\n"),
            &["simulation.substeps", "5e9 RK4 steps", "at most 1.000e8"],
        ),
        // Dormand–Prince used to take a million ever smaller steps per period on this arm.
        (light.to_string(), &["unstable"]),
        // One RK4 step of 100 s: this reported an RMS error of 1e14 rad, with exit 0.
        (
            format!("{GOOD}[simulation]\nduration = 100.0\ndt = 100.0\n"),
            &["unstable", "rad/s"],
        ),
        (
            format!("{GOOD}[simulation]\nduration = 10.0\ndt = 100.0\n"),
            &["simulation.dt", "longer than the run"],
        ),
        // A 1e296 N·m torque at the last sample, with exit 0.
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid\"\nkp = 1e300\nki = 0.0\nkd = 0.0\n[simulation]\nduration = 0.01\n".to_string(),
            &["unstable", "N·m"],
        ),
        (
            "[plant]\nbase = \"fixed\"\ng = 1e300\n[controller]\nkind = \"pid\"\n".to_string(),
            &["plant.g", "got 1e300", "1000"],
        ),
        (
            format!("{GOOD}[initial]\nq = [1e300, 0.0]\n"),
            &["initial.q[0]", "got 1e300"],
        ),
        (
            format!("{GOOD}[initial]\nqd = [1e300, 0.0]\n"),
            &["initial.qd[0]", "got 1e300"],
        ),
    ];
    for (i, (text, expect)) in cases.iter().enumerate() {
        let path = dir.path().join(format!("absurd{i}.toml"));
        std::fs::write(&path, text).unwrap();
        let out = dir.path().join(format!("out{i}"));
        let (code, err) = spacearm_within(
            &[
                "simulate",
                path.to_str().unwrap(),
                "--no-plots",
                "--out",
                out.to_str().unwrap(),
            ],
            std::time::Duration::from_secs(60),
        );
        assert_eq!(code, Some(2), "case {i} {text}: {err}");
        assert_eq!(
            err.trim().lines().count(),
            1,
            "case {i}: one line, got {err}"
        );
        assert!(err.len() < 400, "case {i}: short numbers: {err}");
        for e in *expect {
            assert!(err.contains(e), "case {i}: expected {e:?} in {err}");
        }
        assert!(!out.exists(), "case {i}: nothing written");
    }
}
