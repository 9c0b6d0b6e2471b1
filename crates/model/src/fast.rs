//! Forward dynamics for chains of up to 8 bodies (base included) with every buffer on the
//! stack, for the integrator's hot loop. Same equations as `dynamics.rs` (see its header), with
//! one more step: on a free base the translation is eliminated first. The translational block of
//! M is m_tot·I, so with f the generalized force,
//!
//!   (M_aa − M_taᵀ M_ta / m_tot) θ̈ = f_a − M_taᵀ f_t / m_tot,   ẍ_t = (f_t − M_ta θ̈) / m_tot,
//!
//! and only the angular block (the inertia about the centre of mass) is factorised.

use crate::chain::{Body, Model};
use crate::dynamics::ldlt_solve_fixed;
use crate::error::ModelError;

/// q̈ into `out` (nq values). `bodies.len() == NB`.
pub(crate) fn forward_dynamics<const NB: usize>(
    model: &Model,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    out: &mut [f64],
) -> Result<(), ModelError> {
    let bodies: &[Body; NB] =
        model
            .bodies
            .as_slice()
            .try_into()
            .map_err(|_| ModelError::Dimension {
                what: "bodies",
                expected: NB,
                got: model.bodies.len(),
            })?;
    let t = model.trans_dofs();
    let g = model.gravity();
    let (qa, qda) = (&q[t..t + NB], &qd[t..t + NB]);

    // Forward pass: pivots, centroids, velocity-product accelerations (relative to the root).
    let (mut pivot, mut com, mut acc) = ([[0.0; 2]; NB], [[0.0; 2]; NB], [[0.0; 2]; NB]);
    let (mut phi, mut omega) = (0.0, 0.0);
    let (mut p, mut a) = ([0.0f64; 2], [0.0f64; 2]);
    for j in 0..NB {
        let b = &bodies[j];
        phi += qa[j];
        omega += qda[j];
        let (s, c) = phi.sin_cos();
        let w2 = omega * omega;
        pivot[j] = p;
        com[j] = [p[0] - b.to_com * s, p[1] + b.to_com * c];
        acc[j] = [a[0] + b.to_com * w2 * s, a[1] - b.to_com * w2 * c];
        p = [p[0] - b.to_next * s, p[1] + b.to_next * c];
        a = [a[0] + b.to_next * w2 * s, a[1] - b.to_next * w2 * c];
    }

    // Backward pass: suffix sums give M_aa, M_ta and the bias h.
    let mut maa = [[0.0; NB]; NB];
    let mut mta = [[0.0; NB]; 2];
    let mut ha = [0.0; NB];
    let (mut s0, mut s1, mut s2) = (0.0, [0.0f64; 2], 0.0);
    let (mut f, mut torque) = ([0.0f64; 2], 0.0);
    for j in (0..NB).rev() {
        let b = &bodies[j];
        let c = com[j];
        s0 += b.mass;
        s1 = [s1[0] + b.mass * c[0], s1[1] + b.mass * c[1]];
        s2 += b.mass * (c[0] * c[0] + c[1] * c[1]) + b.inertia;
        let pj = pivot[j];
        for i in 0..=j {
            let pi = pivot[i];
            let v = s2 - ((pi[0] + pj[0]) * s1[0] + (pi[1] + pj[1]) * s1[1])
                + (pi[0] * pj[0] + pi[1] * pj[1]) * s0;
            maa[j][i] = v;
        }
        mta[0][j] = -(s1[1] - pj[1] * s0);
        mta[1][j] = s1[0] - pj[0] * s0;
        let fj = [b.mass * acc[j][0], b.mass * (acc[j][1] + g)];
        f = [f[0] + fj[0], f[1] + fj[1]];
        torque += c[0] * fj[1] - c[1] * fj[0];
        ha[j] = torque - (pj[0] * f[1] - pj[1] * f[0]);
    }

    // Generalized forces: torques drive the joints only (θ0 of a free base is unactuated).
    let first_joint = NB - model.n_joints();
    let mut rhs = [0.0; NB];
    for j in 0..NB {
        let drive = if j >= first_joint {
            tau[j - first_joint]
        } else {
            0.0
        };
        rhs[j] = drive - ha[j];
    }
    if t == 2 {
        let m = s0;
        let ft = [-f[0], -f[1]];
        for i in 0..NB {
            for j in 0..=i {
                maa[i][j] -= (mta[0][i] * mta[0][j] + mta[1][i] * mta[1][j]) / m;
            }
            rhs[i] -= (mta[0][i] * ft[0] + mta[1][i] * ft[1]) / m;
        }
        ldlt_solve_fixed(&mut maa, &mut rhs)?;
        let (mut ax, mut ay) = (ft[0], ft[1]);
        for j in 0..NB {
            ax -= mta[0][j] * rhs[j];
            ay -= mta[1][j] * rhs[j];
        }
        out[0] = ax / m;
        out[1] = ay / m;
    } else {
        ldlt_solve_fixed(&mut maa, &mut rhs)?;
    }
    out[t..t + NB].copy_from_slice(&rhs);
    Ok(())
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use crate::{Arm, BaseBody, Link, Model, Mount};

    proptest! {
        /// The stack path and the general path (M and h assembled, LDLᵀ of the full M) agree.
        #[test]
        fn fixed_size_path_matches_the_general_path(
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
            let q = &seed[..nq];
            let qd = &seed[nq..2 * nq];
            let tau = &seed[2 * nq..2 * nq + model.n_joints()];
            let mut d = model.data();
            let fast = model.forward_dynamics(&mut d, q, qd, tau).unwrap().to_vec();
            let general = model.forward_dynamics_general(&mut d, q, qd, tau).unwrap().to_vec();
            for (a, b) in fast.iter().zip(&general) {
                prop_assert!((a - b).abs() <= 1e-9 * (1.0 + b.abs()), "{fast:?} vs {general:?}");
            }
        }
    }
}
