//! The pieces a closed loop is made of, each against mathematics it must satisfy: the task
//! paths against their closed forms and their own derivatives, the spline's exactness and order,
//! the PID's sums, gravity compensation against the potential energy, the metrics on signals
//! whose RMS and mean are known.

use nalgebra::Vector2;
use proptest::prelude::*;
use spacearm_model::{Model, Mount};
use spacearm_sim::Metrics;
use spacearm_sim::controller::{Command, Controller, ErrorRate, GravityModel, Measurement};
use spacearm_sim::controllers::pid::law::Pid;
use spacearm_sim::record::Record;
use spacearm_sim::trajectory::{Samples, Trajectory};

/// Central difference of the position: what the reported velocity must agree with.
fn fd_velocity(path: &Trajectory, t: f64) -> Vector2<f64> {
    let h = 1e-6;
    (path.sample(t + h).p - path.sample(t - h).p) / (2.0 * h)
}

fn circle(period: f64, phase: f64) -> Trajectory {
    Trajectory::Circle {
        center: Vector2::new(0.85, -0.1),
        radius: 0.28,
        period,
        phase,
    }
}

#[test]
fn the_paper_circle_is_eq_9() {
    let path = Trajectory::paper_circle();
    for t in [0.0, 1.3, 2.5, 7.77, 10.0] {
        let w = std::f64::consts::PI / 5.0;
        let s = path.sample(t);
        let want = Vector2::new(0.85 + 0.28 * (w * t).cos(), 0.28 * (w * t).sin());
        assert!((s.p - want).norm() < 1e-15, "t = {t}");
    }
}

proptest! {
    #[test]
    fn circles_stay_on_their_circle_and_report_their_own_derivative(
        t in -20.0..20.0f64,
        period in prop_oneof![2.0..30.0f64, -30.0..-2.0f64],
        phase in -3.2..3.2f64,
    ) {
        let path = circle(period, phase);
        let s = path.sample(t);
        let c = Vector2::new(0.85, -0.1);
        let r = s.p - c;
        prop_assert!((r.norm() - 0.28).abs() < 1e-12);
        prop_assert!((s.v - fd_velocity(&path, t)).norm() < 1e-7);
        // Speed r·|ω|, tangent to the circle, turning with the sign of the period.
        let w = std::f64::consts::TAU / period;
        prop_assert!((s.v.norm() - 0.28 * w.abs()).abs() < 1e-12);
        prop_assert!(r.dot(&s.v).abs() < 1e-12);
        prop_assert!((r.perp(&s.v) > 0.0) == (period > 0.0));
        prop_assert!((path.sample(t + period).p - s.p).norm() < 1e-12);
    }

    #[test]
    fn quintic_moves_are_rest_to_rest_and_report_their_own_derivative(
        from in (-1.0..1.0f64, -1.0..1.0f64),
        to in (-1.0..1.0f64, -1.0..1.0f64),
        start in 0.0..3.0f64,
        duration in 0.5..5.0f64,
        s in 0.001..0.999f64,
    ) {
        let (from, to) = (Vector2::new(from.0, from.1), Vector2::new(to.0, to.1));
        let path = Trajectory::PointToPoint { from, to, start, duration };
        let t = start + s * duration;
        let d = (to - from).norm();
        prop_assert!((path.sample(start).p - from).norm() < 1e-15);
        prop_assert!((path.sample(start + duration).p - to).norm() < 1e-12);
        for rest in [start - 1.0, start, start + duration, start + duration + 1.0] {
            prop_assert!(path.sample(rest).v.norm() < 1e-12);
        }
        prop_assert!((path.sample(t).v - fd_velocity(&path, t)).norm() < 1e-7 * (1.0 + d));
        // On the segment, moving forward, fastest at mid-time: 15/8 of the mean speed.
        let p = path.sample(t).p;
        prop_assert!(((p - from).norm() + (to - p).norm() - d).abs() < 1e-12);
        prop_assert!(path.sample(t).v.dot(&(to - from)) >= 0.0);
        let peak = path.sample(start + duration / 2.0).v.norm();
        prop_assert!((peak - 15.0 / 8.0 * d / duration).abs() < 1e-12 * (1.0 + d));
        prop_assert!(path.sample(t).v.norm() <= peak + 1e-12);
    }
}

fn samples(rows: &[(f64, f64, f64)]) -> Trajectory {
    Trajectory::Samples(Samples::new(rows, "test.csv").unwrap())
}

#[test]
fn the_spline_passes_through_its_samples_and_reproduces_straight_lines() {
    // Uneven spacing: Catmull–Rom tangents of a line are its slope, so the spline is the line.
    let ts = [0.0, 0.3, 1.0, 1.1, 2.5, 4.0];
    let line = |t: f64| Vector2::new(0.4 + 0.2 * t, -0.3 * t);
    let rows: Vec<_> = ts.iter().map(|&t| (t, line(t).x, line(t).y)).collect();
    let path = samples(&rows);
    for &t in &ts[1..ts.len() - 1] {
        assert!((path.sample(t).p - line(t)).norm() < 1e-15, "t = {t}");
    }
    for k in 0..=400 {
        let t = 4.0 * k as f64 / 400.0;
        let s = path.sample(t);
        assert!((s.p - line(t)).norm() < 1e-14, "t = {t}");
        if t > 0.0 && t < 4.0 {
            assert!((s.v - Vector2::new(0.2, -0.3)).norm() < 1e-13, "t = {t}");
        }
    }
    // Outside the samples the end effector rests at the end points.
    assert_eq!(path.sample(-1.0).p, line(0.0));
    assert_eq!(path.sample(9.0).p, line(4.0));
    assert_eq!(path.sample(9.0).v, Vector2::zeros());
}

#[test]
fn the_spline_is_continuously_differentiable_and_reports_its_own_derivative() {
    let rows: Vec<_> = (0..12)
        .map(|k| {
            let t = k as f64 * 0.5 + 0.1 * (k as f64).sin();
            (t, t.cos(), (2.0 * t).sin())
        })
        .collect();
    let path = samples(&rows);
    for pair in rows.windows(2) {
        let mid = 0.5 * (pair[0].0 + pair[1].0);
        assert!((path.sample(mid).v - fd_velocity(&path, mid)).norm() < 1e-7);
    }
    // C¹ at the knots: the velocity from both sides agrees.
    for &(t, _, _) in &rows[1..rows.len() - 1] {
        let h = 1e-9;
        assert!((path.sample(t - h).v - path.sample(t + h).v).norm() < 1e-6);
    }
}

#[test]
fn the_spline_of_a_sampled_circle_converges_at_third_order_inside() {
    // Interpolation error on the interior intervals (one-sided end tangents excluded).
    let error = |n: usize| {
        let path = circle(10.0, 0.0);
        let h = 10.0 / n as f64;
        let rows: Vec<_> = (0..=n)
            .map(|k| {
                let p = path.sample(k as f64 * h).p;
                (k as f64 * h, p.x, p.y)
            })
            .collect();
        let spline = samples(&rows);
        (0..=1000)
            .map(|k| h + (10.0 - 2.0 * h) * k as f64 / 1000.0)
            .map(|t| (spline.sample(t).p - path.sample(t).p).norm())
            .fold(0.0, f64::max)
    };
    let (coarse, fine) = (error(40), error(80));
    let order = (coarse / fine).log2();
    assert!(order > 2.8, "order {order} ({coarse:e} -> {fine:e})");
}

#[test]
fn bad_samples_name_their_row() {
    let err = |rows: &[(f64, f64, f64)]| Samples::new(rows, "path.csv").unwrap_err().to_string();
    assert!(err(&[(0.0, 0.0, 0.0)]).contains("at least 2"));
    let e = err(&[(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 1.0, 0.0)]);
    assert!(
        e.contains("path.csv row 3") && e.contains("does not increase"),
        "{e}"
    );
    let e = err(&[(0.0, 0.0, 0.0), (1.0, f64::NAN, 0.0)]);
    assert!(
        e.contains("path.csv row 2") && e.contains("not finite"),
        "{e}"
    );
}

/// The same three samples written five ways read the same: commas, whitespace, a quoted
/// header (CSV's quoting, read by the csv crate), comments, indented comments and blank lines;
/// a bad field names its line, counted in the file.
#[test]
fn csv_samples_read_alike_however_the_file_is_written() {
    let want: Vec<(f64, f64, f64)> = vec![(0.0, 1.0, 0.5), (0.5, 1.1, 0.4), (1.0, 1.2, 0.3)];
    for text in [
        "0,1,0.5\n0.5,1.1,0.4\n1,1.2,0.3\n",
        "t x y\n0 1 0.5\n0.5   1.1 0.4\n1\t1.2 0.3\n",
        "\"t\",\"x\",\"y\"\n0, 1, 0.5\n\n0.5,1.1,0.4\n1,1.2,0.3",
        "# a path\n0,1,0.5\n   # indented\n0.5,1.1,0.4\n\n1,1.2,0.3\n",
        "0,1,0.5\r\n0.5,1.1,0.4\r\n1,1.2,0.3\r\n",
    ] {
        let s = Samples::parse(text, "p.csv").unwrap_or_else(|e| panic!("{text:?}: {e}"));
        assert_eq!(s.rows().collect::<Vec<_>>(), want, "{text:?}");
    }
    let e = Samples::parse("t,x,y\n0,1,0.5\n\n0.5,abc,0.4\n", "p.csv")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("p.csv:4") && e.contains("column 2") && e.contains("abc"),
        "{e}"
    );
    let e = Samples::parse("# c\n\n0,1,0.5\n  # d\n# e\n0.5,1,x\n", "p.csv")
        .unwrap_err()
        .to_string();
    assert!(e.contains("p.csv:6") && e.contains("column 3"), "{e}");
}

// ---------------------------------------------------------------- controllers

/// Run `controller` for `samples` samples of period dt against a fixed measurement generator.
fn run_controller<C: Controller>(
    controller: &C,
    dt: f64,
    samples: usize,
    measure: impl Fn(f64) -> ([f64; 2], [f64; 2], [f64; 2], [f64; 2]),
) -> Vec<[f64; 2]> {
    let mut state = controller.new_state();
    let signals = controller.signals();
    let mut tau = [0.0; 2];
    let mut per_joint = vec![0.0; 2 * signals.per_joint.len()];
    let mut scalar = vec![0.0; signals.scalar.len()];
    (0..samples)
        .map(|k| {
            let t = k as f64 * dt;
            let (q_des, qd_des, q, qd) = measure(t);
            let m = Measurement {
                t,
                dt,
                q_des: &q_des,
                qd_des: &qd_des,
                qdd_des: &[0.0; 2],
                q: &q,
                qd: &qd,
            };
            let mut cmd = Command {
                tau: &mut tau,
                per_joint: &mut per_joint,
                scalar: &mut scalar,
            };
            controller.update(&mut state, &m, &mut cmd).unwrap();
            tau
        })
        .collect()
}

fn pid(kp: f64, ki: f64, kd: f64, derivative: ErrorRate, gravity: Option<GravityModel>) -> Pid {
    Pid {
        kp: vec![kp; 2],
        ki: vec![ki; 2],
        kd: vec![kd; 2],
        derivative,
        gravity,
    }
}

#[test]
fn pid_on_a_constant_error_integrates_by_the_rectangle_rule() {
    let (e, dt) = ([0.2, -0.05], 0.01);
    let c = pid(250.0, 3.0, 50.0, ErrorRate::Rate, None);
    let tau = run_controller(&c, dt, 200, |_| (e, [0.0; 2], [0.0; 2], [0.0; 2]));
    for (k, t) in tau.iter().enumerate() {
        for j in 0..2 {
            // The current sample is included: after k + 1 samples ∫e = (k + 1)·e·dt.
            let want = 250.0 * e[j] + 3.0 * e[j] * dt * (k + 1) as f64;
            assert!((t[j] - want).abs() < 1e-12 * want.abs().max(1.0), "k = {k}");
        }
    }
}

#[test]
fn the_two_error_rates_agree_on_a_ramp() {
    // e(t) = a·t: the measured rate is a; the backward difference is exactly a after one sample.
    let a = [0.3, -1.1];
    let measure = |t: f64| ([a[0] * t, a[1] * t], a, [0.0; 2], [0.0; 2]);
    let kd_only = |rate| pid(0.0, 0.0, 2.0, rate, None);
    let by_rate = run_controller(&kd_only(ErrorRate::Rate), 0.01, 50, measure);
    let by_difference = run_controller(&kd_only(ErrorRate::Difference), 0.01, 50, measure);
    assert_eq!(
        by_difference[0],
        [0.0, 0.0],
        "no previous sample at the first"
    );
    for k in 1..50 {
        for j in 0..2 {
            assert!((by_rate[k][j] - 2.0 * a[j]).abs() < 1e-15);
            assert!((by_difference[k][j] - 2.0 * a[j]).abs() < 1e-9, "k = {k}");
        }
    }
}

proptest! {
    #[test]
    fn gravity_compensation_is_the_gradient_of_the_potential_and_linear_in_g(
        q1 in -3.2..3.2f64,
        q2 in -3.2..3.2f64,
        g in 0.0..12.0f64,
    ) {
        let plant = Model::paper_table4(Mount::Fixed { g });
        let c = pid(0.0, 0.0, 0.0, ErrorRate::Rate, Some(GravityModel::new(&plant, g).unwrap()));
        let q = [q1, q2];
        let tau = run_controller(&c, 0.01, 1, |_| (q, [0.0; 2], q, [0.0; 2]))[0];
        // τ holds the arm still, so it must equal ∂V/∂q.
        let mut d = plant.data();
        let h = 1e-6;
        for j in 0..2 {
            let (mut up, mut down) = (q, q);
            up[j] += h;
            down[j] -= h;
            let dv = (plant.potential_energy(&mut d, &up).unwrap()
                - plant.potential_energy(&mut d, &down).unwrap())
                / (2.0 * h);
            prop_assert!((tau[j] - dv).abs() < 1e-6 * (1.0 + dv.abs()), "{} vs {dv}", tau[j]);
        }
        // A model of any other gravity scales the same torques.
        let unit = pid(0.0, 0.0, 0.0, ErrorRate::Rate, Some(GravityModel::new(&plant, 1.0).unwrap()));
        let tau1 = run_controller(&unit, 0.01, 1, |_| (q, [0.0; 2], q, [0.0; 2]))[0];
        for j in 0..2 {
            prop_assert!((tau[j] - g * tau1[j]).abs() < 1e-12 * (1.0 + tau[j].abs()));
        }
    }
}

#[test]
fn a_ground_model_on_a_free_floating_plant_still_compensates_its_own_gravity() {
    // The paper's point: the model knows nothing of orbit, so it pushes with the ground's G(q).
    let ground = Model::paper_table4(Mount::Fixed { g: 9.8 });
    let orbit = Model::paper_table4(Mount::FreeFloating);
    let q = [0.4, -1.0];
    let run = |plant: &Model| {
        let c = pid(
            0.0,
            0.0,
            0.0,
            ErrorRate::Rate,
            Some(GravityModel::new(plant, 9.8).unwrap()),
        );
        run_controller(&c, 0.01, 1, |_| (q, [0.0; 2], q, [0.0; 2]))[0]
    };
    assert_eq!(run(&ground), run(&orbit));
    assert!(run(&orbit)[0].abs() > 1.0);
}

// ---------------------------------------------------------------- metrics

fn record(t: &[f64], e: impl Fn(f64) -> [f64; 2], task: impl Fn(f64) -> [f64; 2]) -> Record {
    let mut rec = Record::with_capacity(
        2,
        t.len(),
        false,
        spacearm_sim::controller::Signals {
            per_joint: spacearm_sim::controller::GAINS,
            scalar: &[],
        },
    );
    for &t in t {
        rec.t.push(t);
        let e = e(t);
        for (j, &ej) in e.iter().enumerate() {
            rec.q_des[j].push(ej);
            rec.q[j].push(0.0);
            rec.e[j].push(ej);
            rec.tau[j].push(100.0 * ej);
            rec.joint_signals[0].values[j].push(250.0);
            rec.joint_signals[1].values[j].push(1.0);
            rec.joint_signals[2].values[j].push(50.0);
        }
        let p = task(t);
        rec.x_des.push(p[0]);
        rec.y_des.push(p[1]);
        rec.x.push(0.0);
        rec.y.push(0.0);
    }
    rec
}

#[test]
fn metrics_of_signals_with_known_rms_maximum_and_final_mean() {
    // 10 s at 0.01 s; a sine over whole periods has RMS A/√2 (sampled: exactly A·√(500/1001)).
    let t: Vec<f64> = (0..=1000).map(|k| k as f64 * 0.01).collect();
    let w = std::f64::consts::TAU / 2.0;
    let rec = record(
        &t,
        |t| [0.3 * (w * t).sin(), if t >= 9.0 { -0.02 } else { 0.5 }],
        |_| [0.3, 0.4],
    );
    let m = Metrics::of(&rec);
    assert!((m.rms_joint_error[0] - 0.3 * (500.0f64 / 1001.0).sqrt()).abs() < 1e-12);
    assert!((m.max_joint_error[0] - 0.3).abs() < 1e-12);
    assert!((m.max_joint_error[1] - 0.5).abs() < 1e-15);
    // The final window is the last second, samples at 9.00 … 10.00 included.
    assert!((m.final_joint_error[1] - 0.02).abs() < 1e-15);
    assert!(
        (m.rms_torque[1] - 100.0 * ((900.0 * 0.25 + 101.0 * 4e-4) / 1001.0f64).sqrt()).abs() < 1e-9
    );
    assert!((m.max_abs_torque[0] - 30.0).abs() < 1e-9);
    // The task error is a distance: the 3-4-5 triangle.
    assert!((m.rms_task_error - 0.5).abs() < 1e-15 && (m.final_task_error - 0.5).abs() < 1e-15);
    assert_eq!(m.kp_range[0], [250.0, 250.0]);
    assert_eq!(m.base_displacement, None);
}

// ---------------------------------------------------------------- verdicts

#[test]
fn each_claim_answers_to_its_own_numbers_and_to_no_others() {
    use spacearm_sim::paper::{PaperResults, TRACK_TOLERANCE, judge};
    let t: Vec<f64> = (0..=100).map(|k| k as f64 * 0.1).collect();
    let base = Metrics::of(&record(&t, |_| [0.0; 2], |_| [0.0; 2]));
    let with = |rms: f64, fin: f64, torque: f64| Metrics {
        rms_joint_error: vec![rms; 2],
        final_joint_error: vec![fin; 2],
        rms_torque: vec![torque, torque / 3.0],
        ..base.clone()
    };
    // A world in which the paper is right on every count.
    let ideal = [
        with(0.004, 0.001, 30.0), // PID, ground
        with(0.12, 0.14, 2.0),    // PID, space: steady-state error
        with(0.003, 0.001, 28.0), // fuzzy, ground
        with(0.002, 0.001, 0.6),  // fuzzy, space
        with(0.003, 0.001, 14.0), // fuzzy, g = 4.9
        with(0.003, 0.001, 3.0),  // fuzzy, g = 1.0
    ];
    let failing = |m: &[Metrics; 6]| -> Vec<&'static str> {
        let r = PaperResults {
            pid_ground: &m[0],
            pid_space: &m[1],
            fuzzy_ground: &m[2],
            fuzzy_space: &m[3],
            fuzzy_g49: &m[4],
            fuzzy_g10: &m[5],
        };
        let claims = judge(&r);
        assert!(claims.iter().all(|c| !c.evidence.is_empty()));
        claims.iter().filter(|c| !c.holds).map(|c| c.id).collect()
    };
    assert!(failing(&ideal).is_empty(), "{:?}", failing(&ideal));
    let above = 1.5 * TRACK_TOLERANCE;
    let cases: [(usize, Metrics, &str); 6] = [
        (0, with(above, 0.001, 30.0), "C1"),
        (1, with(0.12, 0.005, 2.0), "C2"),
        (2, with(0.003, above, 28.0), "C3"),
        (3, with(0.002, 0.001, 31.0), "C4"),
        (4, with(0.003, 0.001, 29.0), "C5"),
        (0, with(0.001, 0.001, 30.0), "C6"),
    ];
    for (slot, metrics, claim) in cases {
        let mut world = ideal.clone();
        world[slot] = metrics;
        assert_eq!(failing(&world), vec![claim]);
    }
}

mod sweep_grid {
    use proptest::prelude::*;
    use spacearm_sim::sweep::{Axis, MAX_RUNS, SweepGrid};

    fn axis(key: &str, n: usize) -> Axis {
        Axis {
            key: key.into(),
            values: (0..n).map(|i| toml::Value::Integer(i as i64)).collect(),
        }
    }

    proptest! {
        /// Every combination appears once, the first axis varies slowest, and the count is the
        /// product of the axes' lengths.
        #[test]
        fn combinations_enumerate_the_grid_in_order(lens in prop::collection::vec(1..5usize, 1..4)) {
            let axes: Vec<Axis> = lens.iter().enumerate().map(|(i, &n)| axis(&format!("k{i}"), n)).collect();
            let grid = SweepGrid::new(axes).unwrap();
            prop_assert_eq!(grid.runs(), lens.iter().product::<usize>());
            let picks: Vec<Vec<i64>> = (0..grid.runs())
                .map(|k| grid.combination(k).iter().map(|(_, v)| v.as_integer().unwrap()).collect())
                .collect();
            let mut sorted = picks.clone();
            sorted.sort();
            sorted.dedup();
            prop_assert_eq!(&sorted, &picks, "lexicographic (first axis slowest) and distinct");
        }
    }

    #[test]
    fn grids_that_wrap_repeat_or_nest_are_refused() {
        // 2^64 combinations wrap to 0 in unchecked arithmetic.
        let many: Vec<Axis> = (0..64).map(|i| axis(&format!("k{i}"), 2)).collect();
        assert!(
            SweepGrid::new(many)
                .unwrap_err()
                .to_string()
                .contains("combinations")
        );
        let big = vec![axis("a", MAX_RUNS), axis("b", 2)];
        assert!(SweepGrid::new(big).is_err());
        assert!(SweepGrid::new(vec![axis("a", MAX_RUNS)]).is_ok());
        assert!(SweepGrid::new(vec![axis("plant.g", 2), axis("plant.g", 1)]).is_err());
        assert!(SweepGrid::new(vec![axis("plant", 2), axis("plant.g", 1)]).is_err());
        assert!(SweepGrid::new(vec![axis("plant.g", 2), axis("plant.gg", 1)]).is_ok());
        assert!(SweepGrid::new(vec![axis("plant.g", 0)]).is_err());
    }

    /// A key has one normal form, the one `set_key` reads: two spellings of it are one key
    /// given twice, and an entry of a list key lies inside that key.
    #[test]
    fn one_key_in_two_spellings_is_one_key_given_twice() {
        use spacearm_sim::load::{get_key, normal_key, set_key};
        assert_eq!(normal_key(" plant . g ").unwrap(), "plant.g");
        assert_eq!(
            normal_key("controller.kp [ 1 ]").unwrap(),
            "controller.kp[1]"
        );
        assert!(normal_key("plant..g").is_err() && normal_key("").is_err());
        let mut t = toml::Table::new();
        set_key(&mut t, "controller.kp", toml::Value::from(vec![1.0, 2.0])).unwrap();
        set_key(&mut t, " controller . kp [ 1 ]", toml::Value::from(5.0)).unwrap();
        assert_eq!(
            get_key(&t, "controller.kp[1]"),
            Some(&toml::Value::from(5.0))
        );
        let twice = SweepGrid::new(vec![axis("plant.g", 1), axis(" plant. g", 1)]);
        assert!(
            twice
                .unwrap_err()
                .to_string()
                .contains("plant.g: given twice")
        );
        let inside = SweepGrid::new(vec![axis("controller.kp", 1), axis("controller.kp[1]", 1)]);
        assert!(inside.unwrap_err().to_string().contains("lies inside"));
        let grid = SweepGrid::new(vec![axis(" plant . g", 2)]).unwrap();
        assert_eq!(grid.axes()[0].key, "plant.g");
    }
}

mod perturbation_and_noise {
    use spacearm_model::{Arm, Link};
    use spacearm_sim::scenario::{BodyScales, Perturbation, Resources, Scenario};

    #[test]
    fn a_payload_merges_into_the_last_link_with_its_mass_centroid_and_inertia() {
        let arm = Arm::paper_table4();
        let p = Perturbation {
            payload_mass: 5.0,
            ..Perturbation::default()
        };
        let heavy = p.apply(&arm).unwrap();
        let (before, after): (&Link, &Link) =
            (arm.links.last().unwrap(), heavy.links.last().unwrap());
        let l = before.length();
        assert_eq!(after.length(), l, "the link keeps its length");
        assert_eq!(after.mass, before.mass + 5.0);
        // First moment about the joint: m a + m_p l.
        assert!((after.mass * after.a - (before.mass * before.a + 5.0 * l)).abs() < 1e-12);
        // Inertia about the joint: I + m a² + m_p l², whatever the centroid.
        let about_joint = |k: &Link| k.inertia + k.mass * k.a * k.a;
        assert!((about_joint(after) - (about_joint(before) + 5.0 * l * l)).abs() < 1e-12);
        assert_eq!(
            heavy.links[0], arm.links[0],
            "only the last link carries it"
        );
    }

    #[test]
    fn scaling_scales_every_body_and_the_controller_keeps_the_nominal_arm() {
        let text = |extra: &str| {
            format!("[plant]\nbase = \"free\"\n{extra}[controller]\nkind = \"adrc\"\n")
        };
        let build = |t: &str| {
            let s: Scenario = toml::from_str(t).unwrap();
            s.build("t", &Resources::default()).unwrap()
        };
        let nominal = build(&text(""));
        let heavy = build(&text(
            "[plant.perturbation]\nmass_scale = 1.2\ninertia_scale = 0.8\n",
        ));
        for (a, b) in nominal
            .plant
            .planar()
            .unwrap()
            .arm()
            .links
            .iter()
            .zip(&heavy.plant.planar().unwrap().arm().links)
        {
            assert!(
                (b.mass - 1.2 * a.mass).abs() < 1e-12
                    && (b.inertia - 0.8 * a.inertia).abs() < 1e-12
            );
        }
        // b0 comes from the nominal arm: the same in both resolved scenarios.
        assert_eq!(
            nominal
                .resolved
                .controller
                .get::<spacearm_sim::controllers::adrc::AdrcSpec>(),
            heavy
                .resolved
                .controller
                .get::<spacearm_sim::controllers::adrc::AdrcSpec>()
        );
        assert_eq!(heavy.resolved.plant.arm, nominal.resolved.plant.arm);
    }

    #[test]
    fn inertia_scale_may_be_one_factor_per_link_then_the_base() {
        let arm = Arm::paper_table4();
        let p = |k: BodyScales| Perturbation {
            inertia_scale: k,
            ..Perturbation::default()
        };
        let scaled = p(BodyScales::PerBody(vec![0.5, 2.0, 1.5]))
            .apply(&arm)
            .unwrap();
        assert_eq!(scaled.links[0].inertia, 0.5 * arm.links[0].inertia);
        assert_eq!(scaled.links[1].inertia, 2.0 * arm.links[1].inertia);
        let (b0, b1) = (arm.base.as_ref().unwrap(), scaled.base.as_ref().unwrap());
        assert_eq!(b1.inertia, 1.5 * b0.inertia);
        assert_eq!(b1.mass, b0.mass, "masses untouched");
        // One factor for every body is the same as the list of it.
        assert_eq!(
            p(BodyScales::All(1.2)).apply(&arm).unwrap(),
            p(BodyScales::PerBody(vec![1.2; 3])).apply(&arm).unwrap()
        );
        let err = p(BodyScales::PerBody(vec![1.0, 1.0]))
            .apply(&arm)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("plant.perturbation.inertia_scale")
                && err.contains("2 values, expected one number or 3"),
            "{err}"
        );
        let err = p(BodyScales::PerBody(vec![1.0, -1.0, 1.0]))
            .apply(&arm)
            .unwrap_err()
            .to_string();
        assert!(err.contains("expected a positive number"), "{err}");
        // From a scenario: a list in TOML.
        let t = "[plant]\nbase = \"free\"\n[plant.perturbation]\ninertia_scale = [0.5, 2.0, 1.5]\n[controller]\nkind = \"pid\"\n";
        let s: Scenario = toml::from_str(t).unwrap();
        let built = s.build("t", &Resources::default()).unwrap();
        assert_eq!(built.plant.planar().unwrap().arm(), &scaled);
    }

    #[test]
    fn sensor_noise_reaches_the_controller_but_not_the_record_of_the_motion() {
        let run = |sensor: &str| {
            let t = format!(
                "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid-gravity\"\n{sensor}[simulation]\nduration = 1.0\n"
            );
            let s: Scenario = toml::from_str(&t).unwrap();
            s.build("t", &Resources::default()).unwrap().run().unwrap()
        };
        let clean = run("");
        assert_eq!(
            run("[sensor]\nq_noise = 0.0\n"),
            clean,
            "zero noise is no noise"
        );
        let noisy = run("[sensor]\nq_noise = 1e-3\nseed = 4\n");
        assert_eq!(
            noisy,
            run("[sensor]\nq_noise = 1e-3\nseed = 4\n"),
            "a seed fixes the run"
        );
        assert_ne!(noisy.tau, clean.tau, "the controller saw the noise");
        // The record keeps the true motion: e = q_d − q with the true q, and the motion is as
        // smooth as the clean run's (recorded noise would make second differences of several
        // times 1e-3).
        let jumps = |q: &[f64]| {
            q.windows(3)
                .map(|w| (w[2] - 2.0 * w[1] + w[0]).abs())
                .fold(0.0, f64::max)
        };
        let (j_noisy, j_clean) = (jumps(&noisy.q[0]), jumps(&clean.q[0]));
        assert!(
            j_noisy < 2.0 * j_clean && j_noisy < 5e-4,
            "second differences {j_noisy} vs {j_clean}"
        );
        for k in 0..noisy.len() {
            assert_eq!(noisy.e[0][k], noisy.q_des[0][k] - noisy.q[0][k]);
        }
    }
}
