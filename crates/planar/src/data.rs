//! Scratch buffers for one model ([`Data`]): allocated once, reused every step.

use nalgebra::{DMatrix, DVector};

use crate::chain::Model;

pub(crate) type V2 = [f64; 2];

/// Planar spatial vector `(ω, v_x, v_y)` or `(n, f_x, f_y)` (see `aba.rs`).
pub(crate) type V3 = [f64; 3];

/// Per joint: what the inward sweep of the articulated-body algorithm leaves for its outward
/// sweep (`aba.rs`).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct ArticulatedJoint {
    /// U = I_A S: the articulated inertia of the outboard chain times the joint's axis.
    pub u: V3,
    /// 1 / D with D = Sᵀ I_A S, the inertia the joint sees.
    pub inv_d: f64,
    /// τ − Sᵀ p_A: the joint's torque less the outboard chain's bias force.
    pub force: f64,
    /// Velocity-product acceleration the joint adds, Ṡ q̇.
    pub bias_acc: V3,
}

/// Everything the dynamics computes for one state, kept apart from the immutable [`Model`]
/// (the Pinocchio/MuJoCo model–data split). Create it once with [`Model::data`]; the dynamics
/// and kinematics functions overwrite it in place, never allocate, and return references to
/// what they wrote.
#[derive(Debug, Clone)]
pub struct Data {
    pub(crate) nq: usize,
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
    /// Per body: the articulated-body algorithm's joint quantities (chains over 8 bodies).
    pub(crate) joints: Vec<ArticulatedJoint>,
    /// Mass matrix M(q) (nq × nq) of the last [`Model::mass_matrix`] or
    /// [`Model::generalized_jacobian`] call.
    pub mass_matrix: DMatrix<f64>,
    /// Bias h(q, q̇) = C(q, q̇)q̇ + G(q) of the last [`Model::bias`] call.
    pub bias: DVector<f64>,
    /// Gravity vector G(q) of the last [`Model::gravity_vector`] call.
    pub gravity: DVector<f64>,
    /// Coriolis matrix C(q, q̇) (nq × nq) of the last [`Model::coriolis_matrix`] call.
    pub coriolis_matrix: DMatrix<f64>,
    /// End-effector Jacobian (2 × nq) of the last [`Model::jacobian`] or
    /// [`Model::generalized_jacobian`] call.
    pub jacobian: DMatrix<f64>,
    /// Generalized Jacobian J* (2 × n) of the last [`Model::generalized_jacobian`] call.
    pub generalized_jacobian: DMatrix<f64>,
    /// Generalized accelerations of the last forward-dynamics call.
    pub qdd: DVector<f64>,
    /// Generalized forces M(q) a + h(q, q̇) of the last [`Model::inverse_dynamics`] call.
    pub tau: DVector<f64>,
}

impl Data {
    pub(crate) fn new(model: &Model) -> Self {
        let nb = model.bodies.len();
        let nq = model.nq();
        Data {
            nq,
            omega: vec![0.0; nb],
            pivot: vec![[0.0; 2]; nb],
            com: vec![[0.0; 2]; nb],
            com_acc: vec![[0.0; 2]; nb],
            com_vel: vec![[0.0; 2]; nb],
            pivot_vel: vec![[0.0; 2]; nb],
            tip: [0.0; 2],
            root: [0.0; 2],
            joints: vec![ArticulatedJoint::default(); nb],
            mass_matrix: DMatrix::zeros(nq, nq),
            bias: DVector::zeros(nq),
            gravity: DVector::zeros(nq),
            coriolis_matrix: DMatrix::zeros(nq, nq),
            jacobian: DMatrix::zeros(2, nq),
            generalized_jacobian: DMatrix::zeros(2, model.n_joints()),
            qdd: DVector::zeros(nq),
            tau: DVector::zeros(nq),
        }
    }

    /// Number of generalized coordinates these buffers are sized for.
    pub fn nq(&self) -> usize {
        self.nq
    }
}
