//! The algorithms against mechanics on random trees (branches, revolute, continuous, prismatic
//! and fixed joints about random axes, random inertias, fixed and free bases): M is the kinetic
//! energy's Hessian and positive definite, ABA inverts RNEA, the bias does no work beyond Ṁ's,
//! G is the gradient of V, Jacobians are the derivatives of forward kinematics, and a free-flyer
//! is invariant under moving its base.

use crate::common;

use common::*;
use nalgebra::{DMatrix, DVector, Matrix3};
use proptest::prelude::*;
use spacearm_spatial::{Base, Model};

fn full_tau(model: &Model, tau: &[f64]) -> DVector<f64> {
    let mut t = DVector::zeros(model.nv());
    t.rows_mut(model.base_dofs(), tau.len())
        .copy_from_slice(tau);
    t
}

/// q ⊕ ε·dir.
fn moved(model: &Model, q: &[f64], dir: &[f64], eps: f64) -> Vec<f64> {
    let mut out = vec![0.0; q.len()];
    model
        .integrate_configuration(q, dir, eps, &mut out)
        .unwrap();
    out
}

/// The rotation vector of a rotation matrix close to the identity's neighbourhood (log map).
fn log_so3(r: &Matrix3<f64>) -> nalgebra::Vector3<f64> {
    let c = ((r.trace() - 1.0) / 2.0).clamp(-1.0, 1.0);
    let theta = c.acos();
    let w = nalgebra::Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    );
    if theta < 1e-9 {
        w * 0.5
    } else {
        w * (theta / (2.0 * theta.sin()))
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// M is symmetric, positive definite, and ½ vᵀ M v is the kinetic energy summed over bodies.
    #[test]
    fn mass_matrix_is_the_kinetic_energy_and_positive_definite((model, q, v, _tau) in model_state(base(), 8)) {
        let mut d = model.data();
        let m = model.mass_matrix(&mut d, &q).unwrap().clone();
        prop_assert_eq!(&m, &m.transpose());
        prop_assert!(m.clone().cholesky().is_some(), "M not positive definite: {m}");
        let vv = DVector::from_column_slice(&v);
        let t = model.kinetic_energy(&mut d, &q, &v).unwrap();
        let quad = 0.5 * vv.dot(&(&m * &vv));
        prop_assert!((t - quad).abs() <= 1e-12 * (1.0 + t.abs()), "T = {t}, ½vᵀMv = {quad}");
    }

    /// ABA(q, v, τ) = M⁻¹(τ − h), RNEA(q, v, ABA(q, v, τ)) = τ, and RNEA(q, v, a) = M a + h.
    #[test]
    fn aba_is_the_inverse_of_rnea((model, q, v, tau) in model_state(base(), 8)) {
        let mut d = model.data();
        let m = model.mass_matrix(&mut d, &q).unwrap().clone();
        let h = model.bias(&mut d, &q, &v).unwrap().clone();
        let tf = full_tau(&model, &tau);
        let expected = m.clone().cholesky().unwrap().solve(&(&tf - &h));
        let a = model.forward_dynamics(&mut d, &q, &v, &tau).unwrap().clone();
        let scale = 1.0 + max_abs(expected.iter().copied());
        prop_assert!((&a - &expected).amax() <= 1e-9 * scale, "ABA {a} vs M⁻¹(τ − h) {expected}");
        let back = model.inverse_dynamics(&mut d, &q, &v, a.as_slice()).unwrap().clone();
        prop_assert!((&back - &tf).amax() <= 1e-9 * (1.0 + tf.amax()), "RNEA(ABA) {back} vs τ {tf}");
        let probe = DVector::from_fn(model.nv(), |i, _| ((i * 7 % 5) as f64) - 2.0);
        let t = model.inverse_dynamics(&mut d, &q, &v, probe.as_slice()).unwrap().clone();
        let mah = &m * &probe + &h;
        prop_assert!((&t - &mah).amax() <= 1e-10 * (1.0 + mah.amax()));
    }

    /// Without gravity the bias does exactly the work of the changing inertia:
    /// vᵀ h = ½ vᵀ Ṁ v (so that dT/dt = τ·v), Ṁ by central differences along q ⊕ ε v.
    #[test]
    fn the_bias_does_the_work_of_the_changing_mass_matrix(
        (model, q, v, _tau) in model_state(prop_oneof![Just(Base::Fixed { g: 0.0 }), Just(Base::ORBIT)], 8)
    ) {
        let mut d = model.data();
        let vv = DVector::from_column_slice(&v);
        let h = model.bias(&mut d, &q, &v).unwrap().clone();
        let eps = 1e-6;
        let mp = model.mass_matrix(&mut d, &moved(&model, &q, &v, eps)).unwrap().clone();
        let mm = model.mass_matrix(&mut d, &moved(&model, &q, &v, -eps)).unwrap().clone();
        let mdot = (mp - mm) / (2.0 * eps);
        let lhs = vv.dot(&h);
        let rhs = 0.5 * vv.dot(&(&mdot * &vv));
        let m = model.mass_matrix(&mut d, &q).unwrap();
        let scale = 1.0 + vv.dot(&(m * &vv)) * (1.0 + vv.amax());
        prop_assert!((lhs - rhs).abs() <= 1e-6 * scale, "vᵀh = {lhs}, ½vᵀṀv = {rhs}");
    }

    /// G is the gradient of the potential energy: G·δ = dV(q ⊕ ε δ)/dε.
    #[test]
    fn gravity_is_the_gradient_of_the_potential((model, q, v, _tau) in model_state(base(), 8)) {
        let mut d = model.data();
        let g = model.gravity_vector(&mut d, &q).unwrap().clone();
        let eps = 1e-6;
        let vp = model.potential_energy(&mut d, &moved(&model, &q, &v, eps)).unwrap();
        let vm = model.potential_energy(&mut d, &moved(&model, &q, &v, -eps)).unwrap();
        let fd = (vp - vm) / (2.0 * eps);
        let dot = g.dot(&DVector::from_column_slice(&v));
        let scale = 1.0 + model.total_mass() * model.gravity() * 4.0 * max_abs(v.iter().copied());
        prop_assert!((dot - fd).abs() <= 1e-7 * scale, "G·v = {dot}, dV/dt = {fd}");
    }

    /// Every frame's Jacobian (LOCAL_WORLD_ALIGNED) maps v to the finite-difference velocity of
    /// its origin and its angular velocity in world axes, the free-flyer's base twist taken in
    /// the base frame; and it agrees with the frame's twist from the forward pass.
    #[test]
    fn frame_jacobians_are_derivatives_of_forward_kinematics((model, q, v, _tau) in model_state(base(), 8)) {
        let mut d = model.data();
        let eps = 1e-6;
        let (qp, qm) = (moved(&model, &q, &v, eps), moved(&model, &q, &v, -eps));
        for f in 0..model.frames().len() {
            let xp = model.frame_placement(&mut d, &qp, f).unwrap();
            let xm = model.frame_placement(&mut d, &qm, f).unwrap();
            let lin = (xp.translation - xm.translation) / (2.0 * eps);
            let ang = log_so3(&(xp.rotation * xm.rotation.transpose())) / (2.0 * eps);
            let j = model.frame_jacobian(&mut d, &q, f).unwrap().clone();
            let jv = &j * DVector::from_column_slice(&v);
            let scale = 1.0 + jv.amax();
            for k in 0..3 {
                prop_assert!((jv[k] - lin[k]).abs() <= 1e-6 * scale, "frame {f} linear: J v = {jv}, fd {lin}");
                prop_assert!((jv[k + 3] - ang[k]).abs() <= 1e-6 * scale, "frame {f} angular: J v = {jv}, fd {ang}");
            }
            let tw = model.frame_velocity(&mut d, &q, &v, f).unwrap();
            let tw = tw.to_vector();
            prop_assert!((jv - tw).amax() <= 1e-12 * scale);
        }
    }

    /// Forward kinematics gives each joint's frame as the frame of the link it moves (the
    /// frames placed at their joint's origin), whatever the internal alignment of the axes.
    #[test]
    fn joint_placements_are_the_frames_of_the_links_they_move((model, q, _v, _tau) in model_state(base(), 8)) {
        let mut d = model.data();
        let joints = model.forward_kinematics(&mut d, &q).unwrap().to_vec();
        let frames = model.frame_placements(&mut d, &q).unwrap().to_vec();
        let mut seen = 0;
        for (f, x) in model.frames().iter().zip(&frames) {
            if let (Some(k), true) = (f.parent, f.placement == spacearm_spatial::Transform::IDENTITY) {
                prop_assert!((x.rotation - joints[k].rotation).amax() < 1e-14);
                prop_assert!((x.translation - joints[k].translation).amax() < 1e-14);
                seen += 1;
            }
        }
        prop_assert!(seen >= model.joints().len());
    }

    /// With the base twist in the base frame, a free-flyer's M(q) and (without gravity) h(q, v)
    /// depend on the joints only: moving and turning the whole system changes nothing.
    #[test]
    fn a_free_flyer_is_invariant_under_moving_its_base(
        (model, q, v, _tau) in model_state(Just(Base::ORBIT), 8),
        pose in prop::array::uniform7(-1.0..1.0f64),
    ) {
        let mut d = model.data();
        let mut q2 = q.clone();
        q2[..7].copy_from_slice(&pose);
        if q2[3..7].iter().map(|x| x * x).sum::<f64>() < 1e-2 {
            q2[6] = 1.0;
        }
        model.normalize_configuration(&mut q2);
        let m1 = model.mass_matrix(&mut d, &q).unwrap().clone();
        let m2 = model.mass_matrix(&mut d, &q2).unwrap().clone();
        prop_assert!((&m1 - &m2).amax() <= 1e-11 * (1.0 + m1.amax()));
        let h1 = model.bias(&mut d, &q, &v).unwrap().clone();
        let h2 = model.bias(&mut d, &q2, &v).unwrap().clone();
        prop_assert!((&h1 - &h2).amax() <= 1e-10 * (1.0 + h1.amax()));
    }

    /// J* maps joint rates to the end-effector twist when the base reacts at zero momentum: the
    /// base twist −H_b⁻¹ H_bm q̇_m makes the total momentum vanish, and then J v = J* q̇_m.
    #[test]
    fn generalized_jacobian_is_the_zero_momentum_map((model, q, v, _tau) in model_state(Just(Base::ORBIT), 8)) {
        let mut d = model.data();
        let n = model.n_actuated();
        prop_assume!(n > 0);
        let m = model.mass_matrix(&mut d, &q).unwrap().clone();
        let qm = DVector::from_column_slice(&v[6..]);
        let hb = m.view((0, 0), (6, 6)).into_owned();
        let hbm = m.view((0, 6), (6, n)).into_owned();
        let vb = -hb.cholesky().unwrap().solve(&(&hbm * &qm));
        let mut vz = v.clone();
        vz[..6].copy_from_slice(vb.as_slice());
        let h = model.momentum(&mut d, &q, &vz).unwrap();
        let hs = 1.0 + model.total_mass() * max_abs(v.iter().copied());
        prop_assert!(h.linear.amax() <= 1e-11 * hs && h.angular.amax() <= 1e-11 * hs, "momentum {h:?}");
        let frame = model.end_effector();
        let js = model.generalized_jacobian(&mut d, &q, frame).unwrap().clone();
        let tw = model.frame_velocity(&mut d, &q, &vz, frame).unwrap().to_vector();
        let pred = &js * &qm;
        prop_assert!((pred - tw).amax() <= 1e-10 * (1.0 + tw.amax()));
    }

    /// The base rows of M give the system's momentum in the base frame about the base origin:
    /// [H_b H_bm] v is the world momentum (about the world origin) carried into the base frame.
    /// (The released arm's references rest on it: the base drift H_b⁻¹ h at momentum h.)
    #[test]
    fn base_rows_of_the_mass_matrix_are_the_momentum_in_the_base_frame((model, q, v, _tau) in model_state(Just(Base::ORBIT), 8)) {
        let mut d = model.data();
        let m = model.mass_matrix(&mut d, &q).unwrap().clone();
        let rows = m.view((0, 0), (6, model.nv())) * DVector::from_column_slice(&v);
        let h = model.momentum(&mut d, &q, &v).unwrap();
        let r = spacearm_spatial::quaternion_matrix([q[3], q[4], q[5], q[6]]).unwrap();
        let base = spacearm_spatial::Transform::new(r, spacearm_spatial::V3::new(q[0], q[1], q[2]));
        let local = base.act_inv_force(&h).to_vector();
        let hs = 1.0 + model.total_mass() * max_abs(v.iter().copied()) * (1.0 + max_abs(q[..3].iter().copied()));
        prop_assert!((&rows - local).amax() <= 1e-10 * hs, "{rows} against {local}");
    }
}

#[test]
fn a_fixed_base_generalized_jacobian_is_the_jacobian_of_the_joints() {
    let model = shipped("industrial6", Base::Fixed { g: 9.81 });
    let mut d = model.data();
    let q = [0.3, -0.7, 1.1, 0.2, -0.4, 0.9];
    let j: DMatrix<f64> = model
        .frame_jacobian(&mut d, &q, model.end_effector())
        .unwrap()
        .clone();
    let js = model
        .generalized_jacobian(&mut d, &q, model.end_effector())
        .unwrap();
    assert_eq!(&j, js);
}
