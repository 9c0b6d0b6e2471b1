//! Kinematics against geometry: eq. (1) and (4) closed forms, finite differences of forward
//! kinematics, IK round trips on both branches, the reachable annulus.

use crate::common;

use approx::assert_relative_eq;
use common::*;
use nalgebra::{DVector, Vector2};
use proptest::prelude::*;
use spacearm_planar::{
    Elbow, Model, ModelError, Mount, two_link_ik, two_link_jacobian, two_link_joint_rates,
};

#[test]
fn end_effector_follows_eq_1_and_eq_4() {
    let fixed = Model::paper_table4(Mount::Fixed { g: 9.8 });
    let mut d = fixed.data();
    let (q1, q2) = (0.3, -1.1);
    let p = fixed.end_effector(&mut d, &[q1, q2]).unwrap();
    assert_relative_eq!(p.x, -q1.sin() - (q1 + q2).sin(), epsilon = 1e-15);
    assert_relative_eq!(p.y, q1.cos() + (q1 + q2).cos(), epsilon = 1e-15);

    let free = Model::paper_table4(Mount::FreeFloating);
    let mut d = free.data();
    let (x0, y0, t0) = (0.2, -0.4, 0.6);
    let p = free.end_effector(&mut d, &[x0, y0, t0, q1, q2]).unwrap();
    let b0 = 0.5;
    assert_relative_eq!(
        p.x,
        x0 - b0 * t0.sin() - (t0 + q1).sin() - (t0 + q1 + q2).sin(),
        epsilon = 1e-15
    );
    assert_relative_eq!(
        p.y,
        y0 + b0 * t0.cos() + (t0 + q1).cos() + (t0 + q1 + q2).cos(),
        epsilon = 1e-15
    );
}

#[test]
fn unreachable_targets_name_the_point_and_the_annulus() {
    let err = two_link_ik(1.0, 0.5, Vector2::new(2.0, 0.5), Elbow::Positive).unwrap_err();
    match err {
        ModelError::Unreachable {
            x, y, r_min, r_max, ..
        } => {
            assert_eq!((x, y, r_min, r_max), (2.0, 0.5, 0.5, 1.5));
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("[0.5, 1.5]"), "{err}");
    assert!(two_link_ik(1.0, 0.5, Vector2::new(0.1, 0.1), Elbow::Negative).is_err());
    let three = Model::new(
        spacearm_planar::Arm {
            links: vec![spacearm_planar::Arm::paper_table4().links[0]; 3],
            ..spacearm_planar::Arm::paper_table4()
        },
        Mount::Fixed { g: 0.0 },
    )
    .unwrap();
    assert!(matches!(
        three.inverse_kinematics(Vector2::new(1.0, 0.0), Elbow::Positive),
        Err(ModelError::IkNeedsTwoLinks { links: 3 })
    ));
}

#[test]
fn targets_on_the_annulus_edges_are_reachable() {
    // Stretched out (r = l1 + l2) and folded (r = |l1 − l2|).
    let q = two_link_ik(1.0, 0.5, Vector2::new(-1.5, 0.0), Elbow::Positive).unwrap();
    assert_relative_eq!(q[1], 0.0, epsilon = 1e-7);
    assert_relative_eq!(q[0], std::f64::consts::FRAC_PI_2, epsilon = 1e-12);
    let q = two_link_ik(1.0, 0.5, Vector2::new(0.0, 0.5), Elbow::Negative).unwrap();
    assert_relative_eq!(q[1].abs(), std::f64::consts::PI, epsilon = 1e-7);
}

#[test]
fn stretched_arm_has_a_singular_jacobian() {
    let err = two_link_joint_rates(1.0, 1.0, [0.3, 0.0], Vector2::new(0.1, 0.0)).unwrap_err();
    assert!(matches!(err, ModelError::SingularJacobian { .. }));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn jacobian_matches_finite_differences_of_forward_kinematics((model, q, _qd) in model_and_state()) {
        let mut d = model.data();
        let j = model.jacobian(&mut d, &q).unwrap().clone();
        let eps = 1e-6;
        for i in 0..model.nq() {
            let mut qp = q.clone();
            qp[i] += eps;
            let mut qm = q.clone();
            qm[i] -= eps;
            let col = (model.end_effector(&mut d, &qp).unwrap() - model.end_effector(&mut d, &qm).unwrap()) / (2.0 * eps);
            prop_assert!((col.x - j[(0, i)]).abs() < 1e-8 && (col.y - j[(1, i)]).abs() < 1e-8, "column {i}: {col} vs {}", j.column(i));
        }
    }

    #[test]
    fn ik_round_trips_on_both_branches(l1 in 0.2..2.0f64, l2 in 0.2..2.0f64, s in 0.001..0.999f64, angle in -3.2..3.2f64) {
        let (r_min, r_max) = ((l1 - l2).abs(), l1 + l2);
        let r = r_min + s * (r_max - r_min);
        let target = Vector2::new(r * angle.cos(), r * angle.sin());
        for elbow in [Elbow::Positive, Elbow::Negative] {
            let q = two_link_ik(l1, l2, target, elbow).unwrap();
            let on_branch = match elbow { Elbow::Positive => q[1] >= 0.0, Elbow::Negative => q[1] <= 0.0 };
            prop_assert!(on_branch, "{:?} gave q2 = {}", elbow, q[1]);
            let x = -l1 * q[0].sin() - l2 * (q[0] + q[1]).sin();
            let y = l1 * q[0].cos() + l2 * (q[0] + q[1]).cos();
            prop_assert!((x - target.x).abs() < 1e-9 && (y - target.y).abs() < 1e-9, "{elbow:?}: ({x}, {y}) vs {target}");
        }
    }

    #[test]
    fn joint_rates_invert_the_jacobian(l1 in 0.2..2.0f64, l2 in 0.2..2.0f64, q1 in -3.0..3.0f64, q2 in 0.1..3.0f64, sign in prop::bool::ANY, vx in -1.0..1.0f64, vy in -1.0..1.0f64) {
        let q = [q1, if sign { q2 } else { -q2 }];
        let v = Vector2::new(vx, vy);
        let qd = two_link_joint_rates(l1, l2, q, v).unwrap();
        let back = two_link_jacobian(l1, l2, q) * qd;
        prop_assert!((back - v).norm() < 1e-9 * (1.0 + qd.norm()));
    }

    #[test]
    fn generalized_jacobian_is_the_end_effector_velocity_at_zero_momentum((model, q, qd) in with_state(model_on(Just(Mount::FreeFloating)))) {
        // Choose the base rates that cancel the momentum of the joint rates: H_b q̇_b = −H_bm q̇_m.
        let mut d = model.data();
        let m = model.mass_matrix(&mut d, &q).unwrap().clone();
        let n = model.n_joints();
        let qm = DVector::from_column_slice(&qd[3..]);
        let hb = m.view((0, 0), (3, 3)).into_owned();
        let hbm = m.view((0, 3), (3, n)).into_owned();
        let qb = -hb.cholesky().unwrap().solve(&(hbm * &qm));
        let full: Vec<f64> = qb.iter().chain(qm.iter()).copied().collect();
        prop_assert!(model.linear_momentum(&mut d, &q, &full).unwrap().norm() < 1e-9);
        let jstar = model.generalized_jacobian(&mut d, &q).unwrap().clone();
        let jfull = model.jacobian(&mut d, &q).unwrap();
        let v_true = jfull * DVector::from_column_slice(&full);
        let v_star = jstar * qm;
        prop_assert!((v_true - v_star).norm() < 1e-9, "J* mispredicts");
    }
}
