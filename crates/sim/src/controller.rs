//! Joint-space controllers, sampled once per control period; the torque is held until the next
//! sample. Parameters live in the controller value, everything that evolves (integral, previous
//! error, scratch) in its `State` (rapier's parameters/state split).

use std::any::Any;

use crate::error::SimError;

/// What a controller sees at a sample: references and measured joint motion (never the base).
#[derive(Debug, Clone, Copy)]
pub struct Measurement<'a> {
    /// Time of the sample, s.
    pub t: f64,
    /// Control period, s.
    pub dt: f64,
    /// Desired joint positions, rad (m for a prismatic joint).
    pub q_des: &'a [f64],
    /// Desired joint rates, rad/s (m/s).
    pub qd_des: &'a [f64],
    /// Desired joint accelerations (read by computed torque only).
    pub qdd_des: &'a [f64],
    /// Measured joint positions (with the sensor noise of the run, if any).
    pub q: &'a [f64],
    /// Measured joint rates.
    pub qd: &'a [f64],
}

pub use crate::record::Signals;

/// What a PID-like controller publishes: the gains in force at each sample.
pub const GAINS: &[&str] = &["kp", "ki", "kd"];

/// What a controller returns: torques, and the values of its [`Signals`].
#[derive(Debug)]
pub struct Command<'a> {
    /// Joint torques (N·m; N for a prismatic joint), one per joint, held until the next
    /// sample; the loop clips them to the actuator limits afterwards.
    pub tau: &'a mut [f64],
    /// Per-joint signals, signal-major: entry `s * joints + j` is signal `s` of joint `j`.
    pub per_joint: &'a mut [f64],
    /// Scalar signals, in the order of [`Signals::scalar`].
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
    /// What evolves during a run (integrals, previous errors, observers, scratch); the
    /// controller value itself never changes, so one controller serves parallel runs.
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
    /// The controller itself, to read a law's own settings (a fuzzy PID's engine).
    fn as_any(&self) -> &dyn Any;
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
    C: Controller + std::fmt::Debug + Send + Sync + 'static,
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
    fn as_any(&self) -> &dyn Any {
        self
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

spacearm_planar::keyword_serde!(ErrorRate {
    Rate = "rate",
    Difference = "difference"
});

impl ErrorRate {
    /// The keyword in scenario files: `"rate"` or `"difference"`.
    pub fn name(self) -> &'static str {
        match self {
            ErrorRate::Rate => "rate",
            ErrorRate::Difference => "difference",
        }
    }
}
