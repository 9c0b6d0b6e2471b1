//! `spacearm dynamics`: every dynamic quantity of one model at one state, as one JSON object.

use std::path::PathBuf;

use anyhow::bail;
use clap::{Args, ValueEnum};
use nalgebra::DMatrix;
use serde_json::{Map, Value, json};
use spacearm_model::{Arm, Data, MAX_GRAVITY, Model, ModelError, Mount};
use spacearm_sim::scenario::arm_model;

use crate::checked_json::{Field, add_checked};
use crate::load::{finite_f64, locate, parse_toml, read_text};

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BaseKind {
    /// Joint 1 at the world origin, under gravity.
    Fixed,
    /// Free-floating base in orbit: coordinates x0 y0 θ0 ahead of the joints.
    Free,
}

#[derive(Args, Debug)]
pub struct DynamicsArgs {
    /// Fixed base on the ground, or free-floating base in orbit.
    #[arg(long, value_enum)]
    base: BaseKind,
    /// Gravity in m/s²: planar arms along −y, fixed base only (default 9.8); URDF trees along −z
    /// (default 9.81 fixed, 0 free: a free-flyer under gravity falls freely, as in Pinocchio).
    #[arg(long, value_parser = finite_f64, allow_negative_numbers = true)]
    g: Option<f64>,
    /// Generalized coordinates: q1..qn, or on a free base x0 y0 θ0 q1..qn (planar) or
    /// x y z qx qy qz qw q1..qn (URDF: a unit quaternion, scalar last) (rad, m).
    #[arg(long, required = true, num_args = 1.., value_parser = finite_f64, allow_negative_numbers = true)]
    q: Vec<f64>,
    /// Generalized velocities: the layout of --q, except a URDF free base's v ω (6 values, in
    /// the base frame) in place of its position and quaternion.
    #[arg(long, required = true, num_args = 1.., value_parser = finite_f64, allow_negative_numbers = true)]
    qd: Vec<f64>,
    /// Joint torques, one per joint, N·m (default zero).
    #[arg(long, num_args = 1.., value_parser = finite_f64, allow_negative_numbers = true)]
    tau: Option<Vec<f64>>,
    /// Model file: a planar arm (TOML: optional [base], one [[links]] table per link), or a
    /// URDF tree (`.urdf`: z up, gravity along −z; a free base's q is x y z qx qy qz qw then
    /// the joints, its velocity v ω in the base frame then the joint rates). Table 4 when absent.
    #[arg(long)]
    model: Option<PathBuf>,
    /// The URDF link whose placement and Jacobian are printed (default: the last link of the
    /// longest chain). URDF models only.
    #[arg(long)]
    frame: Option<String>,
}

fn rows(m: &DMatrix<f64>) -> Value {
    Value::from(
        (0..m.nrows())
            .map(|r| m.row(r).iter().copied().collect::<Vec<f64>>())
            .collect::<Vec<_>>(),
    )
}

fn layout(model: &Model) -> String {
    let joints: Vec<String> = (1..=model.n_joints()).map(|j| format!("q{j}")).collect();
    let joints = joints.join(" ");
    if model.mount().is_free() {
        format!("x0 y0 theta0 {joints}")
    } else {
        joints
    }
}

/// The mount the arguments ask for, with gravity in [0, MAX_GRAVITY] on the ground.
fn mount(args: &DynamicsArgs) -> anyhow::Result<Mount> {
    match (args.base, args.g) {
        (BaseKind::Fixed, g) => {
            let g = g.unwrap_or(9.8);
            if !(0.0..=MAX_GRAVITY).contains(&g) {
                bail!("--g {g:?}: expected 0 <= g <= {MAX_GRAVITY} m/s² (gravity points along -y)");
            }
            Ok(Mount::Fixed { g })
        }
        (BaseKind::Free, Some(g)) => bail!(
            "--g {g:?}: a free-floating base has no gravity; --g applies to --base fixed only"
        ),
        (BaseKind::Free, None) => Ok(Mount::FreeFloating),
    }
}

/// `--flag v1 v2 …` as given (numbers short), to name an input in an error.
fn flag(name: &str, values: &[f64]) -> String {
    let values: Vec<String> = values.iter().map(|v| format!("{v:?}")).collect();
    format!("{name} {}", values.join(" "))
}

/// What depends on the model and the coordinates only.
fn kinematics(model: &Model, d: &mut Data, q: &[f64]) -> Result<Vec<Field>, ModelError> {
    let ee = model.end_effector(d, q)?;
    let mut fields = vec![
        (
            "mass_matrix",
            "the mass matrix",
            rows(model.mass_matrix(d, q)?),
        ),
        ("end_effector", "the end effector", json!([ee.x, ee.y])),
        ("jacobian", "the Jacobian", rows(model.jacobian(d, q)?)),
    ];
    if model.mount().is_free() {
        let gj = model.generalized_jacobian(d, q)?;
        fields.push(("generalized_jacobian", "the generalized Jacobian", rows(gj)));
    }
    Ok(fields)
}

/// What gravity adds.
fn weight(model: &Model, d: &mut Data, q: &[f64]) -> Result<Vec<Field>, ModelError> {
    let gravity = model.gravity_vector(d, q)?;
    Ok(vec![
        ("gravity", "the gravity forces", json!(gravity.as_slice())),
        (
            "potential_energy",
            "the potential energy",
            json!(model.potential_energy(d, q)?),
        ),
    ])
}

/// What the rates add.
fn motion(model: &Model, d: &mut Data, q: &[f64], qd: &[f64]) -> Result<Vec<Field>, ModelError> {
    let bias = json!(model.bias(d, q, qd)?.as_slice());
    let mut fields = vec![
        ("bias", "the bias forces", bias),
        (
            "coriolis_matrix",
            "the Coriolis matrix",
            rows(model.coriolis_matrix(d, q, qd)?),
        ),
        (
            "kinetic_energy",
            "the kinetic energy",
            json!(model.kinetic_energy(d, q, qd)?),
        ),
    ];
    if model.mount().is_free() {
        let p = model.linear_momentum(d, q, qd)?;
        let l = model.angular_momentum(d, q, qd)?;
        fields.push(("linear_momentum", "the linear momentum", json!([p.x, p.y])));
        fields.push(("angular_momentum", "the angular momentum", json!(l)));
    }
    Ok(fields)
}

/// Every quantity at (q, q̇, τ), checked group by group in the order the inputs enter them
/// (model and angles, gravity, rates, torques), so that an overflow names its cause.
fn quantities(
    model: &Model,
    args: &DynamicsArgs,
    tau: &[f64],
) -> anyhow::Result<Map<String, Value>> {
    let mut d = model.data();
    let (q, qd) = (&args.q[..], &args.qd[..]);
    // With Table 4 only the arguments can overflow; a model file can hold any finite numbers.
    let (shape, weight_input) = match &args.model {
        Some(path) => {
            let file = format!("--model {}", path.display());
            (file.clone(), file)
        }
        None => (flag("--q", q), format!("--g {:?}", model.gravity())),
    };
    let rates = flag("--qd", qd);
    let torques = args
        .tau
        .as_ref()
        .map_or(rates.clone(), |t| flag("--tau", t));
    let mut out = Map::new();
    let base = if model.mount().is_free() {
        "free"
    } else {
        "fixed"
    };
    out.insert("base".into(), json!(base));
    out.insert("g".into(), json!(model.gravity()));
    let coordinates: Vec<String> = layout(model).split(' ').map(String::from).collect();
    out.insert("coordinates".into(), json!(coordinates));
    let sizes = "masses and lengths whose products are representable";
    add_checked(&mut out, &shape, sizes, kinematics(model, &mut d, q))?;
    let w = weight(model, &mut d, q);
    add_checked(&mut out, &weight_input, "a smaller weight", w)?;
    let squares = "rates whose squares are representable";
    add_checked(&mut out, &rates, squares, motion(model, &mut d, q, qd))?;
    let qdd = model.forward_dynamics(&mut d, q, qd, tau).map(|a| {
        let qdd = json!(a.to_vec());
        vec![("qdd", "the accelerations", qdd)]
    });
    add_checked(&mut out, &torques, "smaller torques", qdd)?;
    Ok(out)
}

pub fn run(args: DynamicsArgs) -> anyhow::Result<()> {
    if let Some(path) = args.model.as_deref().filter(|p| {
        p.extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
    }) {
        return crate::dynamics_urdf::run(crate::dynamics_urdf::UrdfRequest {
            path,
            free: args.base == BaseKind::Free,
            g: args.g,
            frame: args.frame.as_deref(),
            q: &args.q,
            qd: &args.qd,
            tau: args.tau.as_deref(),
        });
    }
    if args.frame.is_some() {
        bail!("--frame: applies to a URDF model (--model FILE.urdf) only");
    }
    let mount = mount(&args)?;
    let model = match &args.model {
        None => Model::paper_table4(mount),
        Some(path) => {
            let text = read_text(path)?;
            let arm: Arm = parse_toml(path, &text)?;
            arm_model(&arm, mount, "").map_err(|e| locate(path, &text, e.into()))?
        }
    };
    let (nq, n) = (model.nq(), model.n_joints());
    let check = |name: &str, v: &[f64], expected: usize, what: String| -> anyhow::Result<()> {
        if v.len() != expected {
            bail!(
                "{name}: expected {expected} values ({what}), got {}",
                v.len()
            );
        }
        Ok(())
    };
    check("--q", &args.q, nq, layout(&model))?;
    check("--qd", &args.qd, nq, layout(&model))?;
    let tau = args.tau.clone().unwrap_or_else(|| vec![0.0; n]);
    check("--tau", &tau, n, "one torque per joint".into())?;
    let out = quantities(&model, &args, &tau)?;
    crate::print_line(&serde_json::to_string(&Value::Object(out))?)
}
