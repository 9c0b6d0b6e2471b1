//! The data a report page embeds: each run's [`Motion`] and time plots as JSON, every series
//! quantised to 16 bits over its own range and written in base64 (about 2.7 bytes a value; a
//! constant series is one number). The error of a value is at most its series' range / 131070:
//! 0.03 mm over a 4 m workspace.

use serde_json::{Value, json};
use spacearm_plot::animation::Motion;
use spacearm_plot::lap::one_lap_of;
use spacearm_plot::palette;
use spacearm_sim::Record;

/// One run as a report page shows it.
pub struct Run<'a> {
    /// The case's name (its folder).
    pub name: &'a str,
    /// What the page shows above the run.
    pub title: &'a str,
    /// The arm's points over the run.
    pub motion: &'a Motion,
    /// The time series the plots are drawn from.
    pub record: &'a Record,
    /// Time of a ground-to-orbit release, s.
    pub release_at: Option<f64>,
}

/// A panel of runs played together on one clock (side by side when there are several).
pub struct Group {
    /// The group's heading.
    pub title: String,
    /// A sentence under the heading (empty for none).
    pub note: String,
    /// Indices into the page's runs.
    pub runs: Vec<usize>,
    /// Show one run at a time, picked from every run of the page (the runs above are ignored).
    pub pick: bool,
}

/// A series of `values` at the kept `rows`, quantised.
pub fn channel(values: impl Iterator<Item = f64>) -> Value {
    let v: Vec<f64> = values
        .map(|x| if x.is_finite() { x } else { 0.0 })
        .collect();
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if v.is_empty() || hi - lo <= 0.0 || !(hi - lo).is_finite() {
        return json!({ "c": if v.is_empty() { 0.0 } else { lo } });
    }
    let step = (hi - lo) / 65535.0;
    let mut bytes = Vec::with_capacity(2 * v.len());
    for x in &v {
        let u = ((x - lo) / step).round().clamp(0.0, 65535.0) as u16;
        bytes.extend(u.to_le_bytes());
    }
    json!({ "o": lo, "s": step, "b": base64(&bytes) })
}

/// Times: `{t0, dt}` when uniform (to 1e-9 of the span, as control instants are), else a
/// quantised [`channel`].
pub fn times(t: &[f64]) -> Value {
    if let [t0, t1, ..] = *t {
        let dt = t1 - t0;
        let span = (t[t.len() - 1] - t0).abs().max(dt.abs());
        let uniform = t
            .iter()
            .enumerate()
            .all(|(k, &tk)| (tk - (t0 + k as f64 * dt)).abs() <= 1e-9 * span);
        if uniform && dt > 0.0 {
            return json!({ "t0": t0, "dt": dt });
        }
    }
    channel(t.iter().copied())
}

/// Standard base64 with padding.
pub fn base64(bytes: &[u8]) -> String {
    const ABC: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(ABC[((n >> (18 - 6 * i)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// One run's JSON: time, every point's coordinates, the desired end effector, the skeleton and
/// the time plots (errors, torques, the controller's gains and other signals).
pub fn run_json(run: &Run) -> Value {
    let m = run.motion;
    let points: Vec<Value> = (0..m.skeleton.names.len())
        .map(|i| {
            let axes: Vec<Value> = (0..m.dims)
                .map(|a| channel(m.points.iter().map(|p| p[i][a])))
                .collect();
            Value::Array(axes)
        })
        .collect();
    let desired: Vec<Value> = (0..m.dims)
        .map(|a| channel(m.desired.iter().map(|p| p[a])))
        .collect();
    let s = &m.skeleton;
    json!({
        "name": run.name,
        "title": run.title,
        "release": run.release_at,
        "dims": m.dims,
        "n": m.len(),
        "stride": m.rows.get(1).map_or(1, |r| r - m.rows[0]),
        "t": times(&m.t),
        "points": points,
        "desired": desired,
        "lap": desired_lap(run),
        "skeleton": {
            "names": s.names, "links": s.links, "joints": s.joints,
            "bodies": s.bodies, "mounts": s.mounts, "anchors": s.anchors,
            "ee": s.end_effector,
        },
        "plots": plots(run),
    })
}

/// How many kept samples of the desired path to draw: one lap of a periodic path (a two-lap
/// circle drawn twice fills the gaps of its own dashes), found on the record's every sample
/// (so whatever the stride) and closed at the first kept sample at or past the lap's end.
fn desired_lap(run: &Run) -> usize {
    let (m, r) = (run.motion, run.record);
    let axes: Vec<&[f64]> = [&r.x_des, &r.y_des, &r.z_des]
        .into_iter()
        .map(Vec::as_slice)
        .filter(|a| !a.is_empty())
        .collect();
    let covered = m
        .rows
        .last()
        .is_some_and(|&last| axes.len() >= m.dims.min(2) && axes.iter().all(|a| a.len() > last));
    if !covered {
        // A motion without its record (tests): the kept samples themselves.
        let kept: Vec<Vec<f64>> = (0..m.dims)
            .map(|a| m.desired.iter().map(|p| p[a]).collect())
            .collect();
        let kept: Vec<&[f64]> = kept.iter().map(Vec::as_slice).collect();
        return one_lap_of(&kept);
    }
    let closing = one_lap_of(&axes).saturating_sub(1);
    m.rows
        .iter()
        .position(|&row| row >= closing)
        .map_or(m.len(), |i| i + 1)
}

/// The time plots of a run: one per per-joint signal (a line per joint) and per scalar signal.
fn plots(run: &Run) -> Vec<Value> {
    let rows = &run.motion.rows;
    let r = run.record;
    let at = |v: &[f64]| channel(rows.iter().map(|&k| v.get(k).copied().unwrap_or(f64::NAN)));
    let joint_plot = |id: &str, label: &str, series: &[Vec<f64>]| {
        let lines: Vec<Value> = series
            .iter()
            .enumerate()
            .map(|(j, v)| json!({ "label": format!("joint {}", j + 1), "v": at(v) }))
            .collect();
        json!({ "id": id, "label": label, "lines": lines })
    };
    let mut out = vec![
        joint_plot("e", "joint error e (rad)", &r.e),
        joint_plot("tau", "joint torque τ (N·m)", &r.tau),
    ];
    for s in &r.joint_signals {
        out.push(joint_plot(s.name, &format!("gain {}", s.name), &s.values));
    }
    for s in &r.signals {
        let line = json!({ "label": s.name, "v": at(&s.values) });
        out.push(json!({ "id": s.name, "label": s.name, "lines": [line] }));
    }
    // A plot with nothing to draw (a record without joints) is left out.
    out.retain(|p| p["lines"].as_array().is_some_and(|l| !l.is_empty()));
    out
}

/// The page's data: its runs and the groups that play them.
pub fn page_json(runs: &[Run], groups: &[Group]) -> String {
    let groups: Vec<Value> = groups
        .iter()
        .map(|g| json!({ "title": g.title, "note": g.note, "runs": g.runs, "pick": g.pick }))
        .collect();
    // The joints' colours are the figures' (one palette, enough colours for 7 joints and more).
    let colors: Vec<String> = palette::JOINTS.iter().map(|c| c.hex()).collect();
    let v = json!({
        "runs": runs.iter().map(run_json).collect::<Vec<_>>(),
        "groups": groups,
        "colors": colors,
    });
    // Inside <script>: no "</" may appear, and JSON allows "\/" for "/".
    v.to_string().replace("</", "<\\/")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_the_rfc_vectors() {
        for (raw, enc) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(raw.as_bytes()), enc);
        }
    }

    #[test]
    fn channels_read_back_within_half_a_step_and_constants_are_one_number() {
        let v: Vec<f64> = (0..300).map(|i| (i as f64 * 0.1).sin() * 3.0).collect();
        let c = channel(v.iter().copied());
        let (o, s) = (c["o"].as_f64().unwrap(), c["s"].as_f64().unwrap());
        let b = c["b"].as_str().unwrap();
        assert_eq!(b.len(), (2 * v.len()).div_ceil(3) * 4);
        // Decode as the page does.
        let abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        let mut bits = Vec::new();
        for ch in b.chars().filter(|&c| c != '=') {
            bits.push(abc.find(ch).unwrap() as u32);
        }
        let mut bytes = Vec::new();
        for q in bits.chunks(4) {
            let n = q
                .iter()
                .enumerate()
                .fold(0, |n, (i, &x)| n | (x << (18 - 6 * i)));
            bytes.extend([(n >> 16) as u8, (n >> 8) as u8, n as u8]);
        }
        for (i, x) in v.iter().enumerate() {
            let u = u16::from_le_bytes([bytes[2 * i], bytes[2 * i + 1]]);
            assert!((o + s * f64::from(u) - x).abs() <= s / 2.0 + 1e-12);
        }
        assert_eq!(channel([2.5, 2.5].into_iter()), json!({ "c": 2.5 }));
        assert_eq!(channel(std::iter::empty()), json!({ "c": 0.0 }));
    }

    #[test]
    fn uniform_times_are_two_numbers() {
        let t: Vec<f64> = (0..1001).map(|k| k as f64 * 0.02).collect();
        assert_eq!(times(&t), json!({ "t0": 0.0, "dt": 0.02 }));
        let mut bent = t.clone();
        bent[500] += 1e-3;
        assert!(times(&bent).get("b").is_some());
        assert!(times(&[1.0]).get("c").is_some());
    }

    /// A circle of period 10 s run for 15 s, 1501 rows kept every 3rd: one lap closes at row
    /// 1000, which no kept sample hits; drawn to the first kept one past it (row 1002).
    #[test]
    fn the_desired_path_of_a_repeating_run_is_one_lap_whatever_the_stride() {
        use spacearm_plot::animation::Skeleton;
        let n = 1501;
        let (x, y): (Vec<f64>, Vec<f64>) = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 1000.0;
                (0.85 + 0.28 * a.cos(), 0.28 * a.sin())
            })
            .unzip();
        let record = Record {
            x_des: x.clone(),
            y_des: y.clone(),
            ..Record::default()
        };
        let rows: Vec<usize> = (0..n).step_by(3).collect();
        let motion = Motion {
            t: rows.iter().map(|&k| k as f64 * 0.01).collect(),
            desired: rows.iter().map(|&k| [x[k], y[k], 0.0]).collect(),
            points: rows.iter().map(|&k| vec![[x[k], y[k], 0.0]]).collect(),
            rows,
            skeleton: Skeleton {
                names: vec!["end effector".into()],
                links: vec![],
                mounts: vec![],
                joints: vec![],
                anchors: vec![],
                bodies: vec![],
                end_effector: 0,
            },
            dims: 2,
        };
        let run = Run {
            name: "circle",
            title: "circle",
            motion: &motion,
            record: &record,
            release_at: None,
        };
        assert_eq!(run_json(&run)["lap"], 335);
        assert_eq!(motion.rows[334], 1002);
        // Less than a lap: all of it.
        let short = Record {
            x_des: x[..900].to_vec(),
            y_des: y[..900].to_vec(),
            ..Record::default()
        };
        let m = Motion {
            rows: motion.rows[..300].to_vec(),
            t: motion.t[..300].to_vec(),
            desired: motion.desired[..300].to_vec(),
            points: motion.points[..300].to_vec(),
            ..motion.clone()
        };
        let run = Run {
            motion: &m,
            record: &short,
            ..run
        };
        assert_eq!(run_json(&run)["lap"], 300);
    }

    #[test]
    fn the_json_never_closes_its_script() {
        let groups = [Group {
            title: "a </script> b".into(),
            note: String::new(),
            runs: vec![],
            pick: false,
        }];
        let j = page_json(&[], &groups);
        assert!(!j.contains("</"));
        let back: Value = serde_json::from_str(&j).unwrap();
        assert_eq!(back["groups"][0]["title"], "a </script> b");
    }
}
