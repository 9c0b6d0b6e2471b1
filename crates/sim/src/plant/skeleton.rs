//! A robot drawn as points: which points are joints, links and bodies ([`Skeleton`]), and where
//! each is at a recorded sample, for the animated report. The planar arm is its chain in the
//! plane with the base body as the uniform square of its mass and inertia; a tree is every
//! moving joint's origin with a free base as the uniform box of its inertia.

use spacearm_model::{Arm, Model};
use spacearm_spatial::{JointKind, Transform, V3};

use super::TreePlant;

/// Which points of a drawn robot are what: indices into each sample's points (see
/// [`super::Robot::skeleton`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Skeleton {
    /// A name per point ("base", "base corner 1", "joint 1", "end effector").
    pub names: Vec<String>,
    /// Segments drawn as links.
    pub links: Vec<[usize; 2]>,
    /// Segments inside a body, drawn thin: the base centroid to joint 1.
    pub mounts: Vec<[usize; 2]>,
    /// Points drawn as joints.
    pub joints: Vec<usize>,
    /// Points bolted to the ground (joint 1 of a fixed-base arm), drawn with a ground mark.
    pub anchors: Vec<usize>,
    /// Closed outlines drawn as bodies (the base body of a free-floating arm).
    pub bodies: Vec<Vec<usize>>,
    /// The end effector, also traced as the path.
    pub end_effector: usize,
}

/// Side of the square plate the base body is drawn as: the uniform square of the base's mass
/// with its moment of inertia (I = m s²/6), so the Table 4 base (40 kg, 6.667 kg·m²) is the
/// 1 m square whose top edge carries joint 1 (b = 0.5 m). Falls back to 2b when mass or
/// inertia give no size.
pub fn base_side(arm: &Arm) -> Option<f64> {
    let base = arm.base?;
    let s = (6.0 * base.inertia / base.mass).sqrt();
    Some(if s.is_finite() && s > 0.0 {
        s
    } else {
        2.0 * base.b
    })
}

/// Points of a planar chain: on a base `([x0, y0, θ0], b, side)` the base centroid and the four
/// corners of its square, then joint 1 (`b` along the base's +y), the other joints and the end
/// effector; on the ground joint 1 at the origin. Angles as in the model: counter-clockwise from
/// +y, a link at absolute angle φ along (−sin φ, cos φ).
fn chain_points(lengths: &[f64], q: &[f64], base: Option<([f64; 3], f64, f64)>) -> Vec<[f64; 3]> {
    let mut out = Vec::with_capacity(lengths.len() + 6);
    let (mut p, mut phi) = ([0.0, 0.0], 0.0);
    if let Some(([x0, y0, th], b, side)) = base {
        let (s, c) = th.sin_cos();
        let to_world = |u: f64, v: f64| [x0 + c * u - s * v, y0 + s * u + c * v, 0.0];
        out.push([x0, y0, 0.0]);
        let h = side / 2.0;
        for (u, v) in [(-h, -h), (h, -h), (h, h), (-h, h)] {
            out.push(to_world(u, v));
        }
        let j1 = to_world(0.0, b);
        (p, phi) = ([j1[0], j1[1]], th);
    }
    out.push([p[0], p[1], 0.0]);
    for (l, qj) in lengths.iter().zip(q) {
        phi += qj;
        p = [p[0] - l * phi.sin(), p[1] + l * phi.cos()];
        out.push([p[0], p[1], 0.0]);
    }
    out
}

/// Which point is what, for `n` links with or without a base body (the order of
/// [`chain_points`]).
fn skeleton(n: usize, base: bool) -> Skeleton {
    let first = if base { 5 } else { 0 };
    let mut names = Vec::with_capacity(first + n + 1);
    let mut links = Vec::new();
    let mut bodies = Vec::new();
    let mut mounts = Vec::new();
    if base {
        names.push("base".to_string());
        names.extend((1..=4).map(|i| format!("base corner {i}")));
        bodies.push(vec![1, 2, 3, 4]);
        mounts.push([0, first]);
    }
    names.extend((1..=n).map(|j| format!("joint {j}")));
    names.push("end effector".to_string());
    links.extend((0..n).map(|j| [first + j, first + j + 1]));
    Skeleton {
        names,
        links,
        mounts,
        joints: (first..first + n).collect(),
        anchors: if base { vec![] } else { vec![0] },
        bodies,
        end_effector: first + n,
    }
}

/// The planar arm's skeleton, with its base body when `base_body`; `None` when asked for a base
/// body the arm does not have.
pub(super) fn planar_skeleton(model: &Model, base_body: bool) -> Option<Skeleton> {
    if base_body && model.arm().base.is_none() {
        return None;
    }
    Some(skeleton(model.arm().links.len(), base_body))
}

/// The planar arm's points at joint angles `q`, on the base pose `[x0, y0, θ0]` when drawn with
/// its base body.
pub(super) fn planar_points(model: &Model, q: &[f64], base: Option<[f64; 3]>) -> Vec<[f64; 3]> {
    let arm = model.arm();
    let base = base
        .zip(arm.base)
        .map(|(pose, b)| (pose, b.b, base_side(arm).unwrap_or(2.0 * b.b)));
    chain_points(&arm.lengths(), q, base)
}

/// Corners of a box in the order `(±x, ±y, ±z)` with x fastest; faces as corner loops.
const BOX_FACES: [[usize; 4]; 6] = [
    [0, 1, 3, 2], // −z
    [4, 5, 7, 6], // +z
    [0, 1, 5, 4], // −y
    [2, 3, 7, 6], // +y
    [0, 2, 6, 4], // −x
    [1, 3, 7, 5], // +x
];

/// Side used for a base body whose inertia gives no box (zero mass, or moments that no box
/// has, which the URDF checks already rule out for real bodies), m.
const FALLBACK_SIDE: f64 = 0.5;

/// The base body as a box in the root link's frame: its eight corners.
pub(super) fn base_box(tree: &TreePlant) -> Option<[V3; 8]> {
    let inertia = tree.model.body_inertia(0)?;
    let m = inertia.mass();
    let eig = inertia.inertia_com().symmetric_eigen();
    let l = eig.eigenvalues;
    // A uniform box of sides a, b, c has I_x = m (b² + c²) / 12, so a² = 6 (I_y + I_z − I_x) / m.
    let side = |i: usize| {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let s2 = 6.0 * (l[j] + l[k] - l[i]) / m;
        if s2.is_finite() && s2 > 0.0 {
            s2.sqrt()
        } else {
            FALLBACK_SIDE
        }
    };
    let half = [side(0) / 2.0, side(1) / 2.0, side(2) / 2.0];
    let com = inertia.com();
    let mut corners = [V3::zeros(); 8];
    for (c, corner) in corners.iter_mut().enumerate() {
        let local = V3::new(
            if c & 1 == 0 { -half[0] } else { half[0] },
            if c & 2 == 0 { -half[1] } else { half[1] },
            if c & 4 == 0 { -half[2] } else { half[2] },
        );
        *corner = com + eig.eigenvectors * local;
    }
    Some(corners)
}

/// Where each point of a sample comes from, and the skeleton that names them.
pub(super) struct Layout {
    /// The base box's corners in the root link's frame (a free base drawn with its body).
    body: Option<[V3; 8]>,
    /// Joint index (into the model's joints) of each joint point, in point order.
    joint_points: Vec<usize>,
    /// Index of the first joint point: after the root (and the base box's corners).
    first: usize,
    pub(super) skeleton: Skeleton,
}

impl Layout {
    /// Points: the root (the base origin on a free base, the world origin bolted), the box's
    /// eight corners on a free base, each moving joint's origin, the end effector.
    fn new(tree: &TreePlant, corners: Option<[V3; 8]>) -> Layout {
        let body = corners.is_some();
        let joints = tree.model.joints();
        let first = if body { 9 } else { 1 };
        let mut names = vec![if body { "base" } else { "root" }.to_string()];
        let mut bodies = Vec::new();
        if body {
            names.extend((1..=8).map(|i| format!("base corner {i}")));
            bodies.extend(BOX_FACES.iter().map(|f| f.iter().map(|&c| 1 + c).collect()));
        }
        let mut joint_points = Vec::new();
        // Point index of each model joint (the free-flyer's is the base origin, 0).
        let mut point_of_joint = vec![0; joints.len()];
        for (j, joint) in joints.iter().enumerate() {
            if !matches!(joint.kind, JointKind::FreeFlyer) {
                point_of_joint[j] = first + joint_points.len();
                joint_points.push(j);
                names.push(joint.name.clone());
            }
        }
        let parent_point = |j: Option<usize>| j.map_or(0, |p| point_of_joint[p]);
        let mut links = Vec::new();
        let mut mounts = Vec::new();
        for &j in &joint_points {
            let seg = [parent_point(joints[j].parent), point_of_joint[j]];
            // Inside the base body the segment is a mount, as on the planar base.
            if body && seg[0] == 0 {
                mounts.push(seg);
            } else {
                links.push(seg);
            }
        }
        let end_effector = first + joint_points.len();
        names.push(format!(
            "end effector ({})",
            tree.model.frames()[tree.frame].name
        ));
        links.push([
            parent_point(tree.model.frames()[tree.frame].parent),
            end_effector,
        ]);
        let skeleton = Skeleton {
            names,
            links,
            mounts,
            joints: (first..end_effector).collect(),
            anchors: if body { vec![] } else { vec![0] },
            bodies,
            end_effector,
        };
        Layout {
            body: corners,
            joint_points,
            first,
            skeleton,
        }
    }

    /// The points from the joints' placements and the end effector's position.
    pub(super) fn points(&self, placements: &[Transform], ee: V3) -> Vec<[f64; 3]> {
        let xyz = |v: V3| [v.x, v.y, v.z];
        let mut out = Vec::with_capacity(self.first + self.joint_points.len() + 1);
        match &self.body {
            Some(corners) => {
                let base = &placements[0];
                out.push(xyz(base.translation));
                out.extend(
                    corners
                        .iter()
                        .map(|c| xyz(base.rotation * c + base.translation)),
                );
            }
            None => out.push([0.0; 3]),
        }
        out.extend(
            self.joint_points
                .iter()
                .map(|&j| xyz(placements[j].translation)),
        );
        out.push(xyz(ee));
        out
    }
}

/// The tree's skeleton and where each point comes from, with its base box when `base_body`;
/// `None` when asked for a base body on a fixed base.
pub(super) fn tree_skeleton(tree: &TreePlant, base_body: bool) -> Option<Layout> {
    if base_body && !tree.model.base().is_free() {
        return None;
    }
    let body = if base_body { base_box(tree) } else { None };
    Some(Layout::new(tree, body))
}

#[cfg(test)]
mod tests {
    use super::*;
    use spacearm_spatial::{Base, parse_urdf};

    fn tree(file: &str, base: Base) -> TreePlant {
        let path = format!("{}/../spatial/models/{file}", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).unwrap();
        TreePlant::new(parse_urdf(&text, file).unwrap(), base, None).unwrap()
    }

    #[test]
    fn the_base_box_has_the_base_bodys_centre_of_mass_and_inertia() {
        let tree = tree("spacecraft7.urdf", Base::ORBIT);
        let corners = base_box(&tree).unwrap();
        let inertia = tree.model.body_inertia(0).unwrap();
        let centre = corners.iter().fold(V3::zeros(), |a, c| a + c) / 8.0;
        assert!((centre - inertia.com()).norm() < 1e-12);
        // Eight point masses m/8 at the corners of a box of sides a, b, c have moments
        // m (b² + c²)/4 about the x axis, three times the uniform box's m (b² + c²)/12.
        let m = inertia.mass();
        let mut points = spacearm_spatial::M3::zeros();
        for c in &corners {
            let r = c - centre;
            points +=
                (spacearm_spatial::M3::identity() * r.norm_squared() - r * r.transpose()) * m / 8.0;
        }
        let uniform = inertia.inertia_com();
        assert!(
            (points / 3.0 - uniform).norm() < 1e-9 * uniform.norm(),
            "{points} {uniform}"
        );
    }
}
