//! Building a scenario whose plant is a URDF file (`plant.model`): the tree on the ground or on
//! a free-flying base, its 3D path and damped least-squares IK, the start, the release.

use std::sync::Arc;

use nalgebra::{Matrix3, Vector2, Vector3};
use spacearm_spatial::{Base, Inertial, RobotDescription, Transform};

use super::initial::{IkSpec, InitialSpec, ik_settings, joint_start};
use super::path::{TrajectorySpec, circle, coordinates, samples};
use super::plant::{BaseKind, Perturbation, PlantSpec};
use super::{Case, Resources, Scenario, keyed};
use spacearm_sim::error::SimError;
use spacearm_sim::ik::{Path3, plane_axes, release_reference, tree_reference};
use spacearm_sim::plant::{Robot, TreePlant};
use spacearm_sim::reference::{IkMode, JointReference};
use spacearm_sim::values::{bad, gravity, non_negative, positive};

type V3 = Vector3<f64>;

/// Default gravity of a URDF arm on the ground, m/s² (the planar scenarios' default).
const G_DEFAULT: f64 = 9.8;

/// A URDF error as the key that named the file.
fn urdf_error(e: SimError) -> SimError {
    match e {
        SimError::Spatial(e) => bad("plant.model", e.to_string()),
        other => other,
    }
}

/// A built `[plant]` naming a URDF: the nominal tree (what the controller is designed for), the
/// simulated one, actuator limits and the section resolved.
struct Trees {
    nominal: TreePlant,
    simulated: TreePlant,
    torque_limit: Option<Vec<f64>>,
    resolved: PlantSpec,
}

/// The trees of `[plant]`.
fn plant(spec: &PlantSpec, res: &Resources) -> Result<Trees, SimError> {
    let file = spec.model.as_deref().unwrap_or_default();
    if spec.preset.is_some() || spec.arm.is_some() {
        let key = if spec.arm.is_some() {
            "plant.arm"
        } else {
            "plant.preset"
        };
        return Err(bad(key, "given together with plant.model; use one"));
    }
    let (text, name) = res
        .urdf
        .as_ref()
        .ok_or_else(|| bad("plant.model", format!("\"{file}\" was not loaded")))?;
    let description =
        spacearm_spatial::parse_urdf(text, name).map_err(|e| bad("plant.model", e.to_string()))?;
    let mut resolved = spec.clone();
    let base = match (spec.base, spec.g) {
        (BaseKind::Fixed, g) => {
            let g = gravity("plant.g", g.unwrap_or(G_DEFAULT))?;
            resolved.g = Some(g);
            Base::Fixed { g }
        }
        (BaseKind::Free, Some(g)) => {
            return Err(bad(
                "plant.g",
                format!("got {g:?}, but a free-floating base has no gravity; remove plant.g"),
            ));
        }
        (BaseKind::Free, None) => Base::ORBIT,
    };
    let frame = spec.frame.as_deref();
    let nominal = TreePlant::new(description, base, frame).map_err(|e| match e {
        SimError::Spatial(spacearm_spatial::SpatialError::UnknownFrame { .. }) => bad(
            "plant.frame",
            format!("{e}: no link of that name in {file}"),
        ),
        other => urdf_error(other),
    })?;
    resolved.frame = Some(nominal.model.frames()[nominal.frame].name.clone());
    let n = nominal.model.n_actuated();
    let torque_limit = super::plant::torque_limits(spec.torque_limit.as_ref(), n)?;
    let simulated = match &spec.perturbation {
        None => nominal.clone(),
        Some(p) => {
            let link = resolved.frame.as_deref().unwrap_or_default();
            let d = perturb(&nominal.description, p, link)?;
            TreePlant::new(d, base, frame).map_err(|e| {
                bad(
                    "plant.perturbation",
                    format!("the perturbed arm is not a valid tree: {e}"),
                )
            })?
        }
    };
    Ok(Trees {
        nominal,
        simulated,
        torque_limit,
        resolved,
    })
}

/// The description as perturbed: every link's mass and inertia scaled, then a point payload at
/// the origin of link `tip` (the end-effector frame) merged into that link's inertial.
fn perturb(
    d: &RobotDescription,
    p: &Perturbation,
    tip: &str,
) -> Result<RobotDescription, SimError> {
    let key = |k: &str| format!("plant.perturbation.{k}");
    positive(&key("mass_scale"), p.mass_scale)?;
    let inertia = p.inertia_scale.resolve(
        &key("inertia_scale"),
        d.links.len(),
        "<link> of the URDF file, in its order",
    )?;
    non_negative(&key("payload_mass"), p.payload_mass)?;
    let mut d = d.clone();
    for (link, k) in d.links.iter_mut().zip(inertia) {
        if let Some(i) = link.inertial.as_mut() {
            i.mass *= p.mass_scale;
            i.inertia.iter_mut().for_each(|x| *x *= k);
        }
    }
    if p.payload_mass > 0.0
        && let Some(link) = d.links.iter_mut().find(|l| l.name == tip)
    {
        link.inertial = Some(with_payload(link.inertial, p.payload_mass));
    }
    Ok(d)
}

/// An inertial with a point mass `mp` added at the link origin: mass and centre of mass
/// combined, the tensor about the new centre (parallel axes), in link axes.
fn with_payload(inertial: Option<Inertial>, mp: f64) -> Inertial {
    let (m, c, ic) = match inertial {
        Some(i) => {
            let r = i.origin.rotation;
            (i.mass, i.origin.translation, r * i.tensor() * r.transpose())
        }
        None => (0.0, V3::zeros(), Matrix3::zeros()),
    };
    let total = m + mp;
    let com = c * (m / total);
    let shift =
        |mass: f64, r: V3| (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * mass;
    let t = ic + shift(m, c - com) + shift(mp, -com);
    Inertial {
        origin: Transform::new(Matrix3::identity(), com),
        mass: total,
        inertia: [
            t[(0, 0)],
            t[(0, 1)],
            t[(0, 2)],
            t[(1, 1)],
            t[(1, 2)],
            t[(2, 2)],
        ],
        line: inertial.map_or(0, |i| i.line),
    }
}

/// The plane of a path: centre (default `start`) and unit normal with in-plane axes.
fn plane(
    center: &Option<Vec<f64>>,
    normal: &Option<[f64; 3]>,
    default_center: V3,
) -> Result<(V3, [f64; 3], V3, V3), SimError> {
    let n = normal.unwrap_or([0.0, 0.0, 1.0]);
    let normal_v = V3::from(coordinates::<3>("trajectory.normal", &n)?);
    let (_, u, w) = plane_axes(&normal_v).ok_or_else(|| {
        bad(
            "trajectory.normal",
            "a zero vector, expected the plane's normal",
        )
    })?;
    let c = match center {
        Some(c) => V3::from(coordinates::<3>("trajectory.center", c)?),
        None => default_center,
    };
    Ok((c, n, u, w))
}

/// The 3D path, and `[trajectory]` with its defaults written out; `start` is the end effector
/// in `ik.posture`.
fn path(
    spec: &TrajectorySpec,
    res: &Resources,
    start: V3,
) -> Result<(Path3, TrajectorySpec), SimError> {
    let mut resolved = spec.clone();
    let path = match spec {
        TrajectorySpec::Circle {
            center,
            radius,
            period,
            phase,
            normal,
        } => {
            let path = circle(Vector2::zeros(), *radius, *period, *phase)?;
            let (_, _, u0, w0) = plane(&None, normal, start)?;
            // Absent, the centre puts the circle's start (phase φ0) at the posture's end effector.
            let offset = (u0 * phase.cos() + w0 * phase.sin()) * *radius;
            let (origin, n, u, w) = plane(center, normal, start - offset)?;
            if let TrajectorySpec::Circle { center, normal, .. } = &mut resolved {
                *center = Some(origin.as_slice().to_vec());
                *normal = Some(n);
            }
            Path3::InPlane { path, origin, u, w }
        }
        TrajectorySpec::PointToPoint {
            from,
            to,
            start: t0,
            duration,
        } => {
            let from = match from {
                Some(f) => V3::from(coordinates::<3>("trajectory.from", f)?),
                None => start,
            };
            if let TrajectorySpec::PointToPoint { from: f, .. } = &mut resolved {
                *f = Some(from.as_slice().to_vec());
            }
            Path3::PointToPoint {
                from,
                to: V3::from(coordinates::<3>("trajectory.to", to)?),
                start: spacearm_sim::values::finite("trajectory.start", *t0)?,
                duration: positive("trajectory.duration", *duration)?,
            }
        }
        TrajectorySpec::Csv {
            file,
            center,
            normal,
        } => {
            let (origin, n, u, w) = plane(center, normal, start)?;
            if let TrajectorySpec::Csv { center, normal, .. } = &mut resolved {
                *center = Some(origin.as_slice().to_vec());
                *normal = Some(n);
            }
            let path = spacearm_sim::trajectory::Trajectory::Samples(samples(res, file)?);
            Path3::InPlane { path, origin, u, w }
        }
        TrajectorySpec::JointQuintic { .. } | TrajectorySpec::JointCsv { .. } => {
            return Err(bad(
                "trajectory.kind",
                "a joint-space path has no task-space path",
            ));
        }
    };
    Ok((path, resolved))
}

/// The starting state [q; v] (base at the origin, unrotated, at rest) and `[initial]` resolved.
fn start(
    init: &InitialSpec,
    reference: &JointReference,
    tree: &TreePlant,
    resting: bool,
) -> Result<(Vec<f64>, InitialSpec), SimError> {
    if init.base.is_some() || init.base_velocity.is_some() {
        let key = if init.base.is_some() {
            "initial.base"
        } else {
            "initial.base_velocity"
        };
        return Err(bad(
            key,
            "a URDF arm's base starts at the origin, unrotated and at rest; remove it",
        ));
    }
    let n = tree.model.n_actuated();
    let (q0, qd0) = joint_start(init, reference, n, resting)?;
    let mut x0 = tree.model.neutral();
    let jq = tree.sizes().joint_q;
    x0[jq..].copy_from_slice(&q0);
    x0.extend(std::iter::repeat_n(0.0, tree.model.base_dofs()));
    x0.extend(&qd0);
    let resolved = InitialSpec {
        q: Some(q0),
        qd: Some(qd0),
        base: None,
        base_velocity: None,
    };
    Ok((x0, resolved))
}

/// The reference of a joint-space path; the end effector by forward kinematics of the tree
/// bolted at its root link. `[ik]` has nothing to resolve: none of its keys apply.
fn joint_reference(
    path: &spacearm_sim::joint_trajectory::JointPath,
    ik: &IkSpec,
    fixed: &TreePlant,
    grid: &super::simulation::Grid,
) -> Result<JointReference, SimError> {
    if *ik != IkSpec::default() {
        return Err(bad(
            "ik",
            "applies to task-space paths; a joint-space trajectory has no IK, remove [ik]",
        ));
    }
    let mut d = fixed.model.data();
    spacearm_sim::joint_trajectory::joint_space_reference(
        path,
        (grid.dt, grid.steps),
        (Vector2::zeros(), 0.0),
        |q| {
            Ok(fixed
                .model
                .frame_placement(&mut d, q, fixed.frame)?
                .translation)
        },
    )
}

/// The reference of a task-space path by damped least squares, with `[trajectory]` and `[ik]`
/// resolved, and whether it follows the generalized Jacobian.
fn task_reference(
    s: &Scenario,
    res: &Resources,
    (nominal, fixed): (&TreePlant, &TreePlant),
    release: Option<usize>,
    grid: &super::simulation::Grid,
) -> Result<(JointReference, TrajectorySpec, IkSpec, bool), SimError> {
    let free = nominal.model.base().is_free();
    let n = nominal.model.n_actuated();
    let (settings, ik) = ik_settings(&s.ik, n, free || release.is_some())?;
    if settings.hold_orientation && release.is_some() {
        return Err(bad(
            "ik.orientation",
            "held is not available with a [release] yet (the released arm's momentum turns the \
             base, whose share of the tool's rotation the IK does not take out); use free",
        ));
    }
    // The IK reads kinematics only: the same tree bolted at its root link, no gravity.
    let mut d = fixed.model.data();
    let at_posture = fixed
        .model
        .frame_placement(&mut d, &settings.posture, fixed.frame)?;
    let (path3, trajectory) = path(&s.trajectory, res, at_posture.translation)?;
    let generalized = s.ik.mode == IkMode::GeneralizedJacobian;
    let reference = match release {
        // On the ground, then through J* of the arm in orbit (the controller's model of it).
        Some(at_step) if generalized => {
            let orbit = nominal.rebased(Base::ORBIT)?;
            let models: (&dyn Robot, &dyn Robot, usize) = (&orbit, fixed, nominal.frame);
            release_reference(models, &path3, &settings, (grid.dt, grid.steps, at_step))
        }
        _ => {
            let models: (&dyn Robot, &dyn Robot, usize) = (nominal, fixed, nominal.frame);
            tree_reference(
                models,
                &path3,
                generalized,
                &settings,
                (grid.dt, grid.steps),
            )
        }
    }
    .map_err(keyed)?;
    Ok((reference, trajectory, ik, generalized))
}

/// [`Scenario::build`] for `plant.model`.
pub(super) fn build(s: &Scenario, fallback: &str, res: &Resources) -> Result<Case, SimError> {
    let Trees {
        nominal,
        simulated,
        torque_limit,
        resolved: plant_spec,
    } = plant(&s.plant, res)?;
    let grid = s.simulation.grid()?;
    let free = nominal.model.base().is_free();
    let release = match s.release {
        None => None,
        Some(_) if free => {
            return Err(bad(
                "release",
                "the arm must start on the ground: set plant.base = \"fixed\"",
            ));
        }
        Some(r) => Some((r.sample(&grid)?, simulated.rebased(Base::ORBIT)?)),
    };
    let noise = s.sensor.unwrap_or_default().build()?;
    let n = nominal.model.n_actuated();
    let fixed = nominal.rebased(Base::Fixed { g: 0.0 })?;
    let (reference, trajectory, ik, generalized) = match s.trajectory.joint_path(res, n)? {
        Some(joint_path) => {
            let reference = joint_reference(&joint_path, &s.ik, &fixed, &grid)?;
            (reference, s.trajectory.clone(), s.ik.clone(), false)
        }
        None => task_reference(
            s,
            res,
            (&nominal, &fixed),
            release.as_ref().map(|(k, _)| *k),
            &grid,
        )?,
    };
    let (x0, initial) = start(&s.initial, &reference, &nominal, generalized && free)?;
    let parts = super::Parts {
        nominal: Arc::new(nominal),
        simulated: Arc::new(simulated),
        reference,
        x0,
        release: release.map(|(k, orbit)| (k, Arc::new(orbit) as Arc<dyn Robot>)),
        torque_limit,
        noise,
        grid: (grid.dt, grid.integrator),
        sections: (plant_spec, trajectory, ik, initial),
    };
    s.assemble(parts, fallback, res)
}
