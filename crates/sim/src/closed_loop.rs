//! The closed loop: the controller sampled every dt with zero-order hold on the torque, the plant
//! integrated in between.
//!
//! A run does bounded work ([`WorkLimit`]) and succeeds only with physical numbers: a state or
//! torque beyond its bound ([`MAX_RATE`], `torque_bound`) stops it as [`SimError::Diverged`].

use spacearm_integrate::{DormandPrince, DormandPrinceOptions, IntegrateError, Rk4};
use spacearm_planar::{Model, ModelError};

use crate::controller::{Command, Controller, Measurement};
use crate::error::{Input, SimError};
use crate::plant::{Job, Plant};
use crate::record::Record;
use crate::reference::JointReference;
pub use crate::settings::{Integrator, SensorNoise};

/// Most plant integration steps one run may take. RK4's are known before the run (control
/// periods × substeps) and a run asking for more is refused before any work; Dormand–Prince's,
/// accepted and rejected alike, are counted as the run goes. At 0.2–0.6 µs per step on this
/// project's machine (controller included) this is about a minute of work at most for a plant of up
/// to five velocities; a bigger plant gets fewer ([`WorkLimit::for_plant`]). Every run in the repository takes at most
/// 1e4 (the paper's take 1e3), and the largest grid a scenario accepts with one step per period
/// (`spacearm_scenario::MAX_SAMPLES`) 1e6.
pub const MAX_PLANT_STEPS: u64 = 100_000_000;

/// Most Dormand–Prince steps (accepted and rejected) within one control period: about 0.1 s of
/// work. The paper's runs take one step per 0.01 s period at rtol = 1e-9 (the step is capped at
/// the period) and at most six even at rtol = 1e-14; a plant needing more than this per period
/// is either far too stiff for its tolerances or blowing up between two samples, where the rate
/// check at the samples cannot see it yet (a 1e-12 kg link now stops within its first period,
/// after some 0.1 s, instead of after a million steps).
pub const MAX_STEPS_PER_PERIOD: usize = 100_000;

/// Largest generalized velocity of a run, rad/s for joints and base attitude, m/s for the base
/// translation: a state beyond it has diverged. 1e4 rad/s is 95 000 rpm, three orders of magnitude
/// beyond any manipulator joint (industrial arms stay below 10 rad/s, the paper's references
/// below 1 rad/s) and ten times [`MAX_REFERENCE_RATE`], so a run that only follows its references
/// never comes near it; yet it is far below where the dynamics overflow (the bias forces grow
/// as q̇², non-finite past 1e154), so a blow-up is caught while its numbers still say what
/// happened.
pub const MAX_RATE: f64 = 1e4;

/// Fastest joint reference, and fastest initial velocity, a run accepts: a tenth of
/// [`MAX_RATE`], so that tracking what was asked for never looks like a divergence.
pub const MAX_REFERENCE_RATE: f64 = MAX_RATE / 10.0;

/// The work one run may do; the defaults are [`MAX_PLANT_STEPS`] and [`MAX_STEPS_PER_PERIOD`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WorkLimit {
    /// Plant steps over the whole run (RK4 steps, or Dormand–Prince steps accepted or rejected).
    pub steps_per_run: u64,
    /// Dormand–Prince steps (accepted or rejected) within one control period.
    pub steps_per_period: usize,
}

impl Default for WorkLimit {
    fn default() -> Self {
        WorkLimit {
            steps_per_run: MAX_PLANT_STEPS,
            steps_per_period: MAX_STEPS_PER_PERIOD,
        }
    }
}

/// Coordinates of the plant whose steps [`WorkLimit::steps_per_run`] counts; a plant with more
/// velocities `nv` is allowed (5/nv)² as many steps.
pub const WORK_REFERENCE_NV: usize = 5;

impl WorkLimit {
    /// The limit for a plant of `nv` velocities. A step's cost grows with the coordinates (mass
    /// matrix, bias and the controller's model, about as nv² at these sizes): a 13-coordinate
    /// spacecraft step costs some 20 times the planar free-floating arm's, so a step count that
    /// is a minute of work on the planar arm would be twenty on the spacecraft.
    pub fn for_plant(self, nv: usize) -> Self {
        let nv = nv.max(WORK_REFERENCE_NV) as u128;
        let r = WORK_REFERENCE_NV as u128;
        let steps = u128::from(self.steps_per_run) * (r * r) / (nv * nv);
        WorkLimit {
            steps_per_run: u64::try_from(steps).unwrap_or(u64::MAX),
            ..self
        }
    }
}

/// Refuse, before any work, a run whose RK4 steps (`periods` × substeps) exceed the limit.
pub fn check_work(
    periods: usize,
    integrator: Integrator,
    limit: WorkLimit,
) -> Result<(), SimError> {
    match (integrator, integrator.planned_steps(periods)) {
        (Integrator::Rk4 { substeps }, Some(steps)) if steps > limit.steps_per_run => {
            Err(SimError::Input {
                input: Input::Work,
                reason: format!(
                    "{periods} control periods × {substeps} substeps = {:e} RK4 steps, at most \
                     {:.3e} allowed for this plant (fewer, the more coordinates it has); use fewer \
                     substeps or a longer control period",
                    steps as f64, limit.steps_per_run as f64
                ),
            })
        }
        _ => Ok(()),
    }
}

enum Stepper {
    Rk4(Rk4<Vec<f64>>, usize),
    Dp(Box<DormandPrince<Vec<f64>>>),
}

const UNSTABLE: &str = "the closed loop is unstable at this control period or these gains";

/// A finite state that fails inside one step means the stages blew up: say so in control
/// terms, not as the linear-algebra symptom alone. Cold: kept out of the step loop.
#[cold]
#[inline(never)]
fn blew_up(t: f64, t1: f64, tau: &[f64], e: &dyn std::fmt::Display) -> SimError {
    diverged(
        t,
        format!(
            "the plant could not be integrated to t = {t1:?} s under torque [{}] N·m ({e}); \
             {UNSTABLE}",
            tau.iter()
                .map(|v| crate::error::short(*v))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    )
}

fn diverged(t: f64, e: impl std::fmt::Display) -> SimError {
    SimError::Diverged {
        t,
        reason: e.to_string(),
    }
}

/// The state after a period: non-finite, or a velocity beyond [`MAX_RATE`], is a divergence.
#[inline]
fn check_state<P: Plant>(t: f64, x: &[f64], nq: usize, plant: &P) -> Result<(), SimError> {
    let (q, v) = x.split_at(nq);
    // One pass each, no early exit: a NaN velocity fails `<=` too.
    if q.iter().all(|q| q.is_finite()) && v.iter().all(|v| v.abs() <= MAX_RATE) {
        Ok(())
    } else {
        Err(runaway(t, x, nq, plant))
    }
}

/// What [`check_state`] refused: the first non-finite value, else the first runaway velocity.
#[cold]
#[inline(never)]
fn runaway<P: Plant>(t: f64, x: &[f64], nq: usize, plant: &P) -> SimError {
    if let Some(bad) = x.iter().find(|v| !v.is_finite()) {
        return diverged(t, format!("state became {bad:?}"));
    }
    let i = x[nq..]
        .iter()
        .position(|v| v.abs() > MAX_RATE)
        .expect("a velocity beyond the bound");
    let (name, unit) = plant.velocity_name(i);
    let v = crate::error::short(x[nq + i]);
    diverged(
        t,
        format!("{name} reached {v} {unit}, beyond {MAX_RATE:e} {unit}; {UNSTABLE}"),
    )
}

/// Dormand–Prince used up its steps: a runaway state if the state shows one, else the work limit.
#[cold]
#[inline(never)]
fn dp_gave_up<P: Plant>(
    stop: (f64, f64),
    x: &[f64],
    (nq, plant): (usize, &P),
    (steps, rejected): (usize, usize),
    run_total: u64,
    limit: WorkLimit,
) -> SimError {
    let (t, t1) = stop;
    if let Err(e @ SimError::Diverged { .. }) = check_state(t, x, nq, plant) {
        return e;
    }
    let reason = if steps < limit.steps_per_period {
        format!(
            "dopri5 took {run_total} steps (accepted and rejected) by t = {t:?} s, at most {} per \
             run; loosen simulation.rtol and simulation.atol, or shorten the run",
            limit.steps_per_run
        )
    } else {
        format!(
            "dopri5 took {steps} steps ({rejected} of them rejected) within one control period \
             without reaching t = {t1:?} s, at most {} per period: the plant is far too stiff \
             for these tolerances (a body far lighter than the others?), or it is blowing up \
             between two samples",
            limit.steps_per_period
        )
    };
    SimError::WorkLimit { t, reason }
}

/// A change of plant during a run: at sample `at_step` the arm, bolted to the ground so far, is
/// released into orbit on `orbit` (the same arm on a free-floating base). The base starts at rest
/// with its attitude 0 and its centroid placed so that joint 1 stays where it was; the joints
/// keep their angles and rates, the controller keeps its state.
#[derive(Debug)]
pub struct Release<'a, P = Model> {
    /// The control sample at which the arm is released (0 < at_step < the run's periods).
    pub at_step: usize,
    /// The same arm on a free-floating base, simulated from the release on.
    pub orbit: &'a P,
}

impl<P> Clone for Release<'_, P> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<P> Copy for Release<'_, P> {}

/// Largest |τ| a plant accepts from the controller, N·m, for a control period `dt`: enough to
/// take the largest inertia any joint can feel to [`MAX_RATE`] within one period, to balance the
/// Coriolis and centrifugal torques at that rate and to hold the whole arm up against gravity
/// (see [`Plant::torque_bound`]). Anything beyond accelerates the arm past [`MAX_RATE`] within
/// the next period whatever else acts on it: a divergence, caught at the sample that asks for
/// it (the last sample's torque is recorded but never applied).
fn torque_bound<P: Plant>(plant: &P, dt: f64) -> f64 {
    plant.torque_bound(dt, MAX_RATE)
}

/// The plant being integrated, with its scratch and stepper.
struct Stage<'m, P: Plant + 'm> {
    model: &'m P,
    ode: P::Ode<'m>,
    data: P::Scratch,
    stepper: Stepper,
    /// See [`torque_bound`].
    torque_bound: f64,
}

impl<'m, P: Plant> Stage<'m, P> {
    fn new(model: &'m P, x: &[f64], integrator: Integrator, dt: f64) -> Self {
        let x = x.to_vec();
        let stepper = match integrator {
            Integrator::Rk4 { substeps } => Stepper::Rk4(Rk4::new(&x), substeps.max(1)),
            Integrator::DormandPrince { rtol, atol } => Stepper::Dp(Box::new(DormandPrince::new(
                &x,
                DormandPrinceOptions {
                    rtol,
                    atol,
                    max_step: dt.max(f64::MIN_POSITIVE),
                    ..Default::default()
                },
            ))),
        };
        Stage {
            model,
            ode: model.ode(),
            data: model.scratch(),
            stepper,
            torque_bound: torque_bound(model, dt),
        }
    }

    /// Refuse a non-finite command, clip it to the actuator limits (telling whether any bound),
    /// and refuse an applied torque beyond [`torque_bound`].
    #[inline]
    fn limit_torque(
        &self,
        t: f64,
        tau: &mut [f64],
        limit: Option<&[f64]>,
    ) -> Result<bool, SimError> {
        let bound = self.torque_bound;
        let mut clipped = false;
        if let Some(limit) = limit {
            // Clipping would turn an infinite command into the limit: refuse it first.
            if !tau.iter().all(|v| v.is_finite()) {
                return Err(torque_runaway(t, tau, bound));
            }
            for (v, l) in tau.iter_mut().zip(limit) {
                clipped |= v.abs() > *l;
                *v = v.clamp(-l, *l);
            }
        }
        // Fails for NaN and ±inf too.
        if !tau.iter().all(|v| v.abs() <= bound) {
            return Err(torque_runaway(t, tau, bound));
        }
        Ok(clipped)
    }

    /// Integrate `x` from `t` to `t1` under `tau`; `steps` counts the plant steps of the run.
    #[inline]
    fn advance(
        &mut self,
        (t, t1): (f64, f64),
        x: &mut Vec<f64>,
        tau: &[f64],
        steps: &mut u64,
        limit: WorkLimit,
    ) -> Result<(), SimError> {
        P::hold(&mut self.ode, tau)?;
        let nq = self.model.sizes().nq;
        match &mut self.stepper {
            Stepper::Rk4(rk, sub) => {
                rk.integrate(&mut self.ode, t, x, t1, *sub)
                    .map_err(|e| blew_up(t, t1, tau, &e))?;
                *steps += *sub as u64;
            }
            Stepper::Dp(dp) => {
                let left = limit.steps_per_run.saturating_sub(*steps);
                dp.options.max_steps = limit
                    .steps_per_period
                    .min(usize::try_from(left).unwrap_or(usize::MAX));
                match dp.integrate(&mut self.ode, t, x, t1) {
                    Ok(stats) => *steps += (stats.accepted + stats.rejected) as u64,
                    Err(IntegrateError::TooManySteps {
                        t: stop,
                        steps: taken,
                        rejected,
                    }) => {
                        *steps += taken as u64;
                        let taken = (taken, rejected);
                        let plant = (nq, self.model);
                        return Err(dp_gave_up((stop, t1), x, plant, taken, *steps, limit));
                    }
                    Err(e) => return Err(blew_up(t, t1, tau, &e)),
                }
            }
        }
        check_state(t1, x, nq, self.model)
    }
}

/// What a run may add to the plant and controller.
pub struct RunOptions<'a, P = Model> {
    /// Release a ground-mounted arm into orbit part-way (see [`Release`]).
    pub release: Option<Release<'a, P>>,
    /// Largest |τ| each actuator delivers, N·m: commands beyond it are clipped, and the record
    /// holds the torque applied. The controller is not told (no anti-windup).
    pub torque_limit: Option<&'a [f64]>,
    /// Bounds on the integration work (see [`WorkLimit`]).
    pub work_limit: WorkLimit,
    /// Called as `progress(periods done, periods in all)` at most about 100 times per run, the
    /// last time with both equal; nothing is done for it when absent.
    pub progress: Option<&'a dyn Fn(usize, usize)>,
    /// Noise on what the controller measures; the record keeps the true motion.
    pub noise: Option<SensorNoise>,
}

impl<P> Clone for RunOptions<'_, P> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<P> Copy for RunOptions<'_, P> {}

impl<P> Default for RunOptions<'_, P> {
    fn default() -> Self {
        RunOptions {
            release: None,
            torque_limit: None,
            work_limit: WorkLimit::default(),
            progress: None,
            noise: None,
        }
    }
}

impl<P: std::fmt::Debug> std::fmt::Debug for RunOptions<'_, P> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunOptions")
            .field("release", &self.release)
            .field("torque_limit", &self.torque_limit)
            .field("work_limit", &self.work_limit)
            .field("progress", &self.progress.map(|_| "Fn(usize, usize)"))
            .field("noise", &self.noise)
            .finish()
    }
}

/// Run the loop over every instant of `reference`, starting from `x0 = [q; q̇]` (all generalized
/// coordinates). Samples t_0..t_N are recorded; the torque computed at t_k acts on [t_k, t_k+1).
pub fn simulate<P: Plant, C: Controller + ?Sized>(
    plant: &P,
    reference: &JointReference,
    controller: &C,
    x0: &[f64],
    integrator: Integrator,
) -> Result<Record, SimError> {
    simulate_with(
        plant,
        RunOptions::default(),
        reference,
        controller,
        x0,
        integrator,
    )
}

/// What [`simulate_with`] checks before any work: the state's shape and speed, the release, the
/// reference's speed and the RK4 work.
fn check_inputs<P: Plant>(
    plant: &P,
    options: &RunOptions<P>,
    reference: &JointReference,
    x0: &[f64],
    integrator: Integrator,
) -> Result<(), SimError> {
    let bad = |input: Input, reason: String| Err(SimError::Input { input, reason });
    let sizes = plant.sizes();
    if x0.len() != sizes.nq + sizes.nv {
        return Err(SimError::Model(ModelError::Dimension {
            what: "initial state [q; qd]",
            expected: sizes.nq + sizes.nv,
            got: x0.len(),
        }));
    }
    let (q0, v0) = x0.split_at(sizes.nq);
    if let Some(v) = q0.iter().chain(v0).find(|v| !v.is_finite()) {
        return bad(
            Input::InitialState,
            format!("got {v:?}, expected a finite state"),
        );
    }
    if let Some(v) = v0.iter().find(|v| v.abs() > MAX_REFERENCE_RATE) {
        return bad(
            Input::InitialState,
            format!("a velocity of {v:?}, at most {MAX_REFERENCE_RATE:e} (rad/s or m/s) allowed"),
        );
    }
    if let Some(r) = options.release
        && (plant.is_free() || !r.orbit.is_free() || r.orbit.sizes().joints != sizes.joints)
    {
        return bad(
            Input::Release,
            "a release goes from a fixed base to a free-floating base of the same arm".into(),
        );
    }
    let n = sizes.joints;
    let shaped =
        |rows: &[Vec<f64>]| rows.len() == reference.t.len() && rows.iter().all(|r| r.len() == n);
    if !(shaped(&reference.q) && shaped(&reference.qd) && shaped(&reference.qdd)) {
        return bad(
            Input::Path,
            format!(
                "the joint reference needs q, qd and qdd at each of its {} instants, {n} values each",
                reference.t.len()
            ),
        );
    }
    let fastest = reference
        .qd
        .iter()
        .enumerate()
        .flat_map(|(k, qd)| qd.iter().enumerate().map(move |(j, v)| (k, j, v.abs())))
        .find(|(_, _, v)| v.is_nan() || *v > MAX_REFERENCE_RATE);
    if let Some((k, j, v)) = fastest {
        return bad(
            Input::Path,
            format!(
                "the joint {} reference reaches {v:?} rad/s at t = {:?} s, at most \
                 {MAX_REFERENCE_RATE:e} rad/s allowed; slow the path down",
                j + 1,
                reference.t[k]
            ),
        );
    }
    check_work(
        reference.t.len().saturating_sub(1),
        integrator,
        options.work_limit,
    )
}

/// [`simulate`] with a release into orbit, actuator limits, a work limit or a progress report.
/// With a release, the base pose is recorded throughout (the bolted base before it).
pub fn simulate_with<P: Plant, C: Controller + ?Sized>(
    plant: &P,
    options: RunOptions<P>,
    reference: &JointReference,
    controller: &C,
    x0: &[f64],
    integrator: Integrator,
) -> Result<Record, SimError> {
    let mut options = options;
    let nv = options.release.map_or(plant.sizes().nv, |r| {
        r.orbit.sizes().nv.max(plant.sizes().nv)
    });
    options.work_limit = options.work_limit.for_plant(nv);
    check_inputs(plant, &options, reference, x0, integrator)?;
    let start = start_offset(plant, reference, x0);
    run_loop(plant, options, reference, controller, x0, integrator)
        .map_err(|e| blame_the_start(e, start))
}

/// How far from its reference a run starts: the largest joint angle error and rate error at
/// t₀, each with its joint (0-based).
fn start_offset<P: Plant>(plant: &P, reference: &JointReference, x0: &[f64]) -> [(usize, f64); 2] {
    let sizes = plant.sizes();
    let (jq, jv) = (sizes.joint_q, sizes.joint_v);
    let (q, v) = x0.split_at(sizes.nq);
    let worst = |actual: &[f64], wanted: &[f64]| {
        actual
            .iter()
            .zip(wanted)
            .map(|(a, w)| (w - a).abs())
            .enumerate()
            .fold((0, 0.0), |m, (j, e)| if e > m.1 { (j, e) } else { m })
    };
    match (reference.q.first(), reference.qd.first()) {
        (Some(qd0), Some(vd0)) => [worst(&q[jq..], qd0), worst(&v[jv..], vd0)],
        _ => [(0, 0.0); 2],
    }
}

/// A start this far off the reference (rad, rad/s) is named as the cause of a divergence: a
/// joint a radian off its path asks a PID for kp·1 rad at once, and the paper's runs start on
/// their path (0 rad off) at the path's rates (below 1 rad/s).
pub const FAR_START: [f64; 2] = [1.0, 10.0];

/// A divergence of a run that started far from its reference blames that start, not the loop.
fn blame_the_start(e: SimError, [(jq, dq), (jv, dv)]: [(usize, f64); 2]) -> SimError {
    let SimError::Diverged { t, reason } = e else {
        return e;
    };
    let start = if dq > FAR_START[0] {
        format!(
            "the run started {} rad from its reference at joint {} (the initial state)",
            crate::error::short(dq),
            jq + 1
        )
    } else if dv > FAR_START[1] {
        format!(
            "the run started {} rad/s from its reference rate at joint {} (the initial state)",
            crate::error::short(dv),
            jv + 1
        )
    } else {
        return SimError::Diverged { t, reason };
    };
    let reason = match reason.strip_suffix(UNSTABLE) {
        Some(what) => format!(
            "{what}{start}: a start that far off the path, not the control period or the gains \
             alone, drives the loop unstable; start nearer the reference"
        ),
        None => format!("{reason}; {start}"),
    };
    SimError::Diverged { t, reason }
}

/// The loop of [`simulate_with`], its inputs checked.
fn run_loop<P: Plant, C: Controller + ?Sized>(
    plant: &P,
    options: RunOptions<P>,
    reference: &JointReference,
    controller: &C,
    x0: &[f64],
    integrator: Integrator,
) -> Result<Record, SimError> {
    let RunOptions {
        release,
        torque_limit,
        work_limit,
        progress,
        noise,
    } = options;
    let n = plant.sizes().joints;
    let samples = reference.t.len();
    // The control period (none for a run of one sample).
    let dt = reference.t.get(1).map_or(0.0, |t1| t1 - reference.t[0]);
    let periods = samples.saturating_sub(1);
    let stride = periods.div_ceil(100).max(1);
    let signals = controller.signals();
    let spatial = plant.world() == crate::plant::World::Space;
    let free = plant.is_free() || release.is_some();
    let mut rec = new_record((n, samples), (free, spatial), signals);
    let mut x = x0.to_vec();
    let mut stage = Stage::new(plant, &x, integrator, dt);
    let mut state = controller.new_state();
    let mut tau = vec![0.0; n];
    let mut per_joint = vec![0.0; signals.per_joint.len() * n];
    let mut scalar = vec![0.0; signals.scalar.len()];
    let mut sensor = noise.map(|s| Sensor::new(s, n, dt));
    for k in 0..samples {
        let t = reference.t[k];
        if let Some(r) = release.filter(|r| r.at_step == k) {
            // Bolted until now: the base is at rest where the ground held it.
            let (q, qd) = x.split_at(n);
            x = r.orbit.released_state(q, qd);
            stage = Stage::new(r.orbit, &x, integrator, dt);
        }
        let sizes = stage.model.sizes();
        let (nq, jq, jv) = (sizes.nq, sizes.joint_q, sizes.joint_v);
        {
            let (q, qd) = x.split_at(nq);
            let (q_seen, qd_seen) = match sensor.as_mut() {
                Some(s) => s.measure(&q[jq..], &qd[jv..]),
                None => (&q[jq..], &qd[jv..]),
            };
            let m = Measurement {
                t,
                dt,
                q_des: &reference.q[k],
                qd_des: &reference.qd[k],
                qdd_des: &reference.qdd[k],
                q: q_seen,
                qd: qd_seen,
            };
            let mut cmd = Command {
                tau: &mut tau,
                per_joint: &mut per_joint,
                scalar: &mut scalar,
            };
            controller.update(&mut state, &m, &mut cmd)?;
            let clipped = stage.limit_torque(t, cmd.tau, torque_limit)?;
            controller.applied(&mut state, cmd.tau);
            rec.torque_limited_samples += usize::from(clipped);
            let ee = stage
                .model
                .end_effector_position(&mut stage.data, q)
                .map_err(|e| diverged(t, e))?;
            let ends = (reference.x_world[k], ee);
            push_sample(&mut rec, (&m, &q[jq..]), &cmd, ends, spatial);
            if stage.model.is_free() {
                stage.model.record_base(Some(q), &mut rec);
            } else if let Some(r) = release {
                r.orbit.record_base(None, &mut rec);
            }
        }
        if k + 1 == samples {
            break;
        }
        let span = (t, reference.t[k + 1]);
        stage.advance(span, &mut x, &tau, &mut rec.plant_steps, work_limit)?;
        if let Some(report) = progress.filter(|_| (k + 1) % stride == 0 || k + 1 == periods) {
            report(k + 1, periods);
        }
    }
    rec.counters = controller.counters(&state);
    rec.final_state = x;
    Ok(rec)
}

/// An empty record with room for the run: a base pose when `free`, z and a quaternion when
/// `spatial`.
fn new_record(
    (joints, samples): (usize, usize),
    (free, spatial): (bool, bool),
    signals: crate::controller::Signals,
) -> Record {
    let mut rec = Record::with_capacity(joints, samples, free, signals);
    if spatial {
        rec.make_spatial(free);
    }
    rec
}

/// What the controller sees when its sensors are noisy: the true values plus noise, in buffers
/// made once.
struct Sensor {
    noise: SensorNoise,
    rng: crate::rng::Rng,
    q: Vec<f64>,
    qd: Vec<f64>,
    /// The angle noise of the previous sample (differenced rates only).
    previous: Vec<f64>,
    dt: f64,
}

impl Sensor {
    fn new(noise: SensorNoise, joints: usize, dt: f64) -> Self {
        let mut rng = crate::rng::Rng::new(noise.seed);
        // A differentiator running before the first sample: its rate is noisy from the start.
        let previous = if noise.differenced {
            (0..joints).map(|_| noise.q * rng.normal()).collect()
        } else {
            Vec::new()
        };
        Sensor {
            noise,
            rng,
            q: vec![0.0; joints],
            qd: vec![0.0; joints],
            previous,
            dt,
        }
    }
}

impl Sensor {
    fn measure(&mut self, q: &[f64], qd: &[f64]) -> (&[f64], &[f64]) {
        for (j, (seen, v)) in self.q.iter_mut().zip(q).enumerate() {
            let n = self.noise.q * self.rng.normal();
            *seen = v + n;
            if self.noise.differenced {
                self.qd[j] = (n - self.previous[j]) / self.dt;
                self.previous[j] = n;
            } else {
                self.qd[j] = 0.0;
            }
        }
        for (seen, v) in self.qd.iter_mut().zip(qd) {
            *seen += v + self.noise.qd * self.rng.normal();
        }
        (&self.q, &self.qd)
    }
}

/// Record one sample: the references, the true joint angles `q` (the controller may have seen
/// them with noise), the command applied, the desired and actual end effector (z only for a
/// spatial record).
#[inline(always)]
fn push_sample(
    rec: &mut Record,
    (m, q): (&Measurement, &[f64]),
    cmd: &Command,
    (xd, ee): (nalgebra::Vector3<f64>, [f64; 3]),
    spatial: bool,
) {
    rec.t.push(m.t);
    for (j, (&q, &q_des)) in q.iter().zip(m.q_des).enumerate() {
        rec.q_des[j].push(q_des);
        rec.q[j].push(q);
        rec.e[j].push(q_des - q);
        rec.tau[j].push(cmd.tau[j]);
    }
    let joints = m.q.len();
    for (s, signal) in rec.joint_signals.iter_mut().enumerate() {
        for (j, values) in signal.values.iter_mut().enumerate() {
            values.push(cmd.per_joint[s * joints + j]);
        }
    }
    for (signal, v) in rec.signals.iter_mut().zip(cmd.scalar.iter()) {
        signal.values.push(*v);
    }
    rec.x_des.push(xd.x);
    rec.y_des.push(xd.y);
    rec.x.push(ee[0]);
    rec.y.push(ee[1]);
    if spatial {
        rec.z_des.push(xd.z);
        rec.z.push(ee[2]);
    }
}

/// A torque beyond [`torque_bound`] (or not finite) is a divergence at the sample asking for it.
#[cold]
#[inline(never)]
fn torque_runaway(t: f64, tau: &[f64], bound: f64) -> SimError {
    let j = tau
        .iter()
        .position(|v| !v.is_finite())
        .or_else(|| tau.iter().position(|v| v.abs() > bound))
        .expect("a torque beyond the bound");
    let v = tau[j];
    let shown = crate::error::short(v);
    let what = if v.is_finite() {
        format!(
            "beyond the {bound:.3e} N·m that would spin the arm past {MAX_RATE:e} rad/s within one period"
        )
    } else {
        "not finite".into()
    };
    diverged(
        t,
        format!(
            "the controller asked joint {} for {shown} N·m, {what}; {UNSTABLE}",
            j + 1
        ),
    )
}

/// [`Job`] on plant `P`, monomorphised: what each engine's [`Robot::simulate`](crate::plant::Robot::simulate) calls.
pub fn run_job<P: Plant>(plant: &P, job: &Job) -> Result<Record, SimError> {
    let release = match job.release {
        None => None,
        Some((at_step, orbit)) => Some(Release {
            at_step,
            orbit: orbit
                .as_any()
                .downcast_ref::<P>()
                .ok_or_else(|| SimError::Input {
                    input: Input::Release,
                    reason: "the orbiting plant is not the same kind of arm as the ground's".into(),
                })?,
        }),
    };
    let options = RunOptions {
        release,
        torque_limit: job.torque_limit,
        progress: job.progress,
        noise: job.noise,
        ..RunOptions::default()
    };
    simulate_with(
        plant,
        options,
        job.reference,
        job.controller,
        job.x0,
        job.integrator,
    )
}

#[cfg(test)]
mod tests {
    use super::{Sensor, SensorNoise};

    #[test]
    fn a_differenced_rate_carries_the_angle_noise_differenced_over_the_period() {
        let (sigma, dt, samples) = (1e-4, 0.01, 200_000);
        let noise = SensorNoise {
            q: sigma,
            qd: 0.0,
            differenced: true,
            seed: 3,
        };
        let mut sensor = Sensor::new(noise, 1, dt);
        // The arm at rest: what is seen is the noise alone.
        let (mut q, mut qd) = (Vec::new(), Vec::new());
        for _ in 0..samples {
            let (a, b) = sensor.measure(&[0.0], &[0.0]);
            q.push(a[0]);
            qd.push(b[0]);
        }
        // Exactly what a differentiator on the noisy angles gives.
        for k in 1..samples {
            assert!((qd[k] * dt - (q[k] - q[k - 1])).abs() < 1e-18, "sample {k}");
        }
        // Var = 2σ²/dt², and successive rates correlate by −½ (they share one angle's noise).
        let mean_sq = |a: &[f64], b: &[f64]| {
            a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>() / a.len() as f64
        };
        let var = mean_sq(&qd, &qd);
        let want = 2.0 * sigma * sigma / (dt * dt);
        assert!((var / want - 1.0).abs() < 0.02, "{var} vs {want}");
        let lag1 = mean_sq(&qd[1..], &qd[..samples - 1]) / var;
        assert!((lag1 + 0.5).abs() < 0.02, "{lag1}");
        // Independent rate noise of the same variance has none of that correlation.
        let mut independent = Sensor::new(
            SensorNoise {
                qd: want.sqrt(),
                differenced: false,
                ..noise
            },
            1,
            dt,
        );
        let qd: Vec<f64> = (0..samples)
            .map(|_| independent.measure(&[0.0], &[0.0]).1[0])
            .collect();
        let lag1 = mean_sq(&qd[1..], &qd[..samples - 1]) / mean_sq(&qd, &qd);
        assert!(lag1.abs() < 0.02, "{lag1}");
    }
}
