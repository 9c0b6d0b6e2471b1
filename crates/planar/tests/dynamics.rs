//! The dynamics against physics: closed forms, finite differences of the Lagrangian, the
//! skew-symmetry of Ṁ − 2C, translation invariance, static balance.

use crate::common;

use approx::assert_relative_eq;
use common::*;
use nalgebra::DVector;
use proptest::prelude::*;
use spacearm_planar::{Model, ModelError, Mount};

fn shifted(q: &[f64], i: usize, h: f64) -> Vec<f64> {
    let mut v = q.to_vec();
    v[i] += h;
    v
}

fn along(q: &[f64], dir: &[f64], h: f64) -> Vec<f64> {
    q.iter().zip(dir).map(|(a, b)| a + h * b).collect()
}

/// h from finite differences of the Lagrangian L = T − V alone (T and V are computed from body
/// velocities and heights, not from M or h):
/// h_i = d/dt(∂L/∂q̇_i)|_{q̈=0} − ∂L/∂q_i.
fn bias_from_lagrangian(model: &Model, q: &[f64], qd: &[f64]) -> DVector<f64> {
    let mut d = model.data();
    let nq = model.nq();
    let t = |d: &mut spacearm_planar::Data, q: &[f64], qd: &[f64]| {
        model.kinetic_energy(d, q, qd).unwrap()
    };
    let v = |d: &mut spacearm_planar::Data, q: &[f64]| model.potential_energy(d, q).unwrap();
    let dv = 1e-3; // T is quadratic in q̇: central differences in q̇ are exact up to round-off.
    let momentum = |d: &mut spacearm_planar::Data, q: &[f64], i: usize| {
        (t(d, q, &shifted(qd, i, dv)) - t(d, q, &shifted(qd, i, -dv))) / (2.0 * dv)
    };
    let eps = 1e-5;
    DVector::from_fn(nq, |i, _| {
        let dp_dt = (momentum(&mut d, &along(q, qd, eps), i)
            - momentum(&mut d, &along(q, qd, -eps), i))
            / (2.0 * eps);
        let dt_dq = (t(&mut d, &shifted(q, i, eps), qd) - t(&mut d, &shifted(q, i, -eps), qd))
            / (2.0 * eps);
        let dv_dq =
            (v(&mut d, &shifted(q, i, eps)) - v(&mut d, &shifted(q, i, -eps))) / (2.0 * eps);
        dp_dt - dt_dq + dv_dq
    })
}

#[test]
fn fixed_two_link_mass_matrix_and_gravity_match_the_textbook_closed_form() {
    let model = Model::paper_table4(Mount::Fixed { g: 9.8 });
    let mut d = model.data();
    let links = &model.arm().links;
    let (l1, a1, a2) = (links[0].length(), links[0].a, links[1].a);
    let (m1, m2, i1, i2) = (
        links[0].mass,
        links[1].mass,
        links[0].inertia,
        links[1].inertia,
    );
    for &(q1, q2) in &[(0.0, 0.0), (0.3, -1.2), (-2.0, 2.5), (1.0, 3.0)] {
        let q = [q1, q2];
        let m = model.mass_matrix(&mut d, &q).unwrap().clone();
        let c2 = f64::cos(q2);
        let m11 = m1 * a1 * a1 + i1 + m2 * (l1 * l1 + a2 * a2 + 2.0 * l1 * a2 * c2) + i2;
        let m12 = m2 * (a2 * a2 + l1 * a2 * c2) + i2;
        let m22 = m2 * a2 * a2 + i2;
        assert_relative_eq!(m[(0, 0)], m11, max_relative = 1e-13);
        assert_relative_eq!(m[(0, 1)], m12, max_relative = 1e-13);
        assert_relative_eq!(m[(1, 0)], m12, max_relative = 1e-13);
        assert_relative_eq!(m[(1, 1)], m22, max_relative = 1e-13);
        // V = g (m1 a1 cos q1 + m2 (l1 cos q1 + a2 cos q12)), G = ∂V/∂q.
        let g = 9.8;
        let s1 = q1.sin();
        let s12 = (q1 + q2).sin();
        let gv = model.gravity_vector(&mut d, &q).unwrap();
        assert_relative_eq!(
            gv[0],
            -g * (m1 * a1 * s1 + m2 * (l1 * s1 + a2 * s12)),
            epsilon = 1e-12
        );
        assert_relative_eq!(gv[1], -g * m2 * a2 * s12, epsilon = 1e-12);
    }
}

#[test]
fn single_link_pendulum_obeys_its_equation_of_motion() {
    // I_pivot q̈ = τ + m g a sin q (angle from the upward vertical: gravity tips it over).
    let arm = spacearm_planar::Arm {
        base: None,
        links: vec![spacearm_planar::Link {
            a: 0.4,
            b: 0.6,
            mass: 2.0,
            inertia: 0.1,
        }],
    };
    let model = Model::new(arm, Mount::Fixed { g: 9.8 }).unwrap();
    let mut d = model.data();
    let ip = 2.0 * 0.4 * 0.4 + 0.1;
    for &q in &[0.0, 0.5, -1.3, 2.9] {
        let qdd = model
            .forward_dynamics(&mut d, &[q], &[1.7], &[0.3])
            .unwrap()[0];
        assert_relative_eq!(
            qdd,
            (0.3 + 2.0 * 9.8 * 0.4 * f64::sin(q)) / ip,
            max_relative = 1e-13
        );
    }
}

#[test]
fn holding_torque_equal_to_gravity_gives_zero_acceleration() {
    let model = Model::paper_table4(Mount::Fixed { g: 9.8 });
    let mut d = model.data();
    let q = [0.4, -0.9];
    let g = model.gravity_vector(&mut d, &q).unwrap().clone();
    let qdd = model
        .forward_dynamics(&mut d, &q, &[0.0, 0.0], g.as_slice())
        .unwrap();
    assert!(max_abs(qdd.iter().copied()) < 1e-12, "{qdd:?}");
}

#[test]
fn free_base_dynamics_do_not_depend_on_where_the_base_is() {
    let (model, q, qd) = table4_state(Mount::FreeFloating);
    let mut d = model.data();
    let a = model
        .forward_dynamics(&mut d, &q, &qd, &[2.0, -1.0])
        .unwrap()
        .to_vec();
    let mut far = q.clone();
    far[0] += 1.0e4;
    far[1] -= 3.0e3;
    let b = model
        .forward_dynamics(&mut d, &far, &qd, &[2.0, -1.0])
        .unwrap()
        .to_vec();
    for (x, y) in a.iter().zip(&b) {
        assert_relative_eq!(x, y, epsilon = 1e-12);
    }
}

#[test]
fn bad_states_are_errors_not_panics() {
    let model = Model::paper_table4(Mount::FreeFloating);
    let mut d = model.data();
    assert!(matches!(
        model.forward_dynamics(&mut d, &[0.0; 4], &[0.0; 5], &[0.0; 2]),
        Err(ModelError::Dimension {
            what: "q",
            expected: 5,
            got: 4
        })
    ));
    assert!(matches!(
        model.forward_dynamics(&mut d, &[0.0; 5], &[0.0; 5], &[0.0; 3]),
        Err(ModelError::Dimension {
            what: "tau",
            expected: 2,
            got: 3
        })
    ));
    assert!(matches!(
        model.forward_dynamics(
            &mut d,
            &[0.0, 0.0, f64::NAN, 0.0, 0.0],
            &[0.0; 5],
            &[0.0; 2]
        ),
        Err(ModelError::NotFinite {
            what: "q",
            index: 2,
            ..
        })
    ));
    let bad = spacearm_planar::Arm {
        links: vec![spacearm_planar::Link {
            a: 0.5,
            b: 0.5,
            mass: -1.0,
            inertia: 0.1,
        }],
        ..spacearm_planar::Arm::paper_table4()
    };
    assert!(matches!(
        Model::new(bad, Mount::Fixed { g: 9.8 }),
        Err(ModelError::InvalidLink {
            index: 0,
            field: "mass",
            ..
        })
    ));
    assert!(matches!(
        Model::new(
            spacearm_planar::Arm::paper_table4(),
            Mount::Fixed { g: -1.0 }
        ),
        Err(ModelError::InvalidGravity { .. })
    ));
    // Gravity is bounded: at 1e300 the gravity forces overflow.
    let gravity = |g| Model::new(spacearm_planar::Arm::paper_table4(), Mount::Fixed { g });
    assert!(gravity(spacearm_planar::MAX_GRAVITY).is_ok());
    for g in [1000.5, 1e300] {
        let err = gravity(g).unwrap_err();
        assert!(matches!(err, ModelError::InvalidGravity { .. }), "{err}");
        let text = err.to_string();
        assert!(
            text.contains(&format!("{g:?}")) && text.contains("1000"),
            "{text}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn mass_matrix_is_symmetric_positive_definite_and_gives_the_kinetic_energy((model, q, qd) in model_and_state()) {
        let mut d = model.data();
        let m = model.mass_matrix(&mut d, &q).unwrap().clone();
        let scale = max_abs(m.iter().copied());
        prop_assert!(max_abs((&m - m.transpose()).iter().copied()) <= 1e-12 * scale);
        let eig = m.clone().symmetric_eigen();
        prop_assert!(eig.eigenvalues.min() > 0.0, "eigenvalues {}", eig.eigenvalues);
        let qdv = DVector::from_column_slice(&qd);
        let t_from_m = 0.5 * qdv.dot(&(&m * &qdv));
        let t = model.kinetic_energy(&mut d, &q, &qd).unwrap();
        prop_assert!((t_from_m - t).abs() <= 1e-11 * (1.0 + t), "{t_from_m} vs {t}");
    }

    #[test]
    fn bias_matches_finite_differences_of_the_lagrangian((model, q, qd) in model_and_state()) {
        let mut d = model.data();
        let h = model.bias(&mut d, &q, &qd).unwrap().clone();
        let h_fd = bias_from_lagrangian(&model, &q, &qd);
        let scale = 1.0 + max_abs(h.iter().copied());
        let err = max_abs((&h - &h_fd).iter().copied());
        prop_assert!(err <= 2e-6 * scale, "h {h} vs finite differences {h_fd}");
    }

    #[test]
    fn coriolis_matrix_reproduces_the_bias_and_mdot_minus_2c_is_skew((model, q, qd) in model_and_state()) {
        let mut d = model.data();
        let c = model.coriolis_matrix(&mut d, &q, &qd).unwrap().clone();
        let g = model.gravity_vector(&mut d, &q).unwrap().clone();
        let h = model.bias(&mut d, &q, &qd).unwrap().clone();
        let qdv = DVector::from_column_slice(&qd);
        let scale = 1.0 + max_abs(h.iter().copied());
        prop_assert!(max_abs((&c * &qdv + &g - &h).iter().copied()) <= 1e-11 * scale);
        // Ṁ by a central difference along q̇ (exact to O(ε²)).
        let eps = 1e-6;
        let mp = model.mass_matrix(&mut d, &along(&q, &qd, eps)).unwrap().clone();
        let mm = model.mass_matrix(&mut d, &along(&q, &qd, -eps)).unwrap().clone();
        let mdot = (mp - mm) / (2.0 * eps);
        let s = &mdot - 2.0 * &c;
        let sc = 1.0 + max_abs(mdot.iter().copied());
        prop_assert!(max_abs((&s + s.transpose()).iter().copied()) <= 1e-6 * sc, "Ṁ − 2C = {s}");
    }

    #[test]
    fn gravity_vector_is_the_gradient_of_the_potential((model, q, _qd) in model_and_state()) {
        let mut d = model.data();
        let g = model.gravity_vector(&mut d, &q).unwrap().clone();
        let eps = 1e-6;
        for i in 0..model.nq() {
            let fd = (model.potential_energy(&mut d, &shifted(&q, i, eps)).unwrap()
                - model.potential_energy(&mut d, &shifted(&q, i, -eps)).unwrap())
                / (2.0 * eps);
            prop_assert!((fd - g[i]).abs() <= 1e-6 * (1.0 + g[i].abs()), "G[{i}] = {} vs {fd}", g[i]);
        }
    }

    #[test]
    fn forward_dynamics_inverts_the_equation_of_motion((model, q, qd) in model_and_state(), seed in prop::collection::vec(-20.0..20.0f64, 4)) {
        let mut d = model.data();
        let tau: Vec<f64> = (0..model.n_joints()).map(|i| seed[i % seed.len()]).collect();
        let qdd = DVector::from_column_slice(model.forward_dynamics(&mut d, &q, &qd, &tau).unwrap());
        let m = model.mass_matrix(&mut d, &q).unwrap().clone();
        let h = model.bias(&mut d, &q, &qd).unwrap().clone();
        let base = model.base_dofs();
        let lhs = m * qdd + h;
        for i in 0..model.nq() {
            let expect = if i >= base { tau[i - base] } else { 0.0 };
            prop_assert!((lhs[i] - expect).abs() <= 1e-9 * (1.0 + expect.abs() + lhs[i].abs()));
        }
    }

    #[test]
    fn forward_dynamics_of_long_chains_solves_the_assembled_equation_of_motion(
        (model, q, qd) in with_state(chain_on(5..=64, mount())),
        seed in prop::collection::vec(-20.0..20.0f64, 7),
    ) {
        // 5–8 bodies go through the stack path, longer chains through the articulated-body
        // algorithm; both must solve M q̈ = τ − h with M and h assembled independently.
        let mut d = model.data();
        let tau: Vec<f64> = (0..model.n_joints()).map(|i| seed[i % seed.len()]).collect();
        let qdd = DVector::from_column_slice(model.forward_dynamics(&mut d, &q, &qd, &tau).unwrap());
        let m = model.mass_matrix(&mut d, &q).unwrap().clone();
        let h = model.bias(&mut d, &q, &qd).unwrap().clone();
        let base = model.base_dofs();
        let lhs = &m * &qdd + &h;
        for i in 0..model.nq() {
            let expect = if i >= base { tau[i - base] } else { 0.0 };
            // Relative to the size of the terms that cancel in row i.
            let terms: f64 = (0..model.nq()).map(|k| (m[(i, k)] * qdd[k]).abs()).sum::<f64>()
                + h[i].abs() + expect.abs();
            prop_assert!((lhs[i] - expect).abs() <= 1e-10 * terms, "row {i} of {}: {} vs {expect} (terms {terms})", model.nq(), lhs[i]);
        }
    }
}
