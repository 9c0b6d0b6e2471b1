//! τ = kp·e + ki·∫e + kd·ė per joint, optionally + G(q; g_model) from a ground model.

use crate::controller::{
    Command, Controller, ErrorRate, GAINS, GravityModel, GravityScratch, Measurement, Signals,
};
use crate::error::SimError;

/// The running parts of a PID: integral of the error and the previous sample's error.
#[derive(Debug, Clone)]
pub struct PidState {
    pub integral: Vec<f64>,
    pub previous_error: Vec<f64>,
    pub started: bool,
    pub(crate) gravity_scratch: Option<(GravityScratch, Vec<f64>)>,
}

impl PidState {
    pub(crate) fn new(joints: usize, gravity: Option<&GravityModel>) -> Self {
        PidState {
            integral: vec![0.0; joints],
            previous_error: vec![0.0; joints],
            started: false,
            gravity_scratch: gravity.map(|g| (g.scratch(), vec![0.0; joints])),
        }
    }

    /// Forget the integral and the previous error.
    pub fn reset(&mut self) {
        self.integral.iter_mut().for_each(|x| *x = 0.0);
        self.previous_error.iter_mut().for_each(|x| *x = 0.0);
        self.started = false;
    }

    /// Update the integral (rectangle rule, current sample included) and return ė for joint j.
    pub(crate) fn advance(
        &mut self,
        j: usize,
        e: f64,
        edot_rate: f64,
        m: &Measurement,
        rate: ErrorRate,
    ) -> f64 {
        self.integral[j] += e * m.dt;
        match rate {
            ErrorRate::Rate => edot_rate,
            ErrorRate::Difference if self.started => (e - self.previous_error[j]) / m.dt,
            ErrorRate::Difference => 0.0,
        }
    }
}

/// τ = kp·e + ki·∫e + kd·ė per joint, optionally + G(q; g_model).
#[derive(Debug, Clone)]
pub struct Pid {
    pub kp: Vec<f64>,
    pub ki: Vec<f64>,
    pub kd: Vec<f64>,
    pub derivative: ErrorRate,
    pub gravity: Option<GravityModel>,
}

impl Controller for Pid {
    type State = PidState;

    fn new_state(&self) -> PidState {
        PidState::new(self.kp.len(), self.gravity.as_ref())
    }

    fn signals(&self) -> Signals {
        Signals {
            per_joint: GAINS,
            scalar: &[],
        }
    }

    fn update(&self, s: &mut PidState, m: &Measurement, out: &mut Command) -> Result<(), SimError> {
        for j in 0..self.kp.len() {
            let e = m.q_des[j] - m.q[j];
            let edot = s.advance(j, e, m.qd_des[j] - m.qd[j], m, self.derivative);
            out.tau[j] = self.kp[j] * e + self.ki[j] * s.integral[j] + self.kd[j] * edot;
            out.set(0, j, self.kp[j]);
            out.set(1, j, self.ki[j]);
            out.set(2, j, self.kd[j]);
            s.previous_error[j] = e;
        }
        s.started = true;
        if let (Some(g), Some((d, buf))) = (&self.gravity, s.gravity_scratch.as_mut()) {
            g.add_to(d, m.q, buf, out.tau)?;
        }
        Ok(())
    }
}
