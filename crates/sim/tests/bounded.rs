//! Bounded work and honest failure: a run either finishes with physical numbers or stops with an
//! error that names its cause, and it never takes unbounded time to do either.
//!
//! Every test here ends quickly by construction: the work asked for is refused before the run,
//! or the run stops at its first periods.

use std::cell::RefCell;

use spacearm_model::{Elbow, Model, Mount};
use spacearm_sim::SimError;
use spacearm_sim::closed_loop::{
    Integrator, MAX_PLANT_STEPS, MAX_RATE, MAX_STEPS_PER_PERIOD, RunOptions, WorkLimit,
    simulate_with,
};
use spacearm_sim::controller::ErrorRate;
use spacearm_sim::controllers::pid::law::Pid;
use spacearm_sim::error::Input;
use spacearm_sim::paper;
use spacearm_sim::reference::{IkMode, joint_reference};
use spacearm_sim::scenario::{Case, Resources, Scenario};
use spacearm_sim::trajectory::Trajectory;

fn scenario(text: &str) -> Scenario {
    toml::from_str(text).unwrap()
}

fn build(text: &str) -> Result<Case, SimError> {
    scenario(text).build("test", &Resources::default())
}

const GROUND: &str = "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid-gravity\"\n";

fn invalid_key(err: SimError) -> (String, String) {
    match err {
        SimError::Invalid { key, reason } => (key, reason),
        other => panic!("expected a validation error, got {other}"),
    }
}

/// Which input domain code refused (the library's own error, before a scenario names a key).
fn refused_input(err: SimError) -> (Input, String) {
    match err {
        SimError::Input { input, reason } => (input, reason),
        other => panic!("expected a refused input, got {other}"),
    }
}

/// A 2-link arm whose second link weighs `mass` kg with centroidal inertia `inertia`.
fn light_link(base: &str, mass: f64, inertia: f64, integrator: &str) -> String {
    format!(
        "[plant]\nbase = \"{base}\"\n[plant.arm]\n[plant.arm.base]\nmass = 40.0\ninertia = 6.667\nb = 0.5\n\
         [[plant.arm.links]]\na = 0.5\nb = 0.5\nmass = 4.0\ninertia = 0.333\n\
         [[plant.arm.links]]\na = 0.5\nb = 0.5\nmass = {mass:?}\ninertia = {inertia:?}\n\
         [controller]\nkind = \"pid\"\n[simulation]\nintegrator = \"{integrator}\"\n"
    )
}

// ------------------------------------------------------------------ item 9: bounded work

#[test]
fn rk4_work_beyond_the_limit_is_refused_before_the_run() {
    // 500 000 periods of 20 µs with 10 000 RK4 steps each: 5e9 steps, some half an hour.
    let err = build(&format!(
        "{GROUND}[simulation]\nduration = 10.0\ndt = 2e-5\nsubsteps = 10000\n"
    ))
    .unwrap_err();
    let (key, reason) = invalid_key(err);
    assert_eq!(key, "simulation.substeps");
    for part in ["500000", "10000", "5e9 RK4 steps", "at most 1.000e8"] {
        assert!(reason.contains(part), "{part:?} in {reason}");
    }
    assert_eq!(MAX_PLANT_STEPS, 100_000_000);
    // The same grid with one step per period is 5e5 steps: accepted.
    assert!(build(&format!("{GROUND}[simulation]\ndt = 2e-5\nsubsteps = 1\n")).is_ok());
}

#[test]
fn the_library_refuses_rk4_work_beyond_its_limit_before_doing_any() {
    let case = build(&format!("{GROUND}[simulation]\nsubsteps = 10\n")).unwrap();
    let calls = RefCell::new(0);
    let progress = |_: usize, _: usize| *calls.borrow_mut() += 1;
    let run = |steps_per_run| {
        simulate_with(
            case.plant.planar().unwrap(),
            RunOptions {
                work_limit: WorkLimit {
                    steps_per_run,
                    ..WorkLimit::default()
                },
                progress: Some(&progress),
                ..RunOptions::default()
            },
            &case.reference,
            case.controller.as_any().downcast_ref::<Pid>().unwrap(),
            &case.x0,
            case.integrator,
        )
    };
    // 1000 periods × 10 substeps = 10 000 steps: one fewer allowed is refused up front.
    let (input, reason) = refused_input(run(9_999).unwrap_err());
    assert_eq!(input, Input::Work);
    assert!(
        reason.contains("1000 control periods × 10 substeps"),
        "{reason}"
    );
    assert_eq!(*calls.borrow(), 0, "refused before the first period");
    let rec = run(10_000).unwrap();
    assert_eq!(rec.plant_steps, 10_000);
}

#[test]
fn dormand_prince_stops_at_its_step_budget_per_run() {
    let mut s = paper::cases()
        .into_iter()
        .find(|s| s.name.as_deref() == Some("fig09-pid-ground"))
        .unwrap();
    s.simulation.integrator = spacearm_sim::scenario::IntegratorKind::Dopri5;
    let case = s.build("dp", &Resources::default()).unwrap();
    let full = case.run().unwrap();
    // Accepted and rejected steps both count; the paper's run needs at least one per period.
    assert!(full.plant_steps >= 1000, "{}", full.plant_steps);
    let budget = full.plant_steps / 2;
    let c = case.controller.as_any().downcast_ref::<Pid>().unwrap();
    let err = simulate_with(
        case.plant.planar().unwrap(),
        RunOptions {
            work_limit: WorkLimit {
                steps_per_run: budget,
                ..WorkLimit::default()
            },
            ..RunOptions::default()
        },
        &case.reference,
        c,
        &case.x0,
        case.integrator,
    )
    .unwrap_err();
    let text = err.to_string();
    match err {
        SimError::WorkLimit { t, .. } => assert!(t > 0.0 && t < 10.0, "{text}"),
        other => panic!("expected the work limit, got {other}"),
    }
    assert!(text.contains(&format!("at most {budget}")), "{text}");
    assert!(text.contains("dopri5"), "{text}");
}

#[test]
fn a_featherweight_link_stops_at_the_first_periods_with_either_integrator() {
    // A 1e-12 kg link with 1e-12 kg·m² under the paper's gains: the sampled loop is wildly
    // unstable (kd·dt/I ≈ 5e11), and within one period the link spins up without bound.
    // Dormand–Prince used to take 1e6 ever smaller steps per period before giving up.
    for integrator in ["rk4", "dopri5"] {
        for base in ["fixed", "free"] {
            let err = build(&light_link(base, 1e-12, 1e-12, integrator))
                .unwrap()
                .run()
                .unwrap_err();
            let text = err.to_string();
            match err {
                SimError::Diverged { t, .. } => assert!(t <= 0.05, "{text}"),
                other => panic!("{integrator} {base}: expected a divergence, got {other}"),
            }
            assert!(text.contains("unstable"), "{integrator} {base}: {text}");
            assert!(
                text.contains("/s") || text.contains("N·m"),
                "{integrator} {base}: names the runaway rate or torque: {text}"
            );
        }
    }
    assert_eq!(MAX_STEPS_PER_PERIOD, 100_000);
}

#[test]
fn progress_is_reported_a_bounded_number_of_times_and_changes_nothing() {
    let case = build(GROUND).unwrap();
    let seen = RefCell::new(Vec::new());
    let progress = |done: usize, total: usize| seen.borrow_mut().push((done, total));
    let with = case.run_with_progress(&progress).unwrap();
    assert_eq!(with, case.run().unwrap(), "the same run");
    let seen = seen.into_inner();
    assert!(
        !seen.is_empty() && seen.len() <= 101,
        "{} calls",
        seen.len()
    );
    assert!(seen.windows(2).all(|w| w[0].0 < w[1].0), "{seen:?}");
    assert_eq!(*seen.last().unwrap(), (1000, 1000));
}

// ------------------------------------------------------------------ item 10: honest failure

fn diverged(text: &str) -> (f64, String) {
    match build(text).unwrap().run() {
        Err(SimError::Diverged { t, reason }) => (t, reason),
        Err(other) => panic!("expected a divergence, got {other}"),
        Ok(rec) => panic!(
            "expected a divergence, the run succeeded with peak |q̇| {:?}",
            rec.final_state
        ),
    }
}

#[test]
fn a_control_period_far_too_long_is_a_divergence_not_a_result() {
    // One period of 100 s: the PD's kp·dt²/I ≈ 2.5e6, and the one RK4 step returns joint
    // angles of 1e14 rad. That used to be a success.
    let (t, reason) = diverged(&format!(
        "{GROUND}[simulation]\nduration = 100.0\ndt = 100.0\n"
    ));
    assert_eq!(t, 100.0);
    assert!(reason.contains("unstable"), "{reason}");
    // A period longer than the run is refused as such.
    let (key, reason) = invalid_key(
        build(&format!(
            "{GROUND}[simulation]\nduration = 10.0\ndt = 100.0\n"
        ))
        .unwrap_err(),
    );
    assert_eq!(key, "simulation.dt");
    assert!(
        reason.contains("100.0") && reason.contains("10.0"),
        "{reason}"
    );
}

#[test]
fn a_run_that_diverges_from_a_start_far_off_its_path_blames_the_start() {
    // Angles 99 rad off the path (accepted: within ±100 rad) and a 300 rad/s start (accepted:
    // within 1000 rad/s) both diverge under the paper's gains; the cause is the start.
    for (initial, words) in [
        ("q = [99.0, -99.0]", ["101.5 rad from", "joint 1"]),
        ("qd = [300.0, 0.0]", ["299.8 rad/s from", "joint 1"]),
    ] {
        let (_, reason) = diverged(&format!("{GROUND}[initial]\n{initial}\n"));
        assert!(reason.contains("initial state"), "{initial}: {reason}");
        assert!(
            !reason.contains("at this control period or these gains"),
            "{reason}"
        );
        for w in words {
            assert!(reason.contains(w), "{initial}: {w:?} in {reason}");
        }
        // Numbers in the message are short.
        assert!(!reason.contains("0000000"), "{reason}");
    }
    // A run that starts on its path and diverges is still the loop's fault.
    let (_, reason) = diverged(&format!(
        "{GROUND}[simulation]\nduration = 100.0\ndt = 100.0\n"
    ));
    assert!(
        reason.contains("at this control period or these gains"),
        "{reason}"
    );
}

#[test]
fn a_huge_but_finite_torque_is_a_divergence_even_at_the_last_sample() {
    // kp = 1e300 over a single period: the first torque is gravity alone, the second
    // (never applied, but recorded) is 1e296 N·m. That used to be a success.
    let (_, reason) = diverged(
        "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid-gravity\"\nkp = 1e300\nki = 0.0\nkd = 0.0\n\
         [simulation]\nduration = 0.01\n",
    );
    assert!(
        reason.contains("N·m") && reason.contains("unstable"),
        "{reason}"
    );
}

#[test]
fn a_runaway_rate_is_a_divergence_before_it_overflows() {
    // kp = 1e9 at dt = 0.01 s: the sampled loop's amplification is about 1e5 per period, so the
    // rates pass 1e4 rad/s within a few periods, long before the state overflows to inf.
    let (t, reason) = diverged(
        "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid-gravity\"\nkp = 1e9\nki = 0.0\nkd = 50.0\n",
    );
    assert!(t < 0.1, "{t}");
    assert!(
        reason.contains(&format!("{MAX_RATE:e} rad/s")) || reason.contains("N·m"),
        "{reason}"
    );
    assert!(
        !reason.contains("NaN") && !reason.contains("inf"),
        "{reason}"
    );
}

#[test]
fn absurd_physical_inputs_are_refused_naming_their_key() {
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "[plant]\nbase = \"fixed\"\ng = 1e300\n[controller]\nkind = \"pid\"\n",
            "plant.g",
            &["1e300", "1000"],
        ),
        (
            "[plant]\nbase = \"fixed\"\ng = 1000.5\n[controller]\nkind = \"pid\"\n",
            "plant.g",
            &["1000.5"],
        ),
        (
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid-gravity\"\ngravity_model_g = 1e300\n",
            "controller.gravity_model_g",
            &["1e300", "1000"],
        ),
        (
            &format!("{GROUND}[initial]\nq = [1e300, 0.0]\n"),
            "initial.q[0]",
            &["1e300"],
        ),
        (
            &format!("{GROUND}[initial]\nqd = [0.0, -1e300]\n"),
            "initial.qd[1]",
            &["-1e300", "rad/s"],
        ),
        (
            "[plant]\nbase = \"free\"\n[controller]\nkind = \"pid\"\n[initial]\nbase = [1e300, 0.0, 0.0]\n",
            "initial.base[0]",
            &["1e300"],
        ),
        (
            "[plant]\nbase = \"free\"\n[controller]\nkind = \"pid\"\n[initial]\nbase_velocity = [0.0, 0.0, 1e300]\n",
            "initial.base_velocity[2]",
            &["1e300"],
        ),
        (
            &format!("{GROUND}[trajectory]\nkind = \"circle\"\nradius = 1e300\n"),
            "trajectory.radius",
            &["1e300", "1e3 m"],
        ),
        // Tolerances below the f64 precision: the step used to shrink until the integrator gave
        // up, reported as an unstable loop.
        (
            &format!(
                "{GROUND}[simulation]\nintegrator = \"dopri5\"\nrtol = 1e-300\natol = 1e-300\n"
            ),
            "simulation.rtol",
            &["1e-300", "2.2e-15"],
        ),
    ];
    for (text, key, parts) in cases {
        let (k, reason) = invalid_key(build(text).unwrap_err());
        assert_eq!(&k, key, "{reason}");
        for p in *parts {
            assert!(reason.contains(p), "{key}: {p:?} in {reason}");
        }
        // Short numbers, never 300 digits.
        assert!(reason.len() < 200, "{reason}");
    }
}

#[test]
fn a_reference_faster_than_any_joint_is_refused_as_such() {
    // A circle of 0.28 m once every microsecond: joint rates near 1e6 rad/s.
    let model = Model::paper_table4(Mount::Fixed { g: 9.8 });
    let path = Trajectory::Circle {
        center: [0.85, 0.0].into(),
        radius: 0.28,
        period: 1e-6,
        phase: 0.0,
    };
    let reference = joint_reference(
        &model,
        &path,
        IkMode::BaseFrame,
        Elbow::Positive,
        [0.0; 3],
        0.01,
        10,
    )
    .unwrap();
    let pid = Pid {
        kp: vec![250.0; 2],
        ki: vec![1.0; 2],
        kd: vec![50.0; 2],
        derivative: ErrorRate::Rate,
        gravity: None,
    };
    let mut x0 = reference.q[0].clone();
    x0.extend([0.0; 2]);
    let err = simulate_with(
        &model,
        RunOptions::default(),
        &reference,
        &pid,
        &x0,
        Integrator::Rk4 { substeps: 1 },
    )
    .unwrap_err();
    let (input, reason) = refused_input(err);
    assert_eq!(input, Input::Path);
    assert!(reason.contains("rad/s"), "{reason}");
}

#[test]
fn every_legitimate_run_of_the_paper_is_far_inside_the_bounds() {
    for s in paper::cases() {
        let case = s.build("p", &Resources::default()).unwrap();
        let rec = case.run().unwrap();
        assert_eq!(rec.plant_steps, 1000);
        let n = case.plant.sizes().nq;
        let peak_rate = rec.final_state[n..]
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(peak_rate < MAX_RATE / 1000.0, "{peak_rate}");
    }
}
