//! Error messages: found after parsing, they still name the .fis line; they count inputs and
//! outputs from 1 as MATLAB does; numbers and echoed input stay short (issue 7, item 14).

use crate::common;

use common::*;
use spacearm_fuzzy::{
    Engine, EngineOptions, FuzzyError, FuzzySystem, OutOfRange, SourceLines, parse_fis,
};

/// MATLAB's tipper. Lines: 2 Name, 5 NumInputs, 8 AndMethod, 12 DefuzzMethod, 14 [Input1],
/// 15 its Name, 16 its Range, 18 its MF1, 22 [Input2], 23 its Name, 29 [Output1], 33-35 its
/// MF1-MF3, 38-40 the rules.
const TIPPER: &str = "[System]
Name='tipper'
Type='mamdani'
Version=2.0
NumInputs=2
NumOutputs=1
NumRules=3
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='service'
Range=[0 10]
NumMFs=3
MF1='poor':'gaussmf',[1.5 0]
MF2='good':'gaussmf',[1.5 5]
MF3='excellent':'gaussmf',[1.5 10]

[Input2]
Name='food'
Range=[0 10]
NumMFs=2
MF1='rancid':'trapmf',[0 0 1 3]
MF2='delicious':'trapmf',[7 9 10 10]

[Output1]
Name='tip'
Range=[0 30]
NumMFs=3
MF1='cheap':'trimf',[0 5 10]
MF2='average':'trimf',[10 15 20]
MF3='generous':'trimf',[20 25 30]

[Rules]
1 1, 1 (1) : 2
2 0, 2 (1) : 1
3 2, 3 (1) : 2
";

fn with_line(n: usize, text: &str) -> String {
    TIPPER
        .lines()
        .enumerate()
        .map(|(i, l)| if i + 1 == n { text } else { l })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The message of the error building an engine from `text` gives.
fn build_error(text: &str) -> String {
    let s = parse_fis(text).unwrap_or_else(|e| panic!("parses: {e}"));
    Engine::new(&s, EngineOptions::default())
        .expect_err("an invalid system")
        .to_string()
}

#[test]
fn errors_found_after_parsing_name_the_line() {
    let cases = [
        (
            18,
            "MF1='poor':'trimf',[0 1]",
            "variable 'service', term 'poor': trimf takes 3 parameters, found 2",
        ),
        (
            18,
            "MF1='poor':'trimf',[2 1 0]",
            "variable 'service', term 'poor': trimf parameters [2 1 0] are invalid: trimf needs a <= b <= c",
        ),
        (
            18,
            "MF1='poor':'foomf',[1 2]",
            "unsupported membership function type 'foomf' here",
        ),
        (
            35,
            "MF3='generous':'constant',[20]",
            "variable 'tip', term 'generous': unsupported membership function type 'constant'",
        ),
        (
            16,
            "Range=[10 0]",
            "variable 'service': range [10 0] must be finite with min < max",
        ),
        (
            23,
            "Name='service'",
            "input name 'service' is used more than once",
        ),
        (2, "Name=''", "system name \"\" cannot be written"),
        (8, "AndMethod='myand'", "unsupported AND method 'myand'"),
        (
            12,
            "DefuzzMethod='wtaver'",
            "unsupported defuzzification method 'wtaver'",
        ),
        (
            39,
            "2 7, 2 (1) : 1",
            "rule 2: input 'food' has 2 terms, term index 7 is out of range",
        ),
        (
            39,
            "2 0, -9 (1) : 1",
            "rule 2: output 'tip' has 3 terms, term index -9 is out of range",
        ),
        (
            39,
            "2 0, 2 (1.5) : 1",
            "rule 2: weight 1.5 must be in [0, 1]",
        ),
        (
            39,
            "0 0, 2 (1) : 1",
            "rule 2: every antecedent is 0 (don't care)",
        ),
    ];
    for (line, text, expected) in cases {
        let msg = build_error(&with_line(line, text));
        assert!(
            msg.starts_with(&format!("line {line}: ")) && msg.contains(expected),
            "{text}: {msg}"
        );
    }
}

#[test]
fn the_line_travels_with_the_error() {
    let s = parse_fis(&with_line(18, "MF1='poor':'trimf',[0 1]")).unwrap();
    let e = Engine::new(&s, EngineOptions::default()).unwrap_err();
    assert_eq!(e.line(), Some(18));
    assert!(
        matches!(
            e.unlocated(),
            FuzzyError::ParameterCount {
                expected: 3,
                found: 2,
                ..
            }
        ),
        "{e:?}"
    );
    // Parse errors have their line too.
    assert_eq!(
        parse_fis(&with_line(5, "NumInputs=x")).unwrap_err().line(),
        Some(5)
    );
}

#[test]
fn sugeno_rule_errors_name_the_line() {
    let text = "[System]\nName='s'\nType='sugeno'\nNumInputs=1\nNumOutputs=1\nNumRules=2\n\
                AndMethod='prod'\nOrMethod='probor'\nImpMethod='prod'\nAggMethod='sum'\nDefuzzMethod='wtaver'\n\
                [Input1]\nName='x'\nRange=[0 1]\nNumMFs=1\nMF1='a':'trimf',[0 0.5 1]\n\
                [Output1]\nName='y'\nRange=[0 1]\nNumMFs=1\nMF1='c':'linear',[2]\n\
                [Rules]\n1, 1 (1) : 1\n1, -1 (1) : 1\n";
    let msg = build_error(text);
    assert!(
        msg.starts_with("line 21: variable 'y', term 'c': linear takes 2 parameters, found 1"),
        "{msg}"
    );
    let fixed = text.replace("[2]", "[2 0]");
    assert!(
        build_error(&fixed).starts_with("line 24: rule 2: output 'y' has a negated consequent"),
        "{}",
        build_error(&fixed)
    );
}

/// A system built in code has no lines, and one whose rules or terms were added or removed
/// after parsing drops the lines that no longer fit.
#[test]
fn systems_built_or_edited_in_code_name_no_line() {
    let mut s = single_rule([0.0, 1.0], vec![term("t", "trimf", &[0.0, 1.0])], 1);
    assert!(s.source.is_empty());
    let msg = Engine::new(&s, EngineOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        msg.starts_with("variable 'y', term 't': trimf takes 3"),
        "{msg}"
    );
    s.outputs[0].terms[0].params = vec![0.0, 0.5, 1.0];
    s.rules[0].weight = 2.0;
    let msg = Engine::new(&s, EngineOptions::default())
        .unwrap_err()
        .to_string();
    assert_eq!(msg, "rule 1: weight 2 must be in [0, 1]");

    let mut parsed = parse_fis(TIPPER).unwrap();
    assert!(!parsed.source.is_empty());
    parsed.rules.remove(2);
    parsed.rules[0].weight = -1.0;
    let msg = Engine::new(&parsed, EngineOptions::default())
        .unwrap_err()
        .to_string();
    assert_eq!(msg, "rule 1: weight -1 must be in [0, 1]");
    // Where a system was read from is no part of what it is.
    let mut again = parse_fis(&format!("% comment\n\n{TIPPER}")).unwrap();
    assert_eq!(again, parse_fis(TIPPER).unwrap());
    again.source = SourceLines::default();
    assert_eq!(again, parse_fis(TIPPER).unwrap());
}

#[test]
fn rule_arity_messages_quote_the_rule_once() {
    let (e, expected) = (
        parse_fis(&with_line(38, "1 1 1, 1 (1) : 2")).unwrap_err(),
        "line 38: expected 2 input term indices before ',', found 3 in rule \"1 1 1, 1\"",
    );
    let msg = e.to_string();
    assert!(msg.starts_with(expected), "{msg}");
    let msg = parse_fis(&with_line(38, "1 1 (1) : 2"))
        .unwrap_err()
        .to_string();
    assert_eq!(
        msg,
        "line 38: expected 3 term indices (2 inputs, 1 outputs), found 2 in rule \"1 1\""
    );
    // Other found-texts are quoted once, with the quotes of the file left as they are.
    let msg = parse_fis(&with_line(18, "MF1='poor' 'gaussmf',[1.5 0]"))
        .unwrap_err()
        .to_string();
    assert!(msg.ends_with("found \"'gaussmf',[1.5 0]\""), "{msg}");
}

#[test]
fn an_empty_file_says_so() {
    for text in ["", "\n\n", "% only a comment\n   # and another\n"] {
        let e = parse_fis(text).unwrap_err();
        assert!(matches!(e, FuzzyError::EmptyFile { .. }), "{e:?}");
        assert_eq!(
            e.to_string(),
            "the file is empty: expected a [System] section"
        );
    }
    // FLL and FCL files say what they start with (an empty .fll was "expected a [System]
    // section", a .fis section).
    for text in ["", "\n# a comment\n"] {
        let e = spacearm_fuzzy::parse_fll(text).unwrap_err().to_string();
        assert_eq!(
            e,
            "the file is empty: expected an `Engine:` line and variables"
        );
    }
    for text in ["", "(* a comment *)\n"] {
        let e = spacearm_fuzzy::parse_fcl(text).unwrap_err().to_string();
        assert_eq!(e, "the file is empty: expected a FUNCTION_BLOCK");
    }
    // Sections but no [System]: the ordinary message.
    let msg = parse_fis("[Rules]\n").unwrap_err().to_string();
    assert_eq!(
        msg,
        "line 1: expected a [System] section, found none in the file"
    );
}

#[test]
fn inputs_and_outputs_are_counted_from_one() {
    let s = parse_fis(TIPPER).unwrap();
    let e = Engine::new(&s, EngineOptions::default()).unwrap();
    let msg = e.evaluate_once(&[1.0, f64::NAN]).unwrap_err().to_string();
    assert_eq!(msg, "input 2 is NaN, expected a finite number");
    let strict = EngineOptions {
        out_of_range: OutOfRange::Error,
        ..Default::default()
    };
    let e = Engine::new(&s, strict).unwrap();
    let msg = e.evaluate_once(&[11.0, 5.0]).unwrap_err().to_string();
    assert_eq!(msg, "input 1 ('service') is 11, outside its range [0 10]");
    let opts = EngineOptions::default().with_output_default(0, f64::INFINITY);
    let msg = Engine::new(&s, opts).unwrap_err().to_string();
    assert!(msg.contains("default of output 1 is inf"), "{msg}");

    // A Sugeno output whose sum overflows.
    let mut sug = FuzzySystem::sugeno("big");
    sug.inputs = vec![input(
        "x",
        [0.0, 1.0],
        vec![term("a", "trimf", &[0.0, 0.5, 1.0])],
    )];
    sug.outputs = vec![output(
        "y",
        [0.0, 1.0],
        vec![term("c", "constant", &[1e308])],
    )];
    sug.defuzz_method = "wtsum".into();
    sug.rules = vec![rule(&[1], &[1], 1.0, false), rule(&[1], &[1], 1.0, false)];
    let e = Engine::new(&sug, EngineOptions::default()).unwrap();
    let msg = e.evaluate_once(&[0.5]).unwrap_err().to_string();
    assert_eq!(msg, "output 1 ('y') evaluated to inf");
}

#[test]
fn numbers_in_messages_are_short() {
    let msg = build_error(&with_line(16, "Range=[1e300 0]"));
    assert_eq!(
        msg,
        "line 16: variable 'service': range [1e300 0] must be finite with min < max"
    );
    let msg = build_error(&with_line(39, "2 0, 2 (1e300) : 1"));
    assert_eq!(msg, "line 39: rule 2: weight 1e300 must be in [0, 1]");
    let msg = build_error(&with_line(
        34,
        "MF2='average':'trimf',[1e300 1e299 -5e-324]",
    ));
    assert!(
        msg.contains("trimf parameters [1e300 1e299 -5e-324] are invalid"),
        "{msg}"
    );
    let strict = EngineOptions {
        out_of_range: OutOfRange::Error,
        ..Default::default()
    };
    let e = Engine::new(&parse_fis(TIPPER).unwrap(), strict).unwrap();
    let msg = e.evaluate_once(&[-1e300, 5.0]).unwrap_err().to_string();
    assert_eq!(
        msg,
        "input 1 ('service') is -1e300, outside its range [0 10]"
    );
}

/// Pieces of the input echoed in a message are cut to 60 characters, whatever their length.
#[test]
fn echoed_input_is_cut_short() {
    let long = "x".repeat(5000);
    let cut = format!("{}…", "x".repeat(60));
    let texts = [
        with_line(18, &format!("MF1='poor':'{long}',[1 2]")),
        with_line(8, &format!("AndMethod='{long}'")),
        with_line(18, &format!("MF1='{long}':'trimf',[0 1]")),
        with_line(
            27,
            "MF2='delicious':'trapmf',[4.000000000000001 3.0000000000000004 2.0000000000000004 1.0000000000000002]",
        ),
    ];
    for text in &texts {
        let msg = match parse_fis(text) {
            Ok(s) => Engine::new(&s, EngineOptions::default())
                .unwrap_err()
                .to_string(),
            Err(e) => e.to_string(),
        };
        assert!(
            msg.len() < 400 && msg.contains('…'),
            "{} characters: {msg}",
            msg.len()
        );
    }
    // Duplicate and unknown names, and parse errors whose expectation repeats a key.
    let mut s = parse_fis(TIPPER).unwrap();
    s.inputs[0].name = long.clone();
    s.inputs[1].name = long.clone();
    let msg = Engine::new(&s, EngineOptions::default())
        .unwrap_err()
        .to_string();
    // (The lines still fit the edited system: those of the two Name= entries.)
    assert_eq!(
        msg,
        format!("line 23: input name '{cut}' is used more than once")
    );
    s.inputs[1].name = format!("{long}\n");
    let msg = Engine::new(&s, EngineOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        msg.starts_with(&format!("line 23: input name \"{cut}\" cannot be written")),
        "{msg}"
    );
    let msg = parse_fis(&with_line(4, &format!("{long}=1\n{long}=2")))
        .unwrap_err()
        .to_string();
    assert!(msg.len() < 300 && msg.contains(&cut), "{msg}");
}

/// A UTF-8 byte-order mark before the text (as editors on Windows write it) is skipped by all
/// three readers, as by the URDF, TOML and CSV ones: the same system, and errors on the same
/// lines. It was "expected the [System] section header, found \"\\u{feff}\"".
#[test]
fn a_byte_order_mark_is_skipped_in_every_format() {
    use spacearm_fuzzy::{Document, Format, parse, write};
    let paper = parse_fis(include_str!("../../../presets/fuzzy_pid.fis")).unwrap();
    let doc = Document::new(paper.clone());
    for format in [Format::Fis, Format::Fll, Format::Fcl] {
        let text = write(&doc, format).unwrap();
        let plain = parse(&text, format).unwrap();
        let marked =
            parse(&format!("\u{feff}{text}"), format).unwrap_or_else(|e| panic!("{format:?}: {e}"));
        assert_eq!(marked.system, plain.system, "{format:?}");
        // A line broken after the mark is reported where it is.
        let mut lines: Vec<&str> = text.lines().collect();
        let at = lines.len() / 2;
        lines[at] = "%%% ]]] not a line of any format [[[";
        let broken = lines.join("\n");
        let line = |t: &str| parse(t, format).unwrap_err().line();
        assert!(line(&broken).is_some(), "{format:?}");
        assert_eq!(
            line(&format!("\u{feff}{broken}")),
            line(&broken),
            "{format:?}"
        );
    }
}
