//! Scenario files (TOML): what to simulate, with every open choice explicit. A [`Scenario`] is
//! plain serialisable data, one struct per section; each section builds its own domain value
//! and its resolved form (defaults filled in), and [`Scenario::build`] puts them together into
//! a runnable [`Case`] whose `resolved` scenario is written beside the results.
//!
//! Key paths (`controller.fuzzy.k2`) are named here and only here: domain code returns typed
//! errors, and this layer says which key of the file set the value.
#![warn(missing_docs)]

mod initial;
pub mod load;
mod name;
mod path;
mod plant;
mod release;
mod sensor;
mod simulation;
mod spatial;
pub mod sweep;

use serde::{Deserialize, Serialize};

pub use initial::{
    IkOrientation, IkSolver, IkSpec, InitialSpec, MAX_BASE_OFFSET, MAX_INITIAL_ANGLE,
    build_joint_start, build_start,
};
pub use name::{MAX_NAME_LEN, check_name, name_from};
pub use path::{MAX_RADIUS, TrajectorySpec};
pub use plant::{BaseKind, BodyScales, Perturbation, Plant, PlantSpec, arm_model};
pub use release::ReleaseSpec;
pub use sensor::SensorSpec;
pub use simulation::{Grid, IntegratorKind, MAX_SAMPLES, MAX_SUBSTEPS, MIN_RTOL, SimulationSpec};
pub use spacearm_sim::controllers::ControllerSection;
pub use spacearm_sim::values::Gains;

use std::sync::Arc;

use spacearm_sim::closed_loop::Integrator;
use spacearm_sim::controller::DynController;
use spacearm_sim::controllers::BuildContext;
use spacearm_sim::error::{Input, SimError};
use spacearm_sim::plant::Job;
use spacearm_sim::plant::Robot;
use spacearm_sim::record::Record;
use spacearm_sim::reference::JointReference;
use spacearm_sim::trajectory::Samples;

/// A whole scenario file. Only `[plant]` and `[controller]` are required; every other
/// section has the paper's default (docs/choices.md). Unknown keys are parse errors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// The name of the run and of its output files (checked by [`check_name`]); absent, the
    /// scenario file's stem.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Free text for the reader, carried into the outputs (`summary.json`, the report page).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// `[plant]`: the arm (planar or URDF), its mount and gravity, actuator limits.
    pub plant: PlantSpec,
    /// `[trajectory]`: the desired path, in task or joint space (default: eq. 9's circle).
    #[serde(default)]
    pub trajectory: TrajectorySpec,
    /// `[ik]`: how a task-space path becomes joint references.
    #[serde(default)]
    pub ik: IkSpec,
    /// `[controller]`: the control law, chosen by its `kind`, and its parameters.
    pub controller: ControllerSection,
    /// `[simulation]`: run length, control period, integrator.
    #[serde(default)]
    pub simulation: SimulationSpec,
    /// `[initial]`: the starting state (default: on the reference, at rest).
    #[serde(default)]
    pub initial: InitialSpec,
    /// `[release]`: a ground-to-orbit release during the run, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub release: Option<ReleaseSpec>,
    /// `[sensor]`: noise on what the controller measures, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensor: Option<SensorSpec>,
}

/// What a scenario refers to outside itself, loaded by the caller (the library does no I/O).
#[derive(Debug, Clone, Default)]
pub struct Resources {
    /// Texts of the files the controller names (a .fis), by the key that names each.
    pub files: std::collections::BTreeMap<String, String>,
    /// Samples of a `csv` trajectory.
    pub samples: Option<Samples>,
    /// Rows of a `joint-csv` trajectory.
    pub joint_waypoints: Option<spacearm_sim::joint_trajectory::Waypoints>,
    /// Text of the URDF file `plant.model` names, and the name its errors carry (the path).
    pub urdf: Option<(String, String)>,
}

/// A validated scenario, ready to run. Immutable once built: [`Case::run`] may be called from
/// several threads at once, and every run of one case gives the same record.
#[derive(Debug, Clone)]
pub struct Case {
    /// The name of the run (the scenario's `name`, or the file's stem), valid as a file name.
    pub name: String,
    /// The simulated plant: the planar arm, or a spatial tree from URDF.
    pub plant: Arc<dyn Robot>,
    /// The desired joint positions, rates and accelerations at every control sample.
    pub reference: JointReference,
    /// The controller, built for the nominal plant (`plant.perturbation` leaves it unchanged).
    pub controller: Arc<dyn DynController>,
    /// The starting state `[q; v]` of the simulated plant, every generalized coordinate: for
    /// the planar arm `[x0, y0, θ0,] q1..qn` then their rates; for a URDF tree Pinocchio's
    /// configuration (a free-flyer's `[x y z qx qy qz qw]` first) then its velocity
    /// (`[v ω]` in the base frame first).
    pub x0: Vec<f64>,
    /// How the plant is integrated between control samples.
    pub integrator: Integrator,
    /// Ground-to-orbit release: the sample at which it happens and the orbiting plant.
    pub release: Option<(usize, Arc<dyn Robot>)>,
    /// Actuator limits per joint, N·m.
    pub torque_limit: Option<Vec<f64>>,
    /// Noise on what the controller measures.
    pub noise: Option<spacearm_sim::closed_loop::SensorNoise>,
    /// The scenario with every default filled in.
    pub resolved: Scenario,
}

impl Case {
    /// Run the closed loop over the whole grid and return its record.
    ///
    /// # Errors
    ///
    /// The simulation's [`SimError`]s (a state that diverged, an integrator that gave up, a
    /// controller that failed), with errors about the case's own inputs (the initial state, the
    /// release, the work asked for, the fuzzy system, the gravity model, the path) turned into
    /// [`SimError::Invalid`] naming the scenario key behind them.
    pub fn run(&self) -> Result<Record, SimError> {
        self.run_reporting(None)
    }

    /// [`Case::run`], calling `progress(periods done, periods in all)` at most about 100 times.
    pub fn run_with_progress(&self, progress: &dyn Fn(usize, usize)) -> Result<Record, SimError> {
        self.run_reporting(Some(progress))
    }

    fn run_reporting(&self, progress: Option<&dyn Fn(usize, usize)>) -> Result<Record, SimError> {
        let job = Job {
            reference: &self.reference,
            controller: self.controller.as_ref(),
            x0: &self.x0,
            integrator: self.integrator,
            release: self.release.as_ref().map(|(k, p)| (*k, p.as_ref())),
            torque_limit: self.torque_limit.as_deref(),
            progress,
            noise: self.noise,
        };
        self.plant.simulate(&job).map_err(keyed)
    }
}

/// The key of the file behind an input that domain code judged.
fn keyed(e: SimError) -> SimError {
    match e {
        SimError::Input { input, reason } => SimError::Invalid {
            key: match input {
                Input::InitialState => "initial",
                Input::Release => "release",
                Input::Work => "simulation.substeps",
                Input::FuzzySystem => "controller.fuzzy.fis",
                Input::GravityModel => "controller.gravity_model_g",
                _ => "trajectory",
            }
            .into(),
            reason,
        },
        other => other,
    }
}

/// What the builder of either engine hands over: the plants, the references and the start,
/// and the sections it resolved; [`Scenario::assemble`] adds the controller.
pub(crate) struct Parts {
    /// The arm as designed (the controller's model) and as simulated.
    pub nominal: Arc<dyn Robot>,
    pub simulated: Arc<dyn Robot>,
    pub reference: JointReference,
    pub x0: Vec<f64>,
    pub release: Option<(usize, Arc<dyn Robot>)>,
    pub torque_limit: Option<Vec<f64>>,
    pub noise: Option<spacearm_sim::closed_loop::SensorNoise>,
    /// The control period and the integrator.
    pub grid: (f64, Integrator),
    /// `[plant]`, `[trajectory]`, `[ik]` and `[initial]` resolved.
    pub sections: (PlantSpec, TrajectorySpec, IkSpec, InitialSpec),
}

impl Scenario {
    /// The case of `parts` with its controller (built for the nominal arm at the start) and
    /// the scenario resolved.
    pub(crate) fn assemble(
        &self,
        p: Parts,
        fallback_name: &str,
        res: &Resources,
    ) -> Result<Case, SimError> {
        let sizes = p.nominal.sizes();
        let q_start = &p.x0[sizes.joint_q..sizes.nq];
        let (dt, integrator) = p.grid;
        let limits = (dt, p.torque_limit.as_deref());
        let (controller, controller_spec) =
            self.build_controller(p.nominal.as_ref(), res, q_start, limits)?;
        let name = self.name_or(fallback_name);
        let (plant, trajectory, ik, initial) = p.sections;
        let resolved = Scenario {
            name: Some(name.clone()),
            plant,
            trajectory,
            ik,
            initial,
            controller: controller_spec,
            ..self.clone()
        };
        Ok(Case {
            name,
            plant: p.simulated,
            reference: p.reference,
            controller,
            x0: p.x0,
            integrator,
            release: p.release,
            torque_limit: p.torque_limit,
            noise: p.noise,
            resolved,
        })
    }

    /// The controller for `plant` (its nominal model) in a loop of period `dt` with actuator
    /// limits, and `[controller]` resolved.
    pub(crate) fn build_controller(
        &self,
        plant: &dyn Robot,
        res: &Resources,
        q_start: &[f64],
        (dt, torque_limit): (f64, Option<&[f64]>),
    ) -> Result<(Arc<dyn DynController>, ControllerSection), SimError> {
        let cx = BuildContext {
            plant,
            q_start,
            dt,
            torque_limit,
            files: &res.files,
        };
        let (controller, resolved) = self.controller.spec().build(&cx)?;
        Ok((Arc::from(controller), ControllerSection(resolved)))
    }

    /// A name for outputs: the scenario's own, or `fallback` made into a valid name (see
    /// [`check_name`]).
    pub fn name_or(&self, fallback: &str) -> String {
        self.name.clone().unwrap_or_else(|| name_from(fallback))
    }

    /// The files the controller needs loaded into [`Resources::files`]: (key, path).
    pub fn controller_files(&self) -> Vec<(&'static str, &str)> {
        self.controller.spec().files()
    }

    /// The CSV file a `csv` or `joint-csv` trajectory names (relative to the scenario), for the
    /// caller to load into [`Resources::samples`] or [`Resources::joint_waypoints`].
    pub fn csv_file(&self) -> Option<&str> {
        match &self.trajectory {
            TrajectorySpec::Csv { file, .. } | TrajectorySpec::JointCsv { file } => Some(file),
            _ => None,
        }
    }

    /// The URDF file `plant.model` names, for the caller to load into [`Resources::urdf`].
    pub fn urdf_file(&self) -> Option<&str> {
        self.plant.model.as_deref()
    }

    /// Validate everything and build the runnable case, section by section; `fallback_name`
    /// names the case when the scenario has no `name`.
    ///
    /// # Errors
    ///
    /// [`SimError::Invalid`] naming the key of the first value refused (`simulation.dt`,
    /// `plant.arm.links[1].mass`, …) and why; a file named by the scenario but missing from
    /// `res` is refused at the key that names it.
    pub fn build(&self, fallback_name: &str, res: &Resources) -> Result<Case, SimError> {
        if let Some(name) = &self.name {
            check_name(name)?;
        }
        if self.plant.model.is_some() {
            return spatial::build(self, fallback_name, res);
        }
        let (
            Plant {
                model,
                simulated,
                torque_limit,
            },
            plant,
        ) = self.plant.build()?;
        let grid = self.simulation.grid()?;
        let release = self
            .release
            .map(|r| r.build(simulated.mount(), simulated.arm(), &grid))
            .transpose()?
            .map(|(k, orbit)| (k, Arc::new(orbit) as Arc<dyn Robot>));
        let noise = self.sensor.unwrap_or_default().build()?;
        let (reference, x0, initial, ik) =
            match self.trajectory.joint_path(res, model.n_joints())? {
                Some(path) => {
                    self.ik.refuse_spatial_keys()?;
                    build_joint_start((&self.ik, &self.initial), &model, &path, &grid)
                        .map(|(r, x0, i)| (r, x0, i, self.ik.clone()))
                }
                None => {
                    let path = self.trajectory.build(res)?;
                    // The controller's own arm in orbit, which the references after a release
                    // plan with.
                    let nominal_orbit = self
                        .release
                        .map(|r| r.build(model.mount(), model.arm(), &grid))
                        .transpose()?;
                    build_start(
                        (&self.ik, &self.initial),
                        &model,
                        nominal_orbit.as_ref().map(|(k, m)| (*k, m)),
                        &path,
                        &grid,
                    )
                }
            }
            .map_err(keyed)?;
        let parts = Parts {
            nominal: Arc::new(model),
            simulated: Arc::new(simulated),
            reference,
            x0,
            release,
            torque_limit,
            noise,
            grid: (grid.dt, grid.integrator),
            sections: (plant, self.trajectory.resolved_planar(), ik, initial),
        };
        self.assemble(parts, fallback_name, res)
    }
}
