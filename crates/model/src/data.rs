//! Scratch buffers for one model ([`Data`]): allocated once, reused every step.

use nalgebra::{DMatrix, DVector};

use crate::chain::Model;

pub(crate) type V2 = [f64; 2];

/// Everything the dynamics computes for one state, kept apart from the immutable [`Model`]
/// (the Pinocchio/MuJoCo model–data split). Create it once with [`Model::data`]; the dynamics
/// functions overwrite it in place and never allocate.
#[derive(Debug, Clone)]
pub struct Data {
    pub(crate) nq: usize,
    /// Per body: unit vector along the body axis, `(−sin φ, cos φ)`.
    pub(crate) axis: Vec<V2>,
    /// Per body: absolute angular velocity.
    pub(crate) omega: Vec<f64>,
    /// Per body: inboard pivot, relative to the root (world origin, or the base centroid).
    pub(crate) pivot: Vec<V2>,
    /// Per body: centroid, relative to the root.
    pub(crate) com: Vec<V2>,
    /// Per body: velocity-product acceleration of the centroid (the part of c̈ not due to q̈).
    pub(crate) com_acc: Vec<V2>,
    /// Per body: centroid velocity (absolute).
    pub(crate) com_vel: Vec<V2>,
    /// Per body: pivot velocity (absolute).
    pub(crate) pivot_vel: Vec<V2>,
    /// End effector relative to the root.
    pub(crate) tip: V2,
    /// Root position: (x0, y0) on a free base, the origin otherwise.
    pub(crate) root: V2,
    /// LDLᵀ factor of the mass matrix (see `cholesky_solve`).
    pub(crate) factor: Vec<f64>,
    /// Mass matrix M(q) of the last [`Model::mass_matrix`] call.
    pub mass_matrix: DMatrix<f64>,
    /// Bias h(q, q̇) = C(q, q̇)q̇ + G(q) of the last [`Model::bias`] call.
    pub bias: DVector<f64>,
    /// Generalized accelerations of the last forward-dynamics call.
    pub qdd: DVector<f64>,
}

impl Data {
    pub(crate) fn new(model: &Model) -> Self {
        let nb = model.bodies.len();
        let nq = model.nq();
        Data {
            nq,
            axis: vec![[0.0; 2]; nb],
            omega: vec![0.0; nb],
            pivot: vec![[0.0; 2]; nb],
            com: vec![[0.0; 2]; nb],
            com_acc: vec![[0.0; 2]; nb],
            com_vel: vec![[0.0; 2]; nb],
            pivot_vel: vec![[0.0; 2]; nb],
            tip: [0.0; 2],
            root: [0.0; 2],
            factor: vec![0.0; nq * nq + nq],
            mass_matrix: DMatrix::zeros(nq, nq),
            bias: DVector::zeros(nq),
            qdd: DVector::zeros(nq),
        }
    }

    /// Number of generalized coordinates these buffers are sized for.
    pub fn nq(&self) -> usize {
        self.nq
    }
}
