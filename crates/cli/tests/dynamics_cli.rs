//! `spacearm dynamics` end to end: the JSON keys, physics the numbers must satisfy, and every
//! kind of bad input giving exit code 2 and one line that names the argument or key.

use crate::common;

use common::spacearm;

use serde_json::Value;

fn json(args: &[&str]) -> Value {
    let (code, out, err) = spacearm(args);
    assert_eq!(code, 0, "stderr: {err}");
    serde_json::from_str(&out).expect("one JSON object")
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn fixed_base_json_satisfies_the_equation_of_motion() {
    let v = json(&[
        "dynamics", "--base", "fixed", "--q", "-0.5", "1.2", "--qd", "0.3", "-0.1", "--tau", "5",
        "-2",
    ]);
    for key in [
        "mass_matrix",
        "bias",
        "gravity",
        "coriolis_matrix",
        "qdd",
        "kinetic_energy",
        "potential_energy",
        "end_effector",
        "jacobian",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert!(v.get("generalized_jacobian").is_none());
    let m = matrix(&v["mass_matrix"]);
    let (h, qdd) = (vector(&v["bias"]), vector(&v["qdd"]));
    for i in 0..2 {
        let lhs = m[i][0] * qdd[0] + m[i][1] * qdd[1] + h[i];
        assert!((lhs - [5.0, -2.0][i]).abs() < 1e-9, "row {i}: {lhs}");
    }
    // Eq. (1) with l1 = l2 = 1.
    let ee = vector(&v["end_effector"]);
    assert!((ee[0] - (-(-0.5f64).sin() - 0.7f64.sin())).abs() < 1e-12);
    assert!((ee[1] - ((-0.5f64).cos() + 0.7f64.cos())).abs() < 1e-12);
    assert_eq!(matrix(&v["jacobian"]).len(), 2);
}

#[test]
fn upright_arm_feels_no_gravity_torque_and_g_scales_potential() {
    let a = json(&[
        "dynamics", "--base", "fixed", "--q", "0", "0", "--qd", "0", "0",
    ]);
    assert!(vector(&a["gravity"]).iter().all(|g| g.abs() < 1e-12));
    let b = json(&[
        "dynamics", "--base", "fixed", "--g", "1.62", "--q", "0", "0", "--qd", "0", "0",
    ]);
    // Upright: centroids at 0.5 m (4 kg) and 1.5 m (3 kg).
    assert!(
        (b["potential_energy"].as_f64().unwrap() - 1.62 * (4.0 * 0.5 + 3.0 * 1.5)).abs() < 1e-12
    );
}

#[test]
fn free_base_json_has_momentum_and_generalized_jacobian() {
    let v = json(&[
        "dynamics", "--base", "free", "--q", "0", "0", "0", "-0.5", "1.2", "--qd", "0", "0", "0",
        "0", "0", "--tau", "1", "0",
    ]);
    assert_eq!(matrix(&v["mass_matrix"]).len(), 5);
    let gj = matrix(&v["generalized_jacobian"]);
    assert_eq!((gj.len(), gj[0].len()), (2, 2));
    assert!(
        vector(&v["linear_momentum"])
            .iter()
            .all(|p| p.abs() < 1e-15)
    );
    assert_eq!(v["angular_momentum"].as_f64().unwrap(), 0.0);
    // Torque on the joints only: no net force on the system, so the centre of mass does not
    // accelerate — Σ M[0..2, :] q̈ = 0 at rest.
    let m = matrix(&v["mass_matrix"]);
    let qdd = vector(&v["qdd"]);
    for row in &m[..2] {
        let f: f64 = row.iter().zip(&qdd).map(|(a, b)| a * b).sum();
        assert!(f.abs() < 1e-12);
    }
}

#[test]
fn model_files_are_read_and_validated_with_key_paths() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("one_link.toml");
    std::fs::write(
        &good,
        "[[links]]\na = 0.4\nb = 0.6\nmass = 2.0\ninertia = 0.1\n",
    )
    .unwrap();
    let v = json(&[
        "dynamics",
        "--base",
        "fixed",
        "--model",
        good.to_str().unwrap(),
        "--q",
        "0.3",
        "--qd",
        "0",
    ]);
    assert!((matrix(&v["mass_matrix"])[0][0] - (2.0 * 0.16 + 0.1)).abs() < 1e-12);

    let (code, _, err) = spacearm(&[
        "dynamics",
        "--base",
        "free",
        "--model",
        good.to_str().unwrap(),
        "--q",
        "0",
        "0",
        "0",
        "0",
        "--qd",
        "0",
        "0",
        "0",
        "0",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("base") && err.contains("missing"), "{err}");

    // Bad model files: (file name, contents, fixed-base coordinates, what the one-line error names).
    let one_link = "[[links]]\na = 0.5\nb = 0.5\nmass = 4.0\ninertia = 0.3\n";
    let cases: [(&str, String, usize, &[&str]); 4] = [
        (
            "bad.toml",
            format!("{one_link}[[links]]\na = 0.5\nb = 0.5\nmass = -3.0\ninertia = 0.25\n"),
            2,
            &["links[1].mass", "positive"],
        ),
        (
            "zero.toml",
            "[[links]]\na = 0.0\nb = 0.0\nmass = 1.0\ninertia = 0.3\n".into(),
            1,
            &["links[0]", "length"],
        ),
        (
            "typo.toml",
            one_link.replace("mass", "mas"),
            1,
            &["typo.toml:4", "mas"],
        ),
        (
            "word.toml",
            one_link.replace("b = 0.5", "b = \"long\""),
            1,
            &["word.toml:3", "links[0].b"],
        ),
    ];
    for (name, text, nq, expect) in cases {
        let file = dir.path().join(name);
        std::fs::write(&file, text).unwrap();
        let zeros = vec!["0"; nq];
        let mut args = vec![
            "dynamics",
            "--base",
            "fixed",
            "--model",
            file.to_str().unwrap(),
            "--q",
        ];
        args.extend(&zeros);
        args.push("--qd");
        args.extend(&zeros);
        let (code, _, err) = spacearm(&args);
        assert_eq!(code, 2, "{name}");
        assert_eq!(err.trim().lines().count(), 1, "{name}: {err}");
        for e in expect {
            assert!(err.contains(e), "{name}: expected {e:?} in {err}");
        }
    }

    let (code, _, err) = spacearm(&[
        "dynamics",
        "--base",
        "fixed",
        "--model",
        "/nonexistent/arm.toml",
        "--q",
        "0",
        "--qd",
        "0",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("/nonexistent/arm.toml"), "{err}");
}

#[test]
fn bad_arguments_exit_2_with_one_line_naming_the_argument() {
    let cases: &[(&[&str], &str)] = &[
        (
            &[
                "dynamics", "--base", "fixed", "--q", "1", "2", "3", "--qd", "0", "0",
            ],
            "--q",
        ),
        (
            &["dynamics", "--base", "fixed", "--q", "1", "2", "--qd", "0"],
            "--qd",
        ),
        (
            &[
                "dynamics", "--base", "free", "--q", "0", "0", "0", "0", "0", "--qd", "0", "0",
                "0", "0", "0", "--tau", "1",
            ],
            "--tau",
        ),
        (
            &[
                "dynamics", "--base", "fixed", "--q", "1", "abc", "--qd", "0", "0",
            ],
            "--q",
        ),
        (
            &[
                "dynamics", "--base", "fixed", "--q", "1", "NaN", "--qd", "0", "0",
            ],
            "--q",
        ),
        (
            &[
                "dynamics", "--base", "fixed", "--q", "1", "2", "--qd", "inf", "0",
            ],
            "--qd",
        ),
        (
            &[
                "dynamics", "--base", "fixed", "--g", "-9.8", "--q", "1", "2", "--qd", "0", "0",
            ],
            "--g",
        ),
        (
            &[
                "dynamics", "--base", "orbit", "--q", "1", "2", "--qd", "0", "0",
            ],
            "--base",
        ),
        (&["dynamics", "--base", "fixed", "--q", "1", "2"], "--qd"),
    ];
    for (args, name) in cases {
        let (code, out, err) = spacearm(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?} printed {out}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(name), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn results_that_overflow_are_errors_naming_the_input() {
    let cases: &[(&[&str], &[&str])] = &[
        (
            &[
                "--base", "fixed", "--q", "0.1", "0.2", "--qd", "1e200", "1e200",
            ],
            &["--qd 1e200 1e200", "not finite"],
        ),
        (
            &[
                "--base", "free", "--q", "0", "0", "0", "0.1", "0.2", "--qd", "0", "0", "0",
                "1e200", "1e200",
            ],
            &["--qd", "not finite"],
        ),
        (
            &[
                "--base", "fixed", "--q", "0.1", "0.2", "--qd", "0", "0", "--tau", "1e308", "1e308",
            ],
            &["--tau 1e308 1e308", "not finite"],
        ),
        (
            &[
                "--base", "fixed", "--g", "1e308", "--q", "0.1", "0.2", "--qd", "0", "0",
            ],
            &["--g 1e308", "1000"],
        ),
    ];
    for (args, expect) in cases {
        let mut all = vec!["dynamics"];
        all.extend_from_slice(args);
        let (code, out, err) = spacearm(&all);
        assert_eq!(code, 2, "{args:?}: {out} {err}");
        assert!(out.is_empty(), "{args:?} printed {out}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.len() < 300, "{args:?}: short numbers: {err}");
        for e in *expect {
            assert!(err.contains(e), "{args:?}: expected {e:?} in {err}");
        }
    }
    // Large but representable inputs still print every number.
    let v = json(&[
        "dynamics", "--base", "fixed", "--q", "0.1", "0.2", "--qd", "1e100", "1e100", "--tau",
        "1e200", "1e200",
    ]);
    assert!(vector(&v["qdd"]).iter().all(|x| x.is_finite()), "{v}");
}
