//! The three shipped URDF models through `dynamics`, `simulate`, `sweep` and `tune`, and the
//! errors of bad model paths and keys.

use crate::common;

use common::{repo, spacearm};
use serde_json::Value;

fn model(name: &str) -> String {
    repo()
        .join("crates/spatial/models")
        .join(name)
        .display()
        .to_string()
}

fn example(name: &str) -> String {
    repo().join("examples").join(name).display().to_string()
}

fn json(text: &str) -> Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("{e}: {text}"))
}

fn zeros(n: usize) -> Vec<String> {
    vec!["0".to_string(); n]
}

/// `dynamics` on every shipped model, fixed and free: shapes, M symmetric, and the physics a
/// state at rest must show (zero bias but gravity on the ground, zero momentum in orbit).
#[test]
fn dynamics_prints_every_quantity_of_each_shipped_urdf() {
    for (file, n) in [
        ("paper_arm.urdf", 2),
        ("industrial6.urdf", 6),
        ("spacecraft7.urdf", 7),
    ] {
        for free in [false, true] {
            let (nq, nv) = if free { (n + 7, n + 6) } else { (n, n) };
            let mut q = zeros(nq);
            if free {
                q[6] = "1".into();
            }
            // Joint 2 tilted: every shipped arm then feels gravity on the ground.
            q[nq - n + 1] = "0.3".into();
            let path = model(file);
            let mut args = vec!["dynamics", "--model", &path, "--base"];
            args.push(if free { "free" } else { "fixed" });
            args.push("--q");
            args.extend(q.iter().map(String::as_str));
            args.push("--qd");
            let v = zeros(nv);
            args.extend(v.iter().map(String::as_str));
            let (code, out, err) = spacearm(&args);
            assert_eq!(code, 0, "{file} free={free}: {err}");
            let d = json(&out);
            let m = d["mass_matrix"].as_array().unwrap();
            assert_eq!(m.len(), nv);
            for (i, row) in m.iter().enumerate() {
                for (j, mij) in row.as_array().unwrap().iter().enumerate() {
                    let (a, b) = (mij.as_f64().unwrap(), m[j][i].as_f64().unwrap());
                    assert!(
                        (a - b).abs() <= 1e-12 * (1.0 + a.abs()),
                        "{file}: M not symmetric"
                    );
                }
            }
            assert_eq!(d["jacobian"].as_array().unwrap().len(), 6);
            assert_eq!(d["jacobian"][0].as_array().unwrap().len(), nv);
            assert_eq!(d["qdd"].as_array().unwrap().len(), nv);
            // At rest the bias is the gravity vector.
            assert_eq!(d["bias"], d["gravity"], "{file}");
            assert_eq!(d["kinetic_energy"].as_f64(), Some(0.0));
            if free {
                let gj = d["generalized_jacobian"].as_array().unwrap();
                assert_eq!((gj.len(), gj[0].as_array().unwrap().len()), (6, n));
                for k in 0..3 {
                    assert_eq!(d["linear_momentum"][k].as_f64(), Some(0.0));
                }
            } else {
                assert!(d.get("generalized_jacobian").is_none());
                assert!(
                    d["gravity"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .any(|g| g.as_f64() != Some(0.0))
                );
            }
        }
    }
}

#[test]
fn dynamics_refuses_a_quaternion_that_is_not_unit_and_an_unknown_frame() {
    let path = model("paper_arm.urdf");
    let base = ["dynamics", "--model", &path, "--base", "free", "--q"];
    let q = ["0", "0", "0", "0", "0", "0", "0.9", "0", "0"];
    let qd = ["--qd", "0", "0", "0", "0", "0", "0", "0", "0"];
    let args: Vec<&str> = base.iter().chain(&q).chain(&qd).copied().collect();
    let (code, _, err) = spacearm(&args);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("unit quaternion"), "{err}");
    let args = [
        "dynamics", "--model", &path, "--base", "fixed", "--frame", "nowhere", "--q", "0", "0",
        "--qd", "0", "0",
    ];
    let (code, _, err) = spacearm(&args);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--frame") && err.contains("nowhere"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
}

/// The paper's arm from URDF, on the ground with the paper's PID: the planar arm in 3D.
#[test]
fn paper_arm_urdf_simulates_on_the_ground_and_in_orbit() {
    let dir = tempfile::tempdir().unwrap();
    for base in ["fixed", "free"] {
        let scenario = dir.path().join(format!("paper-{base}.toml"));
        let g = if base == "fixed" { "g = 9.8\n" } else { "" };
        std::fs::write(
            &scenario,
            format!(
                "[plant]\nmodel = \"{}\"\nbase = \"{base}\"\n{g}\n[trajectory]\nkind = \"circle\"\n\
                 radius = 0.1\nnormal = [0.0, 1.0, 0.0]\n\n[ik]\nposture = [0.5, 1.0]\n\n\
                 [controller]\nkind = \"pid-gravity\"\n\n[simulation]\nduration = 2.0\n",
                model("paper_arm.urdf")
            ),
        )
        .unwrap();
        let out = dir.path().join(base);
        let (code, _, err) = spacearm(&[
            "simulate",
            scenario.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{base}: {err}");
        let csv = std::fs::read_to_string(out.join(format!("paper-{base}.csv"))).unwrap();
        let header = csv.lines().next().unwrap();
        assert!(header.contains("x_des,y_des,z_des,x,y,z"), "{header}");
        assert_eq!(header.contains("base_qw"), base == "free", "{header}");
        for figure in ["joints", "errors", "torques", "path"] {
            assert!(out.join(format!("{figure}.png")).exists(), "{figure}");
        }
        assert_eq!(out.join("base.png").exists(), base == "free");
    }
}

#[test]
fn sweep_and_tune_run_urdf_scenarios() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    let (code, _, err) = spacearm(&[
        "sweep",
        &example("industrial6-ground.toml"),
        "--vary",
        "plant.g=1.62,9.81",
        "--vary",
        "simulation.duration=1.0",
        "--out",
        out.to_str().unwrap(),
        "--no-plots",
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("2 of 2 runs completed"), "{err}");
    let out = dir.path().join("tune");
    let (code, _, err) = spacearm(&[
        "tune",
        &example("spacecraft7-orbit.toml"),
        "--param",
        "controller.fuzzy.k3=0.0..0.2",
        "--set",
        "simulation.duration=1.0",
        "--iterations",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--no-plots",
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.join("tune.json").exists());
}

/// `controller.kp[1]` moves the shoulder's gain alone: the tuned scenario differs from the
/// example in that entry only, and an index past the six joints is refused with the length.
#[test]
fn tune_sets_one_joints_gain_by_index() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tune");
    let run = |param: &str| {
        spacearm(&[
            "tune",
            &example("industrial6-ground.toml"),
            "--param",
            param,
            "--set",
            "simulation.duration=0.5",
            "--iterations",
            "3",
            "--out",
            out.to_str().unwrap(),
            "--no-plots",
            "-q",
        ])
    };
    let (code, _, err) = run("controller.kp[1]=1000..4000");
    assert_eq!(code, 0, "{err}");
    let tuned: toml::Table =
        toml::from_str(&std::fs::read_to_string(out.join("best/industrial6-ground.toml")).unwrap())
            .unwrap();
    let kp: Vec<f64> = tuned["controller"]["kp"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_float().unwrap())
        .collect();
    assert_eq!(kp.len(), 6);
    assert!((1000.0..=4000.0).contains(&kp[1]), "{kp:?}");
    assert_ne!(kp[1], 2500.0, "the search moved from the start: {kp:?}");
    assert_eq!(
        [kp[0], kp[2], kp[3], kp[4], kp[5]],
        [2000.0, 600.0, 4.0, 7.0, 0.3]
    );
    let (code, _, err) = run("controller.kp[6]=1000..4000");
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("index 6 is past the end") && err.contains("6 entries"),
        "{err}"
    );
}

/// Every refusal is one line naming the scenario file, line and key (or the URDF's own line).
#[test]
fn bad_model_paths_and_keys_are_one_line_errors_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = model("industrial6.urdf");
    let broken = dir.path().join("broken.urdf");
    std::fs::write(
        &broken,
        "<robot name=\"r\">\n  <link name=\"a\"/>\n  <joint name=\"j\" type=\"continuous\">\n    \
         <parent link=\"nowhere\"/>\n    <child link=\"a\"/>\n  </joint>\n</robot>\n",
    )
    .unwrap();
    let cases: [(&str, String, &[&str]); 6] = [
        (
            "missing file",
            "[plant]\nmodel = \"no-such.urdf\"\nbase = \"fixed\"\n".into(),
            &["plant.model", "no-such.urdf"],
        ),
        (
            "broken URDF",
            format!(
                "[plant]\nmodel = \"{}\"\nbase = \"fixed\"\n",
                broken.display()
            ),
            &["plant.model", "broken.urdf:", "nowhere"],
        ),
        (
            "unknown frame",
            format!("[plant]\nmodel = \"{urdf}\"\nbase = \"fixed\"\nframe = \"hand\"\n"),
            &["plant.frame", "hand"],
        ),
        (
            "planar centre",
            format!(
                "[plant]\nmodel = \"{urdf}\"\nbase = \"fixed\"\n[trajectory]\nkind = \"circle\"\ncenter = [0.8, 0.0]\n"
            ),
            &["trajectory.center", "expected 3"],
        ),
        (
            "posture of the planar arm",
            "[plant]\nbase = \"fixed\"\n[ik]\nposture = [0.0, 1.0]\n".into(),
            &["ik.posture", "ik.solver = \"dls\""],
        ),
        (
            "unreachable circle",
            format!(
                "[plant]\nmodel = \"{urdf}\"\nbase = \"fixed\"\n[trajectory]\nkind = \"circle\"\ncenter = [5.0, 0.0, 0.5]\n"
            ),
            &["trajectory", "reach"],
        ),
    ];
    for (what, body, expected) in cases {
        let scenario = dir.path().join("s.toml");
        std::fs::write(&scenario, format!("{body}\n[controller]\nkind = \"pid\"\n")).unwrap();
        let (code, _, err) = spacearm(&["simulate", scenario.to_str().unwrap(), "--no-plots"]);
        assert_eq!(code, 2, "{what}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{what}: {err}");
        for e in expected {
            assert!(err.contains(e), "{what}: {err} lacks {e}");
        }
        assert!(err.contains("s.toml"), "{what}: {err}");
    }
}

/// A URDF result that overflows names the input that made it; gravity out of its range is
/// refused as on the planar arm.
#[test]
fn urdf_results_that_overflow_name_the_input() {
    let path = model("industrial6.urdf");
    let q = ["0.1", "0.2", "0.3", "0.4", "0.5", "0.6"];
    let run = |extra: &[&str]| {
        let mut args = vec!["dynamics", "--model", &path, "--base", "fixed", "--q"];
        args.extend_from_slice(&q);
        args.extend_from_slice(extra);
        spacearm(&args)
    };
    let cases: [(&[&str], &str); 3] = [
        (
            &["--qd", "1e200", "1e200", "1e200", "1e200", "1e200", "1e200"],
            "--qd: overflow",
        ),
        (
            &[
                "--qd", "0", "0", "0", "0", "0", "0", "--tau", "1e308", "1e308", "1e308", "1e308",
                "1e308", "1e308",
            ],
            "--tau: overflow in qdd",
        ),
        (
            &["--g", "1e308", "--qd", "0", "0", "0", "0", "0", "0"],
            "--g 1e308: expected 0 <= g <= 1000",
        ),
    ];
    for (extra, expect) in cases {
        let (code, out, err) = run(extra);
        assert_eq!(code, 2, "{extra:?}: {out}");
        assert!(out.is_empty());
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(
            err.contains(expect),
            "{extra:?}: expected {expect:?} in {err}"
        );
    }
}

/// Gravity on a free-flying base is free fall: every body accelerates at g along −z and
/// nothing else changes, so q̈(g) − q̈(0) is the base's (0, 0, −g) in its own frame (identity
/// attitude here) and zero on every joint, whatever the rates.
#[test]
fn a_free_flyer_under_gravity_falls_freely() {
    let path = model("spacecraft7.urdf");
    let mut q = vec!["0.1", "-0.2", "0.3", "0", "0", "0", "1"];
    q.extend(["0.3", "-0.4", "0.5", "-0.6", "0.7", "-0.8", "0.9"]);
    let qd = [
        "0.01", "0.02", "-0.01", "0.02", "-0.03", "0.01", "0.2", "-0.1", "0.3", "0.1", "-0.2",
        "0.1", "0.05",
    ];
    let qdd = |g: &str| {
        let mut args = vec![
            "dynamics", "--model", &path, "--base", "free", "--g", g, "--q",
        ];
        args.extend_from_slice(&q);
        args.push("--qd");
        args.extend_from_slice(&qd);
        let (code, out, err) = spacearm(&args);
        assert_eq!(code, 0, "{err}");
        let v: Vec<f64> = json(&out)["qdd"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        v
    };
    let (a, b) = (qdd("9.81"), qdd("0"));
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        let want = if i == 2 { -9.81 } else { 0.0 };
        assert!((x - y - want).abs() < 1e-9, "coordinate {i}: {x} - {y}");
    }
}
