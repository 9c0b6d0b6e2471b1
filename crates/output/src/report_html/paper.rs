//! The animated section of `reproduce`'s report: the paper's comparisons side by side (Fig. 9
//! with Fig. 10, Fig. 12 with Fig. 13), the three releases into orbit, and any one case.

use spacearm_plot::animation::Motion;
use spacearm_sim::paper::{BeyondCase, PaperCase, Reproduction};

use super::{Group, Run, motion, section, title};
use crate::error::OutputError;

/// Every run of the reproduction (the paper's, then those beyond it) and the groups that play
/// them, as the section's HTML.
pub fn reproduce_section(rep: &Reproduction) -> Result<String, OutputError> {
    let all: Vec<&spacearm_sim::paper::Run> = rep.runs.iter().chain(&rep.beyond).collect();
    let motions: Vec<Motion> = all
        .iter()
        .map(|r| motion(&r.case, &r.record))
        .collect::<Result<_, _>>()?;
    let titles: Vec<String> = all.iter().map(|r| title(&r.case)).collect();
    let runs: Vec<Run> = all
        .iter()
        .zip(&motions)
        .zip(&titles)
        .map(|((r, m), t)| Run {
            name: &r.case.name,
            title: t,
            motion: m,
            record: &r.record,
            release_at: r.case.resolved.release.map(|rel| rel.at),
        })
        .collect();
    let index = |name: &str| runs.iter().position(|r| r.name == name);
    let pick = |names: &[&str]| -> Vec<usize> { names.iter().filter_map(|n| index(n)).collect() };
    use PaperCase::*;
    let releases: Vec<&str> = BeyondCase::RELEASES.iter().map(|c| c.name()).collect();
    let groups = vec![
        Group {
            title: "Fig. 9 and Fig. 10: the PID compensating 9.8 m/s², ground and orbit".into(),
            note: "In orbit the 9.8 m/s² compensation is a constant torque against a gravity \
                   that is not there: the joints settle off their references (claim C2), and \
                   every torque also turns and pushes the free base."
                .into(),
            runs: pick(&[Fig09PidGround.name(), Fig10PidSpace.name()]),
            pick: false,
        },
        Group {
            title: "Fig. 12 and Fig. 13: the fuzzy PID, ground and orbit".into(),
            note: "The gain plots show what the fuzzy system schedules at each instant.".into(),
            runs: pick(&[Fig12FuzzyGround.name(), Fig13FuzzySpace.name()]),
            pick: false,
        },
        Group {
            title: "Ground to orbit: three controllers through the release".into(),
            note: format!(
                "Bolted to the ground until {} s (dashed line on the plots), then free in orbit.",
                spacearm_sim::paper::RELEASE_AT
            ),
            runs: pick(&releases),
            pick: false,
        },
        Group {
            title: "Any case, alone".into(),
            note: "Pick a case of the paper or beyond it.".into(),
            runs: Vec::new(),
            pick: true,
        },
    ];
    Ok(section(
        "The arm in motion",
        "Each run replayed from its recorded time series, drawn to scale (link lengths and base \
         body from the arm's parameters): links, joints, the base body on a free base, the \
         desired path (dashed) and the traced end-effector path. Press a plot to move the arm \
         to that instant; the runs of a group share one clock.",
        &runs,
        &groups,
    ))
}
