//! `spacearm dynamics --model FILE.urdf`: the spatial engine's quantities of a URDF tree at one
//! state, as one JSON object (the planar presets' keys where they mean the same).

use anyhow::{Context, anyhow, bail};
use nalgebra::DMatrix;
use serde_json::{Map, Value, json};
use spacearm_spatial::{Base, Data, Model, SpatialError};

use crate::load::read_text;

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
    if v.len() != names.len() {
        bail!(
            "{name}: expected {} values ({}), got {}",
            names.len(),
            names.join(" "),
            v.len()
        );
    }
    Ok(())
}

/// The quantities, every result checked finite.
fn quantities(
    model: &Model,
    frame: usize,
    r: &UrdfRequest,
    tau: &[f64],
) -> Result<Map<String, Value>, SpatialError> {
    let mut d: Data = model.data();
    let (q, v) = (r.q, r.qd);
    let mut out = Map::new();
    out.insert("base".into(), json!(if r.free { "free" } else { "fixed" }));
    out.insert("g".into(), json!(model.gravity()));
    let (qn, vn) = layout(model);
    out.insert("coordinates".into(), json!(qn));
    out.insert("velocities".into(), json!(vn));
    out.insert("frame".into(), json!(model.frames()[frame].name));
    out.insert("mass_matrix".into(), rows(model.crba(&mut d, q)?));
    out.insert(
        "bias".into(),
        json!(model.nonlinear_effects(&mut d, q, v)?.as_slice()),
    );
    out.insert(
        "gravity".into(),
        json!(model.gravity_vector(&mut d, q)?.as_slice()),
    );
    out.insert(
        "qdd".into(),
        json!(model.aba(&mut d, q, v, tau)?.as_slice()),
    );
    out.insert(
        "kinetic_energy".into(),
        json!(model.kinetic_energy(&mut d, q, v)?),
    );
    out.insert(
        "potential_energy".into(),
        json!(model.potential_energy(&mut d, q)?),
    );
    out.insert(
        "com".into(),
        json!(model.center_of_mass(&mut d, q)?.as_slice()),
    );
    let x = model.frame_placement(&mut d, q, frame)?;
    let rotation: Vec<Vec<f64>> = (0..3)
        .map(|i| (0..3).map(|k| x.rotation[(i, k)]).collect())
        .collect();
    out.insert(
        "end_effector".into(),
        json!({"position": x.translation.as_slice(), "rotation": rotation}),
    );
    out.insert(
        "jacobian".into(),
        rows(model.frame_jacobian(&mut d, q, frame)?),
    );
    if r.free {
        let h = model.momentum(&mut d, q, v)?;
        out.insert("linear_momentum".into(), json!(h.linear.as_slice()));
        out.insert("angular_momentum".into(), json!(h.angular.as_slice()));
        out.insert(
            "generalized_jacobian".into(),
            rows(model.generalized_jacobian(&mut d, q, frame)?),
        );
    }
    Ok(out)
}

/// Whether a JSON value holds a number that was not finite (serde_json writes those as null).
fn first_null(m: &Map<String, Value>) -> Option<&str> {
    fn has_null(v: &Value) -> bool {
        match v {
            Value::Null => true,
            Value::Array(a) => a.iter().any(has_null),
            Value::Object(o) => o.values().any(has_null),
            _ => false,
        }
    }
    // In the order of what each depends on (q, then g, then q̇, then τ), so that the first
    // result to overflow names the input that did it.
    const ORDER: [&str; 12] = [
        "mass_matrix",
        "end_effector",
        "jacobian",
        "generalized_jacobian",
        "com",
        "potential_energy",
        "gravity",
        "bias",
        "kinetic_energy",
        "linear_momentum",
        "angular_momentum",
        "qdd",
    ];
    ORDER
        .iter()
        .copied()
        .find(|k| m.get(*k).is_some_and(has_null))
        .or_else(|| m.iter().find(|(_, v)| has_null(v)).map(|(k, _)| k.as_str()))
}

/// The input that overflowed `key` (the last one it depends on, the earlier ones having given
/// finite results) and what would be expected of it.
fn culprit(key: &str, r: &UrdfRequest) -> (&'static str, &'static str) {
    match key {
        "gravity" | "potential_energy" if r.g.is_some() => ("--g", "a smaller gravity"),
        "bias" | "kinetic_energy" | "linear_momentum" | "angular_momentum" => {
            ("--qd", "smaller rates")
        }
        "qdd" => ("--tau", "smaller torques"),
        _ => ("--q", "smaller coordinates"),
    }
}

/// Print the quantities of the URDF tree `r.path` at `r.q`, `r.qd`, `r.tau`.
pub fn run(r: UrdfRequest) -> anyhow::Result<()> {
    if let Some(g) =
        r.g.filter(|g| !(0.0..=spacearm_model::MAX_GRAVITY).contains(g))
    {
        bail!(
            "--g {g:?}: expected 0 <= g <= {} m/s² (gravity points along -z)",
            spacearm_model::MAX_GRAVITY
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
    let text = read_text(r.path)?;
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
    if tau.len() != n {
        bail!(
            "--tau: expected {n} values (one per joint), got {}",
            tau.len()
        );
    }
    let out = quantities(&model, frame, &r, &tau).map_err(|e| anyhow!("{e}"))?;
    if let Some(key) = first_null(&out) {
        bail!(
            "{}: overflow in {key} (not finite); expected {}",
            culprit(key, &r).0,
            culprit(key, &r).1
        );
    }
    println!(
        "{}",
        serde_json::to_string(&Value::Object(out)).context("writing JSON")?
    );
    Ok(())
}
