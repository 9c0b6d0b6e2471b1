//! The whole of section 4 in one call: the paper's cases, the verdicts, the ablation and the
//! runs beyond the paper, run in parallel. Pure computation; the caller writes the results.

use rayon::prelude::*;

use super::ablation::{AblationRow, ablation_variants};
use super::cases::{BeyondCase, PaperCase};
use super::claims::{Claim, PaperResults, judge};
use crate::study::{self, Contender, Evaluation, Presets};
use spacearm_scenario::{Case, Resources, Scenario};
use spacearm_sim::error::SimError;
use spacearm_sim::metrics::Metrics;
use spacearm_sim::record::Record;

/// A case built and run.
#[derive(Debug, Clone)]
pub struct Run {
    /// The case as built (its resolved scenario included).
    pub case: Case,
    /// Its time series.
    pub record: Record,
    /// Its tracking and effort metrics.
    pub metrics: Metrics,
}

/// Everything `spacearm reproduce` reports.
#[derive(Debug, Clone)]
pub struct Reproduction {
    /// The paper's cases, in [`PaperCase::ALL`] order.
    pub runs: Vec<Run>,
    /// The runs beyond the paper, in [`BeyondCase::ALL`] order.
    pub beyond: Vec<Run>,
    /// The verdicts on C1–C6, judged from `runs`.
    pub claims: Vec<Claim>,
    /// The defaults first, then each open choice changed alone.
    pub ablation: Vec<AblationRow>,
    /// Largest |G(q_d)| per joint along the ground reference at 9.8 m/s² (why C3 fails).
    pub gravity_load: Vec<f64>,
    /// The shipped tuned controllers of the study, and their re-runs.
    pub study_presets: Presets,
    /// The shipped study controllers re-run in every environment under every variant.
    pub study: Evaluation,
}

impl Reproduction {
    /// The run of one paper case.
    pub fn run(&self, case: PaperCase) -> &Run {
        let i = PaperCase::ALL.iter().position(|c| *c == case);
        &self.runs[i.expect("every case is in ALL")]
    }

    /// The run of one case beyond the paper.
    pub fn beyond_run(&self, case: BeyondCase) -> &Run {
        let i = BeyondCase::ALL.iter().position(|c| *c == case);
        &self.beyond[i.expect("every case is in ALL")]
    }
}

/// Steps `reproduce` reports to its progress callback.
pub fn steps() -> usize {
    PaperCase::ALL.len()
        + BeyondCase::ALL.len()
        + ablation_variants().len()
        + Contender::ALL.len() * study::runs_per_contender()
}

fn in_case(name: &str) -> impl Fn(SimError) -> SimError + '_ {
    move |e| SimError::Case {
        name: name.to_string(),
        source: Box::new(e),
    }
}

fn build_and_run(s: &Scenario) -> Result<Run, SimError> {
    let name = s.name.clone().unwrap_or_default();
    let case = s
        .build(&name, &Resources::default())
        .map_err(in_case(&name))?;
    let record = case.run().map_err(in_case(&name))?;
    let metrics = Metrics::of(&record);
    Ok(Run {
        case,
        record,
        metrics,
    })
}

/// Run everything; `progress` is called with each finished step's name (from worker threads):
/// each paper case, each run beyond it, each ablation variant (its two runs), each study run,
/// [`steps`] in all with the shipped presets. The numbers do not depend on the number of
/// threads.
///
/// # Errors
///
/// A paper case or a run beyond it that fails to build or run ([`SimError::Case`] naming it),
/// the shipped study presets not parsing, or a study controller unknown. A failed ablation
/// variant or study run is not an error: it is recorded in its row.
pub fn reproduce(progress: &(dyn Fn(&str) + Sync)) -> Result<Reproduction, SimError> {
    let run_all = |list: Vec<Scenario>| -> Result<Vec<Run>, SimError> {
        list.par_iter()
            .map(|s| {
                let run = build_and_run(s)?;
                progress(&run.case.name);
                Ok(run)
            })
            .collect()
    };
    let runs = run_all(PaperCase::ALL.iter().map(|c| c.scenario()).collect())?;
    let beyond = run_all(BeyondCase::ALL.iter().map(|c| c.scenario()).collect())?;
    let metrics =
        |c: PaperCase| &runs[PaperCase::ALL.iter().position(|x| *x == c).unwrap_or(0)].metrics;
    let claims = judge(&PaperResults {
        pid_ground: metrics(PaperCase::Fig09PidGround),
        pid_space: metrics(PaperCase::Fig10PidSpace),
        fuzzy_ground: metrics(PaperCase::Fig12FuzzyGround),
        fuzzy_space: metrics(PaperCase::Fig13FuzzySpace),
        fuzzy_g49: metrics(PaperCase::Fig14FuzzyG49),
        fuzzy_g10: metrics(PaperCase::Fig15FuzzyG10),
    });
    // Variants start from the paper's scenarios as written, not the resolved ones: a resolved
    // scenario pins q(0) to the default branch's IK, which a variant may change.
    let ablation = run_ablation(
        &PaperCase::Fig12FuzzyGround.scenario(),
        &PaperCase::Fig13FuzzySpace.scenario(),
        progress,
    );
    let ground = &runs[PaperCase::ALL
        .iter()
        .position(|c| *c == PaperCase::Fig12FuzzyGround)
        .unwrap_or(0)];
    let gravity_load = gravity_load(&ground.case)?;
    let study_presets = Presets::shipped()?;
    let study = study::evaluate(&study_presets, &|| progress("study"))?;
    Ok(Reproduction {
        study_presets,
        study,
        runs,
        beyond,
        claims,
        ablation,
        gravity_load,
    })
}

fn run_ablation(
    ground: &Scenario,
    space: &Scenario,
    progress: &(dyn Fn(&str) + Sync),
) -> Vec<AblationRow> {
    ablation_variants()
        .into_par_iter()
        .map(|variant| {
            let run = |base: &Scenario| -> Result<Metrics, String> {
                let mut s = base.clone();
                (variant.apply)(&mut s);
                build_and_run(&s)
                    .map(|r| r.metrics)
                    .map_err(|e| e.to_string())
            };
            let outcome = run(ground).and_then(|g| run(space).map(|s| (g, s)));
            progress(&format!("ablation {} = {}", variant.option, variant.value));
            AblationRow { variant, outcome }
        })
        .collect()
}

/// Largest |G(q_d)| per joint along a case's joint reference, on its own plant: the torque a
/// controller without gravity compensation must find from its error and integral terms.
pub fn gravity_load(case: &spacearm_scenario::Case) -> Result<Vec<f64>, spacearm_sim::SimError> {
    let Some(model) = case.plant.planar() else {
        return Ok(Vec::new());
    };
    let mut d = model.data();
    let nb = model.base_dofs();
    let mut q = vec![0.0; model.nq()];
    let mut g = vec![0.0; model.nq()];
    let mut worst = vec![0.0f64; model.n_joints()];
    for qd in &case.reference.q {
        q[nb..].copy_from_slice(qd);
        model.gravity_into(&mut d, &q, model.gravity(), &mut g)?;
        for (w, v) in worst.iter_mut().zip(&g[nb..]) {
            *w = w.max(v.abs());
        }
    }
    Ok(worst)
}
