//! `spacearm dynamics`: every dynamic quantity of one model at one state, as one JSON object.

use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use nalgebra::DMatrix;
use serde_json::{Value, json};
use spacearm_model::{Model, Mount};
use spacearm_sim::arm_spec::ArmSpec;

use crate::load::{finite_f64, parse_toml, read_text};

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
    /// Gravity in m/s² along −y (fixed base only; default 9.8).
    #[arg(long, value_parser = finite_f64, allow_negative_numbers = true)]
    g: Option<f64>,
    /// Generalized coordinates: q1..qn, or x0 y0 θ0 q1..qn on a free base (rad, m).
    #[arg(long, required = true, num_args = 1.., value_parser = finite_f64, allow_negative_numbers = true)]
    q: Vec<f64>,
    /// Generalized velocities, same layout as --q.
    #[arg(long, required = true, num_args = 1.., value_parser = finite_f64, allow_negative_numbers = true)]
    qd: Vec<f64>,
    /// Joint torques, one per joint, N·m (default zero).
    #[arg(long, num_args = 1.., value_parser = finite_f64, allow_negative_numbers = true)]
    tau: Option<Vec<f64>>,
    /// Model file (TOML: optional [base], one [[links]] table per link); Table 4 when absent.
    #[arg(long)]
    model: Option<PathBuf>,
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

pub fn run(args: DynamicsArgs) -> anyhow::Result<()> {
    let mount = match args.base {
        BaseKind::Fixed => {
            let g = args.g.unwrap_or(9.8);
            if g < 0.0 {
                bail!("--g {g}: expected a value >= 0 (gravity points along -y)");
            }
            Mount::Fixed { g }
        }
        BaseKind::Free => {
            if let Some(g) = args.g {
                bail!(
                    "--g {g}: a free-floating base has no gravity; --g applies to --base fixed only"
                );
            }
            Mount::FreeFloating
        }
    };
    let model = match &args.model {
        None => Model::paper_table4(mount),
        Some(path) => {
            let text = read_text(path)?;
            let spec: ArmSpec = parse_toml(path, &text)?;
            spec.to_model(mount, "")
                .with_context(|| path.display().to_string())?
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
    let tau = args.tau.unwrap_or_else(|| vec![0.0; n]);
    check("--tau", &tau, n, "one torque per joint".into())?;

    let mut d = model.data();
    let (q, qd) = (&args.q[..], &args.qd[..]);
    let mass_matrix = model.mass_matrix(&mut d, q)?.clone();
    let bias = model.bias(&mut d, q, qd)?.clone();
    let gravity = model.gravity_vector(&mut d, q)?;
    let coriolis = model.coriolis_matrix(&mut d, q, qd)?;
    let qdd = model.forward_dynamics(&mut d, q, qd, &tau)?.to_vec();
    let ee = model.end_effector(&mut d, q)?;
    let jac = model.jacobian(&mut d, q)?;
    let mut out = json!({
        "base": if model.mount().is_free() { "free" } else { "fixed" },
        "g": model.gravity(),
        "coordinates": layout(&model).split(' ').collect::<Vec<_>>(),
        "mass_matrix": rows(&mass_matrix),
        "bias": bias.as_slice(),
        "gravity": gravity.as_slice(),
        "coriolis_matrix": rows(&coriolis),
        "qdd": qdd,
        "kinetic_energy": model.kinetic_energy(&mut d, q, qd)?,
        "potential_energy": model.potential_energy(&mut d, q)?,
        "end_effector": [ee.x, ee.y],
        "jacobian": rows(&jac),
    });
    if model.mount().is_free() {
        let p = model.linear_momentum(&mut d, q, qd)?;
        let obj = out.as_object_mut().expect("json! built an object");
        obj.insert("linear_momentum".into(), json!([p.x, p.y]));
        obj.insert(
            "angular_momentum".into(),
            json!(model.angular_momentum(&mut d, q, qd)?),
        );
        obj.insert(
            "generalized_jacobian".into(),
            rows(&model.generalized_jacobian(&mut d, q)?),
        );
    }
    println!("{}", serde_json::to_string(&out)?);
    Ok(())
}
