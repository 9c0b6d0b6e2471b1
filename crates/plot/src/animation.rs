//! The arm in motion as plain data: where every joint, link and body of a run is at each kept
//! sample, in the world frame, from the model and the [`Record`]. A viewer draws these points;
//! it knows nothing of the arm's structure beyond the [`Skeleton`] (which points are joints,
//! which pairs are links, which loops are bodies), so a chain of any length (and, with `z`, a
//! spatial one drawn in orthographic views) needs no change on the drawing side.

use spacearm_sim::Record;
use spacearm_sim::plant::{Robot, World};

pub use spacearm_sim::plant::{Skeleton, base_side};

/// Why a run cannot be turned into a [`Motion`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MotionError {
    /// The record is empty.
    #[error("cannot animate: the record has no samples")]
    NoSamples,
    /// The record is of another arm.
    #[error("cannot animate: the record has {record} joints, the model {model}")]
    Joints {
        /// Joints in the record.
        record: usize,
        /// Joints of the robot given.
        model: usize,
    },
    /// The record has a base pose, but the robot has no base body to draw.
    #[error("cannot animate: the record has a free base but the arm has no base body")]
    NoBaseBody,
    /// A signal the drawing needs (named) is shorter than the record's time.
    #[error("cannot animate: signal {0} has fewer samples than the record's time")]
    Short(&'static str),
    /// The robot's forward kinematics failed at a recorded configuration (the message).
    #[error("cannot animate: {0}")]
    Kinematics(String),
}

/// The positions of an arm over a run, plain data for a viewer.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    /// Rows of the record kept (every `stride`-th, from 0).
    pub rows: Vec<usize>,
    /// Their times, s.
    pub t: Vec<f64>,
    /// `points[sample][i]`: point `i` (see [`Skeleton`]) at that sample, world frame, m. Planar
    /// arms have `z = 0`.
    pub points: Vec<Vec<[f64; 3]>>,
    /// Desired end-effector position at each kept sample, world frame, m.
    pub desired: Vec<[f64; 3]>,
    /// Which points are joints, which pairs links, which loops bodies, which the end effector.
    pub skeleton: Skeleton,
    /// 2 for a planar arm (drawn in its plane), 3 for a spatial one (three orthographic views).
    pub dims: usize,
}

/// Every `stride`-th sample (≥ 1) such that at most about `max` samples are kept.
pub fn stride_for(samples: usize, max: usize) -> usize {
    samples.saturating_sub(1).div_ceil(max.max(2) - 1).max(1)
}

impl Motion {
    /// The motion of `rec`, run on `robot`, keeping every `stride`-th sample (0 counts as 1).
    /// When the record has a base pose (a free-floating run, or one released into orbit), the
    /// base body is `robot`'s: pass the orbiting robot of a release, whose base the record holds
    /// still until the release. The end effector is the robot's tracked frame, which the
    /// record's end effector is to rounding.
    ///
    /// # Errors
    ///
    /// [`MotionError`]: an empty record, one of another number of joints or with signals
    /// shorter than its time, a base pose without a base body, or kinematics that fail.
    pub fn of(robot: &dyn Robot, rec: &Record, stride: usize) -> Result<Motion, MotionError> {
        check(robot, rec)?;
        let base_body = rec.free_base();
        let skeleton = robot.skeleton(base_body).ok_or(MotionError::NoBaseBody)?;
        let rows: Vec<usize> = (0..rec.len()).step_by(stride.max(1)).collect();
        let points = robot
            .skeleton_points(rec, &rows, base_body)
            .map_err(|e| MotionError::Kinematics(e.to_string()))?;
        let space = robot.world() == World::Space;
        let z_des = |k: usize| if space { rec.z_des[k] } else { 0.0 };
        Ok(Motion {
            t: rows.iter().map(|&k| rec.t[k]).collect(),
            desired: rows
                .iter()
                .map(|&k| [rec.x_des[k], rec.y_des[k], z_des(k)])
                .collect(),
            rows,
            points,
            skeleton,
            dims: robot.world().dims(),
        })
    }

    /// Samples kept.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether no sample is kept.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The end effector at kept sample `k`.
    pub fn end_effector(&self, k: usize) -> [f64; 3] {
        self.points[k][self.skeleton.end_effector]
    }
}

/// The record's shape against the robot's: joints, and every signal the motion reads as long
/// as the time (z and a quaternion base in space, a planar base's angle in the plane).
fn check(robot: &dyn Robot, rec: &Record) -> Result<(), MotionError> {
    if rec.is_empty() {
        return Err(MotionError::NoSamples);
    }
    let joints = robot.sizes().joints;
    if rec.joints() != joints {
        return Err(MotionError::Joints {
            record: rec.joints(),
            model: joints,
        });
    }
    let n = rec.len();
    let space = robot.world() == World::Space;
    let mut signals: Vec<(&'static str, usize)> =
        vec![("x_des", rec.x_des.len()), ("y_des", rec.y_des.len())];
    if space {
        signals.push(("z_des", rec.z_des.len()));
    }
    signals.extend(rec.q.iter().map(|q| ("q", q.len())));
    if rec.free_base() {
        signals.extend([("base_x", rec.base_x.len()), ("base_y", rec.base_y.len())]);
        signals.extend(if space {
            vec![
                ("base_z", rec.base_z.len()),
                ("base_quat", rec.base_quat.len()),
            ]
        } else {
            vec![("base_angle", rec.base_angle.len())]
        });
    }
    match signals.into_iter().find(|(_, len)| *len < n) {
        Some((name, _)) => Err(MotionError::Short(name)),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use spacearm_planar::{Arm, Model, Mount};

    fn record(free: bool, n: usize) -> Record {
        let signals = spacearm_sim::controller::Signals {
            per_joint: &[],
            scalar: &[],
        };
        let mut r = Record::with_capacity(2, n, free, signals);
        let model = Model::paper_table4(if free {
            Mount::FreeFloating
        } else {
            Mount::Fixed { g: 9.8 }
        });
        let mut d = model.data();
        for k in 0..n {
            let t = k as f64 * 0.1;
            let q = [0.3 * t - 1.0, 1.2 - 0.2 * t];
            let base = [0.01 * t, -0.02 * t, 0.05 * t];
            let mut full = if free { base.to_vec() } else { vec![] };
            full.extend(q);
            let ee = model.end_effector(&mut d, &full).unwrap();
            r.t.push(t);
            for (j, &qj) in q.iter().enumerate() {
                r.q[j].push(qj);
                r.q_des[j].push(qj);
                r.e[j].push(0.0);
                r.tau[j].push(0.0);
            }
            r.x.push(ee.x);
            r.y.push(ee.y);
            r.x_des.push(ee.x + 0.01);
            r.y_des.push(ee.y);
            if free {
                r.base_x.push(base[0]);
                r.base_y.push(base[1]);
                r.base_angle.push(base[2]);
            }
        }
        r
    }

    fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    }

    #[test]
    fn the_end_effector_is_the_models_on_both_mounts_and_links_keep_their_length() {
        for free in [false, true] {
            let rec = record(free, 21);
            let model = Model::paper_table4(Mount::FreeFloating);
            let m = Motion::of(&model, &rec, 3).unwrap();
            assert_eq!(m.rows, vec![0, 3, 6, 9, 12, 15, 18]);
            for (k, &row) in m.rows.iter().enumerate() {
                let ee = m.end_effector(k);
                assert!((ee[0] - rec.x[row]).abs() < 1e-12, "{free} {k}");
                assert!((ee[1] - rec.y[row]).abs() < 1e-12, "{free} {k}");
                let joints = &m.skeleton.joints;
                let l1 = dist(m.points[k][joints[0]], m.points[k][joints[1]]);
                assert!((l1 - 1.0).abs() < 1e-12);
                if free {
                    // Joint 1 sits b = 0.5 m from the centroid, on the top edge of the 1 m base.
                    let p = &m.points[k];
                    assert!((dist(p[0], p[joints[0]]) - 0.5).abs() < 1e-12);
                    assert!((dist(p[1], p[2]) - 1.0).abs() < 1e-3);
                    let mid = [(p[3][0] + p[4][0]) / 2.0, (p[3][1] + p[4][1]) / 2.0, 0.0];
                    assert!(dist(mid, p[joints[0]]) < 1e-3);
                } else {
                    assert_eq!(m.points[k][joints[0]], [0.0, 0.0, 0.0]);
                }
            }
            assert_eq!(m.skeleton.bodies.len(), usize::from(free));
            assert_eq!(m.skeleton.anchors.len(), usize::from(!free));
            assert_eq!(m.skeleton.names.len(), m.points[0].len());
        }
    }

    #[test]
    fn bad_records_are_errors() {
        let model = Model::paper_table4(Mount::FreeFloating);
        let empty = record(false, 0);
        assert_eq!(Motion::of(&model, &empty, 1), Err(MotionError::NoSamples));
        let mut short = record(true, 5);
        short.base_angle.pop();
        assert_eq!(
            Motion::of(&model, &short, 1),
            Err(MotionError::Short("base_angle"))
        );
        let mut three = record(false, 5);
        three.q.push(vec![0.0; 5]);
        assert!(matches!(
            Motion::of(&model, &three, 1),
            Err(MotionError::Joints { .. })
        ));
        let mut no_base = Arm::paper_table4();
        no_base.base = None;
        let fixed = Model::new(no_base, Mount::Fixed { g: 9.8 }).unwrap();
        assert_eq!(
            Motion::of(&fixed, &record(true, 5), 1),
            Err(MotionError::NoBaseBody)
        );
    }

    #[test]
    fn strides_keep_at_most_about_max_samples() {
        assert_eq!(stride_for(1001, 501), 2);
        assert_eq!(stride_for(2001, 501), 4);
        assert_eq!(stride_for(1, 501), 1);
        assert_eq!(stride_for(0, 501), 1);
        assert_eq!(stride_for(500, 501), 1);
        for n in [2, 10, 999, 1000, 1001, 123_457] {
            let s = stride_for(n, 100);
            assert!((n - 1) / s < 100, "{n}: {s}");
        }
    }
}

#[cfg(test)]
mod tree_tests {
    use super::*;
    use spacearm_sim::plant::TreePlant;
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
            let m = Motion::of(&tree, &rec, 2).unwrap();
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
    fn records_that_do_not_fit_the_tree_are_errors() {
        let free = tree("spacecraft7.urdf", Base::ORBIT);
        let fixed = tree("spacecraft7.urdf", Base::Fixed { g: 9.81 });
        let rec = record(&free, 4);
        assert_eq!(Motion::of(&fixed, &rec, 1), Err(MotionError::NoBaseBody));
        let ground = tree("industrial6.urdf", Base::Fixed { g: 9.81 });
        assert!(matches!(
            Motion::of(&ground, &rec, 1),
            Err(MotionError::Joints {
                record: 7,
                model: 6
            })
        ));
        let mut short = rec.clone();
        short.z_des.pop();
        assert_eq!(
            Motion::of(&free, &short, 1),
            Err(MotionError::Short("z_des"))
        );
        let empty = record(&free, 0);
        assert_eq!(Motion::of(&free, &empty, 1), Err(MotionError::NoSamples));
    }
}
