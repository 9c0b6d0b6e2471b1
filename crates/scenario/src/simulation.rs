//! `[simulation]`: the run's length, control period and integrator.

use serde::{Deserialize, Serialize};

use spacearm_sim::closed_loop::{Integrator, WorkLimit, check_work};
use spacearm_sim::error::SimError;
use spacearm_sim::values::{bad, positive};

/// Largest number of control samples a run may have (10 s at 10 µs).
pub const MAX_SAMPLES: usize = 1_000_000;

/// Most RK4 substeps per control period.
pub const MAX_SUBSTEPS: usize = 10_000;

/// Smallest `simulation.rtol`: ten times the f64 precision, as Hairer's DOPRI5 requires. Below
/// it the error estimate is rounding noise, and the step shrinks until the integrator gives up
/// (at rtol = atol = 1e-300 at the very first step).
pub const MIN_RTOL: f64 = 10.0 * f64::EPSILON;

/// `simulation.integrator`: the keyword; the domain's [`Integrator`] carries its settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum IntegratorKind {
    /// `"rk4"`: classical RK4, `substeps` equal steps per control period (the default).
    #[default]
    Rk4,
    /// `"dopri5"`: adaptive Dormand–Prince 5(4) with `rtol` and `atol`.
    Dopri5,
}

spacearm_planar::keyword_serde!(IntegratorKind {
    Rk4 = "rk4",
    Dopri5 = "dopri5"
});

/// `[simulation]`. Defaults: 10 s at 0.01 s, one RK4 step per period.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationSpec {
    /// Run length, s.
    pub duration: f64,
    /// Control period, s; the torque is held over it.
    pub dt: f64,
    /// `rk4` or `dopri5`.
    pub integrator: IntegratorKind,
    /// RK4 plant steps per control period.
    pub substeps: usize,
    /// Dormand–Prince relative tolerance, at least [`MIN_RTOL`] (default 1e-9).
    pub rtol: f64,
    /// Dormand–Prince absolute tolerance, positive, in the state's units (default 1e-12).
    pub atol: f64,
}

impl Default for SimulationSpec {
    fn default() -> Self {
        SimulationSpec {
            duration: 10.0,
            dt: 0.01,
            integrator: IntegratorKind::Rk4,
            substeps: 1,
            rtol: 1e-9,
            atol: 1e-12,
        }
    }
}

/// A validated `[simulation]`: the run length, the control period, the number of periods and
/// the integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Run length, s.
    pub duration: f64,
    /// Control period, s.
    pub dt: f64,
    /// Control periods in the run, `duration / dt` (a whole number); the record has
    /// `steps + 1` samples.
    pub steps: usize,
    /// The integrator with its settings.
    pub integrator: Integrator,
}

impl SimulationSpec {
    /// Validate the grid and the integrator, and refuse before any work a run whose RK4 steps
    /// exceed [`MAX_PLANT_STEPS`](spacearm_sim::closed_loop::MAX_PLANT_STEPS).
    ///
    /// # Errors
    ///
    /// [`SimError::Invalid`] at `simulation.duration` or `simulation.dt` (not positive, dt
    /// longer than the run, not a whole number of periods, more than [`MAX_SAMPLES`]
    /// samples), `simulation.substeps` (0, over [`MAX_SUBSTEPS`], or too much work in all),
    /// `simulation.rtol` or `simulation.atol`.
    pub fn grid(&self) -> Result<Grid, SimError> {
        let duration = positive("simulation.duration", self.duration)?;
        let dt = positive("simulation.dt", self.dt)?;
        if dt > duration {
            return Err(bad(
                "simulation.dt",
                format!("{dt:?} s is longer than the run (simulation.duration = {duration:?} s)"),
            ));
        }
        let steps_f = (duration / dt).round();
        if (steps_f * dt - duration).abs() > 1e-9 * duration.max(1.0) {
            return Err(bad(
                "simulation.duration",
                format!("{duration:?} s is not a whole number of control periods dt = {dt:?} s"),
            ));
        }
        if steps_f + 1.0 > MAX_SAMPLES as f64 {
            return Err(bad(
                "simulation.dt",
                format!("{:e} samples, at most {MAX_SAMPLES} allowed", steps_f + 1.0),
            ));
        }
        let steps = steps_f as usize;
        let integrator = self.integrator()?;
        check_work(steps, integrator, WorkLimit::default()).map_err(|e| match e {
            SimError::Input { reason, .. } => bad("simulation.substeps", reason),
            other => other,
        })?;
        Ok(Grid {
            duration,
            dt,
            steps,
            integrator,
        })
    }

    fn integrator(&self) -> Result<Integrator, SimError> {
        Ok(match self.integrator {
            IntegratorKind::Rk4 => {
                if self.substeps == 0 || self.substeps > MAX_SUBSTEPS {
                    return Err(bad(
                        "simulation.substeps",
                        format!("got {}, expected 1 to {MAX_SUBSTEPS}", self.substeps),
                    ));
                }
                Integrator::Rk4 {
                    substeps: self.substeps,
                }
            }
            IntegratorKind::Dopri5 => {
                if !(self.rtol.is_finite() && self.rtol >= MIN_RTOL) {
                    return Err(bad(
                        "simulation.rtol",
                        format!(
                            "got {:?}, expected at least {MIN_RTOL:.1e} (ten times the f64 precision)",
                            self.rtol
                        ),
                    ));
                }
                Integrator::DormandPrince {
                    rtol: self.rtol,
                    atol: positive("simulation.atol", self.atol)?,
                }
            }
        })
    }
}
