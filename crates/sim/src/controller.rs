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
