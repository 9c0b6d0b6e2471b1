//! The analytical derivatives of RNEA and ABA against central finite differences of the
//! algorithms themselves, on random trees (chains and branches, revolute, continuous,
//! prismatic and fixed joints about random axes) on fixed and free bases, at random states.
//! Configuration columns are tangent directions: q ⊕ ε e_k by the exponential map
//! ([`Model::integrate_configuration`]), Pinocchio's `integrate`. ∂q̈/∂τ is M⁻¹: M times it is
//! the identity. The derivative of the generalized Jacobian's product J* q̇ likewise.

use crate::common;

use common::*;
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use spacearm_spatial::{Base, Model};

/// Central differences, column by column, of `f` along the tangent direction e_k of `x`:
/// `step(x, k, ε)` moves x, `f` evaluates the quantity.
fn central<F, S>(n_out: usize, n_dir: usize, eps: f64, mut step: S, mut f: F) -> DMatrix<f64>
where
    S: FnMut(usize, f64) -> Vec<f64>,
    F: FnMut(&[f64]) -> DVector<f64>,
{
    let mut out = DMatrix::zeros(n_out, n_dir);
    for k in 0..n_dir {
        let plus = f(&step(k, eps));
        let minus = f(&step(k, -eps));
        out.set_column(k, &((plus - minus) / (2.0 * eps)));
    }
    out
}

/// q ⊕ ε e_k.
fn along_q(model: &Model, q: &[f64], k: usize, eps: f64) -> Vec<f64> {
    let mut dir = vec![0.0; model.nv()];
    dir[k] = 1.0;
    let mut out = vec![0.0; model.nq()];
    model
        .integrate_configuration(q, &dir, eps, &mut out)
        .unwrap();
    out
}

fn along(x: &[f64], k: usize, eps: f64) -> Vec<f64> {
    let mut out = x.to_vec();
    out[k] += eps;
    out
}

/// Largest entry difference, relative to the larger matrix's largest entry (and 1).
fn relative(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).amax() / (1.0 + a.amax().max(b.amax()))
}

/// A random acceleration from the state's velocity (any vector will do; this one varies).
fn acceleration(v: &[f64]) -> Vec<f64> {
    v.iter()
        .enumerate()
        .map(|(i, x)| 1.5 * x - 0.3 * i as f64)
        .collect()
}

const EPS: f64 = 1e-6;
const TOL: f64 = 1e-6;

/// The tolerance a comparison with central differences at `eps` can claim: `TOL`, or more on
/// an ill-conditioned tree (light bodies, large M⁻¹), where the differences at `eps` and
/// `eps / 2` already disagree; `fd` and `fd_half` are those two.
fn fd_tolerance(fd: &DMatrix<f64>, fd_half: &DMatrix<f64>) -> f64 {
    TOL.max(8.0 * relative(fd, fd_half))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(150))]

    /// ∂τ/∂q and ∂τ/∂v of the RNEA are its finite differences.
    #[test]
    fn rnea_derivatives_are_the_finite_differences((model, q, v, _tau) in model_state(base(), 8)) {
        let mut d = model.data();
        let a = acceleration(&v);
        let (dq, dv) = model.rnea_derivatives(&mut d, &q, &v, &a).unwrap();
        let (dq, dv) = (dq.clone(), dv.clone());
        let nv = model.nv();
        let mut rnea = |q: &[f64], v: &[f64]| model.inverse_dynamics(&mut d, q, v, &a).unwrap().clone();
        let fq = central(nv, nv, EPS, |k, e| along_q(&model, &q, k, e), |x| rnea(x, &v));
        let fv = central(nv, nv, EPS, |k, e| along(&v, k, e), |x| rnea(&q, x));
        prop_assert!(relative(&dq, &fq) < TOL, "∂τ/∂q {dq} against {fq}");
        prop_assert!(relative(&dv, &fv) < TOL, "∂τ/∂v {dv} against {fv}");
    }

    /// ∂q̈/∂q, ∂q̈/∂v and the joint columns of ∂q̈/∂τ of the ABA are its finite differences;
    /// M ∂q̈/∂τ = 1 (the base columns included); q̈ is the ABA's, to the bit.
    #[test]
    fn aba_derivatives_are_the_finite_differences((model, q, v, tau) in model_state(base(), 8)) {
        let mut d = model.data();
        let qdd = model.forward_dynamics(&mut d, &q, &v, &tau).unwrap().clone();
        let (dq, dv, dtau) = model.aba_derivatives(&mut d, &q, &v, &tau).unwrap();
        let (dq, dv, dtau) = (dq.clone(), dv.clone(), dtau.clone());
        prop_assert_eq!(&d.ddq, &qdd);
        let (nv, n, b) = (model.nv(), model.n_actuated(), model.base_dofs());
        let mut aba = |q: &[f64], v: &[f64], t: &[f64]| model.forward_dynamics(&mut d, q, v, t).unwrap().clone();
        let fq = central(nv, nv, EPS, |k, e| along_q(&model, &q, k, e), |x| aba(x, &v, &tau));
        let fv = central(nv, nv, EPS, |k, e| along(&v, k, e), |x| aba(&q, x, &tau));
        let ft = central(nv, n, EPS, |k, e| along(&tau, k, e), |x| aba(&q, &v, x));
        let fq2 = central(nv, nv, EPS / 2.0, |k, e| along_q(&model, &q, k, e), |x| aba(x, &v, &tau));
        let fv2 = central(nv, nv, EPS / 2.0, |k, e| along(&v, k, e), |x| aba(&q, x, &tau));
        prop_assert!(relative(&dq, &fq2) < fd_tolerance(&fq, &fq2), "∂q̈/∂q {dq} against {fq2}");
        prop_assert!(relative(&dv, &fv2) < fd_tolerance(&fv, &fv2), "∂q̈/∂v {dv} against {fv2}");
        let joints = dtau.columns(b, n).into_owned();
        prop_assert!(relative(&joints, &ft) < TOL, "∂q̈/∂τ {joints} against {ft}");
        let m = model.mass_matrix(&mut d, &q).unwrap();
        let id = m * &dtau;
        prop_assert!((id - DMatrix::identity(nv, nv)).amax() < 1e-9, "M M⁻¹");
        prop_assert_eq!(&dtau, &dtau.transpose());
    }

    /// The ABA's ∂q̈/∂q and ∂q̈/∂v are −M⁻¹ times the RNEA's at q̈: with the RNEA derivatives
    /// taken on their own at the acceleration the ABA returns.
    #[test]
    fn aba_derivatives_are_the_rnea_derivatives_through_the_mass_matrix((model, q, v, tau) in model_state(base(), 8)) {
        let mut d = model.data();
        let (dq, dv, _) = model.aba_derivatives(&mut d, &q, &v, &tau).unwrap();
        let (dq, dv) = (dq.clone(), dv.clone());
        let qdd = d.ddq.clone();
        let (rq, rv) = model.rnea_derivatives(&mut d, &q, &v, qdd.as_slice()).unwrap();
        let (rq, rv) = (rq.clone(), rv.clone());
        let m = model.mass_matrix(&mut d, &q).unwrap();
        prop_assert!(relative(&(m * &dq), &(-rq)) < 1e-9);
        prop_assert!(relative(&(m * &dv), &(-rv)) < 1e-9);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(150))]

    /// ∂(J* q̇)/∂q is the finite difference of the generalized Jacobian times the joint rates,
    /// for every frame, on fixed bases (where J* is the frame Jacobian) and free ones.
    #[test]
    fn generalized_jacobian_derivative_is_the_finite_difference((model, q, v, _tau) in model_state(base(), 8)) {
        let mut d = model.data();
        let (nv, b) = (model.nv(), model.base_dofs());
        let qd = v[b..].to_vec();
        let qdv = DVector::from_column_slice(&qd);
        for frame in 0..model.frames().len() {
            let ours = model.generalized_jacobian_derivative(&mut d, &q, &qd, frame).unwrap().clone();
            let mut jq = |q: &[f64]| model.generalized_jacobian(&mut d, q, frame).unwrap() * &qdv;
            let fd = central(6, nv, EPS, |k, e| along_q(&model, &q, k, e), |x| jq(x));
            prop_assert!(relative(&ours, &fd) < TOL, "frame {frame}: {ours} against {fd}");
        }
    }
}

/// A free-flyer in orbit: moving the base changes nothing (no gravity), so ∂τ/∂q and ∂q̈/∂q
/// have zero base columns; under gravity the base's attitude matters and its position does not.
#[test]
fn a_free_base_enters_the_configuration_derivatives_through_gravity_only() {
    for (g, attitude) in [(0.0, false), (9.81, true)] {
        let model = shipped("spacecraft7", Base::FreeFlyer { g });
        let mut d = model.data();
        let mut q = vec![0.3, -0.2, 0.1, 0.1, -0.2, 0.3, 0.9];
        q.extend([0.4, -0.6, 0.3, 1.2, -0.5, 0.7, 0.2]);
        model.normalize_configuration(&mut q);
        let v: Vec<f64> = (0..13).map(|k| 0.3 - 0.05 * k as f64).collect();
        let tau: Vec<f64> = (0..7).map(|k| 2.0 - 0.5 * k as f64).collect();
        let (dq, _, _) = model.aba_derivatives(&mut d, &q, &v, &tau).unwrap();
        assert_eq!(dq.columns(0, 3).amax(), 0.0, "base position, g = {g}");
        assert_eq!(
            dq.columns(3, 3).amax() > 1e-6,
            attitude,
            "base attitude, g = {g}"
        );
        let (dtq, _) = model.rnea_derivatives(&mut d, &q, &v, &v).unwrap();
        assert_eq!(dtq.columns(0, 3).amax(), 0.0);
        assert_eq!(dtq.columns(3, 3).amax() > 1e-6, attitude);
    }
}

/// The derivatives refuse what the algorithms refuse, naming the argument.
#[test]
fn derivatives_check_their_arguments() {
    let model = shipped("industrial6", Base::Fixed { g: 9.81 });
    let mut d = model.data();
    let q = [0.1; 6];
    let err = model
        .rnea_derivatives(&mut d, &q, &[0.0; 5], &[0.0; 6])
        .unwrap_err();
    assert!(err.to_string().contains('v'), "{err}");
    let err = model
        .aba_derivatives(&mut d, &q, &[0.0; 6], &[f64::NAN; 6])
        .unwrap_err();
    assert!(err.to_string().contains("tau"), "{err}");
    let free = shipped("industrial6", Base::ORBIT);
    let mut d = free.data();
    let mut q = free.neutral();
    q[3..7].fill(0.0);
    assert!(
        free.aba_derivatives(&mut d, &q, &[0.0; 12], &[0.0; 6])
            .is_err()
    );
}
