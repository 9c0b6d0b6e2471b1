//! `spacearm reproduce`: the paper's section 4 with its own parameters, the verdict on each of
//! its claims, an ablation over the choices it leaves open, figures and a report.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Instant;

use anyhow::Context;
use clap::Args;
use rayon::prelude::*;
use serde_json::{Value, json};
use spacearm_sim::paper::{self, Claim, PaperResults, Variant, tracks_well};
use spacearm_sim::scenario::{Case, Resources, Scenario};
use spacearm_sim::{Metrics, Record};

use crate::charts::{self, Signal};
use crate::out_dir::OutputFolder;
use crate::output::{case_summary, write_json};
use crate::report;
use crate::simulate::{run_case, write_case};

#[derive(Args, Debug)]
pub struct ReproduceArgs {
    /// Output folder. Replaced only when every case has run and every file is written, and
    /// only if `spacearm reproduce` wrote it.
    #[arg(long, default_value = "out/reproduce")]
    out: PathBuf,
    /// Skip the PNG/SVG figures.
    #[arg(long)]
    no_plots: bool,
}

/// One line on stderr per finished step; rewritten in place on a terminal.
struct Progress {
    total: usize,
    done: Mutex<usize>,
    tty: bool,
}

impl Progress {
    fn new(total: usize) -> Self {
        Progress {
            total,
            done: Mutex::new(0),
            tty: std::io::stderr().is_terminal(),
        }
    }

    fn tick(&self, what: &str) {
        let mut done = self.done.lock().unwrap_or_else(|e| e.into_inner());
        *done += 1;
        if self.tty {
            eprint!("\r\x1b[2Kreproduce [{}/{}] {what}", *done, self.total);
            if *done == self.total {
                eprintln!();
            }
        } else {
            eprintln!("reproduce [{}/{}] {what}", *done, self.total);
        }
    }
}

/// A case of the paper, built and run.
pub struct Run {
    pub case: Case,
    pub record: Record,
    pub metrics: Metrics,
}

/// One row of the ablation table.
pub struct AblationRow {
    pub variant: Variant,
    /// (ground, space) metrics, or why the run failed.
    pub outcome: Result<(Metrics, Metrics), String>,
}

impl AblationRow {
    pub fn c3(&self) -> Option<bool> {
        self.outcome
            .as_ref()
            .ok()
            .map(|(g, s)| tracks_well(g).0 && tracks_well(s).0)
    }
}

fn build(s: &Scenario) -> anyhow::Result<Case> {
    let name = s.name.clone().unwrap_or_default();
    s.build(&name, &Resources::default())
        .with_context(|| format!("case {name}"))
}

fn run_ablation(ground: &Scenario, space: &Scenario, progress: &Progress) -> Vec<AblationRow> {
    paper::ablation_variants()
        .into_par_iter()
        .map(|variant| {
            let run = |base: &Scenario| -> Result<Metrics, String> {
                let mut s = base.clone();
                (variant.apply)(&mut s);
                let case = build(&s).map_err(|e| format!("{e:#}"))?;
                let rec = run_case(&case).map_err(|e| format!("{e:#}"))?;
                Ok(Metrics::of(&rec))
            };
            let outcome = run(ground).and_then(|g| run(space).map(|s| (g, s)));
            progress.tick(&format!("ablation {} = {}", variant.option, variant.value));
            AblationRow { variant, outcome }
        })
        .collect()
}

pub fn run(args: ReproduceArgs) -> anyhow::Result<()> {
    let started = Instant::now();
    let out = OutputFolder::claim(&args.out, "reproduce")?;
    let scenarios = paper::cases();
    let beyond_scenarios = paper::beyond_cases();
    let variants = paper::ablation_variants().len();
    let progress = Progress::new(
        scenarios.len() + beyond_scenarios.len() + variants + usize::from(!args.no_plots),
    );
    let run_all = |list: &[Scenario]| -> anyhow::Result<Vec<Run>> {
        list.par_iter()
            .map(|s| {
                let case = build(s)?;
                let record = run_case(&case)?;
                let metrics = Metrics::of(&record);
                progress.tick(&case.name);
                Ok(Run {
                    case,
                    record,
                    metrics,
                })
            })
            .collect()
    };
    let runs = run_all(&scenarios)?;
    let beyond = run_all(&beyond_scenarios)?;
    let by_name = |name: &str| {
        runs.iter()
            .find(|r| r.case.name == name)
            .with_context(|| format!("internal: case {name} missing"))
    };
    let results = PaperResults {
        pid_ground: &by_name("fig09-pid-ground")?.metrics,
        pid_space: &by_name("fig10-pid-space")?.metrics,
        fuzzy_ground: &by_name("fig12-fuzzy-ground")?.metrics,
        fuzzy_space: &by_name("fig13-fuzzy-space")?.metrics,
        fuzzy_g49: &by_name("fig14-fuzzy-ground-g4.9")?.metrics,
        fuzzy_g10: &by_name("fig15-fuzzy-ground-g1.0")?.metrics,
    };
    let claims = paper::judge(&results);
    // Variants start from the paper's scenarios as written, not the resolved ones: a resolved
    // scenario pins q(0) to the default branch's IK, which a variant may change.
    let scenario = |name: &str| {
        scenarios
            .iter()
            .find(|s| s.name.as_deref() == Some(name))
            .with_context(|| format!("internal: scenario {name} missing"))
    };
    let (ground, space) = (
        scenario("fig12-fuzzy-ground")?,
        scenario("fig13-fuzzy-space")?,
    );
    let ablation = run_ablation(ground, space, &progress);
    let gravity_load = paper::gravity_load(&by_name("fig12-fuzzy-ground")?.case)?;

    out.commit(|dir| {
        let write_all = |list: &[Run]| -> anyhow::Result<Vec<Vec<String>>> {
            list.par_iter()
                .map(|r| {
                    let sub = dir.join(&r.case.name);
                    std::fs::create_dir(&sub)
                        .with_context(|| format!("cannot create {}", sub.display()))?;
                    write_case(&sub, &r.case, &r.record, !args.no_plots)
                })
                .collect()
        };
        let figures = write_all(&runs)?;
        let beyond_figures = write_all(&beyond)?;
        let comparisons = if args.no_plots {
            Vec::new()
        } else {
            let figs = comparison_figures(&dir.join("figures"), &runs, &beyond)?;
            progress.tick("figures");
            figs
        };
        let summary = summary_json(&runs, &beyond, &claims, &ablation);
        write_json(&dir.join("summary.json"), &summary)?;
        let md = report::markdown(&report::Inputs {
            runs: &runs,
            figures: &figures,
            comparisons: &comparisons,
            claims: &claims,
            ablation: &ablation,
            gravity_load: &gravity_load,
            beyond: &beyond,
            beyond_figures: &beyond_figures,
        });
        std::fs::write(dir.join("report.html"), report::html(&md))
            .context("cannot write report.html")?;
        std::fs::write(dir.join("report.md"), md).context("cannot write report.md")?;
        Ok(())
    })?;
    let failed: Vec<&str> = claims.iter().filter(|c| !c.holds).map(|c| c.id).collect();
    eprintln!(
        "reproduce: {} cases, {} ablation variants, {} runs beyond the paper in {:.2} s -> {}/report.md; claims not holding: {}",
        runs.len(),
        variants,
        beyond.len(),
        started.elapsed().as_secs_f64(),
        args.out.display(),
        if failed.is_empty() {
            "none".to_string()
        } else {
            failed.join(", ")
        }
    );
    Ok(())
}

/// The cross-case figures: Fig. 11 (gains of the fuzzy cases), torques across environments,
/// and the end-effector paths.
fn comparison_figures(
    dir: &std::path::Path,
    runs: &[Run],
    beyond: &[Run],
) -> anyhow::Result<Vec<(String, String)>> {
    std::fs::create_dir(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    fn pick<'a>(runs: &'a [Run], names: &[&'static str]) -> Vec<(&'static str, &'a Record)> {
        names
            .iter()
            .filter_map(|n| {
                runs.iter()
                    .find(|r| r.case.name == *n)
                    .map(|r| (*n, &r.record))
            })
            .collect()
    }
    let fuzzy = pick(runs, &["fig12-fuzzy-ground", "fig13-fuzzy-space"]);
    let gs = pick(
        runs,
        &[
            "fig12-fuzzy-ground",
            "fig14-fuzzy-ground-g4.9",
            "fig15-fuzzy-ground-g1.0",
            "fig13-fuzzy-space",
        ],
    );
    let pid = pick(runs, &["fig09-pid-ground", "fig10-pid-space"]);
    // Ground and orbit anchor the task frame at different world points (joint 1 starts at the
    // origin on the ground, 0.5 m above the base centroid in orbit): compare in the task frame.
    let task_frame: Vec<(&str, Record)> = [
        "fig09-pid-ground",
        "fig10-pid-space",
        "fig12-fuzzy-ground",
        "fig13-fuzzy-space",
    ]
    .iter()
    .filter_map(|n| runs.iter().find(|r| r.case.name == *n))
    .map(|r| {
        (
            r.case.name.as_str(),
            in_task_frame(
                &r.record,
                r.case.reference.anchor,
                r.case.reference.anchor_angle,
            ),
        )
    })
    .collect();
    let all: Vec<(&str, &Record)> = task_frame.iter().map(|(n, r)| (*n, r)).collect();
    // (file stem, caption in the report, chart title, what to draw)
    let released = pick(
        beyond,
        &[
            "beyond-release-pid",
            "beyond-release-fuzzy",
            "beyond-release-adaptive",
        ],
    );
    let release_at = beyond
        .iter()
        .find_map(|r| r.case.resolved.release.map(|r| r.at));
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

/// The end-effector signals of a record expressed in the task frame (origin at joint 1's
/// starting position, axes along the base's starting attitude).
fn in_task_frame(rec: &Record, anchor: nalgebra::Vector2<f64>, angle: f64) -> Record {
    let (s, c) = (-angle).sin_cos();
    let map = |x: &[f64], y: &[f64]| -> (Vec<f64>, Vec<f64>) {
        x.iter()
            .zip(y)
            .map(|(&x, &y)| {
                let (dx, dy) = (x - anchor.x, y - anchor.y);
                (c * dx - s * dy, s * dx + c * dy)
            })
            .unzip()
    };
    let mut out = rec.clone();
    (out.x, out.y) = map(&rec.x, &rec.y);
    (out.x_des, out.y_des) = map(&rec.x_des, &rec.y_des);
    out
}

fn summary_json(runs: &[Run], beyond: &[Run], claims: &[Claim], ablation: &[AblationRow]) -> Value {
    let default_c3 = ablation.first().and_then(AblationRow::c3);
    json!({
        "cases": runs.iter().map(|r| case_summary(&r.case, &r.metrics, &format!("{0}/{0}.csv", r.case.name))).collect::<Vec<_>>(),
        "claims": claims,
        "beyond": beyond.iter().map(|r| case_summary(&r.case, &r.metrics, &format!("{0}/{0}.csv", r.case.name))).collect::<Vec<_>>(),
        "ablation": ablation.iter().map(|row| {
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
