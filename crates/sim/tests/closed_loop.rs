//! The closed loop against physics and control theory: tracking bounds derived from the plant,
//! static balance under exact gravity compensation, momentum conservation on the free base,
//! integrator convergence, the fuzzy PID's gains following eq. (8).

use nalgebra::DVector;
use spacearm_model::{Model, Mount};
use spacearm_sim::Metrics;
use spacearm_sim::closed_loop::{Integrator, simulate};
use spacearm_sim::controller::{ErrorRate, GravityModel};
use spacearm_sim::controllers::fuzzy_pid::FuzzyPidSpec;
use spacearm_sim::controllers::fuzzy_pid::law::FuzzyPid;
use spacearm_sim::controllers::pid::law::Pid;
use spacearm_sim::paper;
use spacearm_sim::reference::{IkMode, joint_reference};
use spacearm_sim::scenario::{Resources, Scenario};
use spacearm_sim::trajectory::Trajectory;

fn build(s: &Scenario) -> spacearm_sim::scenario::Case {
    s.build("test", &Resources::default()).unwrap()
}

fn paper_case(name: &str) -> Scenario {
    paper::cases()
        .into_iter()
        .find(|s| s.name.as_deref() == Some(name))
        .unwrap()
}

/// Largest |M(q_d) q̈_d + C(q_d, q̇_d) q̇_d| along the reference, q̈_d by central differences:
/// the torque a PD on the error must supply once gravity is compensated exactly.
fn inertial_load(model: &Model, q: &[Vec<f64>], qd: &[Vec<f64>], dt: f64) -> f64 {
    let mut d = model.data();
    let mut worst: f64 = 0.0;
    for k in 1..q.len() - 1 {
        let qdd = [
            (qd[k + 1][0] - qd[k - 1][0]) / (2.0 * dt),
            (qd[k + 1][1] - qd[k - 1][1]) / (2.0 * dt),
        ];
        let m = model.mass_matrix(&mut d, &q[k]).unwrap().clone();
        let c = model.coriolis_matrix(&mut d, &q[k], &qd[k]).unwrap();
        let load = m * DVector::from_column_slice(&qdd) + c * DVector::from_column_slice(&qd[k]);
        worst = worst.max(load.amax());
    }
    worst
}

#[test]
fn ground_pid_with_exact_gravity_compensation_tracks_within_the_inertial_bound() {
    // With G compensated exactly, the error obeys M ë + kd ė + kp e = M q̈_d + C q̇_d: at the
    // circle's 0.63 rad/s the kp term dominates, so after the start-up transient
    // |e| <= 2·max|M q̈_d + C q̇_d| / kp (factor 2 for the neglected M ω² and kd ω terms).
    let case = build(&paper_case("fig09-pid-ground"));
    let rec = case.run().unwrap();
    let load = inertial_load(
        case.plant.planar().unwrap(),
        &case.reference.q,
        &case.reference.qd,
        0.01,
    );
    let bound = 2.0 * load / 250.0;
    let settled = rec.t.partition_point(|&t| t < 5.0);
    for j in 0..2 {
        let worst = rec.e[j][settled..]
            .iter()
            .fold(0.0f64, |m, e| m.max(e.abs()));
        assert!(
            worst <= bound,
            "joint {}: |e| up to {worst} after 5 s, bound {bound}",
            j + 1
        );
    }
    let m = Metrics::of(&rec);
    assert!(m.rms_task_error < 0.01, "task RMS {}", m.rms_task_error);
}

#[test]
fn zero_gains_with_exact_gravity_compensation_hold_a_static_pose() {
    for g in [9.8, 3.71, 1.62] {
        let plant = Model::paper_table4(Mount::Fixed { g });
        let p = nalgebra::Vector2::new(0.9, 0.4);
        let path = Trajectory::PointToPoint {
            from: p,
            to: p,
            start: 0.0,
            duration: 1.0,
        };
        let reference = joint_reference(
            &plant,
            &path,
            IkMode::BaseFrame,
            spacearm_model::Elbow::Positive,
            [0.0; 3],
            0.01,
            1000,
        )
        .unwrap();
        let pid = Pid {
            kp: vec![0.0; 2],
            ki: vec![0.0; 2],
            kd: vec![0.0; 2],
            derivative: ErrorRate::Rate,
            gravity: Some(GravityModel::new(&plant, g).unwrap()),
        };
        let q0 = reference.q[0].clone();
        let rec = simulate(
            &plant,
            &reference,
            &pid,
            &[q0[0], q0[1], 0.0, 0.0],
            Integrator::Rk4 { substeps: 1 },
        )
        .unwrap();
        let drift = rec
            .q
            .iter()
            .zip(&q0)
            .map(|(qj, q0j)| qj.iter().fold(0.0f64, |m, q| m.max((q - q0j).abs())))
            .fold(0.0, f64::max);
        assert!(drift < 1e-12, "g = {g}: pose drifted by {drift} rad");
        // A wrong gravity model does not hold it.
        let wrong = Pid {
            gravity: Some(GravityModel::new(&plant, g * 0.9).unwrap()),
            ..pid.clone()
        };
        let rec = simulate(
            &plant,
            &reference,
            &wrong,
            &[q0[0], q0[1], 0.0, 0.0],
            Integrator::Rk4 { substeps: 1 },
        )
        .unwrap();
        assert!(
            (rec.q[0].last().unwrap() - q0[0]).abs() > 0.1,
            "g = {g}: a 10 % wrong model should let the arm fall"
        );
    }
}

/// Largest centre-of-mass displacement over a free-base run, and the final momenta.
fn momentum_drift(case: &spacearm_sim::scenario::Case) -> (f64, f64, f64, f64) {
    let rec = case.run().unwrap();
    let m = case.plant.planar().unwrap();
    let mut d = m.data();
    let q_at = |k: usize| {
        [
            rec.base_x[k],
            rec.base_y[k],
            rec.base_angle[k],
            rec.q[0][k],
            rec.q[1][k],
        ]
    };
    let c0 = m.center_of_mass(&mut d, &q_at(0)).unwrap();
    let worst = (0..rec.len())
        .map(|k| (m.center_of_mass(&mut d, &q_at(k)).unwrap() - c0).norm())
        .fold(0.0, f64::max);
    let (q, qd) = rec.final_state.split_at(5);
    let p = m.linear_momentum(&mut d, q, qd).unwrap().norm();
    let l = m.angular_momentum(&mut d, q, qd).unwrap().abs();
    (worst, p, l, Metrics::of(&rec).base_rotation.unwrap())
}

#[test]
fn closed_loop_on_the_free_base_conserves_momentum() {
    // Started at rest, joint torques alone can neither move the centre of mass nor spin the
    // system. What remains is RK4's truncation error, which falls at fourth order with the step.
    for name in ["fig10-pid-space", "fig13-fuzzy-space"] {
        let mut s = paper_case(name);
        let (com, p, l, rotation) = momentum_drift(&build(&s));
        assert!(
            com < 1e-7 && p < 1e-7 && l < 1e-7,
            "{name}: COM {com:e} m, |P| {p:e}, |L| {l:e}"
        );
        assert!(rotation.abs() > 1e-3, "{name}: the base should react");
        s.simulation.substeps = 10;
        let (com10, p10, l10, _) = momentum_drift(&build(&s));
        assert!(
            com10 < 1e-11 && p10 < 1e-11 && l10 < 1e-11,
            "{name}: COM {com10:e} m, |P| {p10:e}, |L| {l10:e}"
        );
        assert!(
            com10 < 1e-3 * com.max(1e-300) || com < 1e-13,
            "{name}: drift {com:e} -> {com10:e} is not fourth order"
        );
    }
}

#[test]
fn one_rk4_step_per_control_period_is_converged() {
    for name in ["fig12-fuzzy-ground", "fig13-fuzzy-space"] {
        let mut s = paper_case(name);
        let coarse = build(&s).run().unwrap();
        s.simulation.substeps = 10;
        let fine = build(&s).run().unwrap();
        s.simulation.integrator = spacearm_sim::scenario::IntegratorKind::Dopri5;
        let adaptive = build(&s).run().unwrap();
        for j in 0..2 {
            for k in 0..coarse.len() {
                assert!(
                    (coarse.q[j][k] - fine.q[j][k]).abs() < 1e-8,
                    "{name} joint {j} sample {k}"
                );
                assert!(
                    (adaptive.q[j][k] - fine.q[j][k]).abs() < 1e-8,
                    "{name} joint {j} sample {k}"
                );
            }
        }
    }
}

#[test]
fn fuzzy_pid_gains_follow_eq_8() {
    let case = build(&paper_case("fig12-fuzzy-ground"));
    let rec = case.run().unwrap();
    let c = case
        .controller
        .as_any()
        .downcast_ref::<FuzzyPid>()
        .expect("fuzzy case");
    let engine = c.engine();
    let sys = engine.system();
    let (ie, iec) = (
        sys.input_index("e").unwrap(),
        sys.input_index("ec").unwrap(),
    );
    let (op, oi, od) = (
        sys.output_index("dKp").unwrap(),
        sys.output_index("dKi").unwrap(),
        sys.output_index("dKd").unwrap(),
    );
    let dt = 0.01;
    let mut checked = 0;
    let gain = |name| {
        rec.joint_signal(name)
            .expect("a fuzzy PID publishes its gains")
    };
    let (kp, ki, kd) = (gain("kp"), gain("ki"), gain("kd"));
    for k in (1..rec.len()).step_by(97) {
        for j in 0..2 {
            // ec = ė = q̇_d − q̇ is not in the record; recover q̇ from the final-state-free
            // identity of the derivative term: τ = kp e + ki ∫e + kd ė.
            let e = rec.e[j][k];
            let integral: f64 = rec.e[j][..=k].iter().sum::<f64>() * dt;
            let edot = (rec.tau[j][k] - kp[j][k] * e - ki[j][k] * integral) / kd[j][k];
            let mut x = [0.0; 2];
            x[ie] = (10.0 * e).clamp(-3.0, 3.0);
            x[iec] = edot.clamp(-3.0, 3.0);
            let (y, _) = engine.evaluate_once(&x).unwrap();
            assert!((kp[j][k] - (250.0 + 0.1 * y[op])).abs() < 1e-6, "kp at {k}");
            assert!((ki[j][k] - (1.0 + 20.0 * y[oi])).abs() < 1e-5, "ki at {k}");
            assert!((kd[j][k] - (50.0 + y[od])).abs() < 1e-6, "kd at {k}");
            checked += 1;
        }
    }
    assert!(checked > 10);
    // The scheduler really moves the gains.
    let m = Metrics::of(&rec);
    assert!(
        m.ki_range[0][1] - m.ki_range[0][0] > 1.0,
        "ki range {:?}",
        m.ki_range[0]
    );
}

#[test]
fn generalized_jacobian_references_keep_the_end_effector_on_the_world_circle() {
    let mut s = paper_case("fig13-fuzzy-space");
    let base_frame = build(&s).run().unwrap();
    s.ik.mode = spacearm_sim::reference::IkMode::GeneralizedJacobian;
    let gj = build(&s).run().unwrap();
    let (mb, mg) = (Metrics::of(&base_frame), Metrics::of(&gj));
    // Base-frame references ignore the drift; resolved rates through J* compensate it.
    assert!(
        mg.rms_task_error < 0.25 * mb.rms_task_error,
        "{} vs {}",
        mg.rms_task_error,
        mb.rms_task_error
    );
    assert!(mg.rms_task_error < 0.01, "task RMS {}", mg.rms_task_error);
}

#[test]
fn base_frame_references_satisfy_forward_kinematics_and_differentiate_consistently() {
    let plant = Model::paper_table4(Mount::Fixed { g: 9.8 });
    let dt = 0.01;
    for elbow in [
        spacearm_model::Elbow::Positive,
        spacearm_model::Elbow::Negative,
    ] {
        let r = joint_reference(
            &plant,
            &Trajectory::paper_circle(),
            IkMode::BaseFrame,
            elbow,
            [0.0; 3],
            dt,
            1000,
        )
        .unwrap();
        let mut d = plant.data();
        for k in 1..1000 {
            let p = plant.end_effector(&mut d, &r.q[k]).unwrap();
            assert!((p - r.x_world[k].xy()).norm() < 1e-12);
            for j in 0..2 {
                let fd = (r.q[k + 1][j] - r.q[k - 1][j]) / (2.0 * dt);
                assert!(
                    (fd - r.qd[k][j]).abs() < 1e-3,
                    "joint {j} at {k}: {fd} vs {}",
                    r.qd[k][j]
                );
            }
        }
    }
}

fn adaptive(base: &str, g: Option<f64>, extra: &str) -> Scenario {
    let g = g.map(|g| format!("g = {g}\n")).unwrap_or_default();
    let text = format!(
        "[plant]\nbase = \"{base}\"\n{g}\n[controller]\nkind = \"pid-adaptive-gravity\"\n{extra}"
    );
    toml::from_str(&text).unwrap()
}

#[test]
fn adaptive_gravity_compensation_learns_the_local_gravity() {
    // Starting from the ground value, the estimate converges to whatever gravity acts, and the
    // steady error vanishes with it.
    for (base, g, truth) in [
        ("fixed", Some(9.8), 9.8),
        ("fixed", Some(3.71), 3.71),
        ("fixed", Some(1.62), 1.62),
        ("free", None, 0.0),
    ] {
        let case = build(&adaptive(base, g, ""));
        let rec = case.run().unwrap();
        let g_end = *rec.signal("g_hat").unwrap().last().unwrap();
        assert!(
            (g_end - truth).abs() < 0.3,
            "{base} g = {truth}: estimate ended at {g_end}"
        );
        let m = Metrics::of(&rec);
        assert!(
            m.final_joint_error.iter().all(|e| *e < 2e-3),
            "{base} g = {truth}: {:?}",
            m.final_joint_error
        );
    }
}

#[test]
fn adaptive_gravity_with_zero_gain_is_the_fixed_model_pid() {
    let frozen = build(&adaptive(
        "free",
        None,
        "[controller.adaptive]\ngain = 0.0\ninitial_g = 9.8\n",
    ))
    .run()
    .unwrap();
    let pid = build(&paper_case("fig10-pid-space")).run().unwrap();
    // 9.8·G(q; 1) and G(q; 9.8) differ by rounding only.
    let gap = |a: &[Vec<f64>], b: &[Vec<f64>]| {
        a.iter()
            .zip(b)
            .flat_map(|(x, y)| x.iter().zip(y).map(|(u, v)| (u - v).abs()))
            .fold(0.0, f64::max)
    };
    assert!(
        gap(&frozen.tau, &pid.tau) < 1e-9,
        "torques differ by {}",
        gap(&frozen.tau, &pid.tau)
    );
    assert!(
        gap(&frozen.q, &pid.q) < 1e-10,
        "angles differ by {}",
        gap(&frozen.q, &pid.q)
    );
    assert!(frozen.signal("g_hat").unwrap().iter().all(|g| *g == 9.8));
}

#[test]
fn release_into_orbit_keeps_the_ground_run_until_then_and_conserves_momentum_after() {
    let mut s = paper_case("fig09-pid-ground");
    s.simulation.duration = 6.0;
    let ground = build(&s).run().unwrap();
    s.release = Some(spacearm_sim::scenario::ReleaseSpec { at: 3.0 });
    let case = build(&s);
    let rec = case.run().unwrap();
    let k = 300;
    // Identical up to the release.
    for j in 0..2 {
        assert_eq!(rec.q[j][..=k], ground.q[j][..=k]);
        assert_eq!(rec.tau[j][..=k], ground.tau[j][..=k]);
    }
    assert!(
        rec.base_x[..=k].iter().all(|x| *x == 0.0) && rec.base_y[..=k].iter().all(|y| *y == -0.5)
    );
    // Joint 1 stays at the world origin at the release: the end effector does not jump.
    assert!((rec.x[k + 1] - rec.x[k]).abs() < 0.01 && (rec.y[k + 1] - rec.y[k]).abs() < 0.01);
    // After it, no external force: the centre of mass moves in a straight line at the final
    // momentum's velocity.
    let (_, orbit) = case.release.as_ref().unwrap();
    let orbit = orbit.planar().unwrap();
    let mut d = orbit.data();
    let (qf, qdf) = rec.final_state.split_at(5);
    let v = orbit.linear_momentum(&mut d, qf, qdf).unwrap() / orbit.total_mass();
    let q_at = |i: usize| {
        [
            rec.base_x[i],
            rec.base_y[i],
            rec.base_angle[i],
            rec.q[0][i],
            rec.q[1][i],
        ]
    };
    let c_r = orbit.center_of_mass(&mut d, &q_at(k)).unwrap();
    for i in (k..rec.len()).step_by(50) {
        let c = orbit.center_of_mass(&mut d, &q_at(i)).unwrap();
        let expected = c_r + v * (rec.t[i] - rec.t[k]);
        assert!(
            (c - expected).norm() < 1e-6,
            "t = {}: COM {c} vs {expected}",
            rec.t[i]
        );
    }
    // Released while moving and pushing on its base, the spacecraft does move.
    assert!(rec.base_angle.last().unwrap().abs() > 1e-3);
}

#[test]
fn a_sampled_loop_past_its_stability_limit_stops_with_a_reason_in_control_terms() {
    // A PD on an inertia m sampled with zero-order hold stays stable only while
    // kp·dt²/m is of order one; kp = 1e9 at dt = 0.01 s puts it near 1e5.
    let scenario: Scenario = toml::from_str(
        "[plant]\nbase = \"fixed\"\n\n[controller]\nkind = \"pid-gravity\"\n\
         kp = 1e9\nki = 0.0\nkd = 50.0\ngravity_model_g = 9.8\n",
    )
    .unwrap();
    let err = build(&scenario).run().unwrap_err();
    let text = err.to_string();
    match err {
        spacearm_sim::SimError::Diverged { t, .. } => assert!(t < 1.0, "{text}"),
        other => panic!("expected a divergence, got {other}"),
    }
    assert!(text.contains("unstable"), "{text}");
    // Two orders of magnitude lower the same loop runs to the end.
    let fine: Scenario = toml::from_str(
        "[plant]\nbase = \"fixed\"\n\n[controller]\nkind = \"pid-gravity\"\n\
         kp = 1e4\nki = 0.0\nkd = 50.0\ngravity_model_g = 9.8\n",
    )
    .unwrap();
    assert!(build(&fine).run().is_ok());
}

#[test]
fn a_zero_gain_floor_keeps_every_scheduled_gain_non_negative() {
    use spacearm_sim::controllers::fuzzy_pid::law::GainFloor;
    // Fig. 13 with the ground's gravity compensation: eq. (8) as written drives ki below zero.
    let mut s = paper_case("fig13-fuzzy-space");
    s.controller
        .get_mut::<FuzzyPidSpec>()
        .unwrap()
        .gravity_model_g = Some(9.8);
    let as_written = Metrics::of(&build(&s).run().unwrap());
    assert!(as_written.ki_range[0][0] < 0.0, "{:?}", as_written.ki_range);
    s.controller
        .get_mut::<FuzzyPidSpec>()
        .unwrap()
        .fuzzy_mut()
        .gain_floor = GainFloor::Zero;
    let floored = Metrics::of(&build(&s).run().unwrap());
    for range in [&floored.kp_range, &floored.ki_range, &floored.kd_range] {
        assert!(range.iter().all(|r| r[0] >= 0.0), "{range:?}");
    }
    // The floor binds: ki sits at exactly zero for part of the run.
    assert_eq!(floored.ki_range[0][0], 0.0);
}

#[test]
fn actuator_limits_clip_the_applied_torque_and_bind_only_when_reached() {
    let scenario = |limit: &str| -> Scenario {
        toml::from_str(&format!(
            "[plant]\nbase = \"fixed\"\n{limit}\n[controller]\nkind = \"pid-gravity\"\n"
        ))
        .unwrap()
    };
    let free = build(&scenario("")).run().unwrap();
    let peak = Metrics::of(&free).max_abs_torque;
    // Above the peak the limit never binds: the very same run.
    let loose = build(&scenario(&format!(
        "torque_limit = [{}, {}]",
        peak[0] * 1.01,
        peak[1] * 1.01
    )))
    .run()
    .unwrap();
    assert_eq!(loose.tau, free.tau);
    assert_eq!(loose.torque_limited_samples, 0);
    // Holding the arm on the circle takes up to |G1| = 38.8 N·m at joint 1: with 20 N·m
    // the actuator saturates and the arm sags far below the circle.
    let tight = build(&scenario("torque_limit = 20.0")).run().unwrap();
    let m = Metrics::of(&tight);
    assert!(tight.tau.iter().flatten().all(|t| t.abs() <= 20.0));
    assert!((m.max_abs_torque[0] - 20.0).abs() < 1e-12);
    assert!(
        tight.torque_limited_samples > 100,
        "{}",
        tight.torque_limited_samples
    );
    assert!(m.max_joint_error[0] > 0.1, "{:?}", m.max_joint_error);
    let bad: Scenario = scenario("torque_limit = [20.0, -1.0]");
    let err = bad
        .build("t", &Resources::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("plant.torque_limit") && err.contains("-1"),
        "{err}"
    );
}

#[test]
fn relative_scheduling_scales_the_gains_by_their_initial_values() {
    // kp = kp0 (1 + k1 dKp) against eq. (8)'s kp0 + k1 dKp: for the same fuzzy outputs the
    // relative gains move kp0 times as far from kp0.
    let build = |scheduling: &str| {
        let text = format!(
            "[plant]\nbase = \"free\"\n[controller]\nkind = \"fuzzy-pid\"\n[controller.fuzzy]\nscheduling = \"{scheduling}\"\n[simulation]\nduration = 0.05\n"
        );
        let s: spacearm_sim::scenario::Scenario = toml::from_str(&text).unwrap();
        s.build("t", &spacearm_sim::scenario::Resources::default())
            .unwrap()
            .run()
            .unwrap()
    };
    let (abs, rel) = (build("absolute"), build("relative"));
    let (ka, kr) = (
        abs.joint_signal("kp").unwrap(),
        rel.joint_signal("kp").unwrap(),
    );
    // The first sample sees the same state in both runs, so the same fuzzy output dKp.
    for j in 0..2 {
        let dkp_abs = (ka[j][0] - 250.0) / 0.1;
        let dkp_rel = (kr[j][0] / 250.0 - 1.0) / 0.1;
        assert!(
            dkp_abs.abs() > 1e-3,
            "joint {j}: the scheduler must move kp for the test to tell"
        );
        assert!(
            (dkp_abs - dkp_rel).abs() < 1e-9,
            "joint {j}: {dkp_abs} vs {dkp_rel}"
        );
    }
}

/// `controller.fuzzy.firing_threshold` reaches the engine: at 1 only rules whose premise is
/// fully true fire, so on most samples no rule fires, every ΔK takes its default (0, the
/// middle of its range) and kp stays kp⁰ = 250; at the default 0 the scheduler moves kp
/// on most samples. `maxima` changes nothing for the paper's centroid system and picks the
/// maximum of a mom system.
#[test]
fn the_fuzzy_firing_threshold_and_maxima_keys_reach_the_engine() {
    let run = |extra: &str| {
        let text = format!(
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"fuzzy-pid\"\n[controller.fuzzy]\n{extra}\n[simulation]\nduration = 2.0\n"
        );
        let s: spacearm_sim::scenario::Scenario = toml::from_str(&text).unwrap();
        s.build("t", &spacearm_sim::scenario::Resources::default())
            .unwrap()
            .run()
            .unwrap()
    };
    let at_kp0 = |rec: &spacearm_sim::Record| {
        let kp = rec.joint_signal("kp").unwrap();
        let all = kp.iter().flatten().count();
        kp.iter().flatten().filter(|k| **k == 250.0).count() as f64 / all as f64
    };
    let (default, strict) = (run(""), run("firing_threshold = 1.0"));
    assert!(at_kp0(&default) < 0.1, "{}", at_kp0(&default));
    assert!(at_kp0(&strict) > 0.9, "{}", at_kp0(&strict));
    let fuzzylite = run("maxima = \"fuzzylite\"");
    assert_eq!(fuzzylite.q, default.q);
    // A scheduler whose every output set is two spikes at full height, at -0.5 and 0.5: mom
    // is their mean 0 by MATLAB's definition and the first, -0.5, by fuzzylite 6's, so kp is
    // kp⁰ = 250 or kp⁰ − k1 · 0.5 = 249.95 throughout.
    let mom = |maxima: &str| {
        let text = format!(
            "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"fuzzy-pid\"\n[controller.fuzzy]\nfis = \"mom.fis\"\nmaxima = \"{maxima}\"\n[simulation]\nduration = 0.5\n"
        );
        let s: spacearm_sim::scenario::Scenario = toml::from_str(&text).unwrap();
        let mut fis = String::from(
            "[System]\nName='mom'\nType='mamdani'\nNumInputs=2\nNumOutputs=3\nNumRules=2\nAndMethod='min'\nOrMethod='max'\nImpMethod='min'\nAggMethod='max'\nDefuzzMethod='mom'\n",
        );
        for i in 1..=2 {
            fis += &format!(
                "[Input{i}]\nName='in{i}'\nRange=[-3 3]\nNumMFs=1\nMF1='all':'trapmf',[-4 -3 3 4]\n"
            );
        }
        for k in 1..=3 {
            fis += &format!(
                "[Output{k}]\nName='out{k}'\nRange=[-1 1]\nNumMFs=2\nMF1='L':'trimf',[-1 -0.5 0]\nMF2='R':'trimf',[0 0.5 1]\n"
            );
        }
        fis += "[Rules]\n1 1, 1 1 1 (1) : 1\n1 1, 2 2 2 (1) : 1\n";
        let res = spacearm_sim::scenario::Resources {
            files: [("controller.fuzzy.fis".to_string(), fis)].into(),
            ..Default::default()
        };
        s.build("t", &res).unwrap().run().unwrap()
    };
    let kp = |r: &spacearm_sim::Record| r.joint_signal("kp").unwrap()[0].clone();
    assert!(kp(&mom("matlab")).iter().all(|k| (k - 250.0).abs() < 1e-12));
    assert!(
        kp(&mom("fuzzylite"))
            .iter()
            .all(|k| (k - 249.95).abs() < 1e-12)
    );
}

/// The paper's arm released into orbit with references resolved through J* from the release
/// on (carrying the momentum of the arm moving at the release): once ĝ has fallen the tool is
/// back on the circle in the inertial frame, while base-frame references leave it with the
/// drifting base. Before the release both are the ground's closed-form IK.
#[test]
fn the_released_paper_arm_tracks_in_the_inertial_frame_through_the_generalized_jacobian() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/ground-to-orbit-inertial.toml"
    ))
    .unwrap();
    let build = |text: &str| {
        let s: spacearm_sim::scenario::Scenario = toml::from_str(text).unwrap();
        s.build("t", &spacearm_sim::scenario::Resources::default())
            .unwrap()
    };
    let gj = build(&text);
    let bf = build(&text.replace("mode = \"generalized-jacobian\"", "mode = \"base-frame\""));
    let k = gj.release.as_ref().unwrap().0;
    assert_eq!(gj.reference.q[..=k], bf.reference.q[..=k]);
    assert_eq!(gj.reference.qd[..=k], bf.reference.qd[..=k]);
    assert_ne!(gj.reference.q[k + 1], bf.reference.q[k + 1]);
    let (a, b) = (gj.run().unwrap(), bf.run().unwrap());
    let (rms_gj, last_gj) = crate::tracking::world_error_after(&a, 15.0);
    let (rms_bf, _) = crate::tracking::world_error_after(&b, 15.0);
    assert!(
        rms_gj < 5e-3 && last_gj < 5e-3,
        "J*: {rms_gj} m RMS, {last_gj} m at the end"
    );
    assert!(
        rms_bf > 50.0 * rms_gj,
        "base frame {rms_bf} m against J* {rms_gj} m"
    );
}
