//! The closed loop: the controller sampled every dt with zero-order hold on the torque, the plant
//! integrated in between.

use spacearm_model::integrate::{DormandPrince, DormandPrinceOptions, Rk4};
use spacearm_model::{ArmOde, Model, ModelError};

use crate::controller::{Command, Controller, Measurement};
use crate::error::SimError;
use crate::record::Record;
use crate::reference::JointReference;

/// How the plant is integrated over one control period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Classical RK4 with `substeps` equal steps per control period.
    Rk4 { substeps: usize },
    /// Adaptive Dormand–Prince 5(4), landing on every control instant.
    DormandPrince { rtol: f64, atol: f64 },
}

impl Integrator {
    pub fn name(&self) -> &'static str {
        match self {
            Integrator::Rk4 { .. } => "rk4",
            Integrator::DormandPrince { .. } => "dopri5",
        }
    }
}

enum Stepper {
    Rk4(Rk4<Vec<f64>>, usize),
    Dp(Box<DormandPrince<Vec<f64>>>),
}

/// A finite state that fails inside one step means the stages blew up: say so in control
/// terms, not as the linear-algebra symptom alone. Cold: kept out of the step loop.
#[cold]
#[inline(never)]
fn blew_up(t: f64, t1: f64, tau: &[f64], e: &dyn std::fmt::Display) -> SimError {
    diverged(
        t,
        format!(
            "the plant could not be integrated to t = {t1} s under torque {tau:?} N·m ({e}); \
             the closed loop is unstable at this control period or these gains"
        ),
    )
}

fn diverged(t: f64, e: impl std::fmt::Display) -> SimError {
    SimError::Diverged {
        t,
        reason: e.to_string(),
    }
}

/// A change of plant during a run: at sample `at_step` the arm, bolted to the ground so far, is
/// released into orbit on `orbit` (the same arm on a free-floating base). The base starts at rest
/// with its attitude 0 and its centroid placed so that joint 1 stays where it was; the joints
/// keep their angles and rates, the controller keeps its state.
#[derive(Debug, Clone, Copy)]
pub struct Release<'a> {
    pub at_step: usize,
    pub orbit: &'a Model,
}

/// The plant being integrated, with its scratch and stepper.
struct Stage<'m> {
    model: &'m Model,
    ode: ArmOde<'m>,
    data: spacearm_model::Data,
    stepper: Stepper,
}

impl<'m> Stage<'m> {
    fn new(model: &'m Model, x: &[f64], integrator: Integrator, dt: f64) -> Self {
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
            ode: ArmOde::new(model),
            data: model.data(),
            stepper,
        }
    }
}

/// What a run may add to the plant and controller.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunOptions<'a> {
    /// Release a ground-mounted arm into orbit part-way (see [`Release`]).
    pub release: Option<Release<'a>>,
    /// Largest |τ| each actuator delivers, N·m: commands beyond it are clipped, and the record
    /// holds the torque applied. The controller is not told (no anti-windup).
    pub torque_limit: Option<&'a [f64]>,
}

/// Run the loop over every instant of `reference`, starting from `x0 = [q; q̇]` (all generalized
/// coordinates). Samples t_0..t_N are recorded; the torque computed at t_k acts on [t_k, t_k+1).
pub fn simulate<C: Controller>(
    plant: &Model,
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

/// [`simulate`] with a release into orbit or actuator limits. With a release, the base pose is
/// recorded throughout (the bolted base before it).
pub fn simulate_with<C: Controller>(
    plant: &Model,
    options: RunOptions,
    reference: &JointReference,
    controller: &C,
    x0: &[f64],
    integrator: Integrator,
) -> Result<Record, SimError> {
    let RunOptions {
        release,
        torque_limit,
    } = options;
    let n = plant.n_joints();
    if x0.len() != 2 * plant.nq() {
        return Err(SimError::Model(ModelError::Dimension {
            what: "initial state [q; qd]",
            expected: 2 * plant.nq(),
            got: x0.len(),
        }));
    }
    if let Some(r) = release {
        if plant.mount().is_free() || !r.orbit.mount().is_free() || r.orbit.n_joints() != n {
            return Err(SimError::Invalid {
                key: "release".into(),
                reason: "a release goes from a fixed base to a free-floating base of the same arm"
                    .into(),
            });
        }
    }
    let samples = reference.t.len();
    let dt = if samples > 1 {
        reference.t[1] - reference.t[0]
    } else {
        0.0
    };
    let mut rec = Record::with_capacity(n, samples, plant.mount().is_free() || release.is_some());
    let mut x = x0.to_vec();
    let mut stage = Stage::new(plant, &x, integrator, dt);
    let mut state = controller.new_state();
    let (mut tau, mut kp, mut ki, mut kd) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for k in 0..samples {
        let t = reference.t[k];
        if let Some(r) = release.filter(|r| r.at_step == k) {
            // Bolted until now: the base is at rest where the ground held it.
            let b0 = r.orbit.arm().base.b;
            let (q, qd) = x.split_at(n);
            let mut released = vec![0.0, -b0, 0.0];
            released.extend_from_slice(q);
            released.extend([0.0; 3]);
            released.extend_from_slice(qd);
            x = released;
            stage = Stage::new(r.orbit, &x, integrator, dt);
        }
        let nq = stage.model.nq();
        let nb = stage.model.base_dofs();
        {
            let (q, qd) = x.split_at(nq);
            let m = Measurement {
                t,
                dt,
                q_des: &reference.q[k],
                qd_des: &reference.qd[k],
                q: &q[nb..],
                qd: &qd[nb..],
            };
            let mut cmd = Command {
                tau: &mut tau,
                kp: &mut kp,
                ki: &mut ki,
                kd: &mut kd,
            };
            controller.update(&mut state, &m, &mut cmd)?;
            if let Some(bad) = tau.iter().find(|v| !v.is_finite()) {
                return Err(diverged(t, format!("controller produced torque {bad}")));
            }
            if let Some(limit) = torque_limit {
                let mut clipped = false;
                for (v, l) in tau.iter_mut().zip(limit) {
                    clipped |= v.abs() > *l;
                    *v = v.clamp(-l, *l);
                }
                rec.torque_limited_samples += usize::from(clipped);
            }
            let ee = stage
                .model
                .end_effector(&mut stage.data, q)
                .map_err(|e| diverged(t, e))?;
            rec.t.push(t);
            for j in 0..n {
                rec.q_des[j].push(m.q_des[j]);
                rec.q[j].push(m.q[j]);
                rec.e[j].push(m.q_des[j] - m.q[j]);
                rec.tau[j].push(tau[j]);
                rec.kp[j].push(kp[j]);
                rec.ki[j].push(ki[j]);
                rec.kd[j].push(kd[j]);
            }
            let xd = reference.x_world[k];
            rec.x_des.push(xd.x);
            rec.y_des.push(xd.y);
            rec.x.push(ee.x);
            rec.y.push(ee.y);
            if let Some(g) = controller.gravity_estimate(&state) {
                rec.g_hat.push(g);
            }
            if nb == 3 {
                rec.base_x.push(q[0]);
                rec.base_y.push(q[1]);
                rec.base_angle.push(q[2]);
            } else if let Some(r) = release {
                rec.base_x.push(0.0);
                rec.base_y.push(-r.orbit.arm().base.b);
                rec.base_angle.push(0.0);
            }
        }
        if k + 1 == samples {
            break;
        }
        stage.ode.set_torque(&tau)?;
        let t1 = reference.t[k + 1];
        match &mut stage.stepper {
            Stepper::Rk4(rk, sub) => rk
                .integrate(&mut stage.ode, t, &mut x, t1, *sub)
                .map_err(|e| blew_up(t, t1, &tau, &e))?,
            Stepper::Dp(dp) => {
                dp.integrate(&mut stage.ode, t, &mut x, t1)
                    .map_err(|e| blew_up(t, t1, &tau, &e))?;
            }
        }
        if let Some(bad) = x.iter().find(|v| !v.is_finite()) {
            return Err(diverged(t1, format!("state became {bad}")));
        }
    }
    rec.fuzzy_fallbacks = controller.fallbacks(&state);
    rec.fuzzy_saturations = controller.saturations(&state);
    rec.final_state = x;
    Ok(rec)
}
