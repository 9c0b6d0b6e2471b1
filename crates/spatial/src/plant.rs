//! The tree as an ODE: state `[q (nq); v (nv)]`, joint torques held constant while it is
//! integrated (a sampled controller's zero-order hold), the base quaternion kept unit.

use spacearm_integrate::{OdeState, OdeSystem};

use crate::data::Data;
use crate::error::SpatialError;
use crate::model::Model;

/// ẋ = (dq/dt(q, v), ABA(q, v, τ)) with τ held. Owns its [`Data`], borrows the model.
///
/// The derivative of the quaternion, ½ q ⊗ (ω, 0), is orthogonal to q, so its length drifts only
/// by truncation error; [`OdeSystem::project`] rescales it after every step of
/// [`spacearm_integrate::Rk4`] and [`spacearm_integrate::DormandPrince`], and
/// intermediate stages use the normalised rotation.
#[derive(Debug, Clone)]
pub struct TreeOde<'m> {
    model: &'m Model,
    data: Data,
    tau: Vec<f64>,
}

impl<'m> TreeOde<'m> {
    pub fn new(model: &'m Model) -> Self {
        TreeOde {
            model,
            data: model.data(),
            tau: vec![0.0; model.n_actuated()],
        }
    }

    pub fn model(&self) -> &'m Model {
        self.model
    }

    /// Hold new joint torques (n values).
    pub fn set_torque(&mut self, tau: &[f64]) -> Result<(), SpatialError> {
        self.model.check_vec("tau", tau, self.model.n_actuated())?;
        self.tau.copy_from_slice(tau);
        Ok(())
    }

    pub fn torque(&self) -> &[f64] {
        &self.tau
    }

    /// The state `[q; v]` as one vector.
    pub fn state(&self, q: &[f64], v: &[f64]) -> Result<Vec<f64>, SpatialError> {
        self.model.check_q(q)?;
        self.model.check_vec("v", v, self.model.nv())?;
        Ok(q.iter().chain(v).copied().collect())
    }
}

impl<S: OdeState> OdeSystem<S> for TreeOde<'_> {
    type Error = SpatialError;

    fn derivative(&mut self, _t: f64, x: &S, dxdt: &mut S) -> Result<(), SpatialError> {
        let (nq, nv) = (self.model.nq(), self.model.nv());
        let x = x.as_slice();
        for (what, len) in [
            ("state [q; v]", x.len()),
            ("derivative", dxdt.as_slice().len()),
        ] {
            if len != nq + nv {
                return Err(SpatialError::Dimension {
                    what,
                    expected: nq + nv,
                    got: len,
                });
            }
        }
        let (q, v) = x.split_at(nq);
        self.model.check_q(q)?;
        let out = dxdt.as_mut_slice();
        self.model
            .configuration_rate_unchecked(q, v, &mut out[..nq]);
        self.model.aba_unchecked(&mut self.data, q, v, &self.tau)?;
        out[nq..].copy_from_slice(self.data.ddq.as_slice());
        Ok(())
    }

    fn project(&mut self, x: &mut S) {
        self.model.normalize_configuration(x.as_mut_slice());
    }
}
