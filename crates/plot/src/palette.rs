//! The fixed palette every figure uses, so that a run or a joint keeps its colour across
//! figures and commands.

use crate::figure::Colour;

/// Desired (reference) lines.
pub const DESIRED: Colour = Colour::rgb(0, 0, 0);
/// Start markers: white with a black rim, a colour no data line uses.
pub const START: Colour = Colour::rgb(255, 255, 255);
/// Event lines and labels (a release).
pub const EVENT: Colour = Colour::rgb(68, 68, 68);
/// Text.
pub const TEXT: Colour = Colour::rgb(0, 0, 0);
/// The tag beside a title.
pub const TAG: Colour = Colour::rgb(110, 110, 110);
/// The page.
pub const BACKGROUND: Colour = Colour::rgb(255, 255, 255);

/// Joint colours: joint 1 blue, joint 2 red, then green and purple, then the rest of "tab10",
/// ten distinct colours in all, so that a 7-joint arm has no two joints alike. The animated
/// report takes its colours from here too.
pub const JOINTS: [Colour; 10] = [
    Colour::rgb(31, 119, 180),
    Colour::rgb(214, 39, 40),
    Colour::rgb(44, 160, 44),
    Colour::rgb(148, 103, 189),
    Colour::rgb(255, 127, 14),
    Colour::rgb(140, 86, 75),
    Colour::rgb(227, 119, 194),
    Colour::rgb(127, 127, 127),
    Colour::rgb(188, 189, 34),
    Colour::rgb(23, 190, 207),
];

/// Run (and series) colours, the familiar "tab10" order.
pub const RUNS: [Colour; 10] = [
    Colour::rgb(31, 119, 180),
    Colour::rgb(255, 127, 14),
    Colour::rgb(44, 160, 44),
    Colour::rgb(214, 39, 40),
    Colour::rgb(148, 103, 189),
    Colour::rgb(140, 86, 75),
    Colour::rgb(227, 119, 194),
    Colour::rgb(127, 127, 127),
    Colour::rgb(188, 189, 34),
    Colour::rgb(23, 190, 207),
];

/// The colour of joint `j` (0-based), [`JOINTS`] repeating after ten.
pub fn joint(j: usize) -> Colour {
    JOINTS[j % JOINTS.len()]
}

/// The colour of run or series `k` (0-based), [`RUNS`] repeating after ten.
pub fn run(k: usize) -> Colour {
    RUNS[k % RUNS.len()]
}

/// Stops of the sequential scale of heat maps: dark blue, teal, green-yellow, orange, dark red,
/// interpolated linearly in sRGB between them (as an SVG gradient is).
pub const HEAT_STOPS: [(f64, Colour); 5] = [
    (0.0, Colour::rgb(35, 55, 135)),
    (0.3, Colour::rgb(35, 145, 160)),
    (0.55, Colour::rgb(150, 205, 95)),
    (0.8, Colour::rgb(245, 160, 45)),
    (1.0, Colour::rgb(165, 25, 35)),
];

/// The sequential scale at `t` in [0, 1] (clamped; NaN is the low end).
pub fn heat(t: f64) -> Colour {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let i = HEAT_STOPS
        .iter()
        .rposition(|s| s.0 <= t)
        .unwrap_or(0)
        .min(HEAT_STOPS.len() - 2);
    let ((t0, a), (t1, b)) = (HEAT_STOPS[i], HEAT_STOPS[i + 1]);
    let u = (t - t0) / (t1 - t0);
    let mix = |x: u8, y: u8| (f64::from(x) + (f64::from(y) - f64::from(x)) * u).round() as u8;
    Colour::rgb(mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heat_scale_runs_through_its_stops_and_clamps() {
        for (t, c) in HEAT_STOPS {
            assert_eq!(heat(t), c);
        }
        assert_eq!(heat(-3.0), HEAT_STOPS[0].1);
        assert_eq!(heat(f64::NAN), HEAT_STOPS[0].1);
        assert_eq!(heat(7.0), HEAT_STOPS[4].1);
        // Half-way between the first two stops.
        assert_eq!(heat(0.15), Colour::rgb(35, 100, 148));
    }

    #[test]
    fn colours_cycle() {
        assert_eq!(joint(10), joint(0));
        assert_eq!(run(10), run(0));
        assert_ne!(run(1), run(0));
        assert_eq!(Colour::rgb(31, 119, 180).hex(), "#1f77b4");
    }

    /// A 7-joint arm (the URDF spacecraft) repeated joint 1's colour on joint 5 before.
    #[test]
    fn the_joints_of_a_seven_joint_arm_have_distinct_colours() {
        let c: Vec<Colour> = (0..10).map(joint).collect();
        for (i, a) in c.iter().enumerate() {
            assert!(c[..i].iter().all(|b| b != a), "joint {} repeats", i + 1);
        }
    }
}
