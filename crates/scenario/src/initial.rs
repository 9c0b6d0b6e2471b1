//! `[ik]` and `[initial]`: how joint references come from the path, and where the run starts.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use spacearm_planar::{Elbow, Model};

use super::simulation::Grid;
use spacearm_sim::closed_loop::MAX_REFERENCE_RATE;
use spacearm_sim::error::SimError;
use spacearm_sim::ik::{DlsSettings, Path3, tree_reference};
use spacearm_sim::joint_trajectory::{JointPath, joint_space_reference};
use spacearm_sim::reference::{IkMode, JointReference, joint_reference, release_joint_reference};
use spacearm_sim::trajectory::Trajectory;
use spacearm_sim::values::{bad, bounded};
use spacearm_sim::values::{non_negative, positive};

/// Largest |initial angle| of a joint or of the free base, rad: 16 turns. The controllers act on
/// the raw angle error (no wrapping), so a start k turns from the reference asks the arm to
/// unwind k turns; nothing anyone means lies beyond this, and at 1e300 the error torque alone
/// overflows.
pub const MAX_INITIAL_ANGLE: f64 = 100.0;

/// Largest |initial base position| coordinate, m. At 1e6 m a position still resolves 1e-10 m,
/// far below the millimetres the task metrics report; much further out the arm's motion drowns
/// in rounding.
pub const MAX_BASE_OFFSET: f64 = 1e6;

/// Default λ of the damped pseudo-inverse, m: see docs/choices.md.
pub const IK_DAMPING: f64 = 0.05;
/// Default gain of the nullspace pull towards `ik.posture`, 1/s.
pub const IK_POSTURE_GAIN: f64 = 1.0;
/// `ik.solver`: how joint angles come from end-effector positions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IkSolver {
    /// The 2-link planar arm's closed form (the paper's), with exact resolved rates through
    /// J* on a free base: the default for that arm.
    ClosedForm,
    /// Damped least squares with a posture in the nullspace ([`spacearm_sim::ik`]): any arm, the
    /// default for every arm but the 2-link planar one. On a planar free base, references in
    /// the base frame only (`ik.mode = "base-frame"`).
    Dls,
}

/// `[ik]`: how joint references are derived. `damping`, `posture` and `posture_gain` are the
/// damped least-squares IK's of a URDF arm (see [`spacearm_sim::ik`] and docs/choices.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct IkSpec {
    /// `base-frame` (the paper's reading, the default) or `generalized-jacobian` (the path
    /// followed in the inertial frame on a free base): see [`IkMode`].
    pub mode: IkMode,
    /// The 2-link closed form's branch: `positive` (q2 ≥ 0, the default) or `negative`.
    pub elbow: Elbow,
    /// `closed-form` (the 2-link planar arm's, its default) or `dls` (any arm).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub solver: Option<IkSolver>,
    /// λ of the damped pseudo-inverse Jᵀ(JJᵀ + λ²I)⁻¹, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping: Option<f64>,
    /// Joint angles the IK starts from and pulls towards in the nullspace, rad.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub posture: Option<Vec<f64>>,
    /// Gain of the nullspace pull towards `posture`, 1/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub posture_gain: Option<f64>,
    /// The end-effector frame's orientation along a task-space path: `free` (a position task,
    /// the default) or `held` at its start.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub orientation: Option<IkOrientation>,
}

/// `ik.orientation`: what a URDF arm's IK does with the tool's orientation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum IkOrientation {
    /// Position only: the orientation follows from the posture in the nullspace.
    #[default]
    Free,
    /// Position, and the orientation the tool has at the start, held (a 6-row task).
    Held,
}

impl IkSpec {
    /// The closed form has no damped least-squares keys.
    pub fn refuse_spatial_keys(&self) -> Result<(), SimError> {
        let given = [
            ("ik.damping", self.damping.is_some()),
            ("ik.posture", self.posture.is_some()),
            ("ik.posture_gain", self.posture_gain.is_some()),
            ("ik.orientation", self.orientation.is_some()),
        ];
        match given.iter().find(|(_, g)| *g) {
            Some((key, _)) => Err(bad(
                *key,
                "applies to the damped least-squares IK (ik.solver = \"dls\"), not the closed form",
            )),
            None => Ok(()),
        }
    }
}

/// `[initial]`: starting state. Defaults: q(0) = q_d(0), q̇(0) = 0, a free base at rest at the
/// origin with θ0 = 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    /// Joint angles at t = 0, one per joint, rad (m for a prismatic joint), within
    /// ±[`MAX_INITIAL_ANGLE`]; absent, the reference's q_d(0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q: Option<Vec<f64>>,
    /// Joint rates at t = 0, one per joint, rad/s; absent, zero.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub qd: Option<Vec<f64>>,
    /// Free base pose [x0, y0, θ0] (m, m, rad) of the planar arm; refused on a fixed base and
    /// for a URDF arm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<[f64; 3]>,
    /// Free base velocity [ẋ0, ẏ0, θ̇0] (m/s, m/s, rad/s) of the planar arm; refused as
    /// `base` is.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_velocity: Option<[f64; 3]>,
}

/// The joint references over the grid and the starting state x0 = [q; q̇] (all generalized
/// coordinates), with `[initial]` resolved (every value written out). `release` is the
/// sample of a release into orbit and the controller's model of the arm there.
pub fn build_start(
    (ik, init): (&IkSpec, &InitialSpec),
    plant: &Model,
    release: Option<(usize, &Model)>,
    path: &Trajectory,
    grid: &Grid,
) -> Result<(JointReference, Vec<f64>, InitialSpec, IkSpec), SimError> {
    let free = plant.mount().is_free();
    let n = plant.n_joints();
    let solver = ik.solver.unwrap_or(if n == 2 {
        IkSolver::ClosedForm
    } else {
        IkSolver::Dls
    });
    if solver == IkSolver::Dls {
        return dls_start((ik, init), plant, release, path, grid);
    }
    if n != 2 {
        return Err(bad(
            "ik.solver",
            format!(
                "\"closed-form\" is the 2-link arm's; this arm has {n} links: use \"dls\" \
                 (damped least squares), or a joint-space trajectory"
            ),
        ));
    }
    ik.refuse_spatial_keys()?;
    let generalized = ik.mode == IkMode::GeneralizedJacobian;
    if generalized && !free && release.is_none() {
        return Err(bad(
            "ik.mode",
            "generalized-jacobian needs plant.base = \"free\", or a [release] into orbit",
        ));
    }
    // Zero-momentum references from the start need the arm at rest; after a release they
    // carry whatever momentum the arm has then.
    let resting = generalized && free;
    let (base0, base_v0) = base_start(init, free, resting)?;
    let reference = match release {
        Some((at_step, orbit)) if generalized => release_joint_reference(
            (plant, orbit),
            path,
            ik.elbow,
            (grid.dt, grid.steps, at_step),
        )?,
        _ => joint_reference(plant, path, ik.mode, ik.elbow, base0, grid.dt, grid.steps)?,
    };
    let (reference, x0, initial) = assemble(init, plant, reference, (base0, base_v0), resting)?;
    Ok((reference, x0, initial, ik.clone()))
}

/// [`build_start`] by damped least squares for a planar arm of any number of links: the
/// references in the base frame (the arm's kinematics bolted down at joint 1), the desired end
/// effector placed in the world where the base starts, as the closed form does.
fn dls_start(
    (ik, init): (&IkSpec, &InitialSpec),
    plant: &Model,
    release: Option<(usize, &Model)>,
    path: &Trajectory,
    grid: &Grid,
) -> Result<(JointReference, Vec<f64>, InitialSpec, IkSpec), SimError> {
    let free = plant.mount().is_free();
    if ik.mode == IkMode::GeneralizedJacobian || release.is_some() {
        return Err(bad(
            "ik.solver",
            "\"dls\" on the planar arm gives references in the base frame only (ik.mode = \
             \"base-frame\", no [release]); the 2-link arm's \"closed-form\" has the \
             generalized Jacobian",
        ));
    }
    let (settings, resolved) = ik_settings(ik, plant.n_joints(), free)?;
    let (base0, base_v0) = base_start(init, free, false)?;
    let fixed = plant.remount(spacearm_planar::Mount::Fixed { g: 0.0 })?;
    // The path in the task frame (joint 1 at the origin, the base's starting attitude), which
    // is the bolted-down arm's world, then the desired end effector where the base starts.
    let in_plane = |origin: Vector3<f64>, angle: f64| Path3::InPlane {
        path: path.clone(),
        origin,
        u: Vector3::new(angle.cos(), angle.sin(), 0.0),
        w: Vector3::new(-angle.sin(), angle.cos(), 0.0),
    };
    let task = in_plane(Vector3::zeros(), 0.0);
    let mut reference = tree_reference(
        (&fixed, &fixed, 0),
        &task,
        false,
        &settings,
        (grid.dt, grid.steps),
    )?;
    let anchor = spacearm_sim::reference::joint1_position(plant, base0);
    let angle = if free { base0[2] } else { 0.0 };
    let world = in_plane(Vector3::new(anchor.x, anchor.y, 0.0), angle);
    for (x, t) in reference.x_world.iter_mut().zip(&reference.t) {
        *x = world.sample(*t).0;
    }
    (reference.anchor, reference.anchor_angle) = (anchor, angle);
    let (reference, x0, initial) = assemble(init, plant, reference, (base0, base_v0), false)?;
    Ok((reference, x0, initial, resolved))
}

/// The start x0 = [q; q̇] for `reference` (q(0) = q_d(0) unless given) and `[initial]` resolved.
fn assemble(
    init: &InitialSpec,
    plant: &Model,
    reference: JointReference,
    (base0, base_v0): ([f64; 3], [f64; 3]),
    resting: bool,
) -> Result<(JointReference, Vec<f64>, InitialSpec), SimError> {
    let free = plant.mount().is_free();
    let n = plant.n_joints();
    let (q0, qd0) = joint_start(init, &reference, n, resting)?;
    let mut x0 = Vec::with_capacity(2 * plant.nq());
    if free {
        x0.extend(base0);
    }
    x0.extend(&q0);
    if free {
        x0.extend(base_v0);
    }
    x0.extend(&qd0);
    let resolved = InitialSpec {
        q: Some(q0),
        qd: Some(qd0),
        base: free.then_some(base0),
        base_velocity: free.then_some(base_v0),
    };
    Ok((reference, x0, resolved))
}

/// [`build_start`] for a joint-space path: the reference straight from `path` (any number of
/// links), its end effector by forward kinematics with the base where it starts.
pub fn build_joint_start(
    (ik, init): (&IkSpec, &InitialSpec),
    plant: &Model,
    path: &JointPath,
    grid: &Grid,
) -> Result<(JointReference, Vec<f64>, InitialSpec), SimError> {
    if ik.mode == IkMode::GeneralizedJacobian {
        return Err(bad(
            "ik.mode",
            "generalized-jacobian resolves a task-space path; a joint-space trajectory has no IK",
        ));
    }
    let free = plant.mount().is_free();
    let (base0, base_v0) = base_start(init, free, false)?;
    let anchor = spacearm_sim::reference::joint1_position(plant, base0);
    let anchor_angle = if free { base0[2] } else { 0.0 };
    let mut d = plant.data();
    let mut q_full = if free { base0.to_vec() } else { Vec::new() };
    let nb = q_full.len();
    q_full.resize(plant.nq(), 0.0);
    let reference =
        joint_space_reference(path, (grid.dt, grid.steps), (anchor, anchor_angle), |q| {
            q_full[nb..].copy_from_slice(q);
            let p = plant.end_effector(&mut d, &q_full)?;
            Ok(nalgebra::Vector3::new(p.x, p.y, 0.0))
        })?;
    assemble(init, plant, reference, (base0, base_v0), false)
}

/// The free base's starting pose and velocity (zero on the ground, where none may be given).
fn base_start(
    init: &InitialSpec,
    free: bool,
    resting: bool,
) -> Result<([f64; 3], [f64; 3]), SimError> {
    if !free && (init.base.is_some() || init.base_velocity.is_some()) {
        return Err(bad(
            "initial.base",
            "only a free-floating base has a base pose; remove it or set plant.base = \"free\"",
        ));
    }
    let base0 = init.base.unwrap_or([0.0; 3]);
    let base_v0 = init.base_velocity.unwrap_or([0.0; 3]);
    for (i, v) in base0.iter().enumerate() {
        let (max, unit) = [(MAX_BASE_OFFSET, "m"); 2]
            .get(i)
            .copied()
            .unwrap_or((MAX_INITIAL_ANGLE, "rad"));
        bounded(&format!("initial.base[{i}]"), *v, max, unit)?;
    }
    for (i, v) in base_v0.iter().enumerate() {
        let unit = if i < 2 { "m/s" } else { "rad/s" };
        let key = format!("initial.base_velocity[{i}]");
        bounded(&key, *v, MAX_REFERENCE_RATE, unit)?;
    }
    if resting && base_v0 != [0.0; 3] {
        return Err(bad(
            "initial.base_velocity",
            "generalized-jacobian references assume the arm starts at rest (zero momentum); remove the base velocity",
        ));
    }
    Ok((base0, base_v0))
}

/// The joints' starting angles (the reference's first unless given) and rates (zero unless
/// given; none allowed when the references assume a start at rest), `[initial]`'s q and qd.
pub(super) fn joint_start(
    init: &InitialSpec,
    reference: &JointReference,
    n: usize,
    resting: bool,
) -> Result<(Vec<f64>, Vec<f64>), SimError> {
    let q_ref = reference.q[0].clone();
    let q0 = joint_values("initial.q", &init.q, q_ref, n, MAX_INITIAL_ANGLE, "rad")?;
    let zero = vec![0.0; n];
    let qd0 = joint_values("initial.qd", &init.qd, zero, n, MAX_REFERENCE_RATE, "rad/s")?;
    if resting && qd0.iter().any(|v| *v != 0.0) {
        return Err(bad(
            "initial.qd",
            "generalized-jacobian references assume the arm starts at rest; remove initial.qd",
        ));
    }
    Ok((q0, qd0))
}

/// One value per joint, each within ±`max`; `default` when not given.
pub(super) fn joint_values(
    key: &str,
    v: &Option<Vec<f64>>,
    default: Vec<f64>,
    n: usize,
    max: f64,
    unit: &str,
) -> Result<Vec<f64>, SimError> {
    match v {
        None => Ok(default),
        Some(v) if v.len() != n => Err(bad(
            key,
            format!("{} values, expected {n} (one per joint)", v.len()),
        )),
        Some(v) => {
            for (i, x) in v.iter().enumerate() {
                bounded(&format!("{key}[{i}]"), *x, max, unit)?;
            }
            Ok(v.clone())
        }
    }
}

/// The IK's settings for `n` joints, and `[ik]` resolved; `orbit` when the arm is or will
/// be in orbit (a free base, or a release).
pub(super) fn ik_settings(
    ik: &IkSpec,
    n: usize,
    orbit: bool,
) -> Result<(DlsSettings, IkSpec), SimError> {
    if ik.mode == IkMode::GeneralizedJacobian && !orbit {
        return Err(bad(
            "ik.mode",
            "generalized-jacobian needs plant.base = \"free\", or a [release] into orbit",
        ));
    }
    let damping = positive("ik.damping", ik.damping.unwrap_or(IK_DAMPING))?;
    let posture_gain = non_negative(
        "ik.posture_gain",
        ik.posture_gain.unwrap_or(IK_POSTURE_GAIN),
    )?;
    let posture = joint_values(
        "ik.posture",
        &ik.posture,
        vec![0.0; n],
        n,
        MAX_INITIAL_ANGLE,
        "rad",
    )?;
    let orientation = ik.orientation.unwrap_or_default();
    let resolved = IkSpec {
        solver: Some(IkSolver::Dls),
        damping: Some(damping),
        posture: Some(posture.clone()),
        posture_gain: Some(posture_gain),
        orientation: Some(orientation),
        ..ik.clone()
    };
    let s = DlsSettings {
        damping,
        posture,
        posture_gain,
        hold_orientation: orientation == IkOrientation::Held,
    };
    Ok((s, resolved))
}
