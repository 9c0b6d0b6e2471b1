#![allow(dead_code)]

//! Random trees for the property tests: branches (each link hangs from a random earlier link),
//! revolute, continuous, prismatic and fixed joints about random axes, random origins, inertias
//! of random solid boxes in random orientations, on a fixed or a free base.

use proptest::prelude::*;
use spacearm_spatial::{
    Base, Inertial, JointDescription, JointType, Model, RobotDescription, Transform, V3,
};

#[derive(Debug, Clone)]
pub struct LinkSpec {
    parent: usize,
    kind: JointType,
    axis: [f64; 3],
    xyz: [f64; 3],
    rpy: [f64; 3],
    mass: f64,
    com: [f64; 3],
    box_size: [f64; 3],
    inertial_rpy: [f64; 3],
}

fn triple(lo: f64, hi: f64) -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(lo..hi)
}

fn link_spec(parent_bound: usize) -> impl Strategy<Value = LinkSpec> {
    let kind = prop_oneof![
        4 => Just(JointType::Revolute),
        2 => Just(JointType::Continuous),
        2 => Just(JointType::Prismatic),
        1 => Just(JointType::Fixed),
    ];
    (
        0..parent_bound,
        kind,
        triple(-1.0, 1.0).prop_filter("axis", |a| a.iter().map(|x| x * x).sum::<f64>() > 0.05),
        triple(-0.4, 0.4),
        triple(-3.1, 3.1),
        0.2..5.0f64,
        triple(-0.15, 0.15),
        triple(0.04, 0.5),
        triple(-3.1, 3.1),
    )
        .prop_map(
            |(parent, kind, axis, xyz, rpy, mass, com, box_size, inertial_rpy)| LinkSpec {
                parent,
                kind,
                axis,
                xyz,
                rpy,
                mass,
                com,
                box_size,
                inertial_rpy,
            },
        )
}

/// Specs of `1..=max_links` links below a root; link k hangs from one of links 0..k.
pub fn tree_specs(max_links: usize) -> impl Strategy<Value = (LinkSpec, Vec<LinkSpec>)> {
    (1..=max_links).prop_flat_map(|n| {
        let links: Vec<_> = (1..=n).map(link_spec).collect();
        (link_spec(1), links)
    })
}

fn inertial(s: &LinkSpec) -> Inertial {
    let [x, y, z] = s.box_size;
    let m = s.mass;
    Inertial {
        origin: Transform::from_xyz_rpy(s.com, s.inertial_rpy),
        mass: m,
        inertia: [
            m * (y * y + z * z) / 12.0,
            0.0,
            0.0,
            m * (x * x + z * z) / 12.0,
            0.0,
            m * (x * x + y * y) / 12.0,
        ],
        line: 0,
    }
}

pub fn description((root, links): &(LinkSpec, Vec<LinkSpec>)) -> RobotDescription {
    let mut d = RobotDescription::new("random", "random");
    d.link("l0", Some(inertial(root)));
    for (k, s) in links.iter().enumerate() {
        let name = format!("l{}", k + 1);
        d.link(&name, Some(inertial(s)));
        d.joints.push(JointDescription {
            name: format!("j{}", k + 1),
            kind: s.kind,
            parent: format!("l{}", s.parent),
            child: name,
            origin: Transform::from_xyz_rpy(s.xyz, s.rpy),
            axis: V3::from(s.axis),
            limits: None,
            line: 0,
        });
    }
    d
}

pub fn base() -> impl Strategy<Value = Base> {
    prop_oneof![
        (0.0..12.0f64).prop_map(|g| Base::Fixed { g }),
        Just(Base::ORBIT),
        (0.0..12.0f64).prop_map(|g| Base::FreeFlyer { g }),
    ]
}

/// A random model, the trees' moving joints at least one.
pub fn model_on(
    base: impl Strategy<Value = Base>,
    max_links: usize,
) -> impl Strategy<Value = Model> {
    (tree_specs(max_links), base)
        .prop_map(|(specs, base)| Model::new(&description(&specs), base).unwrap())
        .prop_filter("at least one degree of freedom", |m| m.nv() > 0)
}

/// A state for `model` from uniform draws in [-1, 1]: joint values in (−π, π) (prismatic in
/// ±0.5 m), base at a random pose, velocities in ±2.
pub fn state(model: &Model, u: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut q = model.neutral();
    let mut k = 0;
    let mut next = || {
        k += 1;
        u[k - 1]
    };
    for j in model.joints() {
        match j.kind {
            spacearm_spatial::JointKind::FreeFlyer => {
                for x in &mut q[..7] {
                    *x = next();
                }
                if q[3..7].iter().map(|x| x * x).sum::<f64>() < 1e-2 {
                    q[6] = 1.0;
                }
                model.normalize_configuration(&mut q);
            }
            spacearm_spatial::JointKind::Prismatic { .. } => q[j.idx_q] = 0.5 * next(),
            _ => q[j.idx_q] = 3.1 * next(),
        }
    }
    let v = (0..model.nv()).map(|_| 2.0 * next()).collect();
    (q, v)
}

/// A random model with a random state and joint torques.
pub fn model_state(
    base: impl Strategy<Value = Base>,
    max_links: usize,
) -> impl Strategy<Value = (Model, Vec<f64>, Vec<f64>, Vec<f64>)> {
    (
        model_on(base, max_links),
        prop::collection::vec(-1.0..1.0f64, 64),
    )
        .prop_map(|(m, u)| {
            let (q, v) = state(&m, &u);
            let tau = u[40..40 + m.n_actuated().min(24)]
                .iter()
                .map(|x| 10.0 * x)
                .collect();
            (m, q, v, tau)
        })
}

pub fn max_abs(v: impl IntoIterator<Item = f64>) -> f64 {
    v.into_iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// The shipped models.
pub fn shipped(name: &str, base: Base) -> Model {
    let path = format!("{}/models/{name}.urdf", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    Model::from_urdf(&text, &format!("{name}.urdf"), base).unwrap()
}
