//! `spacearm fuzzy eval` and `spacearm fuzzy plot` end to end.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use spacearm_fuzzy::{Engine, EngineOptions, parse_fis};

const BIN: &str = env!("CARGO_BIN_EXE_spacearm");

fn preset() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/fuzzy_pid.fis")
}

fn run(args: &[&str], stdin: &str) -> Output {
    let mut child = Command::new(BIN)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn spacearm");
    // A run that rejects its arguments exits before it reads its input, so
    // the pipe may be closed under us: that is the child's answer, not ours.
    let written = child.stdin.take().unwrap().write_all(stdin.as_bytes());
    if let Err(e) = written {
        assert_eq!(e.kind(), std::io::ErrorKind::BrokenPipe, "{e}");
    }
    child.wait_with_output().unwrap()
}

fn eval(stdin: &str, extra: &[&str]) -> Output {
    let p = preset();
    let mut args = vec!["fuzzy", "eval", p.to_str().unwrap()];
    args.extend_from_slice(extra);
    run(&args, stdin)
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

fn rows(o: &Output) -> Vec<Vec<f64>> {
    stdout(o)
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

#[test]
fn eval_reads_stdin_and_writes_csv() {
    let o = eval("0 0\n3 -3\n", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert_eq!(out.lines().next(), Some("dKp,dKi,dKd"));
    // Term peaks: one rule fires fully, the output is the centroid of its triangle.
    let r = rows(&o);
    assert_eq!(r[0], vec![-1.0, 0.0, 0.0]);
    assert!((r[1][0] - 8.0 / 3.0).abs() < 1e-15 && r[1][1] == 0.0 && r[1][2] == 0.0);
}

#[test]
fn eval_numbers_round_trip_exactly() {
    let o = eval("0.3,-1.2\n-2.9, 0.77\n1.234567 2.5\n", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let engine = Engine::new(
        &parse_fis(&std::fs::read_to_string(preset()).unwrap()).unwrap(),
        EngineOptions::default(),
    )
    .unwrap();
    for (row, x) in rows(&o)
        .iter()
        .zip([[0.3, -1.2], [-2.9, 0.77], [1.234567, 2.5]])
    {
        let (y, _) = engine.evaluate_once(&x).unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(row),
            bits(&y),
            "CSV text must parse back to the very same numbers"
        );
    }
}

/// Names that need CSV quoting (a comma, a quote) are read quoted in the header and written
/// quoted in the output's header, by the csv crate's rules.
#[test]
fn eval_quotes_names_as_csv_does() {
    let dir = tempfile::tempdir().unwrap();
    let fis = std::fs::read_to_string(preset())
        .unwrap()
        .replace("Name='e'", "Name='e,1'")
        .replace("Name='dKp'", "Name='dK\"p'");
    let path = dir.path().join("quoted.fis");
    std::fs::write(&path, fis).unwrap();
    let o = run(
        &["fuzzy", "eval", path.to_str().unwrap()],
        "ec,\"e,1\"\n-1.2, 0.3\n",
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert_eq!(out.lines().next(), Some("\"dK\"\"p\",dKi,dKd"), "{out}");
    let plain = eval("0.3 -1.2\n", &[]);
    assert_eq!(out.lines().nth(1), stdout(&plain).lines().nth(1));
}

/// Errors name the row's line in the file, blank lines counted (the csv crate's own count
/// skips them).
#[test]
fn eval_errors_count_blank_lines() {
    let o = eval("e,ec\n0.1,0.2\n\n\n0.3,x\n", &[]);
    assert!(stderr(&o).contains("line 5, column 2"), "{}", stderr(&o));
    let o = eval("0.1,0.2\n\n  \n0.3,0.2,0.1\n", &[]);
    assert!(
        stderr(&o).contains("line 4: expected 2 columns"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn eval_reads_a_file_with_a_header_in_any_column_order() {
    let dir = tempfile::tempdir().unwrap();
    let inputs = dir.path().join("in.csv");
    std::fs::write(&inputs, "ec,e\n-1.2,0.3\n\n2.9,2.5\n").unwrap();
    let by_name = eval("", &["--inputs", inputs.to_str().unwrap()]);
    assert!(by_name.status.success(), "{}", stderr(&by_name));
    let plain = eval("0.3 -1.2\n2.5 2.9\n", &[]);
    assert_eq!(rows(&by_name), rows(&plain));
    let quoted = eval("\"e\",\"ec\"\n0.3,-1.2\n", &["--inputs", "-"]);
    assert_eq!(rows(&quoted)[0], rows(&plain)[0]);
}

#[test]
fn eval_resolution_option() {
    let exact = rows(&eval("0.3 -1.2\n", &[]));
    let matlab = eval("0.3 -1.2\n", &["--resolution", "matlab:101"]);
    assert!(matlab.status.success());
    let matlab = rows(&matlab);
    assert_ne!(exact, matlab);
    assert!((exact[0][0] - matlab[0][0]).abs() < 1e-2);
    let bad = eval("0 0\n", &["--resolution", "cubic"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("cubic"), "{}", stderr(&bad));
}

#[test]
fn eval_bad_rows_fail_with_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("rows.txt");
    for (text, wanted) in [
        (
            "0 0\n1 2 3\n",
            "line 2: expected 2 columns (e, ec), found 3",
        ),
        (
            "0 0\n0.5 abc\n",
            "line 2, column 2: expected a number, found 'abc'",
        ),
        (
            "0 nan\n",
            "line 1, column 2: expected a finite number, found 'nan'",
        ),
        (
            "1,inf\n",
            "line 1, column 2: expected a finite number, found 'inf'",
        ),
        (
            "e,x\n0 0\n",
            "line 1, column 2: unknown input 'x' in the header (inputs: e, ec)",
        ),
        ("e,e\n0 0\n", "line 1, column 2: input 'e' appears twice"),
        ("e\n0\n", "line 1: the header has no column for input 'ec'"),
        ("1,,2\n", "line 1: expected 2 columns"),
    ] {
        std::fs::write(&file, text).unwrap();
        let o = eval("", &["--inputs", file.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{text:?}");
        let err = stderr(&o);
        assert!(err.starts_with("error: "), "{err}");
        assert!(
            err.contains(&format!("{}: {wanted}", file.display())),
            "{text:?}: {err}"
        );
        assert!(o.stdout.is_empty(), "no partial CSV on error");
    }
    let o = eval("5 5\n", &["--out-of-range", "error"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("<stdin>: line 1: input 1 ('e') is 5, outside its range [-3 3]"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn eval_warns_once_about_fallbacks_and_clamping() {
    let dir = tempfile::tempdir().unwrap();
    let fis = dir.path().join("gap.fis");
    std::fs::write(
        &fis,
        "[System]\nName='gap'\nType='mamdani'\nNumInputs=1\nNumOutputs=1\nNumRules=1\nAndMethod='min'\nOrMethod='max'\n\
         ImpMethod='min'\nAggMethod='max'\nDefuzzMethod='centroid'\n[Input1]\nName='x'\nRange=[0 10]\nNumMFs=1\n\
         MF1='low':'trimf',[0 1 2]\n[Output1]\nName='y'\nRange=[2 6]\nNumMFs=1\nMF1='t':'trimf',[2 4 6]\n[Rules]\n1, 1 (1) : 1\n",
    )
    .unwrap();
    let o = run(&["fuzzy", "eval", fis.to_str().unwrap()], "1\n5\n7\n12\n");
    assert!(o.status.success(), "{}", stderr(&o));
    // Row 1 fires its rule (the centroid of [2 4 6], 4 up to rounding); the rest fall back
    // to the middle of [2, 6].
    let r = rows(&o);
    assert!((r[0][0] - 4.0).abs() < 1e-12);
    assert_eq!(
        stdout(&o).lines().skip(2).collect::<Vec<_>>(),
        ["4", "4", "4"]
    );
    let err = stderr(&o);
    assert!(
        err.contains("warning: 3 of 4 rows had an output with no rule fired")
            && err.contains("first on <stdin> line 2"),
        "{err}"
    );
    assert!(
        err.contains(
            "warning: 1 of 4 rows had inputs outside their range (clamped); first on <stdin> line 4"
        ),
        "{err}"
    );
    assert_eq!(err.lines().count(), 2, "{err}");
}

#[test]
fn eval_reports_missing_and_malformed_fis_files() {
    let o = run(&["fuzzy", "eval", "/nonexistent/x.fis"], "");
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("cannot read /nonexistent/x.fis"));
    let dir = tempfile::tempdir().unwrap();
    let fis = dir.path().join("bad.fis");
    std::fs::write(&fis, "[System]\nName='x'\nType='fuzzy'\n").unwrap();
    let o = run(&["fuzzy", "eval", fis.to_str().unwrap()], "");
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains(&format!(
            "{}: line 3: expected Type='mamdani' or Type='sugeno'",
            fis.display()
        )),
        "{}",
        stderr(&o)
    );
}

/// An error found when the engine is built (not by the parser) names the file and the line
/// of the offending entry; a field echoed from the input is cut short.
#[test]
fn eval_names_the_line_of_an_invalid_term_and_cuts_echoed_fields() {
    let dir = tempfile::tempdir().unwrap();
    let fis = dir.path().join("bad.fis");
    let text = std::fs::read_to_string(preset()).unwrap();
    let (n, line) = text
        .lines()
        .enumerate()
        .find(|(_, l)| l.starts_with("MF2="))
        .unwrap();
    let broken = text.replace(line, "MF2='NM':'trimf',[-3 -2]");
    std::fs::write(&fis, broken).unwrap();
    let o = run(&["fuzzy", "eval", fis.to_str().unwrap()], "0 0\n");
    assert_eq!(o.status.code(), Some(2));
    let wanted = format!(
        "{}: line {}: variable 'e', term 'NM': trimf takes 3 parameters, found 2",
        fis.display(),
        n + 1
    );
    assert!(stderr(&o).contains(&wanted), "{}", stderr(&o));

    let long = "9".repeat(100) + "x";
    let o = eval(&format!("0 {long}\n"), &[]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains(&format!("found '{}…'", "9".repeat(60))) && err.len() < 200,
        "{err}"
    );
}

fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn plot_writes_png_and_svg_and_replaces_the_folder_only_on_success() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("charts");
    let p = preset();
    let o = run(
        &[
            "fuzzy",
            "plot",
            p.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--grid",
            "24",
        ],
        "",
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let names = files(&out);
    for stem in [
        "input1_e",
        "input2_ec",
        "output1_dKp",
        "output2_dKi",
        "output3_dKd",
        "surface1_dKp",
        "surface2_dKi",
        "surface3_dKd",
    ] {
        assert!(
            names.contains(&format!("{stem}.png")) && names.contains(&format!("{stem}.svg")),
            "{stem} in {names:?}"
        );
        let png = std::fs::read(out.join(format!("{stem}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        let svg = std::fs::read_to_string(out.join(format!("{stem}.svg"))).unwrap();
        assert!(svg.contains("<svg") && svg.contains("</svg>"));
    }
    // Term labels are drawn as text.
    let svg = std::fs::read_to_string(out.join("input1_e.svg")).unwrap();
    for t in ["NB", "NM", "NS", "ZO", "PS", "PM", "PB"] {
        assert!(svg.contains(&format!(">{t}</text>")), "label {t}");
    }
    // A failing run leaves the existing folder as it was; no temporary folders remain.
    std::fs::write(out.join("keep.txt"), "mine").unwrap();
    let bad = dir.path().join("bad.fis");
    std::fs::write(&bad, "[System]\n").unwrap();
    let o = run(
        &[
            "fuzzy",
            "plot",
            bad.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        "",
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(out.join("keep.txt").exists());
    // A successful run replaces it whole.
    let o = run(
        &[
            "fuzzy",
            "plot",
            p.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--grid",
            "8",
        ],
        "",
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!out.join("keep.txt").exists());
    assert_eq!(
        files(dir.path()),
        vec!["bad.fis".to_string(), "charts".to_string()]
    );
}

#[test]
fn eval_into_a_reader_that_stops_early_ends_quietly() {
    use std::io::{BufRead, BufReader};
    let dir = tempfile::tempdir().unwrap();
    let inputs = dir.path().join("many.txt");
    // Far more output than a pipe buffers, so the child is still writing when we hang up.
    std::fs::write(&inputs, "0.3 -1.2\n".repeat(100_000)).unwrap();
    let p = preset();
    let mut child = Command::new(BIN)
        .args(["fuzzy", "eval", p.to_str().unwrap()])
        .args(["--inputs", inputs.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert_eq!(first, "dKp,dKi,dKd\n");
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stderr(&o), "", "a closed pipe is not an error to report");
}

/// `fuzzy convert` writes the paper's controller as FLL and FCL, and a closed-loop run with
/// each (the scenario's `controller.fuzzy.fis` naming the file) records the very same time
/// series as with the .fis, byte for byte; `fuzzy eval` gives the same numbers on all three.
#[test]
fn the_paper_controller_runs_the_same_in_all_three_formats() {
    let dir = tempfile::tempdir().unwrap();
    let p = preset();
    let fis = dir.path().join("paper.fis");
    std::fs::copy(&p, &fis).unwrap();
    for ext in ["fll", "fcl"] {
        let to = dir.path().join(format!("paper.{ext}"));
        let o = run(
            &[
                "fuzzy",
                "convert",
                fis.to_str().unwrap(),
                to.to_str().unwrap(),
            ],
            "",
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let mut csvs = Vec::new();
    let mut evals = Vec::new();
    for ext in ["fis", "fll", "fcl"] {
        let scenario = dir.path().join(format!("run-{ext}.toml"));
        std::fs::write(
            &scenario,
            format!(
                "name = \"fuzzy-{ext}\"\n[plant]\nbase = \"fixed\"\ng = 9.8\n[controller]\nkind = \"fuzzy-pid\"\n[controller.fuzzy]\nfis = \"paper.{ext}\"\n"
            ),
        )
        .unwrap();
        let out = dir.path().join(format!("out-{ext}"));
        let o = run(
            &[
                "simulate",
                scenario.to_str().unwrap(),
                "--no-plots",
                "--out",
                out.to_str().unwrap(),
            ],
            "",
        );
        assert!(
            o.status.success(),
            "{ext}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let csv = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().path())
            .find(|p| p.extension().is_some_and(|e| e == "csv"))
            .expect("a time-series CSV");
        csvs.push(std::fs::read(csv).unwrap());
        let file = dir.path().join(format!("paper.{ext}"));
        let o = run(
            &[
                "fuzzy",
                "eval",
                file.to_str().unwrap(),
                "--resolution",
                "exact",
            ],
            "e,ec\n0.3,-1.2\n0,0\n-2.9,3\n1e-9,-0.5\n",
        );
        assert!(
            o.status.success(),
            "{ext}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        evals.push(stdout(&o));
    }
    assert!(csvs[0].len() > 1000);
    assert_eq!(csvs[0], csvs[1], "FLL run differs from .fis");
    assert_eq!(csvs[0], csvs[2], "FCL run differs from .fis");
    assert_eq!(evals[0], evals[1]);
    assert_eq!(evals[0], evals[2]);
}

/// What a target cannot express is an error naming it, and nothing is written.
#[test]
fn convert_names_what_the_target_cannot_express() {
    let dir = tempfile::tempdir().unwrap();
    let fis = dir.path().join("neg.fis");
    let text = std::fs::read_to_string(preset()).unwrap();
    // Rule 1's first consequent negated.
    let changed = text.replacen("\n1 1, 7 1 5 (1) : 1", "\n1 1, -7 1 5 (1) : 1", 1);
    assert_ne!(changed, text);
    std::fs::write(&fis, changed).unwrap();
    let to = dir.path().join("neg.fll");
    let o = run(
        &[
            "fuzzy",
            "convert",
            fis.to_str().unwrap(),
            to.to_str().unwrap(),
        ],
        "",
    );
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("FLL cannot express rule 1: a negated consequent"),
        "{err}"
    );
    assert!(!to.exists());
    let o = run(
        &[
            "fuzzy",
            "convert",
            fis.to_str().unwrap(),
            dir.path().join("x.txt").to_str().unwrap(),
        ],
        "",
    );
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("--format"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// `fuzzy eval` on a fuzzylite FLL file takes the file's own options (`Centroid 200` is
/// `midpoint:200`) and gives fuzzylite's recorded outputs; `--format` reads a file whose
/// extension says nothing.
#[test]
fn eval_takes_an_fll_file_with_its_own_options() {
    let fll = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fuzzy/tests/data/fuzzylite/mamdani/SimpleDimmer.fll");
    // Rows of SimpleDimmer.fld: Ambient = 512/1023 and 700/1023, Power printed by fuzzylite.
    let rows = format!("{}\n{}\n", 512.0 / 1023.0, 700.0 / 1023.0);
    let want = [0.499268293, 0.325359248];
    let dir = tempfile::tempdir().unwrap();
    let plain = dir.path().join("dimmer.txt");
    std::fs::copy(&fll, &plain).unwrap();
    for (file, extra) in [(fll.clone(), vec![]), (plain, vec!["--format", "fll"])] {
        let mut args = vec!["fuzzy", "eval", file.to_str().unwrap()];
        args.extend(extra);
        let o = run(&args, &rows);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let out = stdout(&o);
        let got: Vec<f64> = out.lines().skip(1).map(|l| l.parse().unwrap()).collect();
        assert_eq!(out.lines().next(), Some("Power"));
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() <= 5e-10, "{g} vs fuzzylite {w}");
        }
    }
}

#[test]
fn eval_rows_are_one_sequence_for_lock_previous_outputs() {
    // y = x where A (Ramp 0.5 1) fires, kept where it does not (nan before it ever did).
    let fll = "Engine: locked
InputVariable: x
  range: 0.000 1.000
  lock-range: false
  term: A Ramp 0.500 1.000
OutputVariable: y
  range: 0.000 1.000
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  lock-previous: true
  term: f Linear 1.000 0.000
RuleBlock:
  rule: if x is A then y is f
";
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("locked.fll");
    std::fs::write(&path, fll).unwrap();
    let o = run(
        &["fuzzy", "eval", path.to_str().unwrap()],
        "0.2\n0.75\n0.1\n0.3\n",
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let got: Vec<f64> = rows(&o).into_iter().map(|r| r[0]).collect();
    assert_eq!(got, [0.5, 0.75, 0.75, 0.75]);
}

/// `--firing-threshold fuzzylite` skips the rules fuzzylite 6 skips: on its
/// investment_portfolio example (Gaussian terms, rules firing below 1e-6) the row where the
/// two differ most gives fuzzylite's printed 67.362058048 with it and misses by 7e-6 without.
#[test]
fn eval_firing_threshold_reproduces_fuzzylites_skipped_rules() {
    let fll = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fuzzy/tests/data/fuzzylite/mamdani/octave/investment_portfolio.fll");
    let at = |extra: &[&str]| {
        let mut args = vec!["fuzzy", "eval", fll.to_str().unwrap()];
        args.extend_from_slice(extra);
        let o = run(&args, "32.903225806 6.129032258\n");
        assert!(o.status.success(), "{}", stderr(&o));
        rows(&o)[0][0]
    };
    let want = 67.362058048;
    assert!((at(&["--firing-threshold", "fuzzylite"]) - want).abs() < 1e-8);
    assert!((at(&["--firing-threshold", "1e-6"]) - want).abs() < 1e-8);
    assert!((at(&[]) - want).abs() > 5e-6);
    for bad in ["2", "1.5", "nan", "often"] {
        let o = run(
            &[
                "fuzzy",
                "eval",
                fll.to_str().unwrap(),
                "--firing-threshold",
                bad,
            ],
            "",
        );
        assert_eq!(o.status.code(), Some(2), "{bad}");
        assert!(
            stderr(&o).contains("a number in [0, 1] or fuzzylite"),
            "{bad}: {}",
            stderr(&o)
        );
    }
}

/// An FLL file's MeanOfMaximum is fuzzylite 6's (the first maximal plateau): on its Laundry
/// example, where Detergent's set has two plateaus at one height, the default gives
/// fuzzylite's printed 34.8 and `--maxima matlab` the mean over both plateaus.
#[test]
fn eval_maxima_follow_the_file_and_the_flag() {
    let fll = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fuzzy/tests/data/fuzzylite/mamdani/Laundry.fll");
    let at = |extra: &[&str]| {
        let mut args = vec!["fuzzy", "eval", fll.to_str().unwrap()];
        args.extend_from_slice(extra);
        let o = run(&args, "3.483870968 3.096774194\n");
        assert!(o.status.success(), "{}", stderr(&o));
        rows(&o)[0][0]
    };
    assert!((at(&[]) - 34.8).abs() < 1e-9);
    assert!((at(&["--maxima", "fuzzylite"]) - 34.8).abs() < 1e-9);
    assert!(at(&["--maxima", "matlab"]) > 45.0);
    let o = run(
        &["fuzzy", "eval", fll.to_str().unwrap(), "--maxima", "first"],
        "",
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("expected matlab or fuzzylite"),
        "{}",
        stderr(&o)
    );
}

/// An empty system file is "empty", named, in every format (an empty .fll was reported as
/// missing a "[System]" section); a byte-order mark before a system is read past.
#[test]
fn empty_files_are_named_and_byte_order_marks_skipped() {
    let dir = tempfile::tempdir().unwrap();
    for (ext, expected) in [
        ("fis", "a [System] section"),
        ("fll", "an `Engine:` line and variables"),
        ("fcl", "a FUNCTION_BLOCK"),
    ] {
        let path = dir.path().join(format!("empty.{ext}"));
        std::fs::write(&path, "\n").unwrap();
        let o = run(&["fuzzy", "eval", path.to_str().unwrap()], "1\n");
        assert_eq!(o.status.code(), Some(2));
        assert_eq!(
            stderr(&o).trim(),
            format!(
                "error: {}: the file is empty: expected {expected}",
                path.display()
            )
        );
    }
    let marked = dir.path().join("marked.fis");
    let text = std::fs::read_to_string(preset()).unwrap();
    std::fs::write(&marked, format!("\u{feff}{text}")).unwrap();
    let o = run(&["fuzzy", "eval", marked.to_str().unwrap()], "0.3 -1.2\n");
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o), stdout(&eval("0.3 -1.2\n", &[])));
}
