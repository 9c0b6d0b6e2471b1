//! Joint-space trajectories and computed torque: the quintic's and the spline's mathematics,
//! and the closed-loop error dynamics computed torque imposes with the exact model.

use spacearm_sim::joint_trajectory::{JointPath, Waypoints};
use spacearm_sim::scenario::{Case, Resources, Scenario};

const INDUSTRIAL6: &str = include_str!("../../spatial/models/industrial6.urdf");
const SPACECRAFT7: &str = include_str!("../../spatial/models/spacecraft7.urdf");

fn case(text: &str, urdf: Option<&str>) -> Result<Case, spacearm_sim::SimError> {
    let scenario: Scenario = toml::from_str(text).unwrap();
    let res = Resources {
        urdf: urdf.map(|u| (u.to_string(), "model.urdf".into())),
        ..Resources::default()
    };
    scenario.build("test", &res)
}

fn example(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/../../examples/{name}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn quintic() -> JointPath {
    let times = [0.5, 2.0, 2.7, 5.0];
    let points = vec![
        vec![0.0, 1.0, -0.3],
        vec![1.2, -0.4, 0.3],
        vec![0.7, -0.1, 2.0],
        vec![-0.6, 0.0, 0.0],
    ];
    JointPath::Quintic(Waypoints::new("trajectory", &times, &points, 3).unwrap())
}

#[test]
fn the_quintic_stops_at_every_waypoint() {
    let path = quintic();
    let w = path.waypoints().clone();
    for (t, p) in w.times().iter().zip(w.points()) {
        // At the waypoint's time, and an instant either side (continuity).
        for dt in [-1e-9, 0.0, 1e-9] {
            let (q, qd, qdd) = path.at(t + dt);
            for j in 0..3 {
                assert!((q[j] - p[j]).abs() < 1e-8, "q at t = {t}");
                assert!(qd[j].abs() < 1e-6, "q̇ at t = {t}: {}", qd[j]);
                assert!(qdd[j].abs() < 1e-6, "q̈ at t = {t}: {}", qdd[j]);
            }
        }
    }
    // Resting before the first and after the last.
    assert_eq!(path.at(-3.0).0, w.points()[0]);
    assert_eq!(path.at(9.0).0, w.points()[3]);
}

#[test]
fn the_quintics_rates_are_the_finite_differences_of_its_angles() {
    let path = quintic();
    let h = 1e-5;
    for k in 1..100 {
        let t = 0.5 + 4.5 * f64::from(k) / 100.0;
        let (qm, qdm, _) = path.at(t - h);
        let (_, qd, qdd) = path.at(t);
        let (qp, qdp, _) = path.at(t + h);
        for j in 0..3 {
            let v = (qp[j] - qm[j]) / (2.0 * h);
            let a = (qdp[j] - qdm[j]) / (2.0 * h);
            assert!(
                (v - qd[j]).abs() < 1e-6 * (1.0 + v.abs()),
                "q̇ at {t}: {v} against {}",
                qd[j]
            );
            assert!(
                (a - qdd[j]).abs() < 1e-5 * (1.0 + a.abs()),
                "q̈ at {t}: {a} against {}",
                qdd[j]
            );
        }
    }
}

/// s'(τ) = 30τ²(1 − τ)² peaks at τ = ½ with 15/8: the fastest joint speed of a segment is
/// 15/8 of its mean speed Δq/T.
#[test]
fn a_quintic_segment_peaks_at_fifteen_eighths_of_its_mean_speed() {
    let (dq, big_t) = (1.3, 2.5);
    let w = Waypoints::new(
        "trajectory",
        &[1.0, 1.0 + big_t],
        &[vec![0.2], vec![0.2 + dq]],
        1,
    )
    .unwrap();
    let path = JointPath::Quintic(w);
    let peak = (0..=10_000)
        .map(|k| path.at(1.0 + big_t * f64::from(k) / 10_000.0).1[0])
        .fold(0.0f64, f64::max);
    assert!((peak - 15.0 / 8.0 * dq / big_t).abs() < 1e-12, "{peak}");
    assert!((path.at(1.0 + big_t / 2.0).1[0] - 15.0 / 8.0 * dq / big_t).abs() < 1e-12);
}

/// On rows q = a + b t every Catmull–Rom tangent is b, so the cubic spline is the line itself.
#[test]
fn the_joint_csv_spline_is_exact_on_a_straight_line() {
    let (a, b) = ([0.3, -1.0], [0.25, 0.7]);
    let mut text = String::from("t,q1,q2\n# uneven times\n");
    for t in [0.0, 0.4, 1.5, 1.6, 3.0] {
        text += &format!("{t}, {}, {}\n", a[0] + b[0] * t, a[1] + b[1] * t);
    }
    let path = JointPath::Spline(Waypoints::parse(&text, "line.csv").unwrap());
    for k in 0..=300 {
        let t = 3.0 * f64::from(k) / 300.0;
        let (q, qd, qdd) = path.at(t);
        for j in 0..2 {
            assert!((q[j] - (a[j] + b[j] * t)).abs() < 1e-13, "q at {t}");
            // Outside the rows (t ≤ 0, t ≥ 3) it rests: rates inside only.
            if 0 < k && k < 300 {
                assert!((qd[j] - b[j]).abs() < 1e-12, "q̇ at {t}");
                assert!(qdd[j].abs() < 1e-11, "q̈ at {t}");
            }
        }
    }
}

#[test]
fn bad_joint_csvs_and_waypoints_name_the_line_or_key() {
    let err = |r: Result<Waypoints, spacearm_sim::SimError>| r.unwrap_err().to_string();
    let e = err(Waypoints::parse("0, 1, 2\n1, 1\n", "j.csv"));
    assert!(
        e.contains("j.csv:2") && e.contains("expected 3 columns"),
        "{e}"
    );
    let e = err(Waypoints::parse("0, 1\n0, 2\n", "j.csv"));
    assert!(
        e.contains("j.csv:2") && e.contains("does not increase"),
        "{e}"
    );
    let e = err(Waypoints::parse("0, 1\n", "j.csv"));
    assert!(e.contains("j.csv") && e.contains("at least 2"), "{e}");
    let e = err(Waypoints::new(
        "trajectory",
        &[0.0, 1.0, 1.0],
        &vec![vec![0.0]; 3],
        1,
    ));
    assert!(
        e.contains("trajectory.times[2]") && e.contains("does not increase"),
        "{e}"
    );
    let e = err(Waypoints::new(
        "trajectory",
        &[0.0, 1.0],
        &vec![vec![0.0]; 3],
        1,
    ));
    assert!(
        e.contains("trajectory.times") && e.contains("3 waypoints"),
        "{e}"
    );
    let e = err(Waypoints::new(
        "trajectory",
        &[0.0, 1.0],
        &[vec![0.0], vec![0.0, 1.0]],
        1,
    ));
    assert!(
        e.contains("trajectory.waypoints[1]") && e.contains("expected 1"),
        "{e}"
    );
}

/// e(t) of ë + 2ζω ė + ω² e = 0 from e(0) = e0, ė(0) = 0 (0 < ζ ≤ 1).
fn linear_error(e0: f64, omega: f64, zeta: f64, t: f64) -> f64 {
    let decay = (-zeta * omega * t).exp();
    if (zeta - 1.0).abs() < 1e-12 {
        return e0 * (1.0 + omega * t) * decay;
    }
    let wd = omega * (1.0 - zeta * zeta).sqrt();
    e0 * decay * ((wd * t).cos() + zeta * omega / wd * (wd * t).sin())
}

/// Largest |e_j(t) − closed form| over the run of `text` at control period `dt`.
fn deviation(text: &str, urdf: Option<&str>, dt: f64, (omega, zeta): (f64, f64)) -> (f64, f64) {
    let text = text.replace("DT", &dt.to_string());
    let c = case(&text, urdf).unwrap();
    let rec = c.run().unwrap();
    let mut worst: f64 = 0.0;
    let mut e0_max: f64 = 0.0;
    for e in &rec.e {
        e0_max = e0_max.max(e[0].abs());
        for (k, t) in rec.t.iter().enumerate() {
            worst = worst.max((e[k] - linear_error(e[0], omega, zeta, *t)).abs());
        }
    }
    (worst, e0_max)
}

/// With the exact model, the torque held over a control period turns the joint error into the
/// linear ODE's solution up to O(dt): the deviation is small and halves with the period.
fn assert_linear_error_dynamics(text: &str, urdf: Option<&str>, gains: (f64, f64)) {
    let (coarse, e0) = deviation(text, urdf, 0.002, gains);
    let (fine, _) = deviation(text, urdf, 0.001, gains);
    assert!(e0 > 0.04, "a nonzero initial error ({e0})");
    assert!(
        fine < 0.01 * e0,
        "deviation {fine} rad from the closed form (e0 {e0})"
    );
    let ratio = coarse / fine;
    assert!(
        (1.7..2.3).contains(&ratio),
        "first order in dt: {coarse} / {fine} = {ratio}"
    );
}

const PLANAR_CT: &str = r#"
[plant]
base = "fixed"
g = 9.8
[trajectory]
kind = "joint-quintic"
times = [0.0, 2.0]
waypoints = [[0.3, 1.2], [1.0, 0.4]]
[initial]
q = [0.35, 1.15]
[controller]
kind = "computed-torque"
[controller.computed_torque]
natural_frequency = 8.0
damping_ratio = 0.6
[simulation]
duration = 2.0
dt = DT
substeps = 4
"#;

#[test]
fn computed_torque_makes_the_planar_error_obey_the_linear_ode() {
    assert_linear_error_dynamics(PLANAR_CT, None, (8.0, 0.6));
}

const URDF_CT: &str = r#"
[plant]
model = "model.urdf"
base = "fixed"
g = 9.81
[trajectory]
kind = "joint-quintic"
times = [0.0, 2.0]
waypoints = [[0.0, -0.6, 1.4, 0.0, -0.8, 0.0], [0.8, -0.3, 1.0, 0.5, -0.4, 0.6]]
[initial]
q = [0.05, -0.55, 1.35, 0.05, -0.75, 0.05]
[controller]
kind = "computed-torque"
[controller.computed_torque]
natural_frequency = 10.0
damping_ratio = 1.0
[simulation]
duration = 2.0
dt = DT
substeps = 4
"#;

#[test]
fn computed_torque_makes_the_urdf_arms_error_obey_the_linear_ode() {
    assert_linear_error_dynamics(URDF_CT, Some(INDUSTRIAL6), (10.0, 1.0));
}

/// On the free-flying spacecraft started at rest the zero-momentum joint dynamics are the exact
/// model: the same linear error dynamics, though the base drifts under the arm.
#[test]
fn computed_torque_with_the_zero_momentum_dynamics_is_exact_on_a_free_base() {
    let text = r#"
[plant]
model = "model.urdf"
base = "free"
[trajectory]
kind = "joint-quintic"
times = [0.0, 2.0]
waypoints = [[0.0, 0.5, 0.0, 1.0, 0.0, 0.5, 0.0], [0.6, 0.2, 0.4, 1.4, 0.3, 0.2, 0.5]]
[initial]
q = [0.05, 0.45, 0.05, 1.05, 0.05, 0.45, 0.05]
[controller]
kind = "computed-torque"
[controller.computed_torque]
natural_frequency = 10.0
damping_ratio = 0.7
[simulation]
duration = 2.0
dt = DT
substeps = 4
"#;
    assert_linear_error_dynamics(text, Some(SPACECRAFT7), (10.0, 0.7));
    let c = case(&text.replace("DT", "0.01"), Some(SPACECRAFT7)).unwrap();
    let rec = c.run().unwrap();
    assert!(
        rec.base_x.iter().chain(&rec.base_y).any(|x| x.abs() > 1e-4),
        "the base moved"
    );
}

/// A planar arm of three links runs on a joint quintic: the gravity-compensated PID keeps every
/// joint within 0.05 rad of it and ends within 0.02 rad.
#[test]
fn a_three_link_planar_arm_tracks_a_joint_quintic_with_pid_and_gravity_model() {
    let c = case(&example("three-link-joint-space.toml"), None).unwrap();
    assert_eq!(c.plant.sizes().joints, 3);
    let rec = c.run().unwrap();
    for (j, e) in rec.e.iter().enumerate() {
        let peak = e.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        assert!(peak < 0.05, "joint {}: peak error {peak} rad", j + 1);
        assert!(e.last().unwrap().abs() < 0.02, "joint {} final", j + 1);
    }
    // The closed form of the same arm's task-space path is refused, pointing to the others.
    let text = example("three-link-joint-space.toml");
    let i = text.find("[trajectory]").unwrap();
    let j = text.find("[controller]").unwrap();
    let task = format!(
        "{}[ik]\nsolver = \"closed-form\"\n{}",
        &text[..i],
        &text[j..]
    );
    let e = case(&task, None).unwrap_err().to_string();
    assert!(e.contains("ik.solver") && e.contains("\"dls\""), "{e}");
}

/// The URDF arm on computed torque: from 0.05 rad off, the initial error is gone after 1 s
/// (e^{-ωt}(1 + ωt) = 5e-4 of it), and what stays while the quintic moves up to 1.3 rad is the
/// torque held over the 0.01 s period (it lags the reference's jerk by half a period): below
/// 3e-3 rad.
#[test]
fn a_urdf_arm_tracks_a_joint_quintic_with_computed_torque() {
    let c = case(
        &example("industrial6-computed-torque.toml"),
        Some(INDUSTRIAL6),
    )
    .unwrap();
    let rec = c.run().unwrap();
    for e in &rec.e {
        let late = e[100..].iter().fold(0.0f64, |a, x| a.max(x.abs()));
        assert!(late < 3e-3, "error after 1 s: {late} rad");
    }
}

#[test]
fn computed_torque_refuses_keys_that_do_not_apply() {
    let text = |extra: &str| {
        format!("[plant]\nbase = \"free\"\n[controller]\nkind = \"computed-torque\"\n{extra}")
    };
    let msg = |extra: &str| case(&text(extra), None).unwrap_err().to_string();
    // Keys of other kinds are parse errors at their key, listing the kind's own.
    let parse = |extra: &str| {
        let t = text(extra);
        spacearm_sim::load::parse_toml::<Scenario>(std::path::Path::new("ct.toml"), &t)
            .unwrap_err()
            .to_string()
    };
    let e = parse("kp = 10.0\n");
    assert!(
        e.contains("ct.toml:5:6: key controller.kp") && e.contains("computed_torque"),
        "{e}"
    );
    let e = parse("derivative = \"difference\"\n");
    assert!(e.contains("key controller.derivative"), "{e}");
    let e = msg("gravity_model_g = 9.8\n");
    assert!(
        e.contains("controller.gravity_model_g") && e.contains("free-floating"),
        "{e}"
    );
    let e = msg("[controller.computed_torque]\nnatural_frequency = [1.0, 2.0, 3.0]\n");
    assert!(
        e.contains("controller.computed_torque.natural_frequency"),
        "{e}"
    );
    let e = msg("[controller.computed_torque]\ndamping_ratio = -1.0\n");
    assert!(
        e.contains("controller.computed_torque.damping_ratio"),
        "{e}"
    );
    // Waypoints of the wrong size, at their key.
    let text = "[plant]\nbase = \"fixed\"\n[trajectory]\nkind = \"joint-quintic\"\ntimes = [0.0, 1.0]\nwaypoints = [[0.0, 0.0], [1.0]]\n[controller]\nkind = \"pid\"\n";
    let e = case(text, None).unwrap_err().to_string();
    assert!(
        e.contains("trajectory.waypoints[1]") && e.contains("expected 2"),
        "{e}"
    );
    // Angles no run means (the first waypoint is where the arm starts), at their waypoint.
    let far = text.replace("[1.0]]", "[1.0, 1e300]]");
    let e = case(&far, None).unwrap_err().to_string();
    assert!(
        e.contains("trajectory.waypoints[1]") && e.contains("within"),
        "{e}"
    );
}

/// A scenario and the one CSV it names, served from memory.
struct OneCsv(&'static str);

impl spacearm_sim::load::Files for OneCsv {
    fn read(&self, path: &std::path::Path) -> anyhow::Result<String> {
        assert!(path.ends_with("joints.csv"), "{}", path.display());
        Ok(self.0.to_string())
    }
}

const THREE_LINKS: &str = r#"
[plant]
base = "fixed"
g = 9.8
[plant.arm]
[[plant.arm.links]]
a = 0.5
b = 0.5
mass = 4.0
inertia = 0.333
[[plant.arm.links]]
a = 0.4
b = 0.4
mass = 3.0
inertia = 0.16
[[plant.arm.links]]
a = 0.25
b = 0.25
mass = 1.0
inertia = 0.02
[trajectory]
kind = "joint-csv"
file = "joints.csv"
[initial]
qd = [0.2, -0.1, 0.2]
[controller]
kind = "computed-torque"
[simulation]
duration = 2.0
"#;

/// Through the scenario loader: a joint CSV of straight lines gives those lines as the 3-link
/// arm's reference at every sample, and computed torque holds the arm on them: started on them,
/// the error is only the held torque missing how the Coriolis torques change within a period
/// as the arm moves (2e-4 rad at dt = 0.01 s), and it shrinks with the period.
#[test]
fn a_joint_csv_drives_a_three_link_arm_through_the_loader() {
    // From t = -1, so that the run starts inside the rows, on the lines' rates.
    let csv = "t, q1, q2, q3\n-1, -0.1, 0.6, -0.4\n1, 0.3, 0.4, 0.0\n2, 0.5, 0.3, 0.2\n";
    let path = std::path::Path::new("/nowhere/three.toml");
    let c = spacearm_sim::load::case_from_text(&OneCsv(csv), path, THREE_LINKS).unwrap();
    for (t, q) in c.reference.t.iter().zip(&c.reference.q) {
        let line = [0.1 + 0.2 * t, 0.5 - 0.1 * t, -0.2 + 0.2 * t];
        for j in 0..3 {
            assert!((q[j] - line[j]).abs() < 1e-12, "q_d{} at {t}", j + 1);
        }
    }
    // Until the end row, where the reference stops at once.
    let peak = |c: &Case| {
        let rec = c.run().unwrap();
        let last = rec.t.iter().position(|t| *t >= 2.0 - 1e-9).unwrap();
        rec.e
            .iter()
            .flat_map(|e| &e[..last])
            .fold(0.0f64, |a, x| a.max(x.abs()))
    };
    let coarse = peak(&c);
    let fine_text = format!("{THREE_LINKS}dt = 0.005\n");
    let fine = peak(&spacearm_sim::load::case_from_text(&OneCsv(csv), path, &fine_text).unwrap());
    assert!(coarse < 1e-3, "{coarse}");
    assert!(
        fine < 0.6 * coarse,
        "{fine} at dt = 0.005 s against {coarse} at 0.01 s"
    );
    // Two joint columns for three joints: an error at trajectory.file naming both.
    let two = "0, 0.1, 0.5\n1, 0.3, 0.4\n";
    let e = spacearm_sim::load::case_from_text(&OneCsv(two), path, THREE_LINKS)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("trajectory.file") && e.contains("2 joint columns") && e.contains("3 joints"),
        "{e}"
    );
}

/// With every default (ω_n = 10 rad/s, ζ = 1, the plant's own g) computed torque tracks the
/// paper's circle on the ground and, with the zero-momentum model, on the free-floating base.
/// The arm starts at rest while the circle starts moving, so the error is the linear ODE's from
/// ė(0) = q̇_d(0): e(t) = ė(0)·t·e^{−ωt} (peak 5 mrad), within 0.6 mrad — what the torque held
/// over the 0.01 s period leaves (it halves with dt: 0.51, 0.25, 0.13 mrad at 10, 5, 2.5 ms on
/// the free base); after 1 s every joint is within 1 mrad of the circle's reference.
#[test]
fn computed_torque_defaults_track_the_papers_circle() {
    for base in ["fixed", "free"] {
        let text =
            format!("[plant]\nbase = \"{base}\"\n[controller]\nkind = \"computed-torque\"\n");
        let c = case(&text, None).unwrap();
        let rec = c.run().unwrap();
        let start = &c.reference.qd[0];
        assert!(
            start.iter().any(|v| v.abs() > 0.05),
            "the circle starts moving: {start:?}"
        );
        for (j, e) in rec.e.iter().enumerate() {
            let edot0 = start[j];
            for (k, t) in rec.t.iter().enumerate() {
                let linear = edot0 * t * (-10.0 * t).exp();
                let off = (e[k] - linear).abs();
                assert!(
                    off < 6e-4,
                    "{base} base, joint {} at {t} s: {} against {linear}",
                    j + 1,
                    e[k]
                );
                if *t > 1.0 {
                    assert!(e[k].abs() < 1e-3, "{base} base, joint {} at {t} s", j + 1);
                }
            }
        }
    }
}
