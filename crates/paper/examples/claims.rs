//! Reproduce the paper's six simulations (section 4) and print the verdict on each claim of
//! its conclusions, C1–C6, with the numbers behind it. Nothing is written.
//!
//! `cargo run --release -p spacearm-paper --example claims` runs the six cases only;
//! with `-- --full` it runs all of `spacearm reproduce` (the ablation, the runs beyond the
//! paper, the controller study) through [`spacearm_paper::reproduce`] and prints the same.

use spacearm_paper::{Claim, PaperCase, PaperResults, judge, reproduce};
use spacearm_scenario::Resources;
use spacearm_sim::{Metrics, SimError};

fn main() -> Result<(), SimError> {
    let claims: Vec<Claim> = if std::env::args().any(|a| a == "--full") {
        let steps = spacearm_paper::steps();
        let done = std::sync::atomic::AtomicUsize::new(0);
        let rep = reproduce(&|name: &str| {
            let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            eprintln!("[{k}/{steps}] {name}");
        })?;
        rep.claims
    } else {
        // Each case is a plain scenario: build it (validation, IK of the circle), run it.
        let mut metrics = Vec::new();
        for case in PaperCase::ALL {
            let built = case.scenario().build(case.name(), &Resources::default())?;
            let m = Metrics::of(&built.run()?);
            println!(
                "{:<24} RMS task error {:.4} m",
                case.name(),
                m.rms_task_error
            );
            metrics.push(m);
        }
        let [
            pid_ground,
            pid_space,
            fuzzy_ground,
            fuzzy_space,
            fuzzy_g49,
            fuzzy_g10,
        ] = &metrics[..]
        else {
            unreachable!("PaperCase::ALL has six cases")
        };
        judge(&PaperResults {
            pid_ground,
            pid_space,
            fuzzy_ground,
            fuzzy_space,
            fuzzy_g49,
            fuzzy_g10,
        })
    };
    for c in &claims {
        let verdict = if c.holds { "holds" } else { "does not hold" };
        println!("\n{} {verdict}: {}\n   {}", c.id, c.statement, c.evidence);
    }
    Ok(())
}
