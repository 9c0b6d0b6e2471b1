//! Everything `spacearm reproduce` writes (and `spacearm.reproduce(out=…)` in Python): a folder
//! per case, the cross-case figures, the study, `summary.json`, `report.md` and `report.html`.

use std::path::Path;

use rayon::prelude::*;
use serde_json::{Value, json};
use spacearm_sim::Record;
use spacearm_sim::paper::{self, AblationRow, BeyondCase, PaperCase, Reproduction, Run};

use crate::case::write_case;
use crate::charts::{self, Signal};
use crate::error::OutputError;
use crate::files::{case_summary, create_dir, write_json, write_text};
use crate::report;

/// Every file of the reproduction into `dir`: a folder per case, the cross-case figures,
/// `summary.json`, `report.md` and `report.html`.
/// `figures_drawn` is called once the cross-case figures are written (never without `plots`).
pub fn write_reproduction(
    dir: &Path,
    rep: &Reproduction,
    plots: bool,
    figures_drawn: &dyn Fn(),
) -> Result<(), OutputError> {
    let write_runs = |list: &[Run]| -> Result<Vec<Vec<String>>, OutputError> {
        list.par_iter()
            .map(|r| {
                let sub = dir.join(&r.case.name);
                create_dir(&sub)?;
                write_case(&sub, &r.case, &r.record, plots)
            })
            .collect()
    };
    let figures = write_runs(&rep.runs)?;
    let beyond_figures = write_runs(&rep.beyond)?;
    let comparisons = if plots {
        let figs = comparison_figures(&dir.join("figures"), rep)?;
        figures_drawn();
        figs
    } else {
        Vec::new()
    };
    let study_dir = dir.join("study");
    create_dir(&study_dir)?;
    crate::study::write_study(&study_dir, &rep.study, &rep.study_presets, plots)?;
    write_json(&dir.join("summary.json"), &summary_json(rep))?;
    let md = paper::report::markdown(&paper::report::Inputs {
        rep,
        figures: &figures,
        comparisons: &comparisons,
        beyond_figures: &beyond_figures,
        study_figure: (plots && !rep.study.releases.is_empty())
            .then_some("study/errors-through-release.png"),
    });
    let motion = crate::report_html::reproduce_section(rep)?;
    write_text(&dir.join("report.html"), report::html(&md, &motion))?;
    write_text(&dir.join("report.md"), md)
}

/// The cross-case figures: Fig. 11 (gains of the fuzzy cases), torques across environments,
/// and the end-effector paths.
fn comparison_figures(
    dir: &Path,
    rep: &Reproduction,
) -> Result<Vec<(String, String)>, OutputError> {
    create_dir(dir)?;
    let pick = |cases: &[PaperCase]| -> Vec<(&'static str, &Record)> {
        cases
            .iter()
            .map(|c| (c.name(), &rep.run(*c).record))
            .collect()
    };
    use PaperCase::*;
    let fuzzy = pick(&[Fig12FuzzyGround, Fig13FuzzySpace]);
    let gs = pick(&[
        Fig12FuzzyGround,
        Fig14FuzzyG49,
        Fig15FuzzyG10,
        Fig13FuzzySpace,
    ]);
    let pid = pick(&[Fig09PidGround, Fig10PidSpace]);
    let task_frame = task_frame_runs(rep);
    let all: Vec<(&str, &Record)> = task_frame.iter().map(|(n, r)| (*n, r)).collect();
    // (file stem, caption in the report, chart title, what to draw)
    let released: Vec<(&'static str, &Record)> = BeyondCase::RELEASES
        .iter()
        .map(|c| (c.name(), &rep.beyond_run(*c).record))
        .collect();
    let jobs: [(&str, &str, &str, Chart); 9] = [
        (
            "fig11-kp",
            "Fig. 11: kp scheduled by the fuzzy system",
            "Fig. 11 (a): kp of the fuzzy PID, ground vs space",
            Chart::Runs(Signal::Kp, &fuzzy),
        ),
        (
            "fig11-ki",
            "Fig. 11: ki scheduled by the fuzzy system",
            "Fig. 11 (b): ki of the fuzzy PID, ground vs space",
            Chart::Runs(Signal::Ki, &fuzzy),
        ),
        (
            "fig11-kd",
            "Fig. 11: kd scheduled by the fuzzy system",
            "Fig. 11 (c): kd of the fuzzy PID, ground vs space",
            Chart::Runs(Signal::Kd, &fuzzy),
        ),
        (
            "torques-by-gravity",
            "Fuzzy PID torques at g = 9.8, 4.9, 1.0 m/s² and in orbit",
            "Fuzzy PID joint torques: g = 9.8, 4.9, 1.0 m/s² and orbit",
            Chart::Runs(Signal::Tau, &gs),
        ),
        (
            "errors-by-gravity",
            "Fuzzy PID joint errors at g = 9.8, 4.9, 1.0 m/s² and in orbit",
            "Fuzzy PID joint errors: g = 9.8, 4.9, 1.0 m/s² and orbit",
            Chart::Runs(Signal::Error, &gs),
        ),
        (
            "pid-errors",
            "PID with 9.8 m/s² gravity compensation: joint errors, ground vs orbit",
            "PID + gravity compensation: joint errors, ground vs orbit",
            Chart::Runs(Signal::Error, &pid),
        ),
        (
            "paths",
            "End-effector paths of the PID and fuzzy PID, ground and orbit",
            "End-effector paths in the task frame (joint 1 starts at the origin) against eq. (9)",
            Chart::Paths(&all),
        ),
        (
            "release-errors",
            "Beyond the paper: joint errors through a ground-to-orbit release at 10 s",
            "Joint errors, bolted to the ground for 10 s then released into orbit",
            Chart::Released(Signal::Error, &released),
        ),
        (
            "release-torques",
            "Beyond the paper: joint torques through a ground-to-orbit release at 10 s",
            "Joint torques, bolted to the ground for 10 s then released into orbit",
            Chart::Released(Signal::Tau, &released),
        ),
    ];
    draw_all(dir, &jobs)
}

/// The PID and fuzzy PID runs, ground and orbit, in the task frame. Ground and orbit anchor it
/// at different world points (joint 1 starts at the origin on the ground, 0.5 m above the base
/// centroid in orbit), so paths compare there.
fn task_frame_runs(rep: &Reproduction) -> Vec<(&'static str, Record)> {
    use PaperCase::*;
    [
        Fig09PidGround,
        Fig10PidSpace,
        Fig12FuzzyGround,
        Fig13FuzzySpace,
    ]
    .iter()
    .map(|c| {
        let r = rep.run(*c);
        let reference = &r.case.reference;
        let moved = r
            .record
            .in_task_frame(reference.anchor, reference.anchor_angle);
        (c.name(), moved)
    })
    .collect()
}

/// Draw each (file stem, caption, title, chart) in parallel; the report's (path, caption)s.
fn draw_all(
    dir: &Path,
    jobs: &[(&str, &str, &str, Chart)],
) -> Result<Vec<(String, String)>, OutputError> {
    let release_at = Some(paper::RELEASE_AT);
    jobs.par_iter()
        .map(|(stem, caption, title, chart)| {
            match chart {
                Chart::Runs(signal, runs) => {
                    charts::compare_runs(dir, stem, title, *signal, runs, None)?
                }
                Chart::Released(signal, runs) => {
                    charts::compare_runs(dir, stem, title, *signal, runs, release_at)?
                }
                Chart::Paths(runs) => charts::compare_paths(dir, stem, title, runs)?,
            };
            Ok((format!("figures/{stem}.png"), caption.to_string()))
        })
        .collect()
}

/// A cross-case figure: one signal over several runs, or their end-effector paths.
enum Chart<'a> {
    Runs(Signal, &'a [(&'static str, &'a Record)]),
    /// The same through a ground-to-orbit release, marked on the plots.
    Released(Signal, &'a [(&'static str, &'a Record)]),
    Paths(&'a [(&'a str, &'a Record)]),
}

/// The reproduction's `summary.json`: every case, the claims, the runs beyond the paper, the
/// study and the ablation.
pub fn summary_json(rep: &Reproduction) -> Value {
    let default_c3 = rep.ablation.first().and_then(AblationRow::c3);
    let cases = |runs: &[Run]| -> Vec<Value> {
        runs.iter()
            .map(|r| case_summary(&r.case, &r.metrics, &format!("{0}/{0}.csv", r.case.name)))
            .collect()
    };
    json!({
        "cases": cases(&rep.runs),
        "claims": rep.claims,
        "beyond": cases(&rep.beyond),
        "study": crate::study::summary(&rep.study, &rep.study_presets),
        "ablation": rep.ablation.iter().map(|row| {
            let mut v = json!({
                "option": row.variant.option,
                "value": row.variant.value,
                "note": row.variant.note,
            });
            let o = v.as_object_mut().expect("object");
            match &row.outcome {
                Ok((g, s)) => {
                    o.insert("c3_holds".into(), json!(row.c3()));
                    o.insert("changes_c3".into(), json!(row.c3() != default_c3));
                    o.insert("ground".into(), json!({"rms_joint_error": g.rms_joint_error, "final_joint_error": g.final_joint_error, "rms_torque": g.rms_torque}));
                    o.insert("space".into(), json!({"rms_joint_error": s.rms_joint_error, "final_joint_error": s.final_joint_error, "rms_torque": s.rms_torque}));
                }
                Err(e) => {
                    o.insert("error".into(), json!(e));
                }
            }
            v
        }).collect::<Vec<_>>(),
    })
}
