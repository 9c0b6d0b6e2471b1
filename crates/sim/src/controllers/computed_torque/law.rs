//! Computed torque (inverse-dynamics control) for any number of joints:
//! τ = M̂(q)(q̈_d + K_d ė + K_p e) + ĥ(q, q̇) from a nominal model, so that with the exact model
//! the joint error obeys ë + K_d ė + K_p e = 0 (between samples, up to the torque's hold).
//!
//! On a fixed base M̂, ĥ are the ground model's (the arm bolted down, gravity g_model). On a
//! free-floating base they are the joint-space dynamics of the free system with zero momentum:
//! the base rows H_b v̇_b + H_bm q̈ + h_b = 0 eliminate the base acceleration, giving
//! τ = (H_m − H_bmᵀH_b⁻¹H_bm) q̈ + h_m − H_bmᵀH_b⁻¹h_b, with the base velocity that zero momentum
//! implies, v_b = −H_b⁻¹H_bm q̇. Both depend on the joints only (the free system's dynamics do
//! not depend on where the base is or how it is turned), which is all a controller measures.
//! One formula serves both, τ = H_m a + h_m − H_bmᵀH_b⁻¹(H_bm a + h_b), with no base rows on a
//! fixed base.

use std::sync::Arc;

use nalgebra::{DMatrix, DVector};

use crate::controller::{Command, Controller, Measurement};
use crate::error::SimError;
use crate::plant::{Robot, Workspace};

/// The most base coordinates a nominal model has (a spatial free-flyer's six).
const MAX_BASE: usize = 6;

/// The model computed torque inverts: the arm as designed, fixed or free.
pub type NominalModel = Arc<dyn Robot>;

/// (nq, nv, base velocity coordinates) of a nominal model.
fn sizes(model: &dyn Robot) -> (usize, usize, usize) {
    let s = model.sizes();
    (s.nq, s.nv, s.joint_v)
}

/// τ = M̂(q)(q̈_d + K_d ė + K_p e) + ĥ(q, q̇), per joint gains K_p = ω_n², K_d = 2ζω_n.
#[derive(Debug, Clone)]
pub struct ComputedTorque {
    /// K_p per joint, 1/s².
    pub kp: Vec<f64>,
    /// K_d per joint, 1/s.
    pub kd: Vec<f64>,
    pub model: NominalModel,
}

/// Buffers of a run, made once: the configuration and velocity with the base filled in, M and h.
#[derive(Debug, Clone)]
pub struct ComputedTorqueState {
    data: Workspace,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    mass: DMatrix<f64>,
    bias: DVector<f64>,
}

impl ComputedTorque {
    /// Gains from the natural frequency ω_n (rad/s) and damping ratio ζ of each joint's error.
    pub fn from_frequency(model: NominalModel, omega: &[f64], zeta: &[f64]) -> Self {
        ComputedTorque {
            kp: omega.iter().map(|w| w * w).collect(),
            kd: omega.iter().zip(zeta).map(|(w, z)| 2.0 * z * w).collect(),
            model,
        }
    }
}

/// Solve A x = b in place for the leading `n`×`n` block of a symmetric positive definite `a`
/// (Cholesky, on the stack: n ≤ 6 base coordinates). None when A is not positive definite.
fn solve_spd(a: &[[f64; MAX_BASE]; MAX_BASE], n: usize, b: &mut [f64; MAX_BASE]) -> Option<()> {
    let mut l = [[0.0; MAX_BASE]; MAX_BASE];
    for i in 0..n {
        for j in 0..=i {
            let s: f64 = a[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>();
            if i == j {
                if s <= 0.0 || !s.is_finite() {
                    return None;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    for i in 0..n {
        b[i] = (b[i] - (0..i).map(|k| l[i][k] * b[k]).sum::<f64>()) / l[i][i];
    }
    for i in (0..n).rev() {
        b[i] = (b[i] - (i + 1..n).map(|k| l[k][i] * b[k]).sum::<f64>()) / l[i][i];
    }
    Some(())
}

impl ComputedTorqueState {
    /// H_b⁻¹ x for the base block of the mass matrix, x given by its `nb` rows.
    fn base_solve(&self, nb: usize, x: &mut [f64; MAX_BASE]) -> Result<(), SimError> {
        let mut hb = [[0.0; MAX_BASE]; MAX_BASE];
        for (i, row) in hb.iter_mut().enumerate().take(nb) {
            for (j, v) in row.iter_mut().enumerate().take(nb) {
                *v = self.mass[(i, j)];
            }
        }
        solve_spd(&hb, nb, x).ok_or_else(|| SimError::Invalid {
            key: "plant".into(),
            reason: "the base's inertia matrix is not positive definite".into(),
        })
    }
}

impl Controller for ComputedTorque {
    type State = ComputedTorqueState;

    fn new_state(&self) -> ComputedTorqueState {
        let (_, nv, _) = sizes(self.model.as_ref());
        ComputedTorqueState {
            data: self.model.workspace(),
            q: self.model.neutral(),
            v: vec![0.0; nv],
            a: vec![0.0; self.kp.len()],
            mass: DMatrix::zeros(nv, nv),
            bias: DVector::zeros(nv),
        }
    }

    fn update(
        &self,
        s: &mut ComputedTorqueState,
        m: &Measurement,
        out: &mut Command,
    ) -> Result<(), SimError> {
        let (nq, nv, nb) = sizes(self.model.as_ref());
        let n = self.kp.len();
        let (jq, jv) = (nq - n, nv - n);
        for j in 0..n {
            let e = m.q_des[j] - m.q[j];
            let edot = m.qd_des[j] - m.qd[j];
            s.a[j] = m.qdd_des[j] + self.kd[j] * edot + self.kp[j] * e;
        }
        s.q[jq..].copy_from_slice(m.q);
        self.model.mass_matrix(&mut s.data, &s.q, &mut s.mass)?;
        // The base velocity zero momentum implies: v_b = −H_b⁻¹ H_bm q̇.
        let mut vb = [0.0; MAX_BASE];
        for (b, x) in vb.iter_mut().enumerate().take(nb) {
            *x = -(0..n).map(|k| s.mass[(b, jv + k)] * m.qd[k]).sum::<f64>();
        }
        s.base_solve(nb, &mut vb)?;
        s.v[..nb].copy_from_slice(&vb[..nb]);
        s.v[jv..].copy_from_slice(m.qd);
        self.model
            .bias(&mut s.data, &s.q, &s.v, s.bias.as_mut_slice())?;
        // z = H_b⁻¹ (H_bm a + h_b): the base's share, taken back out of the joints' torques.
        let mut z = [0.0; MAX_BASE];
        for (b, x) in z.iter_mut().enumerate().take(nb) {
            *x = (0..n).map(|k| s.mass[(b, jv + k)] * s.a[k]).sum::<f64>() + s.bias[b];
        }
        s.base_solve(nb, &mut z)?;
        for j in 0..n {
            let row = jv + j;
            let inertial: f64 = (0..n).map(|k| s.mass[(row, jv + k)] * s.a[k]).sum();
            let base: f64 = (0..nb).map(|b| s.mass[(b, row)] * z[b]).sum();
            out.tau[j] = inertial + s.bias[row] - base;
        }
        Ok(())
    }
}
