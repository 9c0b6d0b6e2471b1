//! Run one scenario and write the folder `spacearm simulate --no-plots` writes (the CSV, the
//! resolved scenario, `summary.json`, `report.html`), claimed before the run as the CLI claims
//! it: a folder of yours, or another command's results, is refused before any work.
//!
//! `cargo run -p spacearm-output --example simulate_folder -- examples/pid-ground.toml out/example`

use std::path::PathBuf;

use spacearm_output::OutputFolder;
use spacearm_output::case::write_simulation;
use spacearm_sim::Metrics;
use spacearm_sim::load::{load_case, run_case};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let scenario = PathBuf::from(args.next().unwrap_or("examples/pid-ground.toml".into()));
    let dest = PathBuf::from(args.next().unwrap_or("out/example".into()));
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
