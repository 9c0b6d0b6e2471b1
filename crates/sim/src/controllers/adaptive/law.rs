//! PID plus a gravity compensation that learns g online.

use super::super::pid::law::{Pid, PidState};
use crate::controller::{
    Command, Controller, GAINS, GravityModel, GravityScratch, Measurement, Signals,
};
use crate::error::SimError;

/// PID plus gravity compensation with an estimate ĝ learnt online, so that the same controller
/// carries the arm on the ground and stops pushing against a missing gravity in orbit. Gravity
/// torques are linear in g, G(q; g) = g·φ(q), and ĝ follows the gradient law
/// dĝ/dt = γ·φ(q)ᵀ(ė + λe) (the adaptive gravity compensation of Slotine and Li, with one
/// parameter), integrated once per sample.
#[derive(Debug, Clone)]
pub struct AdaptiveGravityPid {
    /// The PID part (its own gravity model must be `None`).
    pub pid: Pid,
    /// Ground model of the arm used for the regressor φ(q) = G(q; 1).
    pub regressor: GravityModel,
    /// Starting estimate ĝ(0), m/s² (the ground value a controller is tuned with).
    pub initial_g: f64,
    /// Adaptation gain γ.
    pub gain: f64,
    /// Weight λ of the error in ė + λe, 1/s.
    pub lambda: f64,
}

/// State of an adaptive run: the PID's, the estimate, and scratch for the regressor.
#[derive(Debug, Clone)]
pub struct AdaptiveGravityState {
    pub pid: PidState,
    pub g_hat: f64,
    scratch: (GravityScratch, Vec<f64>),
}

impl Controller for AdaptiveGravityPid {
    type State = AdaptiveGravityState;

    fn new_state(&self) -> AdaptiveGravityState {
        let n = self.pid.kp.len();
        AdaptiveGravityState {
            pid: PidState::new(n, None),
            g_hat: self.initial_g,
            scratch: (self.regressor.scratch(), vec![0.0; n]),
        }
    }

    fn signals(&self) -> Signals {
        Signals {
            per_joint: GAINS,
            scalar: &["g_hat"],
        }
    }

    fn update(
        &self,
        s: &mut AdaptiveGravityState,
        m: &Measurement,
        out: &mut Command,
    ) -> Result<(), SimError> {
        self.pid.update(&mut s.pid, m, out)?;
        let (d, phi) = &mut s.scratch;
        self.regressor.unit_into(d, m.q, phi)?;
        // The estimate moves with this sample's error (as the integral does), then acts.
        let drive: f64 = (0..phi.len())
            .map(|j| phi[j] * ((m.qd_des[j] - m.qd[j]) + self.lambda * (m.q_des[j] - m.q[j])))
            .sum();
        s.g_hat += self.gain * drive * m.dt;
        for (t, p) in out.tau.iter_mut().zip(phi.iter()) {
            *t += s.g_hat * p;
        }
        out.scalar[0] = s.g_hat;
        Ok(())
    }
}
