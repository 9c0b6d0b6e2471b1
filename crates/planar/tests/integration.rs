//! Integrators against conservation laws and closed forms: energy, momentum, convergence order,
//! tolerance, the generalized Jacobian along a momentum-conserving motion.

use crate::common;

use approx::assert_relative_eq;
use common::*;
use spacearm_integrate::{DormandPrince, DormandPrinceOptions, IntegrateError, OdeSystem, Rk4};
use spacearm_planar::{ArmOde, Model, Mount};

fn energy(model: &Model, x: &[f64]) -> f64 {
    let mut d = model.data();
    let nq = model.nq();
    model.kinetic_energy(&mut d, &x[..nq], &x[nq..]).unwrap()
        + model.potential_energy(&mut d, &x[..nq]).unwrap()
}

fn state(q: &[f64], qd: &[f64]) -> Vec<f64> {
    q.iter().chain(qd).copied().collect()
}

#[test]
fn rk4_conserves_energy_without_torque_on_both_bases() {
    for mount in [Mount::Fixed { g: 9.8 }, Mount::FreeFloating] {
        let (model, q, qd) = table4_state(mount);
        let mut ode = ArmOde::new(&model);
        let mut x = state(&q, &qd);
        let e0 = energy(&model, &x);
        let mut rk = Rk4::new(&x);
        let mut worst: f64 = 0.0;
        for i in 0..10_000 {
            rk.step(&mut ode, i as f64 * 1e-3, &mut x, 1e-3).unwrap();
            if i % 100 == 99 {
                worst = worst.max(((energy(&model, &x) - e0) / e0).abs());
            }
        }
        assert!(
            worst < 1e-7,
            "{mount:?}: relative energy drift {worst:e} (E0 = {e0})"
        );
    }
}

#[test]
fn free_base_conserves_momentum_under_joint_torques() {
    let model = Model::paper_table4(Mount::FreeFloating);
    let mut d = model.data();
    for start_moving in [false, true] {
        let (q, qd) = if start_moving {
            (
                vec![0.3, -0.2, 0.4, 0.7, -1.1],
                vec![0.05, -0.1, 0.2, -0.8, 1.3],
            )
        } else {
            (vec![0.0, 0.0, 0.0, -1.2, 1.5], vec![0.0; 5])
        };
        let mut x = state(&q, &qd);
        let p0 = model.linear_momentum(&mut d, &q, &qd).unwrap();
        let l0 = model.angular_momentum(&mut d, &q, &qd).unwrap();
        let mut ode = ArmOde::new(&model);
        let mut rk = Rk4::new(&x);
        let (mut dp, mut dl): (f64, f64) = (0.0, 0.0);
        for i in 0..10_000 {
            let t = i as f64 * 1e-3;
            // Torques change every step (zero-order hold) and swing the arm through large angles
            // at up to a few rad/s, the speeds of the paper's tracking task.
            ode.set_torque(&[2.0 * (2.0 * t).sin(), -1.5 * (3.0 * t).cos()])
                .unwrap();
            rk.step(&mut ode, t, &mut x, 1e-3).unwrap();
            let p = model.linear_momentum(&mut d, &x[..5], &x[5..]).unwrap();
            let l = model.angular_momentum(&mut d, &x[..5], &x[5..]).unwrap();
            dp = dp.max((p - p0).norm());
            dl = dl.max((l - l0).abs());
        }
        assert!(
            dp < 1e-9 && dl < 1e-9,
            "moving {start_moving}: |ΔP| = {dp:e}, |ΔL| = {dl:e}"
        );
        // The arm really moved.
        assert!((x[3] - q[3]).abs() > 0.1 || (x[4] - q[4]).abs() > 0.1);
    }
}

#[test]
fn centre_of_mass_stays_put_on_a_free_base_started_at_rest() {
    let model = Model::paper_table4(Mount::FreeFloating);
    let mut d = model.data();
    let q = [0.0, 0.0, 0.0, -1.2, 1.5];
    let c0 = model.center_of_mass(&mut d, &q).unwrap();
    let mut x = state(&q, &[0.0; 5]);
    let mut ode = ArmOde::new(&model);
    ode.set_torque(&[1.0, -0.4]).unwrap();
    let mut rk = Rk4::new(&x);
    rk.integrate(&mut ode, 0.0, &mut x, 3.0, 3000).unwrap();
    let c = model.center_of_mass(&mut d, &x[..5]).unwrap();
    assert!((c - c0).norm() < 1e-10, "{c} vs {c0}");
    assert!((x[0].abs() + x[1].abs()) > 1e-3, "base did not move");
}

/// Error of RK4 at step h against a much finer reference, for the fixed arm swinging under gravity.
fn rk4_error(model: &Model, x0: &[f64], t_end: f64, steps: usize, reference: &[f64]) -> f64 {
    let mut ode = ArmOde::new(model);
    let mut x = x0.to_vec();
    Rk4::new(&x)
        .integrate(&mut ode, 0.0, &mut x, t_end, steps)
        .unwrap();
    max_abs(x.iter().zip(reference).map(|(a, b)| a - b))
}

#[test]
fn rk4_converges_at_fourth_order() {
    // A swing about the hanging position: smooth enough that steps of 10 ms and below are in
    // the asymptotic regime.
    let model = Model::paper_table4(Mount::Fixed { g: 9.8 });
    let x0 = vec![std::f64::consts::PI - 0.6, 0.4, 0.5, -0.7];
    let t_end = 2.0;
    let mut reference = x0.clone();
    let mut dp = DormandPrince::new(
        &reference,
        DormandPrinceOptions {
            rtol: 1e-13,
            atol: 1e-13,
            ..Default::default()
        },
    );
    dp.integrate(&mut ArmOde::new(&model), 0.0, &mut reference, t_end)
        .unwrap();
    let errs: Vec<f64> = [200, 400, 800, 1600]
        .iter()
        .map(|&n| rk4_error(&model, &x0, t_end, n, &reference))
        .collect();
    for w in errs.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(
            (3.8..4.2).contains(&order),
            "observed order {order} from errors {errs:?}"
        );
    }
}

/// ẍ = −ω² x, x(0) = 1, ẋ(0) = 0.
struct Oscillator(f64);
impl OdeSystem<[f64; 2]> for Oscillator {
    type Error = std::convert::Infallible;
    fn derivative(&mut self, _t: f64, x: &[f64; 2], dx: &mut [f64; 2]) -> Result<(), Self::Error> {
        *dx = [x[1], -self.0 * self.0 * x[0]];
        Ok(())
    }
}

#[test]
fn dormand_prince_meets_its_tolerance_and_lands_on_the_end_time() {
    let w = 2.0;
    let mut previous_steps = 0;
    for tol in [1e-5, 1e-7, 1e-9, 1e-11] {
        let mut dp = DormandPrince::new(
            &[0.0; 2],
            DormandPrinceOptions {
                rtol: tol,
                atol: tol,
                ..Default::default()
            },
        );
        let mut x = [1.0, 0.0];
        let mut t = 0.0;
        let mut steps = 0;
        // Many short calls, as a sampled controller makes them: each must land exactly on its end.
        for k in 1..=100 {
            let t1 = k as f64 * 0.1;
            steps += dp
                .integrate(&mut Oscillator(w), t, &mut x, t1)
                .unwrap()
                .accepted;
            t = t1;
        }
        let exact = [(w * 10.0).cos(), -w * (w * 10.0).sin()];
        let err = max_abs([x[0] - exact[0], x[1] - exact[1]]);
        // Global error over ~3 periods stays within a small multiple of the local tolerance.
        assert!(err < 20.0 * tol, "tol {tol:e}: error {err:e}");
        assert!(
            steps > previous_steps,
            "tighter tolerance must take more steps"
        );
        previous_steps = steps;
    }
}

#[test]
fn dormand_prince_agrees_with_rk4_on_the_free_floating_arm() {
    let (model, q, qd) = table4_state(Mount::FreeFloating);
    let x0 = state(&q, &qd);
    let mut a = x0.clone();
    Rk4::new(&a)
        .integrate(&mut ArmOde::new(&model), 0.0, &mut a, 2.0, 20_000)
        .unwrap();
    let mut b = x0.clone();
    let stats = DormandPrince::new(
        &b,
        DormandPrinceOptions {
            rtol: 1e-11,
            atol: 1e-11,
            ..Default::default()
        },
    )
    .integrate(&mut ArmOde::new(&model), 0.0, &mut b, 2.0)
    .unwrap();
    assert!(stats.accepted > 10);
    for (x, y) in a.iter().zip(&b) {
        assert_relative_eq!(x, y, epsilon = 1e-8);
    }
}

#[test]
fn generalized_jacobian_predicts_the_end_effector_velocity_along_a_free_motion() {
    // Start at rest (zero momentum), drive the joints, and compare J*(q) q̇_m with the velocity of
    // the simulated end-effector path by central differences in time.
    let model = Model::paper_table4(Mount::FreeFloating);
    let mut d = model.data();
    let mut ode = ArmOde::new(&model);
    ode.set_torque(&[6.0, -3.0]).unwrap();
    let mut x = state(&[0.0, 0.0, 0.0, -1.0, 1.4], &[0.0; 5]);
    let h = 1e-4;
    let mut rk = Rk4::new(&x);
    let mut path = Vec::new();
    for i in 0..20_000 {
        path.push((model.end_effector(&mut d, &x[..5]).unwrap(), x.clone()));
        rk.step(&mut ode, i as f64 * h, &mut x, h).unwrap();
    }
    for k in [2000, 9000, 19_000] {
        let v_fd = (path[k + 1].0 - path[k - 1].0) / (2.0 * h);
        let xs = &path[k].1;
        let jstar = model.generalized_jacobian(&mut d, &xs[..5]).unwrap();
        let v = jstar * nalgebra::DVector::from_column_slice(&xs[8..10]);
        assert!(
            (&v - v_fd).norm() < 1e-6 * (1.0 + v_fd.norm()),
            "step {k}: J* q̇ = {v}, path gives {v_fd}"
        );
        assert!(v_fd.norm() > 0.05, "the end effector should be moving");
    }
}

/// ẋ = 0 until t = 0.5, then a sudden steep forcing: the steps grown over the quiet part fail
/// at the kink and are rejected until they are short enough.
struct Kink;
impl OdeSystem<[f64; 1]> for Kink {
    type Error = std::convert::Infallible;
    fn derivative(&mut self, t: f64, _x: &[f64; 1], dx: &mut [f64; 1]) -> Result<(), Self::Error> {
        dx[0] = 1e6 * (t - 0.5).max(0.0).powi(3);
        Ok(())
    }
}

#[test]
fn dormand_prince_counts_rejected_steps_against_its_step_budget() {
    let run = |max_steps| {
        let mut dp = DormandPrince::new(
            &[0.0],
            DormandPrinceOptions {
                rtol: 1e-9,
                atol: 1e-12,
                max_steps,
                ..Default::default()
            },
        );
        let mut x = [0.0];
        (dp.integrate(&mut Kink, 0.0, &mut x, 1.0), x)
    };
    let (stats, x) = run(1_000_000);
    let stats = stats.unwrap();
    assert!(stats.rejected > 0, "{stats:?}");
    assert!((x[0] - 1e6 * 0.5f64.powi(4) / 4.0).abs() < 1e-6 * x[0]);
    let needed = stats.accepted + stats.rejected;
    assert!(run(needed).0.is_ok());
    match run(needed - 1) {
        (
            Err(IntegrateError::TooManySteps {
                t, steps, rejected, ..
            }),
            x,
        ) => {
            assert_eq!(steps, needed - 1);
            assert!(rejected > 0 && rejected <= stats.rejected);
            // Stopped short, with the state where the last accepted step left it.
            assert!(t < 1.0);
            let exact = 1e6 * (t - 0.5).max(0.0).powi(4) / 4.0;
            assert!(
                (x[0] - exact).abs() <= 1e-6 * exact.max(1e-12),
                "{x:?} at {t}"
            );
        }
        (other, _) => panic!("expected TooManySteps, got {other:?}"),
    }
}

/// A chain of `n` links whose parameters vary along it, on a 40 kg base when free.
fn long_chain(n: usize, mount: Mount) -> Model {
    let links = (0..n)
        .map(|i| {
            let s = (i as f64 * 0.7).sin();
            spacearm_planar::Link {
                a: 0.2 + 0.05 * s,
                b: 0.25 - 0.04 * s,
                mass: 1.0 + 0.3 * s,
                inertia: 0.02 + 0.005 * s,
            }
        })
        .collect();
    let base = Some(spacearm_planar::BaseBody {
        mass: 40.0,
        inertia: 6.0,
        b: 0.5,
    });
    Model::new(spacearm_planar::Arm { base, links }, mount).unwrap()
}

/// Largest change of `invariant` along an RK4 run of `ode` from `x0` over `t_end` in `steps`.
fn rk4_drift(
    ode: &mut ArmOde,
    x0: &[f64],
    t_end: f64,
    steps: usize,
    mut torque: impl FnMut(f64) -> Vec<f64>,
    mut invariant: impl FnMut(&[f64]) -> f64,
) -> f64 {
    let mut x = x0.to_vec();
    let i0 = invariant(&x);
    let mut rk = Rk4::new(&x);
    let h = t_end / steps as f64;
    let mut worst: f64 = 0.0;
    for i in 0..steps {
        let t = i as f64 * h;
        ode.set_torque(&torque(t)).unwrap();
        rk.step(ode, t, &mut x, h).unwrap();
        worst = worst.max((invariant(&x) - i0).abs());
    }
    worst
}

#[test]
fn a_long_chain_falling_under_gravity_conserves_energy() {
    // 12 bodies: the articulated-body path. Released from a bent pose with no torque, the
    // chain whips (joint rates reach tens of rad/s); RK4's energy error must fall at fourth
    // order with the step, which it cannot if the dynamics are not conservative.
    let model = long_chain(12, Mount::Fixed { g: 9.8 });
    let q: Vec<f64> = (0..12).map(|i| 0.3 * (i as f64 * 1.3).cos()).collect();
    let x0 = state(&q, &[0.0; 12]);
    let mut ode = ArmOde::new(&model);
    let drift = |ode: &mut ArmOde, steps| {
        rk4_drift(
            ode,
            &x0,
            1.0,
            steps,
            |_| vec![0.0; 12],
            |x| energy(&model, x),
        )
    };
    let (coarse, fine) = (drift(&mut ode, 2000), drift(&mut ode, 4000));
    let scale = model.total_mass() * 9.8 * model.reach();
    assert!(
        coarse / fine > 12.0,
        "drift {coarse:e} then {fine:e}: not fourth order"
    );
    assert!(fine < 1e-8 * scale, "energy drift {fine:e} (scale {scale})");
}

#[test]
fn a_long_free_chain_conserves_momentum_under_joint_torques() {
    // 11 bodies on a free base: the articulated-body path with the carrier's 2 × 2 solve.
    // Joint torques are internal: RK4's momentum error must fall at fourth order.
    let model = long_chain(10, Mount::FreeFloating);
    let nq = model.nq();
    let q: Vec<f64> = (0..nq).map(|i| 0.3 * (i as f64 * 1.3).cos()).collect();
    let qd: Vec<f64> = (0..nq).map(|i| 0.2 * (i as f64 * 0.9).sin()).collect();
    let x0 = state(&q, &qd);
    let mut ode = ArmOde::new(&model);
    let mut d = model.data();
    let tau = |t: f64| (0..10).map(|j| (2.0 * t + j as f64).sin()).collect();
    let mut drift = |ode: &mut ArmOde, steps, which: usize| {
        rk4_drift(ode, &x0, 1.0, steps, tau, |x| {
            let (q, qd) = x.split_at(nq);
            match which {
                0 => model.linear_momentum(&mut d, q, qd).unwrap().x,
                1 => model.linear_momentum(&mut d, q, qd).unwrap().y,
                _ => model.angular_momentum(&mut d, q, qd).unwrap(),
            }
        })
    };
    for which in 0..3 {
        let (coarse, fine) = (drift(&mut ode, 500, which), drift(&mut ode, 1000, which));
        assert!(
            coarse / fine > 12.0,
            "component {which}: {coarse:e} then {fine:e}"
        );
        assert!(fine < 1e-8, "component {which}: drift {fine:e}");
    }
}
