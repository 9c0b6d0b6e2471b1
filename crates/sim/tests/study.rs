//! The study: its knobs, its score, its budget, and the shipped presets re-derived.

use spacearm_sim::Metrics;
use spacearm_sim::study::{
    self, Budget, Contender, Environment, Presets, Score, Variant, chattering, cost, resolved_start,
};
use spacearm_sim::tune::CmaEs;

#[test]
fn every_knob_reads_back_what_was_set_and_stays_inside_its_box() {
    let budget = Budget::default();
    for c in Contender::ALL {
        let (start, joints) = resolved_start(c, &budget).unwrap();
        let knobs = c.knobs(joints);
        // A value inside the box, distinct per knob, so that a knob writing another's field
        // is caught below.
        let value = |i: usize, k: &study::Knob| {
            let (lo, hi) = k.bounds;
            lo * (hi / lo).powf((i as f64 + 1.0) / (knobs.len() as f64 + 2.0))
        };
        let set: Vec<(&study::Knob, f64)> = knobs
            .iter()
            .enumerate()
            .map(|(i, k)| (k, value(i, k)))
            .collect();
        for k in &knobs {
            let (lo, hi) = k.bounds;
            assert!(0.0 < lo && lo < hi, "{c:?} {k:?}");
        }
        let spec = study::with_knobs(&start, &set).unwrap();
        for (i, k) in knobs.iter().enumerate() {
            assert_eq!(k.get(&spec), Some(value(i, k)), "{c:?} {}", k.key);
        }
        // The controller so set is one the scenario layer accepts.
        let s = study::scenario(
            c.name(),
            &spec,
            &budget.torque_limit,
            Environment::Ground,
            Variant::Nominal,
        );
        s.build(c.name(), &Default::default()).unwrap();
    }
}

#[test]
fn chattering_counts_the_sign_changes_of_a_sine() {
    // sin(2π f t) over T seconds changes sign 2 f T times (sampled off its zeros).
    let signals = spacearm_sim::controller::Signals {
        per_joint: &[],
        scalar: &[],
    };
    let mut rec = spacearm_sim::Record::with_capacity(2, 1001, false, signals);
    let (f, dt) = (3.0, 0.01);
    for k in 0..1001 {
        let t = k as f64 * dt;
        rec.t.push(t);
        rec.tau[0].push((2.0 * std::f64::consts::PI * f * (t + dt / 2.0)).sin());
        rec.tau[1].push(1.0);
    }
    assert!(
        (chattering(&rec) - 2.0 * f).abs() < 0.11,
        "{}",
        chattering(&rec)
    );
}

/// A record of `samples` samples at 0.01 s on two joints, errors and torques given per sample.
fn record(
    samples: usize,
    e: impl Fn(usize, f64) -> [f64; 2],
    tau: impl Fn(f64) -> [f64; 2],
) -> spacearm_sim::Record {
    let signals = spacearm_sim::controller::Signals {
        per_joint: &[],
        scalar: &[],
    };
    let mut rec = spacearm_sim::Record::with_capacity(2, samples, false, signals);
    for k in 0..samples {
        let t = k as f64 * 0.01;
        rec.t.push(t);
        for (j, (e, tau)) in e(k, t).into_iter().zip(tau(t)).enumerate() {
            rec.q_des[j].push(0.0);
            rec.q[j].push(-e);
            rec.e[j].push(e);
            rec.tau[j].push(tau);
        }
        for v in [&mut rec.x_des, &mut rec.y_des, &mut rec.x, &mut rec.y] {
            v.push(0.0);
        }
    }
    rec
}

#[test]
fn the_effort_term_is_the_busiest_joints_rms_torque_over_its_limit_at_the_stated_price() {
    // Joint 1 holds 30 N·m (RMS 30, half its 60 N·m); joint 2 swings 16√2 sin ωt over whole
    // periods (RMS 16, 0.8 of its 20 N·m): the busiest relative to its limit is joint 2.
    let w = 2.0 * std::f64::consts::PI;
    let rec = record(
        1000,
        |_, _| [0.003, -0.001],
        |t| [30.0, 16.0 * std::f64::consts::SQRT_2 * (w * t).sin()],
    );
    let score = Score::of(&rec, &Metrics::of(&rec));
    assert!((score.rms_torque[0] - 30.0).abs() < 1e-12);
    assert!(
        (score.rms_torque[1] - 16.0).abs() < 1e-9,
        "{:?}",
        score.rms_torque
    );
    let budget = Budget::default();
    assert_eq!(budget.torque_limit, [60.0, 20.0]);
    assert!((budget.effort(&score) - 0.8).abs() < 1e-9);
    // Cost: the larger of RMS and final error (both 3 mrad here) plus 0.002 rad × 0.8.
    assert!(
        (budget.cost(&score) - (0.003 + 0.002 * 0.8)).abs() < 1e-9,
        "{}",
        budget.cost(&score)
    );
    // At zero torque only the error is paid.
    let idle = record(1000, |_, _| [0.003, -0.001], |_| [0.0, 0.0]);
    let idle = Score::of(&idle, &Metrics::of(&idle));
    assert_eq!(budget.effort(&idle), 0.0);
    assert!((budget.cost(&idle) - 0.003).abs() < 1e-15);
}

#[test]
fn a_runs_cost_counts_its_final_error_when_that_is_the_larger() {
    // 1 mrad for 9 s, then 5 mrad over the last second: RMS √((9·1² + 1·5²)/10) mrad ≈ 1.84,
    // final error 5 mrad, which is what the cost pays (no torque, no effort).
    let rec = record(
        1001,
        |k, _| [if k >= 900 { 0.005 } else { 0.001 }, 0.0],
        |_| [0.0, 0.0],
    );
    let score = Score::of(&rec, &Metrics::of(&rec));
    assert!(
        score.rms_error < 0.002 && score.rms_error > 0.0018,
        "{}",
        score.rms_error
    );
    assert!(
        (score.final_error - 0.005).abs() < 1e-12,
        "{}",
        score.final_error
    );
    assert!((Budget::default().cost(&score) - 0.005).abs() < 1e-12);
}

/// A score with the given errors and RMS torques (the rest irrelevant to the cost).
fn score(rms_error: f64, final_error: f64, rms_torque: [f64; 2]) -> Score {
    Score {
        rms_error,
        final_error,
        peak_error: rms_error.max(final_error),
        peak_torque: rms_torque.to_vec(),
        rms_torque: rms_torque.to_vec(),
        sign_changes_per_s: 0.0,
        saturated: 0.0,
    }
}

#[test]
fn a_controllers_cost_is_its_worst_environment() {
    let budget = Budget::default();
    // Ground: 4 mrad, half of joint 1's torque (0.004 + 0.001); orbit: RMS 2 but final 9 mrad,
    // idle (0.009); release: 6 mrad at full joint-2 torque (0.006 + 0.002). Orbit is worst.
    let ground = score(0.004, 0.001, [30.0, 0.0]);
    let orbit = score(0.002, 0.009, [0.0, 0.0]);
    let release = score(0.006, 0.006, [0.0, 20.0]);
    let costs = [&ground, &orbit, &release].map(|s| budget.cost(s));
    for (c, want) in costs.iter().zip([0.005, 0.009, 0.008]) {
        assert!((c - want).abs() < 1e-15, "{c} vs {want}");
    }
    let worst = budget.worst([Some(&ground), Some(&orbit), Some(&release)]);
    assert!((worst - 0.009).abs() < 1e-15);
    // The order of the environments does not matter; a failed run makes the controller unusable.
    assert_eq!(
        budget.worst([Some(&release), Some(&orbit), Some(&ground)]),
        worst
    );
    assert_eq!(
        budget.worst([Some(&ground), None, Some(&release)]),
        f64::INFINITY
    );
}

#[test]
fn the_study_cost_of_a_controller_is_the_worst_of_ground_orbit_and_release() {
    // The paper's plain PID: in orbit it tracks, on the ground gravity pulls it off the
    // circle, so the three environments cost differently and the worst is a ground one.
    let budget = Budget::default();
    let c = Contender::Pid;
    let (start, _) = resolved_start(c, &budget).unwrap();
    let each: Vec<f64> = Environment::ALL
        .iter()
        .map(|&env| {
            let (_, s) = study::run(c, &start, &budget, env, Variant::Nominal).unwrap();
            budget.cost(&s)
        })
        .collect();
    let [ground, orbit, release] = [each[0], each[1], each[2]];
    assert!(orbit < ground && orbit < release, "{each:?}");
    let worst = ground.max(release);
    assert_eq!(cost(c, &start, &budget), worst, "{each:?}");
}

#[test]
fn the_budget_caps_every_torque_and_the_shipped_presets_are_what_tuning_found() {
    let presets = Presets::shipped().unwrap();
    assert_eq!(presets.tuned.len(), Contender::ALL.len());
    let ev = study::evaluate(&presets, &|| {}).unwrap();
    for row in &ev.rows {
        let s = row.score.as_ref().unwrap();
        for (t, l) in s.peak_torque.iter().zip(&presets.budget.torque_limit) {
            assert!(
                t <= l,
                "{:?} {:?} {:?}: {t} > {l}",
                row.contender,
                row.environment,
                row.variant
            );
        }
    }
    // The recorded costs are reproduced by this code: the presets come from this search.
    for t in &presets.tuned {
        let c = Contender::from_name(&t.contender).unwrap();
        let again = cost(c, &t.controller, &presets.budget);
        assert!(
            (again - t.cost).abs() <= 1e-12 * t.cost,
            "{}: {again} vs {}",
            t.contender,
            t.cost
        );
        assert!(t.cost < t.start_cost, "{}", t.contender);
    }
    // The payload cannot be held on the ground within the budget, so those runs are excluded
    // from the verdicts, and in orbit it can.
    assert!(!ev.feasible(Environment::Ground, Variant::Payload));
    assert!(ev.feasible(Environment::Orbit, Variant::Payload));
}

#[test]
fn a_short_search_improves_on_the_start() {
    let budget = Budget::default();
    let search = CmaEs {
        max_evaluations: 30,
        ..CmaEs::default()
    };
    let tuned = study::tune(Contender::Tde, &budget, &search, |_| {}).unwrap();
    assert!(
        tuned.cost < tuned.start_cost,
        "{} vs {}",
        tuned.cost,
        tuned.start_cost
    );
    assert!(tuned.evaluations <= 30);
    // Its presets read back to themselves.
    let p = Presets {
        command: "test".into(),
        seed: 1,
        max_evaluations: 30,
        budget,
        tuned: vec![tuned],
    };
    assert_eq!(Presets::parse(&p.to_toml()).unwrap(), p);
}

#[test]
fn presets_naming_an_unknown_controller_are_an_error() {
    let text = Presets::shipped().unwrap().to_toml().replacen(
        "contender = \"pid\"",
        "contender = \"pdi\"",
        1,
    );
    let p = Presets::parse(&text).unwrap();
    let e = study::evaluate(&p, &|| {}).unwrap_err().to_string();
    assert!(e.contains("\"pdi\"") && e.contains("tde"), "{e}");
    assert!(Presets::parse("command = 1").is_err());
}
