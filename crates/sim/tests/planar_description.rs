//! A planar arm turned into a tree description (`Robot::description`) is the same robot for the
//! spatial engine: on random arms of one to six links, its mass matrix, bias, gravity and
//! forward dynamics are the planar engine's, on the ground and (through the map of planar
//! rates to the base's body-frame twist) on a free base.
//!
//! The map, as `crates/spatial/tests/planar.rs` states it for the paper's arm: planar x → x,
//! planar y → z, counter-clockwise angles → rotations about −y; a free base `[x0, y0, θ0]` is
//! the position `(x0, 0, y0)` with a rotation θ0 about −y, and v = P q̇_p.

use nalgebra::{DMatrix, DVector, Vector3};
use proptest::prelude::*;
use spacearm_planar::{Arm, BaseBody, Link, Model, Mount};
use spacearm_spatial::Base;

fn close_all(a: &[f64], b: &[f64], what: &str) -> Result<(), TestCaseError> {
    prop_assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        prop_assert!(
            (x - y).abs() <= 1e-11 * scale,
            "{}[{}]: spatial {} vs planar {}",
            what,
            i,
            x,
            y
        );
    }
    Ok(())
}

fn link() -> impl Strategy<Value = Link> {
    (0.1..1.0f64, 0.1..1.0f64, 0.5..10.0f64, 0.01..2.0f64).prop_map(|(a, b, mass, inertia)| Link {
        a,
        b,
        mass,
        inertia,
    })
}

fn arm() -> impl Strategy<Value = Arm> {
    (
        prop::collection::vec(link(), 1..=6),
        (5.0..100.0f64, 0.5..20.0f64, 0.1..1.0f64),
    )
        .prop_map(|(links, (mass, inertia, b))| Arm {
            base: Some(BaseBody { mass, inertia, b }),
            links,
        })
}

/// The 3D configuration and velocity of a planar free-base state, and P with v = P q̇_p.
fn lift(qp: &[f64], qdp: &[f64]) -> (Vec<f64>, Vec<f64>, DMatrix<f64>) {
    let (x0, y0, th) = (qp[0], qp[1], qp[2]);
    let (s, c) = (0.5 * th).sin_cos();
    let mut q3 = vec![x0, 0.0, y0, 0.0, -s, 0.0, c];
    q3.extend_from_slice(&qp[3..]);
    let n = qp.len() - 3;
    let (st, ct) = th.sin_cos();
    let mut p = DMatrix::zeros(6 + n, 3 + n);
    p[(0, 0)] = ct;
    p[(0, 1)] = st;
    p[(2, 0)] = -st;
    p[(2, 1)] = ct;
    p[(4, 2)] = -1.0;
    for j in 0..n {
        p[(6 + j, 3 + j)] = 1.0;
    }
    let v3 = (&p * DVector::from_column_slice(qdp)).as_slice().to_vec();
    (q3, v3, p)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn on_the_ground_the_description_has_the_planar_dynamics(
        arm in arm(),
        state in prop::collection::vec(-3.0..3.0f64, 18),
        g in 0.0..12.0f64,
    ) {
        let planar = Model::new(arm, Mount::Fixed { g }).unwrap();
        let n = planar.n_joints();
        let (q, v, tau) = (&state[..n], &state[6..6 + n], &state[12..12 + n]);
        let description = spacearm_sim::plant::planar_description(&planar);
        let tree = spacearm_spatial::Model::new(&description, Base::Fixed { g }).unwrap();
        let (mut dp, mut ds) = (planar.data(), tree.data());
        close_all(tree.mass_matrix(&mut ds, q).unwrap().as_slice(), planar.mass_matrix(&mut dp, q).unwrap().as_slice(), "M")?;
        close_all(tree.bias(&mut ds, q, v).unwrap().as_slice(), planar.bias(&mut dp, q, v).unwrap().as_slice(), "h")?;
        close_all(tree.gravity_vector(&mut ds, q).unwrap().as_slice(), planar.gravity_vector(&mut dp, q).unwrap().as_slice(), "G")?;
        let a = planar.forward_dynamics(&mut dp, q, v, tau).unwrap().to_vec();
        close_all(tree.forward_dynamics(&mut ds, q, v, tau).unwrap().as_slice(), &a, "q̈")?;
        // The tool is where the planar end effector is, in the x–z plane.
        let x = tree.frame_placement(&mut ds, q, tree.end_effector()).unwrap().translation;
        let e = planar.end_effector(&mut dp, q).unwrap();
        close_all(x.as_slice(), &[e.x, 0.0, e.y], "end effector")?;
    }

    #[test]
    fn on_a_free_base_the_description_has_the_planar_dynamics(
        arm in arm(),
        state in prop::collection::vec(-2.0..2.0f64, 27),
    ) {
        let planar = Model::new(arm, Mount::FreeFloating).unwrap();
        let nq = planar.nq();
        let n = nq - 3;
        let (qp, qdp, tau) = (&state[..nq], &state[9..9 + nq], &state[18..18 + n]);
        let description = spacearm_sim::plant::planar_description(&planar);
        let tree = spacearm_spatial::Model::new(&description, Base::ORBIT).unwrap();
        let (mut dp, mut ds) = (planar.data(), tree.data());
        let (q3, v3, p) = lift(qp, qdp);
        let ms = tree.mass_matrix(&mut ds, &q3).unwrap().clone();
        let mp = planar.mass_matrix(&mut dp, qp).unwrap().clone();
        close_all((p.transpose() * &ms * &p).as_slice(), mp.as_slice(), "PᵀMP")?;
        // v̇ = P q̈_p + Ṗ q̇_p, Ṗ q̇_p = (−ω_b × v_b, 0): the body-frame base velocity turns.
        let ap = DVector::from_column_slice(planar.forward_dynamics(&mut dp, qp, qdp, tau).unwrap());
        let vb = Vector3::new(v3[0], v3[1], v3[2]);
        let wb = Vector3::new(v3[3], v3[4], v3[5]);
        let mut pdot = DVector::zeros(6 + n);
        pdot.rows_mut(0, 3).copy_from(&(-wb.cross(&vb)));
        let expected = &p * ap + pdot;
        close_all(tree.forward_dynamics(&mut ds, &q3, &v3, tau).unwrap().as_slice(), expected.as_slice(), "v̇")?;
    }
}
