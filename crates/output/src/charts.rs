//! Figures of simulation results, written as PNG and SVG.
//!
//! What each figure shows comes from `spacearm_plot::record_figures` (plain data, shared with
//! any other user of the library); this module renders each figure once as SVG, rasterises that
//! SVG to PNG, and writes both files under today's names.

use std::path::Path;

use crate::error::{IoContext, OutputError};
use spacearm_plot::Figure;
use spacearm_plot::record_figures as figures;
use spacearm_sim::Record;

pub use spacearm_plot::record_figures::{CaseInfo, SeriesPanel, Signal};

type Result<T> = std::result::Result<T, OutputError>;

/// Writes, into `dir` (which exists), for one run: `joints`, `errors`, `torques`, `gains`,
/// `path`, on a free base `base`, and for an adaptive controller `gravity-estimate`, each as
/// `.png` and `.svg`. Returns the file names written (relative to `dir`).
pub fn case_charts(dir: &Path, info: &CaseInfo, record: &Record) -> Result<Vec<String>> {
    let figs = figures::case_figures(info, record)?;
    let mut written = Vec::with_capacity(2 * figs.len());
    for (stem, fig) in &figs {
        written.extend(write_figure(dir, stem, fig)?);
    }
    Ok(written)
}

/// One figure comparing the same signal across several runs (see
/// [`figures::compare_runs`]), a release time marked when given.
pub fn compare_runs(
    dir: &Path,
    file_stem: &str,
    title: &str,
    signal: Signal,
    runs: &[(&str, &Record)],
    release_at: Option<f64>,
) -> Result<Vec<String>> {
    let fig = figures::compare_runs(title, signal, runs, release_at)?;
    write_figure(dir, file_stem, &fig)
}

/// End-effector paths of several runs over the desired path of the first.
pub fn compare_paths(
    dir: &Path,
    file_stem: &str,
    title: &str,
    runs: &[(&str, &Record)],
) -> Result<Vec<String>> {
    let fig = figures::compare_paths(title, runs)?;
    write_figure(dir, file_stem, &fig)
}

/// A horizontal bar chart: one bar per label, value printed at the bar's end.
pub fn bar_chart(
    dir: &Path,
    file_stem: &str,
    title: &str,
    value_label: &str,
    bars: &[(&str, f64)],
) -> Result<Vec<String>> {
    let fig =
        figures::bar_chart(title, value_label, bars).map_err(|source| OutputError::Chart {
            what: format!("bar chart {file_stem}"),
            source,
        })?;
    write_figure(dir, file_stem, &fig)
}

/// Series over a common, non-decreasing x: one panel per entry, one line per series.
pub fn series_chart(
    dir: &Path,
    file_stem: &str,
    title: &str,
    x_label: &str,
    x: &[f64],
    panels: &[SeriesPanel],
) -> Result<Vec<String>> {
    let fig =
        figures::series_chart(title, x_label, x, panels).map_err(|source| OutputError::Chart {
            what: format!("chart {file_stem}"),
            source,
        })?;
    write_figure(dir, file_stem, &fig)
}

/// Renders `fig` and writes `<stem>.png` and `<stem>.svg` into `dir`; returns their names.
/// Both are rendered before either is written: a drawing error leaves no file behind.
pub fn write_figure(dir: &Path, stem: &str, fig: &Figure) -> Result<Vec<String>> {
    let out = spacearm_plot::render(fig).map_err(|source| OutputError::Drawing {
        stem: stem.to_string(),
        source,
    })?;
    let png_name = format!("{stem}.png");
    let png = dir.join(&png_name);
    std::fs::write(&png, &out.png).or_io(|| format!("writing {}", png.display()))?;
    let svg_name = format!("{stem}.svg");
    let svg = dir.join(&svg_name);
    std::fs::write(&svg, &out.svg).or_io(|| format!("writing {}", svg.display()))?;
    Ok(vec![png_name, svg_name])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp(samples: usize) -> Record {
        let gains = spacearm_sim::controller::Signals {
            per_joint: spacearm_sim::controller::GAINS,
            scalar: &[],
        };
        let mut r = Record::with_capacity(2, samples, false, gains);
        for k in 0..samples {
            let t = k as f64 * 0.01;
            r.t.push(t);
            for j in 0..2 {
                for s in [&mut r.q_des, &mut r.q, &mut r.e, &mut r.tau] {
                    s[j].push(t * (j + 1) as f64);
                }
                for g in &mut r.joint_signals {
                    g.values[j].push(t * (j + 1) as f64);
                }
            }
            for s in [&mut r.x_des, &mut r.y_des, &mut r.x, &mut r.y] {
                s.push(t.sin());
            }
        }
        r
    }

    #[test]
    fn each_figure_is_written_as_png_and_svg_under_its_stem() {
        let dir = tempfile::tempdir().unwrap();
        let info = CaseInfo {
            name: "n",
            title: "t",
            release_at: None,
        };
        let names = case_charts(dir.path(), &info, &ramp(100)).unwrap();
        let mut expected: Vec<String> = ["joints", "errors", "torques", "gains", "path"]
            .iter()
            .flat_map(|s| [format!("{s}.png"), format!("{s}.svg")])
            .collect();
        let mut on_disk: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, expected);
        expected.sort();
        on_disk.sort();
        assert_eq!(on_disk, expected);
        let png = std::fs::read(dir.path().join("path.png")).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        let svg = std::fs::read_to_string(dir.path().join("path.svg")).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("end-effector path"));
    }

    #[test]
    fn errors_name_the_file_or_chart_and_write_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("missing");
        let info = CaseInfo {
            name: "n",
            title: "t",
            release_at: None,
        };
        let err = case_charts(&missing, &info, &ramp(10)).unwrap_err();
        assert!(format!("{err:#}").contains("joints.png"), "{err:#}");
        let err = bar_chart(dir.path(), "rms", "t", "v", &[]).unwrap_err();
        assert!(format!("{err:#}").contains("bar chart rms"), "{err:#}");
        let err = compare_runs(dir.path(), "x", "x", Signal::Tau, &[], None).unwrap_err();
        assert!(format!("{err:#}").contains("no runs"), "{err:#}");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
