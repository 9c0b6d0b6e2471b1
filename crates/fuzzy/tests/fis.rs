//! Reading what MATLAB writes, writing what it reads, and precise errors for malformed files.

use spacearm_fuzzy::{Connection, Engine, EngineOptions, FuzzyError, SystemType, parse_fis};

/// The toolbox's classic tipping example, in the layout `writefis` produces.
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

#[test]
fn reads_what_matlab_writes() {
    let s = parse_fis(TIPPER).unwrap();
    assert_eq!(s.name, "tipper");
    assert_eq!(s.system_type, SystemType::Mamdani);
    assert_eq!(s.version.as_deref(), Some("2.0"));
    assert_eq!(s.inputs.len(), 2);
    assert_eq!(s.inputs[1].terms[1].name, "delicious");
    assert_eq!(s.inputs[1].terms[1].params, vec![7.0, 9.0, 10.0, 10.0]);
    assert_eq!(s.outputs[0].range, [0.0, 30.0]);
    assert_eq!(s.rules[1].antecedents, vec![2, 0]);
    assert_eq!(s.rules[0].connection, Connection::Or);
    assert_eq!(s.input_index("food"), Some(1));
    assert_eq!(s.output_index("tip"), Some(0));
    assert_eq!(s.output_index("nope"), None);
    // Service 5, food anything: only rule 2 fires fully; the average triangle's centroid is 15.
    let e = Engine::new(&s, EngineOptions::default()).unwrap();
    let (y, _) = e.evaluate_once(&[5.0, 5.0]).unwrap();
    assert!(y[0] > 14.0 && y[0] < 16.0, "{y:?}");
}

#[test]
fn accepts_comments_quotes_and_layout_variants() {
    let text = "% a comment line\n# another\n[System]\nName=\"quoted twice\"\nType='sugeno'  % trailing\n\
                NumInputs=1\nNumOutputs=1\nNumRules=1\nAndMethod='prod'\nOrMethod='probor'\nImpMethod='prod'\n\
                AggMethod='sum'\nDefuzzMethod='wtaver'\nSomeNewKey=3\n\n[Input1]\nName=x\nRange=[0, 1]\nNumMFs=1\n\
                MF1 = 'a % b' : 'trimf' , [0 0.5 1]\n[Output1]\nName='y'\nRange=[0 1]\nNumMFs=1\nMF1='c':'linear',[2 -1]\n\
                [Rules]\n1 1 (0.5) : 1\n";
    let s = parse_fis(text).unwrap();
    assert_eq!(s.name, "quoted twice");
    assert_eq!(s.inputs[0].name, "x");
    assert_eq!(s.inputs[0].terms[0].name, "a % b");
    assert_eq!(s.rules[0].consequents, vec![1]);
    assert_eq!(s.rules[0].weight, 0.5);
    assert!(Engine::new(&s, EngineOptions::default()).is_ok());
}

#[test]
fn writes_what_it_reads() {
    let s = parse_fis(TIPPER).unwrap();
    let text = s.to_fis();
    assert_eq!(parse_fis(&text).unwrap(), s);
    // The layout is MATLAB's.
    assert!(text.contains("MF1='poor':'gaussmf',[1.5 0]"), "{text}");
    assert!(text.contains("1 1, 1 (1) : 2"), "{text}");
    assert!(text.starts_with("[System]\nName='tipper'\nType='mamdani'\nVersion=2.0\n"));
}

#[test]
fn numbers_survive_bit_for_bit() {
    let mut s = parse_fis(TIPPER).unwrap();
    let tricky = [
        0.1,
        1.0 / 3.0,
        -0.0,
        1e-300,
        5e-324,
        1.7976931348623157e308,
        -2.5e-7,
        123456789012345680.0,
        0.30000000000000004,
    ];
    s.inputs[0].terms[0].params = vec![tricky[0], tricky[1]];
    s.outputs[0].terms[0].params = tricky[2..5].to_vec();
    s.outputs[0].terms[1].params = tricky[5..8].to_vec();
    s.rules[0].weight = tricky[8];
    let back = parse_fis(&s.to_fis()).unwrap();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&back.inputs[0].terms[0].params), bits(&tricky[0..2]));
    assert_eq!(bits(&back.outputs[0].terms[0].params), bits(&tricky[2..5]));
    assert_eq!(bits(&back.outputs[0].terms[1].params), bits(&tricky[5..8]));
    assert_eq!(back.rules[0].weight.to_bits(), tricky[8].to_bits());
}

/// Replace line `n` (1-based) of the tipper file.
fn with_line(n: usize, text: &str) -> String {
    TIPPER
        .lines()
        .enumerate()
        .map(|(i, l)| if i + 1 == n { text } else { l })
        .collect::<Vec<_>>()
        .join("\n")
}

fn parse_error(text: &str) -> Option<(usize, String, String)> {
    match parse_fis(text) {
        Err(FuzzyError::Parse {
            line,
            expected,
            found,
        }) => Some((line, expected, found)),
        Err(other) => panic!("expected a parse error, got {other:?}"),
        Ok(_) => None,
    }
}

#[test]
fn malformed_files_name_the_line_and_the_expectation() {
    // Line numbers of TIPPER: 5 NumInputs, 7 NumRules, 14 [Input1], 16 its Range, 17 its
    // NumMFs, 18 its MF1, 27 [Input2]'s MF2, 38-40 the rules.
    let cases: Vec<(String, usize, &str)> = vec![
        (
            "Name='x'\n[System]".to_string(),
            1,
            "[System] section header",
        ),
        (with_line(5, "NumInputs=two"), 5, "whole number"),
        (with_line(18, "MF1='poor' 'gaussmf',[1.5 0]"), 18, "':'"),
        (
            with_line(18, "MF1='poor':'gaussmf',1.5 0"),
            18,
            "bracketed list",
        ),
        (
            with_line(18, "MF1='poor':'gaussmf',[1.5 zero]"),
            18,
            "finite number",
        ),
        (with_line(18, "MF1='poor:'gaussmf',[1.5 0]"), 18, "':'"),
        (
            with_line(18, "MF1='poor':'gaussmf',[1.5 inf]"),
            18,
            "finite number",
        ),
        (with_line(16, "Range=[0]"), 16, "two numbers"),
        (with_line(16, "Range 0 10"), 16, "Key=value"),
        (
            with_line(38, "1 1 1, 1 (1) : 2"),
            38,
            "2 input term indices",
        ),
        (
            with_line(38, "1 1, 1 (1) : 3"),
            38,
            "connection 1 (AND) or 2 (OR)",
        ),
        (with_line(38, "1 1, 1 1 : 2"), 38, "weight in parentheses"),
        (with_line(38, "1 x, 1 (1) : 2"), 38, "integer term index"),
        (with_line(38, "1 1, 1 (1)"), 38, "a rule like"),
        (
            with_line(38, "1 1 1 (1) : 2 3"),
            38,
            "connection 1 (AND) or 2 (OR)",
        ),
        (
            with_line(14, "[Inputs1]"),
            14,
            "numbered section like [Input1]",
        ),
        (
            with_line(14, "[Foo]"),
            14,
            "[System], [InputN], [OutputN] or [Rules]",
        ),
        (with_line(2, "Title='tipper'"), 1, "Name= entry in [System]"),
        (
            with_line(3, "Type='type-2'"),
            3,
            "Type='mamdani' or Type='sugeno'",
        ),
        (
            with_line(7, "NumRules=4"),
            41,
            "4 rule lines (NumRules=4 on line 7)",
        ),
        (with_line(7, "NumRules=2"), 40, "no more rules"),
        (with_line(5, "NumInputs=3"), 1, "[Input3] section"),
        (with_line(17, "NumMFs=4"), 14, "MF4= entry"),
        (with_line(17, "NumMFs=2"), 20, "at most 2 terms"),
        (
            with_line(27, "MF1='x':'trimf',[0 1 2]"),
            27,
            "one MF1= entry",
        ),
        (with_line(16, "Range=[0 10"), 16, "bracketed list"),
    ];
    for (text, line, expected) in cases {
        let (l, e, found) =
            parse_error(&text).unwrap_or_else(|| panic!("no error for case {expected:?}"));
        assert_eq!(
            l, line,
            "expected {expected:?}; got line {l}: {e} (found {found})"
        );
        assert!(
            e.contains(expected),
            "line {l}: {e:?} should mention {expected:?}"
        );
        let msg = FuzzyError::Parse {
            line: l,
            expected: e,
            found,
        }
        .to_string();
        assert!(msg.starts_with(&format!("line {line}: expected ")), "{msg}");
    }
}

mod never_panics {
    use proptest::prelude::*;
    use spacearm_fuzzy::{Engine, EngineOptions, parse_fis};

    proptest! {
        #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

        /// Random edits of a valid file: the parser and the engine builder return errors,
        /// never panic, and whatever builds also evaluates.
        #[test]
        fn mutated_files(edits in prop::collection::vec((0..2000usize, prop::sample::select(&["", "'", "\"", "[", "]", ",", ":", "=", "(", ")", "%", "-", "0", "9", "1e999", "nan", " ", "\n", "é", "MF9=", "[Input3]"][..])), 1..6)) {
            let mut text = super::TIPPER.to_string();
            for (pos, ins) in edits {
                let mut p = pos % (text.len() + 1);
                while !text.is_char_boundary(p) {
                    p -= 1;
                }
                if ins.is_empty() {
                    if p < text.len() {
                        let mut end = p + 1;
                        while !text.is_char_boundary(end) {
                            end += 1;
                        }
                        text.replace_range(p..end, "");
                    }
                } else {
                    text.insert_str(p, ins);
                }
            }
            if let Ok(s) = parse_fis(&text)
                && let Ok(e) = Engine::new(&s, EngineOptions::default()) {
                    let x = vec![5.0; e.num_inputs()];
                    let _ = e.evaluate_once(&x);
                }
        }
    }
}
