//! The ground gravity model the PID family adds or learns from: G(q; g) of the arm bolted
//! down, whatever engine computes it.

use std::sync::Arc;

use spacearm_spatial::Base;

use crate::error::SimError;
use crate::plant::{Robot, Workspace};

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
