//! `spacearm dynamics --model FILE.urdf`: the spatial engine's quantities of a URDF tree at one
//! state, as one JSON object (the planar presets' keys where they mean the same).

use anyhow::{Context, anyhow, bail};
use nalgebra::DMatrix;
use serde_json::{Map, Value, json};
use spacearm_spatial::{Base, Data, Model, SpatialError, printable};

use crate::checked_json::{Field, add_checked};
use crate::load::{ReadLimit, read_text};

/// What the command was given, for a URDF model.
pub struct UrdfRequest<'a> {
    pub path: &'a std::path::Path,
    pub free: bool,
    pub g: Option<f64>,
    pub frame: Option<&'a str>,
    pub q: &'a [f64],
    pub qd: &'a [f64],
    pub tau: Option<&'a [f64]>,
}

fn rows(m: &DMatrix<f64>) -> Value {
    Value::from(
        (0..m.nrows())
            .map(|r| m.row(r).iter().copied().collect::<Vec<f64>>())
            .collect::<Vec<_>>(),
    )
}

/// Names of the coordinates of q and of v.
fn layout(model: &Model) -> (Vec<String>, Vec<String>) {
    let joints: Vec<String> = model
        .joints()
        .iter()
        .filter(|j| j.parent.is_some() || !model.base().is_free())
        .map(|j| j.name.clone())
        .collect();
    let mut q: Vec<String> = Vec::new();
    let mut v: Vec<String> = Vec::new();
    if model.base().is_free() {
        q.extend(["x", "y", "z", "qx", "qy", "qz", "qw"].map(String::from));
        v.extend(["vx", "vy", "vz", "wx", "wy", "wz"].map(String::from));
    }
    q.extend(joints.iter().cloned());
    v.extend(joints);
    (q, v)
}

fn check_len(name: &str, v: &[f64], names: &[String]) -> anyhow::Result<()> {
    if names.is_empty() && !v.is_empty() {
        bail!(
            "{name}: expected no values (the model has no moving joint: give {name} alone), got {}",
            v.len()
        );
    }
    if v.len() != names.len() {
        let names: Vec<String> = names.iter().map(|n| printable(n)).collect();
        bail!(
            "{name}: expected {} values ({}), got {}",
            names.len(),
            names.join(" "),
            v.len()
        );
    }
    Ok(())
}

/// What depends on the tree and the coordinates only.
fn kinematics(
    model: &Model,
    d: &mut Data,
    (q, frame, free): (&[f64], usize, bool),
) -> Result<Vec<Field>, SpatialError> {
    let x = model.frame_placement(d, q, frame)?;
    let rotation: Vec<Vec<f64>> = (0..3)
        .map(|i| (0..3).map(|k| x.rotation[(i, k)]).collect())
        .collect();
    let ee = json!({"position": x.translation.as_slice(), "rotation": rotation});
    let mut fields = vec![
        ("mass_matrix", "mass_matrix", rows(model.mass_matrix(d, q)?)),
        ("com", "com", json!(model.center_of_mass(d, q)?.as_slice())),
        ("end_effector", "end_effector", ee),
        (
            "jacobian",
            "jacobian",
            rows(model.frame_jacobian(d, q, frame)?),
        ),
    ];
    if free {
        let gj = rows(model.generalized_jacobian(d, q, frame)?);
        fields.push(("generalized_jacobian", "generalized_jacobian", gj));
    }
    Ok(fields)
}

/// What gravity adds.
fn weight(model: &Model, d: &mut Data, q: &[f64]) -> Result<Vec<Field>, SpatialError> {
    Ok(vec![
        (
            "gravity",
            "gravity",
            json!(model.gravity_vector(d, q)?.as_slice()),
        ),
        (
            "potential_energy",
            "potential_energy",
            json!(model.potential_energy(d, q)?),
        ),
    ])
}

/// What the rates add.
fn motion(
    model: &Model,
    d: &mut Data,
    (q, v, free): (&[f64], &[f64], bool),
) -> Result<Vec<Field>, SpatialError> {
    let mut fields = vec![
        ("bias", "bias", json!(model.bias(d, q, v)?.as_slice())),
        (
            "kinetic_energy",
            "kinetic_energy",
            json!(model.kinetic_energy(d, q, v)?),
        ),
    ];
    if free {
        let h = model.momentum(d, q, v)?;
        fields.push((
            "linear_momentum",
            "linear_momentum",
            json!(h.linear.as_slice()),
        ));
        fields.push((
            "angular_momentum",
            "angular_momentum",
            json!(h.angular.as_slice()),
        ));
    }
    Ok(fields)
}

/// Every quantity, checked group by group in the order the inputs enter them (coordinates,
/// gravity, rates, torques), so that an overflow names its cause, as on the planar arm (each
/// result named by its JSON key).
fn quantities(
    model: &Model,
    frame: usize,
    r: &UrdfRequest,
    tau: &[f64],
) -> anyhow::Result<Map<String, Value>> {
    let mut d: Data = model.data();
    let (q, v) = (r.q, r.qd);
    let mut out = Map::new();
    out.insert("base".into(), json!(if r.free { "free" } else { "fixed" }));
    out.insert("g".into(), json!(model.gravity()));
    let (qn, vn) = layout(model);
    out.insert("coordinates".into(), json!(qn));
    out.insert("velocities".into(), json!(vn));
    out.insert("frame".into(), json!(model.frames()[frame].name));
    let coordinates = "smaller coordinates";
    let k = kinematics(model, &mut d, (q, frame, r.free));
    add_checked(&mut out, "--q", coordinates, k)?;
    let (weight_input, weight_expected) = match r.g {
        Some(_) => ("--g", "a smaller gravity"),
        None => ("--q", coordinates),
    };
    let w = weight(model, &mut d, q);
    add_checked(&mut out, weight_input, weight_expected, w)?;
    let m = motion(model, &mut d, (q, v, r.free));
    add_checked(&mut out, "--qd", "smaller rates", m)?;
    let qdd = match model.forward_dynamics(&mut d, q, v, tau) {
        Ok(a) => Ok(vec![("qdd", "qdd", json!(a.as_slice()))]),
        Err(e @ SpatialError::NotPositiveDefinite { .. }) => return Err(singular_at(&vn, &e)),
        Err(e) => Err(e),
    };
    add_checked(&mut out, "--tau", "smaller torques", qdd)?;
    Ok(out)
}

/// The error of an articulated inertia that is not positive definite: the configuration's
/// doing (the inertias the ABA divides by depend on q alone, never on the rates or torques).
fn singular_at(velocities: &[String], e: &SpatialError) -> anyhow::Error {
    let SpatialError::NotPositiveDefinite { what, pivot, value } = e else {
        return anyhow!("--q: {e}");
    };
    let whose = if what.contains("base") {
        "the free-flyer base".to_string()
    } else {
        let name = velocities.get(*pivot).map_or("", String::as_str);
        format!("joint \"{}\"", printable(name))
    };
    anyhow!(
        "--q: the mass matrix is singular at this configuration (the articulated inertia of \
         {whose} is {value:e}, not positive: joint axes in line across massless links, as at \
         a gimbal lock?), so no accelerations follow from the torques; expected a configuration \
         away from it"
    )
}

/// Print the quantities of the URDF tree `r.path` at `r.q`, `r.qd`, `r.tau`.
pub fn run(r: UrdfRequest) -> anyhow::Result<()> {
    if let Some(g) =
        r.g.filter(|g| !(0.0..=spacearm_planar::MAX_GRAVITY).contains(g))
    {
        bail!(
            "--g {g:?}: expected 0 <= g <= {} m/s² (gravity points along -z)",
            spacearm_planar::MAX_GRAVITY
        );
    }
    let base = match (r.free, r.g) {
        (false, g) => Base::Fixed {
            g: g.unwrap_or(9.81),
        },
        (true, g) => Base::FreeFlyer {
            g: g.unwrap_or(Base::ORBIT.gravity()),
        },
    };
    let text = read_text(r.path, ReadLimit::URDF)?;
    let name = r.path.display().to_string();
    let model = Model::from_urdf(&text, &name, base).map_err(|e| anyhow!("{e}"))?;
    let frame = match r.frame {
        Some(f) => model
            .frame_id(f)
            .map_err(|e| anyhow!("--frame: {e}; {name} has no link of that name"))?,
        None => model.end_effector(),
    };
    let (qn, vn) = layout(&model);
    check_len("--q", r.q, &qn)?;
    check_len("--qd", r.qd, &vn)?;
    if model.base().is_free() {
        let norm = r.q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
        if (norm - 1.0).abs() > 1e-9 {
            bail!(
                "--q: the base quaternion (qx qy qz qw = {:?}) has length {norm:?}, expected a unit \
                 quaternion to 1e-9 (it is not normalised for you)",
                &r.q[3..7]
            );
        }
    }
    let n = model.n_actuated();
    let tau = r.tau.map_or_else(|| vec![0.0; n], <[f64]>::to_vec);
    if n == 0 && !tau.is_empty() {
        bail!(
            "--tau: expected no values (the model has no moving joint), got {}",
            tau.len()
        );
    }
    if tau.len() != n {
        bail!(
            "--tau: expected {n} values (one per joint), got {}",
            tau.len()
        );
    }
    let out = quantities(&model, frame, &r, &tau)?;
    crate::print_line(&serde_json::to_string(&Value::Object(out)).context("writing JSON")?)
}
