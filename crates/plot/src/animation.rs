//! The arm in motion as plain data: where every joint, link and body of a run is at each kept
//! sample, in the world frame, from the model and the [`Record`]. A viewer draws these points;
//! it knows nothing of the arm's structure beyond the [`Skeleton`] (which points are joints,
//! which pairs are links, which loops are bodies), so a chain of any length (and, with `z`, a
//! spatial one drawn in orthographic views) needs no change on the drawing side.

use spacearm_model::{Arm, Model};
use spacearm_sim::Record;

/// Why a run cannot be turned into a [`Motion`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MotionError {
    #[error("cannot animate: the record has no samples")]
    NoSamples,
    #[error("cannot animate: the record has {record} joints, the model {model}")]
    Joints { record: usize, model: usize },
    #[error("cannot animate: the record has a free base but the arm has no base body")]
    NoBaseBody,
    #[error("cannot animate: signal {0} has fewer samples than the record's time")]
    Short(&'static str),
    #[error("cannot animate: {0}")]
    Kinematics(String),
}

/// Which points of a [`Motion`] are what: indices into each sample's points.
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
    pub skeleton: Skeleton,
    /// 2 for a planar arm (drawn in its plane), 3 for a spatial one (three orthographic views).
    pub dims: usize,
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

/// Every `stride`-th sample (≥ 1) such that at most about `max` samples are kept.
pub fn stride_for(samples: usize, max: usize) -> usize {
    samples.saturating_sub(1).div_ceil(max.max(2) - 1).max(1)
}

impl Motion {
    /// The motion of `rec`, run on `model`, keeping every `stride`-th sample (0 counts as 1).
    /// When the record has a base pose (a free-floating run, or one released into orbit), the
    /// base body is taken from `model`'s arm, whichever its mount: pass the orbiting model of a
    /// release. The end effector is the chain's tip, computed here from the link lengths; it
    /// matches the record's `x, y` to rounding.
    pub fn of(model: &Model, rec: &Record, stride: usize) -> Result<Motion, MotionError> {
        check(model, rec)?;
        let arm = model.arm();
        let lengths = arm.lengths();
        let base = if rec.free_base() {
            let b = arm.base.ok_or(MotionError::NoBaseBody)?;
            Some((b.b, base_side(arm).unwrap_or(2.0 * b.b)))
        } else {
            None
        };
        let skeleton = skeleton(lengths.len(), base.is_some());
        let rows: Vec<usize> = (0..rec.len()).step_by(stride.max(1)).collect();
        let mut points = Vec::with_capacity(rows.len());
        for &k in &rows {
            let pose = base.map(|(b, side)| {
                let pose = [rec.base_x[k], rec.base_y[k], rec.base_angle[k]];
                (pose, b, side)
            });
            let q: Vec<f64> = rec.q.iter().map(|qj| qj[k]).collect();
            points.push(chain_points(&lengths, &q, pose));
        }
        Ok(Motion {
            t: rows.iter().map(|&k| rec.t[k]).collect(),
            desired: rows
                .iter()
                .map(|&k| [rec.x_des[k], rec.y_des[k], 0.0])
                .collect(),
            rows,
            points,
            skeleton,
            dims: 2,
        })
    }

    pub fn len(&self) -> usize {
        self.t.len()
    }

    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The end effector at kept sample `k`.
    pub fn end_effector(&self, k: usize) -> [f64; 3] {
        self.points[k][self.skeleton.end_effector]
    }
}

/// The record's shape against the model's: joints, and every signal the motion reads as long
/// as the time.
fn check(model: &Model, rec: &Record) -> Result<(), MotionError> {
    if rec.is_empty() {
        return Err(MotionError::NoSamples);
    }
    if rec.joints() != model.n_joints() {
        return Err(MotionError::Joints {
            record: rec.joints(),
            model: model.n_joints(),
        });
    }
    let n = rec.len();
    let mut signals: Vec<(&'static str, usize)> =
        vec![("x_des", rec.x_des.len()), ("y_des", rec.y_des.len())];
    signals.extend(rec.q.iter().map(|q| ("q", q.len())));
    if rec.free_base() {
        signals.extend([
            ("base_x", rec.base_x.len()),
            ("base_y", rec.base_y.len()),
            ("base_angle", rec.base_angle.len()),
        ]);
    }
    match signals.into_iter().find(|(_, len)| *len < n) {
        Some((name, _)) => Err(MotionError::Short(name)),
        None => Ok(()),
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use spacearm_model::Mount;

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
