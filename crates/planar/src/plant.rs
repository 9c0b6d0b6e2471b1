//! The arm as an ODE: state `[q; q̇]`, joint torques held constant while it is integrated
//! (the zero-order hold of a sampled controller).

use crate::chain::Model;
use crate::data::Data;
use crate::error::ModelError;
use spacearm_integrate::{OdeState, OdeSystem};

/// ẋ = (q̇, M⁻¹(τ − h)) with `tau` held. Owns its scratch [`Data`], borrows the model.
///
/// The state is `[q; q̇]`, 2·nq values in the order of the model's generalized coordinates; the
/// time argument is ignored (the dynamics is autonomous while the torque is held). A state of
/// the wrong length is [`ModelError::Dimension`], a non-finite joint angle
/// [`ModelError::NotPositiveDefinite`] (M cannot be factorised); a non-finite rate or base
/// position is not an error and gives a non-finite derivative (see
/// [`Model::forward_dynamics_unchecked`]).
#[derive(Debug, Clone)]
pub struct ArmOde<'m> {
    model: &'m Model,
    data: Data,
    /// Joint torques applied until changed, N·m, one per joint.
    tau: Vec<f64>,
}

impl<'m> ArmOde<'m> {
    /// The arm with zero torque held.
    pub fn new(model: &'m Model) -> Self {
        ArmOde {
            model,
            data: model.data(),
            tau: vec![0.0; model.n_joints()],
        }
    }

    /// The model being integrated.
    pub fn model(&self) -> &'m Model {
        self.model
    }

    /// Hold new joint torques, N·m, one per joint, until the next call.
    ///
    /// # Errors
    ///
    /// [`ModelError::Dimension`] or [`ModelError::NotFinite`]; the torque held is then unchanged.
    pub fn set_torque(&mut self, tau: &[f64]) -> Result<(), ModelError> {
        self.model.check_len("tau", tau, self.model.n_joints())?;
        self.tau.copy_from_slice(tau);
        Ok(())
    }

    /// The joint torques held, N·m.
    pub fn torque(&self) -> &[f64] {
        &self.tau
    }
}

impl<S: OdeState> OdeSystem<S> for ArmOde<'_> {
    type Error = ModelError;

    fn derivative(&mut self, _t: f64, x: &S, dxdt: &mut S) -> Result<(), ModelError> {
        let nq = self.model.nq();
        let x = x.as_slice();
        if x.len() != 2 * nq {
            return Err(ModelError::Dimension {
                what: "state [q; qd]",
                expected: 2 * nq,
                got: x.len(),
            });
        }
        let (q, qd) = x.split_at(nq);
        let qdd = self
            .model
            .forward_dynamics_unchecked(&mut self.data, q, qd, &self.tau)?;
        let out = dxdt.as_mut_slice();
        out[..nq].copy_from_slice(qd);
        out[nq..].copy_from_slice(qdd);
        Ok(())
    }
}
