//! Joint-space controllers, sampled once per control period; the torque is held until the next
//! sample. Parameters live in the controller value, everything that evolves (integral, previous
//! error, scratch) in its `State` (rapier's parameters/state split).

use spacearm_model::{Data, Model, Mount};

use crate::error::SimError;

/// What a controller sees at a sample: references and measured joint motion (never the base).
#[derive(Debug, Clone, Copy)]
pub struct Measurement<'a> {
    pub t: f64,
    /// Control period, s.
    pub dt: f64,
    pub q_des: &'a [f64],
    pub qd_des: &'a [f64],
    pub q: &'a [f64],
    pub qd: &'a [f64],
}

/// What a controller returns: torques and the gains it used, per joint.
#[derive(Debug)]
pub struct Command<'a> {
    pub tau: &'a mut [f64],
    pub kp: &'a mut [f64],
    pub ki: &'a mut [f64],
    pub kd: &'a mut [f64],
}

/// A sampled joint-space controller.
pub trait Controller {
    type State;
    /// Fresh state for a run (zero integral, no previous error).
    fn new_state(&self) -> Self::State;
    /// Compute the torques for this sample and advance the state.
    fn update(
        &self,
        state: &mut Self::State,
        m: &Measurement,
        out: &mut Command,
    ) -> Result<(), SimError>;
    /// Samples at which a fuzzy system had no rule firing (0 for other controllers).
    fn fallbacks(&self, _state: &Self::State) -> usize {
        0
    }
    /// Samples at which a fuzzy system's scaled input left its universe (0 for others).
    fn saturations(&self, _state: &Self::State) -> usize {
        0
    }
    /// The controller's current estimate of gravity, m/s², if it keeps one.
    fn gravity_estimate(&self, _state: &Self::State) -> Option<f64> {
        None
    }
}

/// How the derivative of the error is obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ErrorRate {
    /// ė = q̇_d − q̇ from the measured joint rates (no sampling lag).
    #[default]
    Rate,
    /// (e_k − e_{k−1}) / dt, a backward difference of sampled errors; zero at the first sample.
    Difference,
}

spacearm_model::keyword_serde!(ErrorRate {
    Rate = "rate",
    Difference = "difference"
});

impl ErrorRate {
    pub fn name(self) -> &'static str {
        match self {
            ErrorRate::Rate => "rate",
            ErrorRate::Difference => "difference",
        }
    }
}

/// Gravity compensation with a ground model: G(q; g_model) of the same arm bolted to the ground,
/// at the measured joint angles. It knows nothing of the base attitude, so in orbit it keeps
/// compensating a gravity that is not there.
#[derive(Debug, Clone)]
pub struct GravityModel {
    ground: Model,
    pub g: f64,
}

impl GravityModel {
    pub fn new(plant: &Model, g: f64) -> Result<Self, SimError> {
        let ground = plant.remount(Mount::Fixed { g })?;
        Ok(GravityModel { ground, g })
    }

    pub fn scratch(&self) -> Data {
        self.ground.data()
    }

    /// G(q; 1) into `buf`: gravity torques are linear in g, so this is their regressor.
    pub fn unit_into(&self, d: &mut Data, q: &[f64], buf: &mut [f64]) -> Result<(), SimError> {
        Ok(self.ground.gravity_into(d, q, 1.0, buf)?)
    }

    /// Add G(q; g) to `tau`.
    pub fn add_to(
        &self,
        d: &mut Data,
        q: &[f64],
        buf: &mut [f64],
        tau: &mut [f64],
    ) -> Result<(), SimError> {
        self.ground.gravity_into(d, q, self.g, buf)?;
        for (t, g) in tau.iter_mut().zip(buf.iter()) {
            *t += g;
        }
        Ok(())
    }
}

/// The running parts of a PID: integral of the error and the previous sample's error.
#[derive(Debug, Clone)]
pub struct PidState {
    pub integral: Vec<f64>,
    pub previous_error: Vec<f64>,
    pub started: bool,
    pub(crate) gravity_scratch: Option<(Data, Vec<f64>)>,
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

    fn update(&self, s: &mut PidState, m: &Measurement, out: &mut Command) -> Result<(), SimError> {
        for j in 0..self.kp.len() {
            let e = m.q_des[j] - m.q[j];
            let edot = s.advance(j, e, m.qd_des[j] - m.qd[j], m, self.derivative);
            out.tau[j] = self.kp[j] * e + self.ki[j] * s.integral[j] + self.kd[j] * edot;
            out.kp[j] = self.kp[j];
            out.ki[j] = self.ki[j];
            out.kd[j] = self.kd[j];
            s.previous_error[j] = e;
        }
        s.started = true;
        if let (Some(g), Some((d, buf))) = (&self.gravity, s.gravity_scratch.as_mut()) {
            g.add_to(d, m.q, buf, out.tau)?;
        }
        Ok(())
    }
}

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
    scratch: (Data, Vec<f64>),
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
        Ok(())
    }

    fn gravity_estimate(&self, s: &AdaptiveGravityState) -> Option<f64> {
        Some(s.g_hat)
    }
}
