//! Run one scenario and write the folder `spacearm simulate --no-plots` writes (the CSV, the
//! resolved scenario, `summary.json`, `report.html`), claimed before the run as the CLI claims
//! it: a folder of yours, or another command's results, is refused before any work.
//!
//! `cargo run -p spacearm-output --example simulate_folder [-- SCENARIO.toml [FOLDER]]`: by
//! default the shipped `examples/pid-ground.toml` into `spacearm-example-simulate` under the
//! system's temporary folder (replaced by the next run, as `spacearm simulate` replaces its own).

use std::path::PathBuf;

use spacearm_output::OutputFolder;
use spacearm_output::case::write_simulation;
use spacearm_scenario::load::{load_case, run_case};
use spacearm_sim::Metrics;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let scenario = args.next().map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/pid-ground.toml"),
        PathBuf::from,
    );
    let dest = args.next().map_or_else(
        || std::env::temp_dir().join("spacearm-example-simulate"),
        PathBuf::from,
    );
    let case = load_case(&scenario)?;
    // Checked and locked first: a refusal costs nothing.
    let folder = OutputFolder::claim(&dest, "simulate")?;
    let record = run_case(&case)?;
    let metrics = Metrics::of(&record);
    // Filled beside the destination, swapped in whole only once every file is written.
    folder.commit(|dir| write_simulation(dir, &case, &record, &metrics, false))?;
    println!(
        "{}: RMS task error {:.4} m -> {}",
        case.name,
        metrics.rms_task_error,
        dest.display()
    );
    Ok(())
}
