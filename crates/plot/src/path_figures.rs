//! The figures of a run's motion in its world: the end-effector path (the plane of a planar
//! arm, or the top x–y, front x–z and side y–z views of a tree's 3D path) and the drift of a
//! free base (its position, and its attitude: the planar angle θ0, or the angle a tree's base has
//! turned since the start). Joint figures are per joint and the same for every arm.

use spacearm_sim::Record;

use crate::figure::{Marker, MarkerShape, Panel, Series, Stroke};
use crate::lap::one_lap_of;
use crate::palette::{self, DESIRED, START};

/// The coordinate series of a record by axis index: (desired, actual).
fn axis(record: &Record, i: usize) -> (&[f64], &[f64]) {
    match i {
        0 => (&record.x_des, &record.x),
        1 => (&record.y_des, &record.y),
        _ => (&record.z_des, &record.z),
    }
}

const NAMES: [&str; 3] = ["x (m)", "y (m)", "z (m)"];

/// One orthographic view: horizontal axis `h`, vertical axis `v`; the desired path's first
/// `lap` points (one lap of a periodic path, see [`one_lap_of`]).
fn view(
    record: &Record,
    (h, v): (usize, usize),
    lap: usize,
    release: Option<(usize, &str)>,
) -> Panel {
    let mut p = Panel::xy();
    p.x_label = NAMES[h].into();
    p.y_label = NAMES[v].into();
    let ((hd, ha), (vd, va)) = (axis(record, h), axis(record, v));
    p.series.push(
        Series::xy(
            &hd[..lap.min(hd.len())],
            &vd[..lap.min(vd.len())],
            DESIRED,
            Stroke::Dashed,
        )
        .label("desired"),
    );
    p.series
        .push(Series::xy(ha, va, palette::joint(0), Stroke::Solid).label("actual"));
    if let (Some(&a), Some(&b)) = (ha.first(), va.first()) {
        p.markers.push(Marker {
            at: (a, b),
            colour: START,
            shape: MarkerShape::Circle,
            label: Some("start".into()),
        });
    }
    if let Some((k, label)) = release
        && let (Some(&a), Some(&b)) = (ha.get(k), va.get(k))
    {
        p.markers.push(Marker {
            at: (a, b),
            colour: palette::run(1),
            shape: MarkerShape::Diamond,
            label: Some(label.into()),
        });
    }
    p
}

/// The end-effector path: the plane (x–y) of a planar run, or the top (x–y), front (x–z) and
/// side (y–z) views of a 3D one; `release` is the sample of a release and its label, marked in
/// each.
pub fn path_views(record: &Record, release: Option<(usize, &str)>) -> Vec<Panel> {
    let mut desired = vec![record.x_des.as_slice(), record.y_des.as_slice()];
    let views: &[(usize, usize)] = if record.spatial() {
        desired.push(record.z_des.as_slice());
        &[(0, 1), (0, 2), (1, 2)]
    } else {
        &[(0, 1)]
    };
    let lap = one_lap_of(&desired);
    views
        .iter()
        .map(|hv| view(record, *hv, lap, release))
        .collect()
}

/// The angle turned from the first attitude to attitude k (unit quaternions, scalar last).
fn turned(first: [f64; 4], q: [f64; 4]) -> f64 {
    let dot: f64 = first.iter().zip(&q).map(|(a, b)| a * b).sum();
    2.0 * dot.abs().min(1.0).acos()
}

/// A free base: its position, and its attitude (the planar angle θ0, or the angle a 3D base
/// has turned since t = 0).
pub fn base_panels(record: &Record) -> Vec<Panel> {
    let t = &record.t;
    let mut axes = vec![("base x", &record.base_x), ("base y", &record.base_y)];
    if record.spatial() {
        axes.push(("base z", &record.base_z));
    }
    let mut pos = Panel::time("base position (m)");
    for (i, (name, v)) in axes.into_iter().enumerate() {
        pos.series
            .push(Series::time(t, v, palette::run(i), Stroke::Solid).label(name));
    }
    let att = if record.spatial() {
        let first = record
            .base_quat
            .first()
            .copied()
            .unwrap_or([0.0, 0.0, 0.0, 1.0]);
        let angle: Vec<f64> = record.base_quat.iter().map(|q| turned(first, *q)).collect();
        let mut att = Panel::time("base attitude: angle turned (rad)");
        att.series
            .push(Series::time(t, &angle, palette::run(3), Stroke::Solid).label("rotation"));
        att
    } else {
        let mut att = Panel::time("base attitude θ0 (rad)");
        att.series.push(
            Series::time(t, &record.base_angle, palette::run(2), Stroke::Solid).label("base θ0"),
        );
        att
    };
    vec![pos, att]
}
