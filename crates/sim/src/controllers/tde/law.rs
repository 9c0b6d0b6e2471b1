//! Time-delay estimation control (TDE), model-free but for a constant inertia estimate M̄:
//! the unknown dynamics H = τ − M̄ q̈ (gravity, coupling, the base's reaction, M − M̄) change
//! little over one control period, so the last period's value estimates them,
//!
//! ```text
//! Ĥ_k = τ_{k−1} − M̄ q̈_{k−1},   q̈_{k−1} = (q̇_k − q̇_{k−1}) / dt,
//! ```
//!
//! and the command imposes error dynamics with the poles at −ω_n (a double pole):
//!
//! ```text
//! τ_k = M̄ (q̈_d + 2ω_n ė + ω_n² e) + Ĥ_k.
//! ```
//!
//! With the torque held over the period, (q̇_k − q̇_{k−1})/dt is exactly the period's mean
//! acceleration, so a constant unknown load is known after one period. Noise on the measured
//! rate enters q̈ divided by dt: TDE trades its model-freedom for noise sensitivity.

use crate::controller::{Command, Controller, Measurement, Signals};
use crate::error::SimError;

/// TDE parameters, per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Tde {
    /// Constant inertia estimate M̄ (diagonal), kg·m².
    pub inertia: Vec<f64>,
    /// Bandwidth ω_n of the imposed error dynamics, rad/s.
    pub bandwidth: Vec<f64>,
}

/// Last sample's torque, measured rate and desired rate.
#[derive(Debug, Clone)]
pub struct TdeState {
    previous_tau: Vec<f64>,
    previous_qd: Vec<f64>,
    previous_qd_des: Vec<f64>,
    started: bool,
}

/// TDE publishes its estimate Ĥ of the unknown dynamics per joint, N·m.
const SIGNALS: &[&str] = &["disturbance"];

impl Controller for Tde {
    type State = TdeState;

    fn new_state(&self) -> TdeState {
        let n = self.inertia.len();
        TdeState {
            previous_tau: vec![0.0; n],
            previous_qd: vec![0.0; n],
            previous_qd_des: vec![0.0; n],
            started: false,
        }
    }

    fn signals(&self) -> Signals {
        Signals {
            per_joint: SIGNALS,
            scalar: &[],
        }
    }

    fn update(&self, s: &mut TdeState, m: &Measurement, out: &mut Command) -> Result<(), SimError> {
        for j in 0..self.inertia.len() {
            let (h, qdd_des) = if s.started {
                let qdd = (m.qd[j] - s.previous_qd[j]) / m.dt;
                (
                    s.previous_tau[j] - self.inertia[j] * qdd,
                    (m.qd_des[j] - s.previous_qd_des[j]) / m.dt,
                )
            } else {
                (0.0, 0.0)
            };
            let w = self.bandwidth[j];
            let e = m.q_des[j] - m.q[j];
            let edot = m.qd_des[j] - m.qd[j];
            out.tau[j] = self.inertia[j] * (qdd_des + 2.0 * w * edot + w * w * e) + h;
            out.set(0, j, h);
            s.previous_tau[j] = out.tau[j];
            s.previous_qd[j] = m.qd[j];
            s.previous_qd_des[j] = m.qd_des[j];
        }
        s.started = true;
        Ok(())
    }

    fn applied(&self, s: &mut TdeState, tau: &[f64]) {
        s.previous_tau.copy_from_slice(tau);
    }
}
