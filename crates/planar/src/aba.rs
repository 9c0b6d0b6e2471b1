//! Articulated-body forward dynamics (Featherstone's ABA) of the planar chain, O(n) in the
//! number of bodies, for chains too long for `fast.rs`.
//!
//! Planar spatial vectors, all in one inertial frame whose origin O is the root at this instant
//! (the world origin, or the base centroid), so that the positions of the outward pass serve
//! as they are: a motion `(ω, v)` with v the velocity of the body point at O, a force `(n, f)`
//! with n the moment about O. Then
//!
//! - a revolute joint at pivot p has axis `S = (1, p_y, −p_x)` and, as p moves with velocity
//!   ṗ, adds the velocity-product acceleration `c = Ṡ q̇ = q̇ (0, ṗ_y, −ṗ_x)`;
//! - a body of mass m, centroidal inertia I and centroid c has the spatial inertia
//!   `[[I + m|c|², −m c_y, m c_x], [−m c_y, m, 0], [m c_x, 0, m]]` about O and, moving with
//!   `ν = (ω, v)`, the bias force `ν ×* (I ν) = (v × m ċ, −ω m ċ_y, ω m ċ_x)`;
//! - gravity is an upward acceleration `(0, 0, g)` of the ground.
//!
//! Inward, each joint sees the articulated inertia I_A of the chain outboard of it and its bias
//! p_A; it passes `I_A − U Uᵀ / D` and `p_A + (I_A − U Uᵀ / D) c + U u / D` to its parent, with
//! `U = I_A S`, `D = Sᵀ U` and `u = τ − Sᵀ p_A`. Outward, `q̈ = (u − Uᵀ (a_parent + c)) / D`
//! and `a = a_parent + c + S q̈`. A free base is a revolute joint at O (the base's θ0) on a
//! massless carrier that translates freely in x and y: the last step inward solves the 2 × 2
//! system of the carrier for (ẍ0, ÿ0).

use crate::chain::Model;
use crate::data::{ArticulatedJoint, Data, V2, V3};
use crate::error::ModelError;
use crate::recursion::{cross, dot};
use crate::solve::ldlt_solve;

/// A symmetric 3 × 3 matrix by its upper triangle `[a00, a01, a02, a11, a12, a22]`.
#[derive(Debug, Clone, Copy, Default)]
struct Sym3([f64; 6]);

impl Sym3 {
    #[inline(always)]
    fn mul(&self, v: V3) -> V3 {
        let a = &self.0;
        [
            a[0] * v[0] + a[1] * v[1] + a[2] * v[2],
            a[1] * v[0] + a[3] * v[1] + a[4] * v[2],
            a[2] * v[0] + a[4] * v[1] + a[5] * v[2],
        ]
    }

    #[inline(always)]
    fn plus(self, other: Sym3) -> Sym3 {
        Sym3(std::array::from_fn(|k| self.0[k] + other.0[k]))
    }

    /// `self − u uᵀ / d`, given `1 / d`.
    #[inline(always)]
    fn minus_outer(self, u: V3, inv_d: f64) -> Sym3 {
        let a = &self.0;
        let w = [u[0] * inv_d, u[1] * inv_d, u[2] * inv_d];
        Sym3([
            a[0] - u[0] * w[0],
            a[1] - u[0] * w[1],
            a[2] - u[0] * w[2],
            a[3] - u[1] * w[1],
            a[4] - u[1] * w[2],
            a[5] - u[2] * w[2],
        ])
    }
}

#[inline(always)]
fn dot3(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
fn add3(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline(always)]
fn axpy3(a: V3, s: f64, b: V3) -> V3 {
    [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
}

/// Axis of a revolute joint at pivot `p`.
#[inline(always)]
fn axis(p: V2) -> V3 {
    [1.0, p[1], -p[0]]
}

/// q̈ into `d.qdd` from the outward pass with rates already in `d`; `rates` are the angular
/// rates (one per body), `tau` the joint torques.
pub(crate) fn forward_dynamics(
    model: &Model,
    d: &mut Data,
    rates: &[f64],
    tau: &[f64],
) -> Result<(), ModelError> {
    let (ia, pa) = inward(model, d, rates, tau)?;
    let t = model.trans_dofs();
    // The ground's acceleration: gravity as an upward acceleration of everything.
    let mut a = [0.0, 0.0, model.gravity()];
    if t == 2 {
        // The carrier's joint: S = [e_x, e_y] in the (v_x, v_y) rows, no force on it.
        let ua = ia.mul(a);
        let mut lin = [[ia.0[3], 0.0], [ia.0[4], ia.0[5]]];
        let mut x = [-pa[1] - ua[1], -pa[2] - ua[2]];
        ldlt_solve(&mut lin, &mut x)?;
        d.qdd[0] = x[0];
        d.qdd[1] = x[1];
        a = [a[0], a[1] + x[0], a[2] + x[1]];
    }
    for (j, joint) in d.joints.iter().enumerate() {
        let a_in = add3(a, joint.bias_acc);
        let qdd = (joint.force - dot3(joint.u, a_in)) * joint.inv_d;
        a = axpy3(a_in, qdd, axis(d.pivot[j]));
        d.qdd[t + j] = qdd;
    }
    Ok(())
}

/// The inward sweep: fills `d.joints` and returns the articulated inertia and bias of the whole
/// chain as its first joint passes them to the root.
fn inward(
    model: &Model,
    d: &mut Data,
    rates: &[f64],
    tau: &[f64],
) -> Result<(Sym3, V3), ModelError> {
    let t = model.trans_dofs();
    let first_joint = model.bodies.len() - model.n_joints();
    let (mut ia, mut pa) = (Sym3::default(), [0.0; 3]);
    for (j, b) in model.bodies.iter().enumerate().rev() {
        let (c, cd, w) = (d.com[j], d.com_vel[j], d.omega[j]);
        let own = Sym3([
            b.inertia + b.mass * dot(c, c),
            -b.mass * c[1],
            b.mass * c[0],
            b.mass,
            0.0,
            b.mass,
        ]);
        // Velocity of the body point at the root, and the body's linear momentum.
        let v = [cd[0] + w * c[1], cd[1] - w * c[0]];
        let f = [b.mass * cd[0], b.mass * cd[1]];
        let bias = [cross(v, f), -w * f[1], w * f[0]];
        let ia_j = own.plus(ia);
        let pa_j = add3(bias, pa);

        let s = axis(d.pivot[j]);
        let u = ia_j.mul(s);
        let dj = dot3(s, u);
        if !(dj > 0.0 && dj.is_finite()) {
            return Err(ModelError::NotPositiveDefinite {
                pivot: t + j,
                value: dj,
            });
        }
        let inv_d = 1.0 / dj;
        let torque = if j >= first_joint {
            tau[j - first_joint]
        } else {
            0.0
        };
        let force = torque - dot3(s, pa_j);
        let pv = d.pivot_vel[j];
        let bias_acc = [0.0, rates[j] * pv[1], -rates[j] * pv[0]];
        ia = ia_j.minus_outer(u, inv_d);
        pa = axpy3(add3(pa_j, ia.mul(bias_acc)), force * inv_d, u);
        d.joints[j] = ArticulatedJoint {
            u,
            inv_d,
            force,
            bias_acc,
        };
    }
    Ok((ia, pa))
}

#[cfg(test)]
mod tests {
    use nalgebra::DVector;
    use proptest::prelude::*;

    use crate::{Arm, BaseBody, Link, Model, Mount};

    proptest! {
        /// On the short chains the public path sends to `fast.rs`, the articulated-body
        /// algorithm solves M q̈ = τ − h too (M and h assembled by `dynamics.rs`).
        #[test]
        fn articulated_body_solves_the_equation_of_motion_of_short_chains(
            links in prop::collection::vec((0.0..1.0f64, 0.1..1.0f64, 0.5..8.0f64, 0.01..1.0f64), 1..=7),
            free in any::<bool>(),
            g in 0.0..12.0f64,
            seed in prop::collection::vec(-2.0..2.0f64, 32),
        ) {
            let arm = Arm {
                base: Some(BaseBody { mass: 30.0, inertia: 5.0, b: 0.4 }),
                links: links.iter().map(|&(a, b, mass, inertia)| Link { a, b, mass, inertia }).collect(),
            };
            let model = Model::new(arm, if free { Mount::FreeFloating } else { Mount::Fixed { g } }).unwrap();
            let nq = model.nq();
            let (q, qd) = (&seed[..nq], &seed[nq..2 * nq]);
            let tau = &seed[2 * nq..2 * nq + model.n_joints()];
            let mut d = model.data();
            let qdd = DVector::from_column_slice(model.forward_dynamics_articulated(&mut d, q, qd, tau).unwrap());
            let m = model.mass_matrix(&mut d, q).unwrap().clone();
            let h = model.bias(&mut d, q, qd).unwrap().clone();
            let lhs = &m * &qdd + &h;
            let base = model.base_dofs();
            for i in 0..nq {
                let expect = if i >= base { tau[i - base] } else { 0.0 };
                let terms: f64 = (0..nq).map(|k| (m[(i, k)] * qdd[k]).abs()).sum::<f64>() + h[i].abs() + expect.abs();
                prop_assert!((lhs[i] - expect).abs() <= 1e-12 * terms, "row {i}: {} vs {expect}", lhs[i]);
            }
        }
    }

    /// A single link: I_p q̈ = τ + m g a sin q (angle from the upward vertical), whatever its
    /// rate: the centripetal load goes through the pivot.
    #[test]
    fn a_pendulum_obeys_its_equation_of_motion() {
        let arm = Arm {
            base: None,
            links: vec![Link {
                a: 0.4,
                b: 0.6,
                mass: 2.0,
                inertia: 0.1,
            }],
        };
        let model = Model::new(arm, Mount::Fixed { g: 9.8 }).unwrap();
        let mut d = model.data();
        let ip = 2.0 * 0.4 * 0.4 + 0.1;
        for (q, rate) in [(0.0, 0.0), (0.5, 1.7), (-1.3, -4.0), (2.9, 9.0)] {
            let qdd = model
                .forward_dynamics_articulated(&mut d, &[q], &[rate], &[0.3])
                .unwrap()[0];
            let expect = (0.3 + 2.0 * 9.8 * 0.4 * f64::sin(q)) / ip;
            assert!(
                (qdd - expect).abs() <= 1e-13 * expect.abs().max(1.0),
                "{qdd} vs {expect}"
            );
        }
    }
}
