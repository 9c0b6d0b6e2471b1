//! The motion of a spatial tree (a URDF model) as the same plain data as a planar arm's
//! ([`Motion`] with `dims = 3`): every moving joint's origin, the root, the end-effector frame
//! and, on a free-flying base, the base body drawn as the uniform box of its mass and inertia.
//! Positions come from the model's forward kinematics at the recorded configuration.

use spacearm_sim::Record;
use spacearm_sim::plant::TreePlant;
use spacearm_spatial::{JointKind, Transform, V3};

use crate::animation::{Motion, MotionError, Skeleton};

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

impl Motion {
    /// The motion of `rec`, run on `tree`, keeping every `stride`-th sample (0 counts as 1). A
    /// free-flying record (base pose recorded) needs a free-flying `tree`: pass the orbiting
    /// plant of a release, whose base the record holds still until the release. The end effector
    /// is `tree.frame`'s origin, which the record's `x, y, z` are to rounding.
    pub fn of_tree(tree: &TreePlant, rec: &Record, stride: usize) -> Result<Motion, MotionError> {
        check_tree(tree, rec)?;
        let model = &tree.model;
        let free = rec.free_base();
        let body = if free { base_box(tree) } else { None };
        let layout = Layout::new(tree, body.is_some());
        let rows: Vec<usize> = (0..rec.len()).step_by(stride.max(1)).collect();
        let mut d = model.data();
        let mut q = vec![0.0; model.nq()];
        let mut points = Vec::with_capacity(rows.len());
        for &k in &rows {
            let joints_at = if free {
                q[..3].copy_from_slice(&[rec.base_x[k], rec.base_y[k], rec.base_z[k]]);
                q[3..7].copy_from_slice(&rec.base_quat[k]);
                7
            } else {
                0
            };
            for (qj, recorded) in q[joints_at..].iter_mut().zip(&rec.q) {
                *qj = recorded[k];
            }
            let ee = model
                .frame_placement(&mut d, &q, tree.frame)
                .map_err(|e| MotionError::Kinematics(e.to_string()))?
                .translation;
            let placements = model
                .forward_kinematics(&mut d, &q)
                .map_err(|e| MotionError::Kinematics(e.to_string()))?;
            points.push(layout.points(placements, body.as_ref(), ee));
        }
        Ok(Motion {
            t: rows.iter().map(|&k| rec.t[k]).collect(),
            desired: rows
                .iter()
                .map(|&k| [rec.x_des[k], rec.y_des[k], rec.z_des[k]])
                .collect(),
            rows,
            points,
            skeleton: layout.skeleton,
            dims: 3,
        })
    }
}

/// The record's shape against the tree's: joints, a base pose only with a free tree, every
/// signal read as long as the time.
fn check_tree(tree: &TreePlant, rec: &Record) -> Result<(), MotionError> {
    if rec.is_empty() {
        return Err(MotionError::NoSamples);
    }
    let joints = tree.model.n_actuated();
    if rec.joints() != joints {
        return Err(MotionError::Joints {
            record: rec.joints(),
            model: joints,
        });
    }
    if rec.free_base() && !tree.model.base().is_free() {
        return Err(MotionError::NoBaseBody);
    }
    let n = rec.len();
    let mut signals: Vec<(&'static str, usize)> = vec![
        ("x_des", rec.x_des.len()),
        ("y_des", rec.y_des.len()),
        ("z_des", rec.z_des.len()),
    ];
    signals.extend(rec.q.iter().map(|q| ("q", q.len())));
    if rec.free_base() {
        signals.extend([
            ("base_x", rec.base_x.len()),
            ("base_y", rec.base_y.len()),
            ("base_z", rec.base_z.len()),
            ("base_quat", rec.base_quat.len()),
        ]);
    }
    match signals.into_iter().find(|(_, len)| *len < n) {
        Some((name, _)) => Err(MotionError::Short(name)),
        None => Ok(()),
    }
}

/// The base body as a box in the root link's frame: its eight corners.
fn base_box(tree: &TreePlant) -> Option<[V3; 8]> {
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
struct Layout {
    /// Joint index (into the model's joints) of each joint point, in point order.
    joint_points: Vec<usize>,
    /// Index of the first joint point: after the root (and the base box's corners).
    first: usize,
    skeleton: Skeleton,
}

impl Layout {
    /// Points: the root (the base origin on a free base, the world origin bolted), the box's
    /// eight corners on a free base, each moving joint's origin, the end effector.
    fn new(tree: &TreePlant, body: bool) -> Layout {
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
            joint_points,
            first,
            skeleton,
        }
    }

    fn points(&self, placements: &[Transform], body: Option<&[V3; 8]>, ee: V3) -> Vec<[f64; 3]> {
        let xyz = |v: V3| [v.x, v.y, v.z];
        let mut out = Vec::with_capacity(self.first + self.joint_points.len() + 1);
        match body {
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

#[cfg(test)]
mod tests {
    use super::*;
    use spacearm_spatial::{Base, parse_urdf};

    fn tree(file: &str, base: Base) -> TreePlant {
        let path = format!("{}/../spatial/models/{file}", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).unwrap();
        TreePlant::new(parse_urdf(&text, file).unwrap(), base, None).unwrap()
    }

    /// A record of `n` samples at configurations that move every joint and, on a free base,
    /// translate and turn the base; x, y, z from the model's own kinematics.
    fn record(tree: &TreePlant, n: usize) -> Record {
        let model = &tree.model;
        let free = model.base().is_free();
        let joints = model.n_actuated();
        let signals = spacearm_sim::controller::Signals {
            per_joint: &[],
            scalar: &[],
        };
        let mut r = Record::with_capacity(joints, n, free, signals);
        r.make_spatial(free);
        let mut d = model.data();
        for k in 0..n {
            let t = k as f64 * 0.1;
            let mut q = Vec::new();
            if free {
                let (s, c) = (0.2 * t).sin_cos();
                // A unit quaternion about the axis (1, 2, 2) / 3.
                let quat = [s / 3.0, 2.0 * s / 3.0, 2.0 * s / 3.0, c];
                q.extend([0.1 * t, -0.05 * t, 0.02 * t]);
                q.extend(quat);
                r.base_x.push(q[0]);
                r.base_y.push(q[1]);
                r.base_z.push(q[2]);
                r.base_quat.push(quat);
            }
            for j in 0..joints {
                let qj = 0.3 * ((j + 1) as f64 * t).sin();
                q.push(qj);
                r.q[j].push(qj);
            }
            let ee = model.frame_placement(&mut d, &q, tree.frame).unwrap();
            r.t.push(t);
            r.x.push(ee.translation.x);
            r.y.push(ee.translation.y);
            r.z.push(ee.translation.z);
            r.x_des.push(ee.translation.x);
            r.y_des.push(ee.translation.y);
            r.z_des.push(ee.translation.z + 0.01);
        }
        r
    }

    fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    }

    #[test]
    fn the_end_effector_is_the_records_and_every_segment_is_rigid() {
        for (file, base) in [
            ("industrial6.urdf", Base::Fixed { g: 9.81 }),
            ("spacecraft7.urdf", Base::ORBIT),
        ] {
            let tree = tree(file, base);
            let rec = record(&tree, 31);
            let m = Motion::of_tree(&tree, &rec, 2).unwrap();
            assert_eq!(m.dims, 3);
            assert_eq!(m.rows.len(), 16);
            assert_eq!(m.skeleton.names.len(), m.points[0].len(), "{file}");
            assert_eq!(m.skeleton.joints.len(), tree.model.n_actuated(), "{file}");
            let free = tree.model.base().is_free();
            assert_eq!(m.skeleton.bodies.len(), if free { 6 } else { 0 }, "{file}");
            assert_eq!(m.skeleton.anchors.len(), usize::from(!free), "{file}");
            let mut segments: Vec<[usize; 2]> = m.skeleton.links.clone();
            segments.extend(&m.skeleton.mounts);
            for b in &m.skeleton.bodies {
                segments.extend((0..b.len()).map(|i| [b[i], b[(i + 1) % b.len()]]));
            }
            for (k, &row) in m.rows.iter().enumerate() {
                let ee = m.end_effector(k);
                let want = [rec.x[row], rec.y[row], rec.z[row]];
                assert!(dist(ee, want) < 1e-12, "{file} sample {k}");
                assert_eq!(m.desired[k][2], rec.z_des[row]);
                // Links and the base box are rigid: every segment keeps its sample-0 length.
                for s in &segments {
                    let l0 = dist(m.points[0][s[0]], m.points[0][s[1]]);
                    let l = dist(m.points[k][s[0]], m.points[k][s[1]]);
                    assert!((l - l0).abs() < 1e-12, "{file} sample {k} segment {s:?}");
                }
            }
        }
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

    #[test]
    fn records_that_do_not_fit_the_tree_are_errors() {
        let free = tree("spacecraft7.urdf", Base::ORBIT);
        let fixed = tree("spacecraft7.urdf", Base::Fixed { g: 9.81 });
        let rec = record(&free, 4);
        assert_eq!(
            Motion::of_tree(&fixed, &rec, 1),
            Err(MotionError::NoBaseBody)
        );
        let ground = tree("industrial6.urdf", Base::Fixed { g: 9.81 });
        assert!(matches!(
            Motion::of_tree(&ground, &rec, 1),
            Err(MotionError::Joints {
                record: 7,
                model: 6
            })
        ));
        let mut short = rec.clone();
        short.z_des.pop();
        assert_eq!(
            Motion::of_tree(&free, &short, 1),
            Err(MotionError::Short("z_des"))
        );
        let empty = record(&free, 0);
        assert_eq!(
            Motion::of_tree(&free, &empty, 1),
            Err(MotionError::NoSamples)
        );
    }
}
