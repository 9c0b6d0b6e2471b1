//! The tree as an ODE under RK4 and Dormand–Prince: the quaternion stays unit, momentum is
//! conserved in free flight under joint torques, energy without them, J* predicts the
//! end-effector twist of a run started at rest, and the configuration's exponential map is
//! consistent with its rate.

use crate::common;

use common::*;
use nalgebra::DVector;
use proptest::prelude::*;
use spacearm_integrate::{DormandPrince, DormandPrinceOptions, OdeSystem, Rk4};
use spacearm_spatial::{Base, Inertial, Model, RobotDescription, SpatialError, Transform, TreeOde};

fn quaternion_error(x: &[f64]) -> f64 {
    (x[3..7].iter().map(|v| v * v).sum::<f64>().sqrt() - 1.0).abs()
}

fn energy(model: &Model, x: &[f64]) -> f64 {
    let mut d = model.data();
    let (q, v) = x.split_at(model.nq());
    model.kinetic_energy(&mut d, q, v).unwrap() + model.potential_energy(&mut d, q).unwrap()
}

/// A spacecraft state with the arm bent and everything moving.
fn moving_spacecraft(model: &Model) -> Vec<f64> {
    let mut q = vec![0.3, -0.2, 0.1, 0.1, -0.2, 0.3, 0.9];
    q.extend([0.4, -0.6, 0.3, 1.2, -0.5, 0.7, 0.2]);
    model.normalize_configuration(&mut q);
    let v = [
        0.05, -0.02, 0.03, 0.04, -0.06, 0.08, 0.5, -0.4, 0.6, -0.3, 0.7, -0.5, 0.4,
    ];
    q.into_iter().chain(v).collect()
}

/// The same ODE without the projection: shows what the projection prevents.
struct Unprojected<'m>(TreeOde<'m>);

impl OdeSystem<Vec<f64>> for Unprojected<'_> {
    type Error = SpatialError;
    fn derivative(&mut self, t: f64, x: &Vec<f64>, dx: &mut Vec<f64>) -> Result<(), SpatialError> {
        self.0.derivative(t, x, dx)
    }
}

/// A rigid body with three distinct moments (the spacecraft's bus) spun about its intermediate
/// axis, where it flips over and over (the tennis-racket effect): 200 s of RK4 at 20 ms keep
/// |q| = 1 to 1e-12 and the same run without the projection drifts; so does Dormand–Prince
/// with a loose tolerance, and a spacecraft holding its arm over 100 s at 5 ms.
#[test]
fn the_quaternion_stays_unit_over_a_long_run() {
    let mut bus = RobotDescription::new("bus", "bus");
    bus.link(
        "bus",
        Some(Inertial {
            origin: Transform::IDENTITY,
            mass: 400.0,
            inertia: [150.667, 0.0, 0.0, 198.667, 0.0, 218.667],
            line: 0,
        }),
    );
    let body = Model::new(&bus, Base::ORBIT).unwrap();
    let x0 = vec![
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.1, 0.2, -0.1, 0.01, 2.0, 0.01,
    ];
    let (mut ode, mut raw) = (TreeOde::new(&body), Unprojected(TreeOde::new(&body)));
    let (mut x, mut y) = (x0.clone(), x0.clone());
    let mut rk = Rk4::new(&x);
    let (mut worst, mut drift): (f64, f64) = (0.0, 0.0);
    let mut d = body.data();
    let mut lowest: f64 = 1.0;
    for i in 0..10_000 {
        let t = i as f64 * 0.02;
        rk.step(&mut ode, t, &mut x, 0.02).unwrap();
        rk.step(&mut raw, t, &mut y, 0.02).unwrap();
        worst = worst.max(quaternion_error(&x));
        drift = drift.max(quaternion_error(&y));
        // World y component of the body's spin axis: it starts at 1 and flips to −1.
        lowest = lowest.min(body.frame_placement(&mut d, &x[..7], 0).unwrap().rotation[(1, 1)]);
    }
    assert!(
        lowest < -0.9,
        "the body should flip over, lowest y·y = {lowest}"
    );
    assert!(worst < 1e-12, "RK4 with projection: ||q| − 1| = {worst:e}");
    assert!(
        drift > 1e-10,
        "without the projection the norm should drift, got {drift:e}"
    );
    let opts = DormandPrinceOptions {
        rtol: 1e-5,
        atol: 1e-7,
        ..Default::default()
    };
    let (mut dp, mut dp_raw) = (DormandPrince::new(&x0, opts), DormandPrince::new(&x0, opts));
    let (mut x, mut y) = (x0.clone(), x0.clone());
    let (mut worst, mut drift): (f64, f64) = (0.0, 0.0);
    for i in 0..200 {
        let (t0, t1) = (i as f64, (i + 1) as f64);
        dp.integrate(&mut ode, t0, &mut x, t1).unwrap();
        dp_raw.integrate(&mut raw, t0, &mut y, t1).unwrap();
        worst = worst.max(quaternion_error(&x));
        drift = drift.max(quaternion_error(&y));
    }
    assert!(worst < 1e-12, "Dormand–Prince: ||q| − 1| = {worst:e}");
    assert!(
        drift > 1e-10,
        "Dormand–Prince without the projection should drift, got {drift:e}"
    );
    let model = shipped("spacecraft7", Base::ORBIT);
    let x0 = moving_spacecraft(&model);
    let pd = Pd::new(&model, &x0, 0.3);
    let mut ode = TreeOde::new(&model);
    let mut x = x0.clone();
    let mut rk = Rk4::new(&x);
    let mut worst: f64 = 0.0;
    for i in 0..20_000 {
        let t = i as f64 * 5e-3;
        ode.set_torque(&pd.torque(&model, &x, t)).unwrap();
        rk.step(&mut ode, t, &mut x, 5e-3).unwrap();
        worst = worst.max(quaternion_error(&x));
    }
    assert!(
        worst < 1e-12,
        "spacecraft with its arm: ||q| − 1| = {worst:e}"
    );
}

/// Joint torques of a PD law tracking q_k(0) + 0.8 sin((0.5 + 0.2k) t), with gains scaled by
/// each joint's effective inertia 1/(M⁻¹)_kk at the start (closed-loop bandwidth about 3 rad/s
/// for every joint, a 0.005 kg·m² wrist and an 8 kg·m² shoulder alike). Open-loop torques on a
/// limp arm would whip its light wrist to hundreds of rad/s and test RK4's step, not the physics.
struct Pd {
    start: Vec<f64>,
    inertia: Vec<f64>,
    amplitude: f64,
}

impl Pd {
    fn new(model: &Model, x0: &[f64], amplitude: f64) -> Pd {
        let (nq, n) = (model.nq(), model.n_actuated());
        let mut d = model.data();
        let m = model.mass_matrix(&mut d, &x0[..nq]).unwrap().clone();
        let minv = m.try_inverse().unwrap();
        let b = model.base_dofs();
        Pd {
            start: x0[nq - n..nq].to_vec(),
            inertia: (b..model.nv()).map(|i| 1.0 / minv[(i, i)]).collect(),
            amplitude,
        }
    }

    fn torque(&self, model: &Model, x: &[f64], t: f64) -> Vec<f64> {
        let (nq, n) = (model.nq(), model.n_actuated());
        let (q, v) = (&x[nq - n..nq], &x[x.len() - n..]);
        let (w, zeta) = (3.0, 0.7);
        (0..n)
            .map(|k| {
                let r = self.start[k] + self.amplitude * ((0.5 + 0.2 * k as f64) * t).sin();
                self.inertia[k] * (w * w * (r - q[k]) - 2.0 * zeta * w * v[k])
            })
            .collect()
    }
}

/// Momentum about the world origin of a free-flyer under joint torques and no gravity: RK4,
/// 10 s at 1 ms with the torques changing every step.
fn momentum_drift(model: &Model, x0: &[f64]) -> (f64, f64) {
    let mut d = model.data();
    let nq = model.nq();
    let h0 = model.momentum(&mut d, &x0[..nq], &x0[nq..]).unwrap();
    let mut ode = TreeOde::new(model);
    let pd = Pd::new(model, x0, 0.8);
    let mut x = x0.to_vec();
    let mut rk = Rk4::new(&x);
    let mut worst: f64 = 0.0;
    for i in 0..10_000 {
        let t = i as f64 * 1e-3;
        ode.set_torque(&pd.torque(model, &x, t)).unwrap();
        rk.step(&mut ode, t, &mut x, 1e-3).unwrap();
        if i % 10 == 9 {
            let h = model.momentum(&mut d, &x[..nq], &x[nq..]).unwrap();
            worst = worst.max((h - h0).to_vector().amax());
        }
    }
    (worst, h0.to_vector().amax())
}

/// Conserved to 1e-9 relative to max(1, |h0|) (kg·m/s and kg·m²/s) over 10 s at 1 ms.
#[test]
fn a_free_flyer_conserves_momentum_under_joint_torques() {
    let model = shipped("spacecraft7", Base::ORBIT);
    let moving = moving_spacecraft(&model);
    let mut rest = moving.clone();
    rest[model.nq()..].fill(0.0);
    for x0 in [moving, rest] {
        let (drift, h0) = momentum_drift(&model, &x0);
        assert!(
            drift < 1e-9 * h0.max(1.0),
            "spacecraft: momentum drift {drift:e} (|h0| = {h0})"
        );
    }
    let paper = shipped("paper_arm", Base::ORBIT);
    let mut x = paper.neutral();
    x[7] = -1.0;
    x.extend([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let (drift, _) = momentum_drift(&paper, &x);
    assert!(
        drift < 1e-9,
        "paper arm from rest: momentum drift {drift:e}"
    );
}

/// No torque: RK4 at 0.25 ms for 2 s keeps the total energy to 1e-8 relative (measured: 6e-10
/// for the falling industrial arm, 1e-13 to 1e-10 for the others). The steps are small because a
/// falling arm whips its light wrist (0.001–0.005 kg·m²) to tens of rad/s.
#[test]
fn energy_is_conserved_without_torques() {
    let cases = [
        (shipped("spacecraft7", Base::ORBIT), None),
        (
            shipped("industrial6", Base::Fixed { g: 9.81 }),
            Some([0.3, -0.7, 1.1, 0.2, -0.4, 0.9]),
        ),
        (shipped("spacecraft7", Base::FreeFlyer { g: 9.81 }), None),
        (
            shipped("paper_arm", Base::Fixed { g: 9.81 }),
            Some([0.3, -0.7, 0.0, 0.0, 0.0, 0.0]),
        ),
    ];
    for (model, q) in cases {
        let mut x: Vec<f64> = match q {
            Some(q) => q[..model.nq()]
                .iter()
                .copied()
                .chain([0.5, -0.4, 0.6, -1.0, 0.7, -0.5])
                .collect(),
            None => moving_spacecraft(&model),
        };
        x.truncate(model.nq() + model.nv());
        let e0 = energy(&model, &x);
        let mut ode = TreeOde::new(&model);
        let mut rk = Rk4::new(&x);
        let mut worst: f64 = 0.0;
        let dt = 2.5e-4;
        for i in 0..8_000 {
            rk.step(&mut ode, i as f64 * dt, &mut x, dt).unwrap();
            if i % 40 == 39 {
                worst = worst.max((energy(&model, &x) - e0).abs());
            }
        }
        let rel = worst / e0.abs().max(1.0);
        eprintln!(
            "{} ({:?}): relative energy drift {rel:.1e}",
            model.name(),
            model.base()
        );
        assert!(
            rel < 1e-8,
            "{}: energy drift {worst:e} of {e0}",
            model.name()
        );
    }
}

#[test]
fn the_generalized_jacobian_predicts_the_twist_of_a_run_from_rest() {
    let model = shipped("spacecraft7", Base::ORBIT);
    let nq = model.nq();
    let mut d = model.data();
    let mut x = moving_spacecraft(&model);
    for v in &mut x[nq..] {
        *v = 0.0;
    }
    let ee = model.end_effector();
    let mut ode = TreeOde::new(&model);
    let mut rk = Rk4::new(&x);
    let pd = Pd::new(&model, &x, 0.8);
    let mut worst: f64 = 0.0;
    let mut largest: f64 = 0.0;
    for i in 0..3_000 {
        let t = i as f64 * 1e-3;
        ode.set_torque(&pd.torque(&model, &x, t)).unwrap();
        rk.step(&mut ode, t, &mut x, 1e-3).unwrap();
        if i % 100 == 99 {
            let (q, v) = x.split_at(nq);
            let js = model.generalized_jacobian(&mut d, q, ee).unwrap().clone();
            let predicted = js * DVector::from_column_slice(&v[6..]);
            let twist = model.frame_velocity(&mut d, q, v, ee).unwrap().to_vector();
            worst = worst.max((predicted - twist).amax());
            largest = largest.max(twist.amax());
        }
    }
    assert!(
        largest > 0.1,
        "the run should move the end effector, max twist {largest}"
    );
    assert!(worst < 1e-9, "J* q̇ vs the simulated twist: {worst:e}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// d/dt (q ⊕ t v) at t = 0 is the configuration rate, and the exponential map of a constant
    /// twist is a one-parameter group: (q ⊕ a v) ⊕ b v = q ⊕ (a + b) v.
    #[test]
    fn the_exponential_map_integrates_the_configuration_rate(
        (model, q, v, _tau) in model_state(base(), 6),
        a in -1.5..1.5f64,
        b in -1.5..1.5f64,
    ) {
        let nq = model.nq();
        let mut rate = vec![0.0; nq];
        model.configuration_rate(&q, &v, &mut rate).unwrap();
        let eps = 1e-6;
        let (mut qp, mut qm) = (vec![0.0; nq], vec![0.0; nq]);
        model.integrate_configuration(&q, &v, eps, &mut qp).unwrap();
        model.integrate_configuration(&q, &v, -eps, &mut qm).unwrap();
        for i in 0..nq {
            let fd = (qp[i] - qm[i]) / (2.0 * eps);
            prop_assert!((fd - rate[i]).abs() <= 1e-7 * (1.0 + rate[i].abs()), "q[{i}]: fd {fd} vs rate {}", rate[i]);
        }
        let (mut qa, mut qab, mut direct) = (vec![0.0; nq], vec![0.0; nq], vec![0.0; nq]);
        model.integrate_configuration(&q, &v, a, &mut qa).unwrap();
        model.integrate_configuration(&qa, &v, b, &mut qab).unwrap();
        model.integrate_configuration(&q, &v, a + b, &mut direct).unwrap();
        let mut d = model.data();
        let x1 = model.frame_placement(&mut d, &qab, model.end_effector()).unwrap();
        let x2 = model.frame_placement(&mut d, &direct, model.end_effector()).unwrap();
        prop_assert!((x1.translation - x2.translation).amax() <= 1e-11);
        prop_assert!((x1.rotation - x2.rotation).amax() <= 1e-11);
    }

    /// Momentum is conserved on random free-flying trees too (RK4 over 10 s under joint torques
    /// and no gravity): the drift is at rounding level, or, on a fast-spinning tree, RK4's own
    /// truncation error, which halving the step cuts by about 2⁴ (at least 8 is asked).
    #[test]
    fn random_free_flyers_conserve_momentum((model, q, v, _tau) in model_state(Just(Base::ORBIT), 5)) {
        let mut d = model.data();
        let h0 = model.momentum(&mut d, &q, &v).unwrap();
        let scale = 1.0 + h0.to_vector().amax();
        let drift = |dt: f64| {
            let nq = model.nq();
            let mut ode = TreeOde::new(&model);
            let mut x: Vec<f64> = q.iter().chain(&v).copied().collect();
            let pd = Pd::new(&model, &x, 0.5);
            let mut rk = Rk4::new(&x);
            let steps = (10.0 / dt).round() as usize;
            for i in 0..steps {
                let t = i as f64 * dt;
                ode.set_torque(&pd.torque(&model, &x, t)).unwrap();
                rk.step(&mut ode, t, &mut x, dt).unwrap();
            }
            let h = model.momentum(&mut model.data(), &x[..nq], &x[nq..]).unwrap();
            (h - h0).to_vector().amax()
        };
        let coarse = drift(1e-3);
        if coarse > 1e-9 * scale {
            let fine = drift(5e-4);
            prop_assert!(fine <= coarse / 8.0, "drift {coarse:e} at 1 ms, {fine:e} at 0.5 ms (scale {scale})");
        }
    }
}
