//! Scratch buffers and results for one model ([`Data`]): allocated once by [`Model::data`],
//! overwritten by every algorithm, never reallocated.

use nalgebra::{DMatrix, DVector};

use crate::algebra::{Force, Inertia, Motion, Transform};
use crate::articulated::{ArticulatedInertia, Ldlt6};
pub(crate) use crate::deriv_data::{DerivBody, DerivColumn};
use crate::model::Model;

/// One body in the ABA, all in the reference frame (the world, or a free-flyer's base frame):
/// placement, twist, acceleration, motion subspace S of its joint, bias acceleration c = v × S q̇,
/// articulated inertia and bias force, and of its 1-DOF joint `U = IA S`, `1/(Sᵀ U)`, `τ − Sᵀ pA`.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct AbaBody {
    pub x: Transform,
    pub v: Motion,
    pub a: Motion,
    pub s: Motion,
    pub c: Motion,
    pub ia: ArticulatedInertia,
    pub pa: Force,
    pub u_col: Force,
    pub d_inv: f64,
    pub u: f64,
}

/// Everything the algorithms compute for one state, apart from the immutable [`Model`]
/// (Pinocchio's Model/Data split). Per-joint quantities are in the joint's own frame unless
/// their name starts with `o` (world).
#[derive(Debug, Clone)]
pub struct Data {
    /// Placement of each joint frame in its parent joint frame (or the world), at the last q.
    pub(crate) li_m_i: Vec<Transform>,
    /// Placement of each joint frame in the world.
    pub(crate) o_m_i: Vec<Transform>,
    /// World placement of each joint's link frame ([`Model::forward_kinematics`]).
    pub(crate) o_m_joint: Vec<Transform>,
    /// Placement of each frame in the world.
    pub(crate) o_m_f: Vec<Transform>,
    /// Body twists, body frames.
    pub(crate) v: Vec<Motion>,
    /// Body spatial accelerations (gravity included as an upward acceleration of the world).
    pub(crate) a: Vec<Motion>,
    /// Per body, what the ABA keeps (one struct per body: one bounds check, one cache line run).
    pub(crate) aba: Vec<AbaBody>,
    /// Body forces (RNEA).
    pub(crate) f: Vec<Force>,
    /// Composite rigid-body inertias (CRBA).
    pub(crate) ycrb: Vec<Inertia>,
    /// Generalized forces of the last [`Model::inverse_dynamics`], [`Model::bias`] or
    /// [`Model::gravity_vector`] call (nv values).
    pub tau: DVector<f64>,
    /// Generalized accelerations of the last [`Model::forward_dynamics`] call (nv values).
    pub ddq: DVector<f64>,
    /// Mass matrix of the last [`Model::mass_matrix`] call (nv × nv, both triangles filled).
    pub mass_matrix: DMatrix<f64>,
    /// Frame Jacobian of the last [`Model::frame_jacobian`] call (6 × nv).
    pub jacobian: DMatrix<f64>,
    /// Generalized Jacobian of the last [`Model::generalized_jacobian`] call (6 × n).
    pub generalized_jacobian: DMatrix<f64>,
    /// ∂τ/∂q of the last [`Model::rnea_derivatives`] (or of the RNEA at the ABA's acceleration
    /// in [`Model::aba_derivatives`]), nv × nv, tangent-space columns.
    pub dtau_dq: DMatrix<f64>,
    /// ∂τ/∂v, as [`Data::dtau_dq`].
    pub dtau_dv: DMatrix<f64>,
    /// ∂q̈/∂q of the last [`Model::aba_derivatives`], nv × nv, tangent-space columns.
    pub dqdd_dq: DMatrix<f64>,
    /// ∂q̈/∂v of the last [`Model::aba_derivatives`], nv × nv.
    pub dqdd_dv: DMatrix<f64>,
    /// ∂q̈/∂τ = M⁻¹ of the last [`Model::aba_derivatives`], nv × nv.
    pub dqdd_dtau: DMatrix<f64>,
    /// ∂(J* q̇)/∂q of the last [`Model::generalized_jacobian_derivative`], 6 × nv.
    pub generalized_jacobian_derivative: DMatrix<f64>,
    /// The derivatives' scratch, behind one pointer (so that `Data` stays small to move).
    pub(crate) work: Box<DerivWork>,
}

/// The scratch of the dynamics derivatives.
#[derive(Debug, Clone)]
pub(crate) struct DerivWork {
    /// Per body, then per subtree, what the derivative passes sum.
    pub deriv: Vec<DerivBody>,
    /// Per velocity coordinate, its column and the motions the derivatives are made of.
    pub cols: Vec<DerivColumn>,
    /// The LDLᵀ factors of a free-flyer base's articulated inertia, from the last ABA run for
    /// the derivatives.
    pub base_factors: Ldlt6,
    /// Per velocity coordinate, the bias force of M⁻¹'s backward pass.
    pub minv_force: Vec<Force>,
    /// Per body and velocity coordinate (body-major), the accelerations of M⁻¹'s forward pass.
    pub minv_accel: Vec<Motion>,
    /// A velocity vector (nv values) assembled inside an algorithm.
    pub rates: Vec<f64>,
}

impl Model {
    /// Fresh scratch buffers sized for this model.
    pub fn data(&self) -> Data {
        Data::new(self)
    }
}

impl Data {
    fn new(model: &Model) -> Self {
        let nb = model.hot.len();
        let (nv, n) = (model.nv(), model.n_actuated());
        Data {
            li_m_i: vec![Transform::IDENTITY; nb],
            o_m_i: vec![Transform::IDENTITY; nb],
            o_m_joint: vec![Transform::IDENTITY; nb],
            o_m_f: vec![Transform::IDENTITY; model.frames.len()],
            v: vec![Motion::ZERO; nb],
            a: vec![Motion::ZERO; nb],
            aba: vec![AbaBody::default(); nb],
            f: vec![Force::ZERO; nb],
            ycrb: vec![Inertia::ZERO; nb],
            tau: DVector::zeros(nv),
            ddq: DVector::zeros(nv),
            mass_matrix: DMatrix::zeros(nv, nv),
            jacobian: DMatrix::zeros(6, nv),
            generalized_jacobian: DMatrix::zeros(6, n),
            dtau_dq: DMatrix::zeros(nv, nv),
            dtau_dv: DMatrix::zeros(nv, nv),
            dqdd_dq: DMatrix::zeros(nv, nv),
            dqdd_dv: DMatrix::zeros(nv, nv),
            dqdd_dtau: DMatrix::zeros(nv, nv),
            generalized_jacobian_derivative: DMatrix::zeros(6, nv),
            work: Box::new(DerivWork {
                deriv: vec![DerivBody::default(); nb],
                cols: vec![DerivColumn::default(); nv],
                base_factors: Ldlt6::default(),
                minv_force: vec![Force::ZERO; nv],
                minv_accel: vec![Motion::ZERO; nb * nv],
                rates: vec![0.0; nv],
            }),
        }
    }

    /// World placements of the joints' link frames after the last [`Model::forward_kinematics`].
    pub fn joint_placements(&self) -> &[Transform] {
        &self.o_m_joint
    }

    /// World placements of the frames after the last [`Model::frame_placements`] call.
    pub fn frame_placements(&self) -> &[Transform] {
        &self.o_m_f
    }
}
