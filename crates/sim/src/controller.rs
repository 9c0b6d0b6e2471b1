//! Joint-space controllers, sampled once per control period; the torque is held until the next
//! sample. Parameters live in the controller value, everything that evolves (integral, previous
//! error, scratch) in its `State` (rapier's parameters/state split).

use std::any::Any;
use std::sync::Arc;

use spacearm_spatial::Base;

use crate::plant::{Robot, Workspace};

use crate::error::SimError;

/// What a controller sees at a sample: references and measured joint motion (never the base).
#[derive(Debug, Clone, Copy)]
pub struct Measurement<'a> {
    pub t: f64,
    /// Control period, s.
    pub dt: f64,
    pub q_des: &'a [f64],
    pub qd_des: &'a [f64],
    /// Desired joint accelerations (read by computed torque only).
    pub qdd_des: &'a [f64],
    pub q: &'a [f64],
    pub qd: &'a [f64],
}

/// Names of what a controller publishes at every sample besides its torques, for the record
/// and the figures. The closed loop knows no particular controller: it records these by name.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Signals {
    /// One value per joint each, e.g. the gains in force `["kp", "ki", "kd"]`.
    pub per_joint: &'static [&'static str],
    /// One value each, e.g. a gravity estimate `["g_hat"]`.
    pub scalar: &'static [&'static str],
}

/// What a PID-like controller publishes: the gains in force at each sample.
pub const GAINS: &[&str] = &["kp", "ki", "kd"];

/// What a controller returns: torques, and the values of its [`Signals`].
#[derive(Debug)]
pub struct Command<'a> {
    pub tau: &'a mut [f64],
    /// Per-joint signals, signal-major: entry `s * joints + j` is signal `s` of joint `j`.
    pub per_joint: &'a mut [f64],
    pub scalar: &'a mut [f64],
}

impl Command<'_> {
    /// Set per-joint signal `signal` (its index in [`Signals::per_joint`]) of `joint`.
    pub fn set(&mut self, signal: usize, joint: usize, value: f64) {
        let joints = self.tau.len();
        self.per_joint[signal * joints + joint] = value;
    }
}

/// A sampled joint-space controller.
pub trait Controller {
    type State;
    /// Fresh state for a run (zero integral, no previous error).
    fn new_state(&self) -> Self::State;
    /// What [`Controller::update`] publishes besides the torques.
    fn signals(&self) -> Signals {
        Signals::default()
    }
    /// Compute the torques for this sample and advance the state.
    fn update(
        &self,
        state: &mut Self::State,
        m: &Measurement,
        out: &mut Command,
    ) -> Result<(), SimError>;
    /// The torques the actuators applied after this sample's update (the command clipped to
    /// their limits), for controllers whose estimates depend on the input (an observer, a
    /// time-delay estimate). The PIDs ignore it: no anti-windup.
    fn applied(&self, _state: &mut Self::State, _tau: &[f64]) {}
    /// Counts kept over a run, read once at its end (e.g. samples at which a fuzzy system fired
    /// no rule).
    fn counters(&self, _state: &Self::State) -> Vec<(&'static str, usize)> {
        Vec::new()
    }
}

/// A [`Controller`] whose state the caller does not name: what a scenario holds, whatever
/// its kind, and what the closed loop runs through `dyn DynController` (the state boxed once
/// per run, the law called through a vtable: a few nanoseconds a sample).
pub trait DynController: std::fmt::Debug + Send + Sync {
    /// Fresh state for a run.
    fn new_state_dyn(&self) -> Box<dyn Any + Send>;
    /// See [`Controller::signals`].
    fn signals_dyn(&self) -> Signals;
    /// See [`Controller::update`].
    fn update_dyn(
        &self,
        state: &mut dyn Any,
        m: &Measurement,
        out: &mut Command,
    ) -> Result<(), SimError>;
    /// See [`Controller::applied`].
    fn applied_dyn(&self, state: &mut dyn Any, tau: &[f64]);
    /// See [`Controller::counters`].
    fn counters_dyn(&self, state: &dyn Any) -> Vec<(&'static str, usize)>;
}

/// The state handed back is always the one [`DynController::new_state_dyn`] made.
fn own<T: Any>(state: &mut dyn Any) -> Result<&mut T, SimError> {
    state.downcast_mut::<T>().ok_or_else(|| SimError::Invalid {
        key: "controller".into(),
        reason: "the state of another controller".into(),
    })
}

impl<C> DynController for C
where
    C: Controller + std::fmt::Debug + Send + Sync,
    C::State: Send + 'static,
{
    fn new_state_dyn(&self) -> Box<dyn Any + Send> {
        Box::new(self.new_state())
    }
    fn signals_dyn(&self) -> Signals {
        self.signals()
    }
    #[inline]
    fn update_dyn(
        &self,
        state: &mut dyn Any,
        m: &Measurement,
        out: &mut Command,
    ) -> Result<(), SimError> {
        self.update(own(state)?, m, out)
    }
    #[inline]
    fn applied_dyn(&self, state: &mut dyn Any, tau: &[f64]) {
        if let Some(s) = state.downcast_mut() {
            self.applied(s, tau);
        }
    }
    fn counters_dyn(&self, state: &dyn Any) -> Vec<(&'static str, usize)> {
        state
            .downcast_ref()
            .map(|s| self.counters(s))
            .unwrap_or_default()
    }
}

impl Controller for dyn DynController + '_ {
    type State = Box<dyn Any + Send>;

    fn new_state(&self) -> Self::State {
        self.new_state_dyn()
    }
    fn signals(&self) -> Signals {
        self.signals_dyn()
    }
    #[inline]
    fn update(
        &self,
        state: &mut Self::State,
        m: &Measurement,
        out: &mut Command,
    ) -> Result<(), SimError> {
        self.update_dyn(state.as_mut(), m, out)
    }
    #[inline]
    fn applied(&self, state: &mut Self::State, tau: &[f64]) {
        self.applied_dyn(state.as_mut(), tau);
    }
    fn counters(&self, state: &Self::State) -> Vec<(&'static str, usize)> {
        self.counters_dyn(state.as_ref())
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
    /// The arm bolted down (its own gravity is not read: see [`Robot::gravity_torques`]).
    ground: Arc<dyn Robot>,
    pub g: f64,
}

/// Scratch of a [`GravityModel`], made once per run.
pub type GravityScratch = Workspace;

impl GravityModel {
    /// The ground model of `plant`: the same arm bolted to the world at its root, gravity `g`.
    pub fn new(plant: &dyn Robot, g: f64) -> Result<Self, SimError> {
        Ok(GravityModel {
            ground: plant.on_base(Base::Fixed { g })?,
            g,
        })
    }

    pub fn scratch(&self) -> GravityScratch {
        self.ground.workspace()
    }

    /// G(q; g) into `buf`.
    #[inline]
    fn gravity_into(
        &self,
        d: &mut GravityScratch,
        q: &[f64],
        g: f64,
        buf: &mut [f64],
    ) -> Result<(), SimError> {
        self.ground.gravity_torques(d, q, g, buf)
    }

    /// G(q; 1) into `buf`: gravity torques are linear in g, so this is their regressor.
    pub fn unit_into(
        &self,
        d: &mut GravityScratch,
        q: &[f64],
        buf: &mut [f64],
    ) -> Result<(), SimError> {
        self.gravity_into(d, q, 1.0, buf)
    }

    /// Add G(q; g) to `tau`.
    pub fn add_to(
        &self,
        d: &mut GravityScratch,
        q: &[f64],
        buf: &mut [f64],
        tau: &mut [f64],
    ) -> Result<(), SimError> {
        self.gravity_into(d, q, self.g, buf)?;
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
