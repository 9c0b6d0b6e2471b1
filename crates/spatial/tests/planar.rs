//! The paper's arm in 3D is the planar model: the spatial engine, fed `models/paper_arm.urdf`,
//! gives the planar engine's M, h, q̈, momenta and energies, on a fixed base and on a free one.
//!
//! The map: planar x → x, planar y (up) → z, planar counter-clockwise angles → rotations about
//! −y. Free base: planar `[x0, y0, θ0]` → position `(x0, 0, y0)` and the quaternion of a
//! rotation θ0 about −y; the 3D base twist is in the base frame, so the planar world rates map
//! through v = P(q) q̇_p with P = diag(Rᵀ on (ẋ0, ẏ0), −ŷ on θ̇0, I on the joints), and then
//! M_p = Pᵀ M P, τ_p = Pᵀ τ, h_p = Pᵀ (h + M Ṗ q̇_p) with Ṗ q̇_p = (−ω_b × v_b, 0, 0).

use nalgebra::{DMatrix, DVector, Vector3};
use proptest::prelude::*;
use spacearm_planar::{Model as Planar, Mount};
use spacearm_spatial::{Base, Model};

const URDF: &str = include_str!("../models/paper_arm.urdf");
/// Joint 1 sits b0 = 0.5 m above the root link's origin, which is the world origin when fixed.
const B0: f64 = 0.5;

fn close(a: f64, b: f64, what: &str) -> Result<(), TestCaseError> {
    let tol = 1e-12 * (1.0 + a.abs().max(b.abs()));
    prop_assert!((a - b).abs() <= tol, "{what}: spatial {a} vs planar {b}");
    Ok(())
}

fn close_all(a: &[f64], b: &[f64], what: &str) -> Result<(), TestCaseError> {
    prop_assert_eq!(a.len(), b.len());
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        close(*x, *y, &format!("{what}[{i}]"))?;
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn fixed_base_matches_the_planar_engine(
        q in prop::array::uniform2(-3.2..3.2f64),
        qd in prop::array::uniform2(-3.0..3.0f64),
        tau in prop::array::uniform2(-50.0..50.0f64),
        g in 0.0..12.0f64,
    ) {
        let planar = Planar::paper_table4(Mount::Fixed { g });
        let spatial = Model::from_urdf(URDF, "paper_arm.urdf", Base::Fixed { g }).unwrap();
        let (mut dp, mut ds) = (planar.data(), spatial.data());
        let mp = planar.mass_matrix(&mut dp, &q).unwrap().clone();
        let ms = spatial.mass_matrix(&mut ds, &q).unwrap().clone();
        close_all(ms.as_slice(), mp.as_slice(), "M")?;
        let hp = planar.bias(&mut dp, &q, &qd).unwrap().clone();
        let hs = spatial.bias(&mut ds, &q, &qd).unwrap().clone();
        close_all(hs.as_slice(), hp.as_slice(), "h")?;
        let gp = planar.gravity_vector(&mut dp, &q).unwrap();
        let gs = spatial.gravity_vector(&mut ds, &q).unwrap().clone();
        close_all(gs.as_slice(), gp.as_slice(), "G")?;
        let ap = planar.forward_dynamics(&mut dp, &q, &qd, &tau).unwrap().to_vec();
        let as_ = spatial.forward_dynamics(&mut ds, &q, &qd, &tau).unwrap().clone();
        close_all(as_.as_slice(), &ap, "qdd")?;
        close(spatial.kinetic_energy(&mut ds, &q, &qd).unwrap(), planar.kinetic_energy(&mut dp, &q, &qd).unwrap(), "T")?;
        // The spatial world origin is b0 below joint 1, the planar origin is at joint 1.
        let m_links = planar.total_mass();
        close(spatial.potential_energy(&mut ds, &q).unwrap(), planar.potential_energy(&mut dp, &q).unwrap() + m_links * g * B0, "V")?;
        let cp = planar.center_of_mass(&mut dp, &q).unwrap();
        let cs = spatial.center_of_mass(&mut ds, &q).unwrap();
        close_all(cs.as_slice(), &[cp.x, 0.0, cp.y + B0], "com")?;
        let h = spatial.momentum(&mut ds, &q, &qd).unwrap();
        let pp = planar.linear_momentum(&mut dp, &q, &qd).unwrap();
        close_all(h.linear.as_slice(), &[pp.x, 0.0, pp.y], "p")?;
        // Angular momentum about joint 1: L_J = L_O − J × p.
        let lj = h.angular - Vector3::new(0.0, 0.0, B0).cross(&h.linear);
        let lp = planar.angular_momentum(&mut dp, &q, &qd).unwrap();
        close_all(lj.as_slice(), &[0.0, -lp, 0.0], "L")?;
    }

    #[test]
    fn free_base_matches_the_planar_engine(
        qp in prop::array::uniform5(-3.2..3.2f64),
        qdp in prop::array::uniform5(-2.0..2.0f64),
        tau in prop::array::uniform2(-50.0..50.0f64),
    ) {
        let planar = Planar::paper_table4(Mount::FreeFloating);
        let spatial = Model::from_urdf(URDF, "paper_arm.urdf", Base::ORBIT).unwrap();
        let (mut dp, mut ds) = (planar.data(), spatial.data());
        let (q3, v3, p) = lift(&qp, &qdp);
        // M_p = Pᵀ M P.
        let mp = planar.mass_matrix(&mut dp, &qp).unwrap().clone();
        let ms = spatial.mass_matrix(&mut ds, &q3).unwrap().clone();
        let mapped = p.transpose() * &ms * &p;
        close_all(mapped.as_slice(), mp.as_slice(), "PᵀMP")?;
        // h_p = Pᵀ (h + M Ṗ q̇_p).
        let hp = planar.bias(&mut dp, &qp, &qdp).unwrap().clone();
        let hs = spatial.bias(&mut ds, &q3, &v3).unwrap().clone();
        let mapped = p.transpose() * (hs + &ms * pdot_qdot(&v3));
        close_all(mapped.as_slice(), hp.as_slice(), "Pᵀ(h + MṖq̇)")?;
        // v̇ = P q̈_p + Ṗ q̇_p.
        let ap = DVector::from_column_slice(planar.forward_dynamics(&mut dp, &qp, &qdp, &tau).unwrap());
        let as_ = spatial.forward_dynamics(&mut ds, &q3, &v3, &tau).unwrap().clone();
        let expected = &p * ap + pdot_qdot(&v3);
        close_all(as_.as_slice(), expected.as_slice(), "v̇")?;
        close(spatial.kinetic_energy(&mut ds, &q3, &v3).unwrap(), planar.kinetic_energy(&mut dp, &qp, &qdp).unwrap(), "T")?;
        close(spatial.potential_energy(&mut ds, &q3).unwrap(), 0.0, "V")?;
        let cp = planar.center_of_mass(&mut dp, &qp).unwrap();
        close_all(spatial.center_of_mass(&mut ds, &q3).unwrap().as_slice(), &[cp.x, 0.0, cp.y], "com")?;
        let h = spatial.momentum(&mut ds, &q3, &v3).unwrap();
        let pp = planar.linear_momentum(&mut dp, &qp, &qdp).unwrap();
        close_all(h.linear.as_slice(), &[pp.x, 0.0, pp.y], "p")?;
        let lp = planar.angular_momentum(&mut dp, &qp, &qdp).unwrap();
        close_all(h.angular.as_slice(), &[0.0, -lp, 0.0], "L")?;
    }
}

/// The 3D configuration and velocity of a planar state, and P (8 × 5) with v = P q̇_p.
fn lift(qp: &[f64; 5], qdp: &[f64; 5]) -> (Vec<f64>, Vec<f64>, DMatrix<f64>) {
    let (x0, y0, th) = (qp[0], qp[1], qp[2]);
    let (s, c) = (0.5 * th).sin_cos();
    let q3 = vec![x0, 0.0, y0, 0.0, -s, 0.0, c, qp[3], qp[4]];
    // R = rotation by θ0 about −y: x̂ → (cos θ0, 0, sin θ0), ẑ → (−sin θ0, 0, cos θ0).
    let (st, ct) = th.sin_cos();
    let mut p = DMatrix::zeros(8, 5);
    // v_b = Rᵀ (ẋ0, 0, ẏ0): rows of Rᵀ are the base axes in the world.
    p[(0, 0)] = ct;
    p[(0, 1)] = st;
    p[(2, 0)] = -st;
    p[(2, 1)] = ct;
    p[(4, 2)] = -1.0;
    p[(6, 3)] = 1.0;
    p[(7, 4)] = 1.0;
    let v3 = (&p * DVector::from_column_slice(qdp)).as_slice().to_vec();
    (q3, v3, p)
}

/// Ṗ q̇_p: the body-frame base velocity turns with the base, −ω_b × v_b.
fn pdot_qdot(v3: &[f64]) -> DVector<f64> {
    let vb = Vector3::new(v3[0], v3[1], v3[2]);
    let wb = Vector3::new(v3[3], v3[4], v3[5]);
    let l = -wb.cross(&vb);
    let mut out = DVector::zeros(8);
    out.rows_mut(0, 3).copy_from(&l);
    out
}

#[test]
fn the_urdf_axes_turn_links_the_planar_way() {
    // Planar: a link at absolute angle φ points along (−sin φ, cos φ); in 3D the tool of the
    // fixed arm at q1 = φ, q2 = 0 is at joint 1 + 2 m along (−sin φ, 0, cos φ).
    let spatial = Model::from_urdf(URDF, "paper_arm.urdf", Base::Fixed { g: 9.81 }).unwrap();
    let mut d = spatial.data();
    let tool = spatial.frame_id("tool").unwrap();
    assert_eq!(spatial.end_effector(), tool);
    let phi: f64 = 0.7;
    let x = spatial.frame_placement(&mut d, &[phi, 0.0], tool).unwrap();
    let expected = Vector3::new(-2.0 * phi.sin(), 0.0, B0 + 2.0 * phi.cos());
    assert!(
        (x.translation - expected).norm() < 1e-14,
        "{}",
        x.translation
    );
}
