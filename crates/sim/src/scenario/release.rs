//! `[release]`: beyond the paper, a ground-to-orbit transition in one run.

use serde::{Deserialize, Serialize};
use spacearm_model::{Arm, Model, Mount};

use super::plant::arm_model;
use super::simulation::Grid;
use crate::error::SimError;
use crate::values::{bad, positive};

/// `[release]`. The arm starts bolted to the ground (`plant.base = "fixed"`) and at `at`
/// seconds is released into orbit on a free-floating base, at rest, joint 1 where it was; the
/// controller keeps running.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReleaseSpec {
    /// Release time, s: a whole number of control periods, strictly inside the run.
    pub at: f64,
}

impl ReleaseSpec {
    /// The sample at which the release happens and the orbiting plant (the same `arm` on a
    /// free-floating base), for a plant on `mount`.
    pub fn build(&self, mount: Mount, arm: &Arm, grid: &Grid) -> Result<(usize, Model), SimError> {
        if mount.is_free() {
            return Err(bad(
                "release",
                "the arm must start on the ground: set plant.base = \"fixed\"",
            ));
        }
        Ok((
            self.sample(grid)?,
            arm_model(arm, Mount::FreeFloating, "plant.arm.")?,
        ))
    }

    /// The sample at which the release happens: a whole number of periods inside the run.
    pub fn sample(&self, grid: &Grid) -> Result<usize, SimError> {
        let (dt, duration) = (grid.dt, grid.duration);
        let at = positive("release.at", self.at)?;
        let k = (at / dt).round();
        if (k * dt - at).abs() > 1e-9 * at.max(1.0) || k as usize >= grid.steps {
            return Err(bad(
                "release.at",
                format!(
                    "got {at:?} s, expected a whole number of control periods (dt = {dt:?} s) before the end ({duration:?} s)"
                ),
            ));
        }
        Ok(k as usize)
    }
}
