//! `spacearm fuzzy eval FILE [--format fis|fll|fcl] [--inputs FILE|-] [--resolution ...]
//! [--out-of-range ...] [--firing-threshold T|fuzzylite] [--maxima matlab|fuzzylite]`

use std::io::{BufWriter, Read, Write};
use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::Args;
use spacearm_fuzzy::{Engine, EngineOptions, Format, FuzzySystem, Maxima, OutOfRange, Resolution};

#[derive(Args)]
pub struct EvalArgs {
    /// The fuzzy system: a MATLAB .fis, fuzzylite .fll or IEC 61131-7 .fcl file.
    pub fis: PathBuf,
    /// The file's format, when its extension does not say (fis, fll, fcl).
    #[arg(long)]
    pub format: Option<Format>,
    /// Rows of input values, comma or whitespace separated, with an optional header row of
    /// input names (a first line with no number in it; then columns may come in any order).
    /// Blank lines are skipped. `-` reads standard input.
    #[arg(long, default_value = "-")]
    pub inputs: String,
    /// How Mamdani outputs are defuzzified: exact, matlab:N (evalfis grid) or midpoint:N
    /// (fuzzylite's). Default: what the file asks for (an FLL `Centroid 200` is midpoint:200),
    /// else exact.
    #[arg(long)]
    pub resolution: Option<Resolution>,
    /// What to do with inputs outside their range: clamp, error, or unclamped (as MATLAB).
    /// Default: what the file says (FLL `lock-range`), else clamp.
    #[arg(long)]
    pub out_of_range: Option<OutOfRange>,
    /// The least firing strength at which a rule fires: a number in [0, 1], or `fuzzylite`
    /// (its 1e-6, below which fuzzylite 6 skips a rule). Default 0: every rule with a
    /// strength above 0 fires, as MATLAB's evalfis.
    #[arg(long, value_parser = firing_threshold)]
    pub firing_threshold: Option<f64>,
    /// Which maximum mom, som and lom take: matlab (mom the mean of every maximal x, som and
    /// lom by magnitude) or fuzzylite (6: mom the middle of the first maximal plateau, som
    /// and lom by position). Default: fuzzylite for FLL and FCL files, matlab for a .fis.
    #[arg(long)]
    pub maxima: Option<Maxima>,
}

/// `--firing-threshold`: `fuzzylite` or a number in [0, 1].
fn firing_threshold(s: &str) -> Result<f64, String> {
    if s == "fuzzylite" {
        return Ok(spacearm_fuzzy::FUZZYLITE_FIRING_THRESHOLD);
    }
    match s.parse::<f64>() {
        Ok(t) if (0.0..=1.0).contains(&t) => Ok(t),
        _ => Err(format!(
            "expected a number in [0, 1] or fuzzylite, got {s:?}"
        )),
    }
}

/// The non-blank lines of the input rows as fields with their line numbers: a file with a
/// comma in its first line is CSV, read by the csv crate (quoted fields, trimmed; a line with
/// no comma in it is split on whitespace); otherwise fields are separated by whitespace, as in
/// fuzzylite's `.fld` files.
struct Rows<'a> {
    text: &'a str,
    csv: Option<csv::Reader<&'a [u8]>>,
    lines: std::iter::Enumerate<std::str::Lines<'a>>,
    record: csv::StringRecord,
}

impl<'a> Rows<'a> {
    fn new(text: &'a str) -> Self {
        let first = text.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
        let csv = first.contains(',').then(|| {
            csv::ReaderBuilder::new()
                .has_headers(false)
                .flexible(true)
                .trim(csv::Trim::All)
                .from_reader(text.as_bytes())
        });
        Rows {
            text,
            csv,
            lines: text.lines().enumerate(),
            record: csv::StringRecord::new(),
        }
    }

    /// Call `f` with each row's line number and fields, in order, until it fails.
    fn each(
        mut self,
        source: &str,
        mut f: impl FnMut(usize, &[&str]) -> anyhow::Result<()>,
    ) -> anyhow::Result<()> {
        if let Some(reader) = self.csv.as_mut() {
            while reader
                .read_record(&mut self.record)
                .map_err(|e| anyhow::anyhow!("{source}: {e}"))?
            {
                let byte = self.record.position().map_or(0, csv::Position::byte);
                let line = spacearm_sim::trajectory::record_line(self.text, byte, false);
                // A line of blanks is one empty field: skipped, as blank lines are.
                if self.record.len() > 1 || self.record.get(0).is_some_and(|x| !x.is_empty()) {
                    // A line without a comma among CSV lines: its fields are separated by
                    // whitespace, as in a file that has no comma at all.
                    let fields: Vec<&str> = if self.record.len() == 1 {
                        self.record[0].split_whitespace().collect()
                    } else {
                        self.record.iter().collect()
                    };
                    f(line, &fields)?;
                }
            }
            return Ok(());
        }
        let mut fields: Vec<&str> = Vec::new();
        for (i, line) in self.lines {
            if !line.trim().is_empty() {
                fields.clear();
                fields.extend(line.split_whitespace());
                f(i + 1, &fields)?;
            }
        }
        Ok(())
    }
}

/// A piece of the input echoed in a message: cut to 60 characters, as the .fis parser does.
fn echo(text: &str) -> String {
    let mut s: String = text.chars().take(60).collect();
    if text.chars().nth(60).is_some() {
        s.push('…');
    }
    s
}

/// The name of the input rows' source (for messages) and its text; `-` is standard input.
fn read_inputs(inputs: &str) -> anyhow::Result<(String, String)> {
    if inputs == "-" {
        let mut s = String::new();
        std::io::stdin()
            .read_to_string(&mut s)
            .context("reading standard input")?;
        Ok(("<stdin>".to_string(), s))
    } else {
        let s = std::fs::read_to_string(inputs).with_context(|| format!("reading {inputs}"))?;
        Ok((inputs.to_string(), s))
    }
}

/// The numbers of a data line into `x`, column c feeding input `order[c]`.
fn parse_row(
    source: &str,
    line_no: usize,
    cols: &[&str],
    order: &[usize],
    names: &[&str],
    x: &mut [f64],
) -> anyhow::Result<()> {
    if cols.len() != x.len() {
        let wanted: Vec<&str> = order.iter().map(|&i| names[i]).collect();
        bail!(
            "{source}: line {line_no}: expected {} columns ({}), found {}",
            x.len(),
            wanted.join(", "),
            cols.len()
        );
    }
    for (c, raw) in cols.iter().enumerate() {
        let v: f64 = raw.parse().map_err(|_| {
            anyhow::anyhow!(
                "{source}: line {line_no}, column {}: expected a number, found '{}'",
                c + 1,
                echo(raw)
            )
        })?;
        if !v.is_finite() {
            bail!(
                "{source}: line {line_no}, column {}: expected a finite number, found '{}'",
                c + 1,
                echo(raw)
            );
        }
        x[order[c]] = v;
    }
    Ok(())
}

/// The input each column of a header line feeds: columns matched to inputs by name, every
/// input exactly once.
fn header_order(
    source: &str,
    line_no: usize,
    cols: &[&str],
    system: &FuzzySystem,
) -> anyhow::Result<Vec<usize>> {
    let names: Vec<&str> = system.inputs.iter().map(|v| v.name.as_str()).collect();
    let mut seen = vec![false; names.len()];
    let mut order = Vec::with_capacity(cols.len());
    for (c, raw) in cols.iter().enumerate() {
        let name = raw.trim_matches('"');
        let Some(i) = system.input_index(name) else {
            bail!(
                "{source}: line {line_no}, column {}: unknown input '{}' in the header (inputs: {})",
                c + 1,
                echo(name),
                echo(&names.join(", "))
            );
        };
        if std::mem::replace(&mut seen[i], true) {
            bail!(
                "{source}: line {line_no}, column {}: input '{}' appears twice in the header",
                c + 1,
                echo(name)
            );
        }
        order.push(i);
    }
    if let Some(i) = seen.iter().position(|s| !s) {
        bail!(
            "{source}: line {line_no}: the header has no column for input '{}'",
            names[i]
        );
    }
    Ok(order)
}

/// The file's options, each overridden by its flag when given.
fn options(args: &EvalArgs, file: EngineOptions) -> EngineOptions {
    EngineOptions {
        resolution: args.resolution.unwrap_or(file.resolution),
        out_of_range: args.out_of_range.unwrap_or(file.out_of_range),
        firing_threshold: args.firing_threshold.unwrap_or(file.firing_threshold),
        maxima: args.maxima.unwrap_or(file.maxima),
        ..file
    }
}

pub fn run(args: EvalArgs) -> anyhow::Result<()> {
    let doc = super::load(&args.fis, args.format)?;
    let system = &doc.system;
    let options = options(&args, doc.options());
    let policy = options.out_of_range;
    let engine = Engine::new(system, options).with_context(|| format!("{}", args.fis.display()))?;

    let (source, text) = read_inputs(&args.inputs)?;

    let n_in = engine.num_inputs();
    let n_out = engine.num_outputs();
    let names: Vec<&str> = system.inputs.iter().map(|v| v.name.as_str()).collect();
    // column c of a row feeds input order[c]; a first row with no number is a header
    let mut order: Option<Vec<usize>> = None;

    // The whole result is built in memory and written at the end, so a bad row leaves no
    // partial CSV behind (the input is in memory already).
    let mut out = csv::Writer::from_writer(Vec::with_capacity(text.len() + 64));
    let fail = |e: csv::Error| anyhow::anyhow!("writing output: {e}");
    out.write_record(system.outputs.iter().map(|v| v.name.as_str()))
        .map_err(fail)?;

    let mut ws = engine.workspace();
    // The rows are one sequence, as fuzzylite evaluates them: a lock-previous output keeps
    // the value of the row before.
    let mut state = engine.state();
    let mut x = vec![0.0; n_in];
    let mut y = vec![0.0; n_out];
    let mut field = String::with_capacity(32);
    let (mut rows, mut fallbacks, mut outside) = (0usize, 0usize, 0usize);
    let (mut first_fallback, mut first_outside) = (None, None);
    Rows::new(&text).each(&source, |line_no, cols| {
        let order = match &order {
            Some(o) => o,
            None if cols.iter().all(|c| c.parse::<f64>().is_err()) => {
                // A header: columns mapped to inputs by name.
                order = Some(header_order(&source, line_no, cols, system)?);
                return Ok(());
            }
            None => order.insert((0..n_in).collect()),
        };
        parse_row(&source, line_no, cols, order, &names, &mut x)?;
        let ev = engine
            .evaluate_with(&x, &mut y, &mut ws, &mut state)
            .with_context(|| format!("{source}: line {line_no}"))?;
        rows += 1;
        if !ev.fallback_outputs().is_empty() {
            fallbacks += 1;
            first_fallback.get_or_insert(line_no);
        }
        if !ev.out_of_range_inputs.is_empty() {
            outside += 1;
            first_outside.get_or_insert(line_no);
        }
        for v in &y {
            // Display prints the shortest text that parses back to the same f64.
            use std::fmt::Write as _;
            field.clear();
            let _ = write!(field, "{v}");
            out.write_field(&field).map_err(fail)?;
        }
        out.write_record(None::<&[u8]>).map_err(fail)
    })?;
    let out = out
        .into_inner()
        .map_err(|e| anyhow::anyhow!("writing output: {e}"))?;
    let stdout = std::io::stdout();
    let mut w = BufWriter::with_capacity(1 << 16, stdout.lock());
    w.write_all(&out)
        .and_then(|()| w.flush())
        .context("writing output")?;

    if let Some(line) = first_fallback {
        say!(
            "warning: {fallbacks} of {rows} rows had an output with no rule fired (or an empty output set), which took its default; first on {source} line {line}"
        );
    }
    if let Some(line) = first_outside {
        let what = match policy {
            OutOfRange::Unclamped => "used as given",
            _ => "clamped",
        };
        say!(
            "warning: {outside} of {rows} rows had inputs outside their range ({what}); first on {source} line {line}"
        );
    }
    Ok(())
}
