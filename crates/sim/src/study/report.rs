//! The study's tables and the text that states its verdicts (plain strings; the caller writes
//! them as CSV or Markdown).

use super::{Environment, Evaluation, Presets, Variant, Verdict};
use crate::paper::TRACK_TOLERANCE;

/// Per-joint values with one decimal, as the paper's report writes them.
fn pair(v: &[f64]) -> String {
    crate::markdown::list(v, 1)
}

/// Columns of the table of nominal runs.
pub fn table_columns() -> Vec<String> {
    [
        "controller",
        "model-free",
        "environment",
        "RMS e (rad)",
        "final e (rad)",
        "peak e (rad)",
        "peak τ (N·m)",
        "RMS τ (N·m)",
        "sign changes/s",
        "saturated",
        "tracks well",
    ]
    .map(String::from)
    .to_vec()
}

/// One row per contender and environment, nominal plant.
pub fn table_rows(ev: &Evaluation) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    for &c in &ev.contenders {
        for env in Environment::ALL {
            let row = ev.row(c, env, Variant::Nominal);
            let head = vec![
                c.description().to_string(),
                yes_no(c.model_free()),
                env.name().to_string(),
            ];
            let tail = match &row.score {
                Ok(s) => vec![
                    format!("{:.4}", s.rms_error),
                    format!("{:.4}", s.final_error),
                    format!("{:.4}", s.peak_error),
                    pair(&s.peak_torque),
                    pair(&s.rms_torque),
                    format!("{:.1}", s.sign_changes_per_s),
                    format!("{:.0} %", 100.0 * s.saturated),
                    yes_no(s.tracks_well()),
                ],
                Err(e) => {
                    let mut v = vec![format!("failed: {e}")];
                    v.resize(7, String::new());
                    v.push("no".into());
                    v
                }
            };
            rows.push([head, tail].concat());
        }
    }
    rows
}

fn yes_no(b: bool) -> String {
    if b { "yes" } else { "no" }.to_string()
}

/// Columns of the robustness table.
pub fn robustness_columns() -> Vec<String> {
    let mut v = vec!["controller".to_string(), "environment".to_string()];
    v.extend(Variant::ALL.iter().map(|v| v.name().to_string()));
    v
}

/// Per contender, environment and variant: max(RMS, final) error, marked with ✗ where it
/// exceeds the tolerance (or the run failed).
pub fn robustness_rows(ev: &Evaluation) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    for &c in &ev.contenders {
        for env in Environment::ALL {
            let mut row = vec![c.description().to_string(), env.name().to_string()];
            for v in Variant::ALL {
                let mark = if ev.feasible(env, v) { "✗" } else { "†" };
                row.push(match &ev.row(c, env, v).score {
                    Ok(s) if s.tracks_well() => format!("{:.4}", s.rms_error.max(s.final_error)),
                    Ok(s) => format!("{:.4} {mark}", s.rms_error.max(s.final_error)),
                    Err(_) => format!("failed {mark}"),
                });
            }
            rows.push(row);
        }
    }
    rows
}

/// The verdicts in words, one line each.
pub fn verdict_lines(verdicts: &[Verdict]) -> Vec<String> {
    verdicts
        .iter()
        .map(|v| {
            let kind = if v.model_free {
                "model-free"
            } else {
                "model-based"
            };
            let nominal = if v.tracks_everywhere {
                "tracks well on the ground, in orbit and through the release".to_string()
            } else {
                let envs: Vec<&str> = v.fails_in.iter().map(|e| e.name()).collect();
                format!("does not track well: {}", envs.join(", "))
            };
            let robust = if v.fragile_under.is_empty() {
                "it keeps tracking under every perturbation it could meet within the budget"
                    .to_string()
            } else {
                let names: Vec<&str> = v.fragile_under.iter().map(|x| x.name()).collect();
                format!("it no longer tracks everywhere under: {}", names.join(", "))
            };
            format!(
                "**{}** ({kind}): {nominal}; {robust}.",
                v.contender.description()
            )
        })
        .collect()
}

/// The one-sentence answer: which model-free controllers meet "tracks well" in all three
/// environments within the budget.
pub fn answer(verdicts: &[Verdict]) -> String {
    let names = |f: &dyn Fn(&Verdict) -> bool| -> Vec<&str> {
        verdicts
            .iter()
            .filter(|v| f(v))
            .map(|v| v.contender.description())
            .collect()
    };
    let free = names(&|v| v.model_free && v.tracks_everywhere);
    let robust = names(&|v| v.model_free && v.tracks_everywhere && v.fragile_under.is_empty());
    if free.is_empty() {
        "No model-free controller tracks well in all three environments within the budget.".into()
    } else {
        format!(
            "Model-free and tracking well in all three environments within the budget: {}; of them still tracking under every perturbation that the budget allows: {}.",
            free.join(", "),
            if robust.is_empty() {
                "none".to_string()
            } else {
                robust.join(", ")
            }
        )
    }
}

/// The tuned knobs that ended at an edge of the search box, per contender, in words.
pub fn bound_notes(p: &Presets) -> Vec<String> {
    p.tuned
        .iter()
        .filter_map(|t| {
            let c = super::Contender::from_name(&t.contender)?;
            let joints = p.budget.torque_limit.len();
            let keys: Vec<String> = super::at_bounds(c, &t.controller, joints)
                .iter()
                .map(|k| {
                    let (lo, hi) = k.bounds;
                    let v = k.get(&t.controller).unwrap_or(f64::NAN);
                    let edge = if (v / lo).ln().abs() < (v / hi).ln().abs() {
                        lo
                    } else {
                        hi
                    };
                    format!("`{}` = {edge}", k.key)
                })
                .collect();
            (!keys.is_empty()).then(|| format!("{}: {}", c.description(), keys.join(", ")))
        })
        .collect()
}

/// How the presets were made, for the report.
pub fn provenance(p: &Presets) -> String {
    format!(
        "Tuned by `{}` (CMA-ES, seed {}, at most {} evaluations per controller; each evaluation runs the ground, orbit and release cases). Actuators saturate at {} N·m; each run costs max(RMS, final) worst-joint error + {} rad × (RMS torque / limit) of the busiest joint; a controller's cost is its worst environment.",
        p.command,
        p.seed,
        p.max_evaluations,
        pair(&p.budget.torque_limit),
        p.budget.effort_price
    ) + &restarts(p)
}

/// How many times each search restarted, when the presets say.
fn restarts(p: &Presets) -> String {
    let known: Vec<(&str, usize)> = p
        .tuned
        .iter()
        .filter_map(|t| t.restarts.map(|r| (t.contender.as_str(), r)))
        .collect();
    if known.is_empty() {
        String::new()
    } else if known.iter().all(|(_, r)| *r == 0) && known.len() == p.tuned.len() {
        " No search restarted: each spent its evaluations in its first run.".into()
    } else {
        let each: Vec<String> = known.iter().map(|(c, r)| format!("{c} {r}")).collect();
        format!(" Restarts: {}.", each.join(", "))
    }
}

fn markdown_table(header: &[String], rows: &[Vec<String>]) -> String {
    let line = |cells: &[String]| {
        let cells: Vec<String> = cells.iter().map(|c| crate::markdown::cell(c)).collect();
        format!("| {} |\n", cells.join(" | "))
    };
    let mut s = line(header);
    s += &line(&vec!["---".to_string(); header.len()]);
    for r in rows {
        s += &line(r);
    }
    s
}

/// The study as a Markdown section: the answer, the verdicts, both tables and how to re-derive
/// the presets. `figure` is the file name of the errors through the release, if drawn.
pub fn markdown(ev: &Evaluation, presets: &Presets, figure: Option<&str>) -> String {
    let verdicts = ev.verdicts();
    let mut s = String::from(
        "## Which controller tracks in both worlds?\n\nThe paper's motivation is a controller that tracks on the ground and in orbit without a model of the change. Each controller below was tuned by the same search on the same cost, under the same actuator budget, then re-run here from the shipped presets (`presets/study.toml`).\n\n",
    );
    s += &provenance(presets);
    s += "\n\n";
    let notes = bound_notes(presets);
    if !notes.is_empty() {
        s += "Knobs the search left at an edge of its box (the box, not the cost, stopped them; the upper gains are where a sampled loop at 0.01 s nears its stability limit, which the 0.02 s variant below shows):\n\n";
        for n in notes {
            s += &format!("- {n}\n");
        }
        s += "\n";
    }
    s += &format!("**Answer.** {}\n\n", answer(&verdicts));
    for line in verdict_lines(&verdicts) {
        s += &format!("- {line}\n");
    }
    s += &format!(
        "\n\"Tracks well\": worst-joint RMS and final (mean |e| over the last second) error ≤ {TRACK_TOLERANCE} rad. Peak and RMS torque are per joint; sign changes/s counts torque reversals on the busiest joint (chattering); saturated is the share of samples at the limit.\n\n",
    );
    s += &markdown_table(&table_columns(), &table_rows(ev));
    if let Some(f) = figure {
        s += &format!("\n![Joint errors of every controller through the release]({f})\n");
    }
    s += "\n### Robustness\n\nEach tuned controller re-run, unchanged, with every body's mass and inertia +20 % or −20 %, a 5 kg payload at the end effector, noise on the measured angles (σ = 1e-4 rad; the rates carry the same noise differenced over the control period, (n_k − n_(k−1))/dt, as a rate differenced from the angles does) and a control period of 0.02 s. Each cell: max(RMS, final) worst-joint error, rad; ✗ above the tolerance.\n\n";
    s += &format!(
        "Holding the arm with the 5 kg payload on the circle at 9.8 m/s² takes up to {} N·m (|G(q_d)| of the loaded arm) against limits of {} N·m{}.\n\n",
        pair(&ev.payload_holding_torque),
        pair(&ev.budget.torque_limit),
        if ev
            .payload_holding_torque
            .iter()
            .zip(&ev.budget.torque_limit)
            .any(|(g, l)| g > l)
        {
            ": no controller within the budget can hold it on the ground, so those cells (†) show what each does at the limit and do not count against it"
        } else {
            ""
        }
    );
    s += &markdown_table(&robustness_columns(), &robustness_rows(ev));
    s += "\nTo re-derive the presets: `spacearm study` (28 s for one controller's 2000 evaluations, 16 s of CPU, measured on 2026-12-16 on two AMD EPYC cores at a load average of 8 to 10 from other builds; see the README), then copy `out/study/study.toml` over `presets/study.toml`.\n";
    s
}
