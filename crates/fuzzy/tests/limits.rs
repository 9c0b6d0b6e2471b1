//! Sizes that come from the input never decide an allocation unchecked, and evaluation time
//! grows linearly with the rule count (issue 7, items 6 and 8).

use crate::common;
use crate::large;

use std::sync::mpsc;
use std::time::Duration;

use common::*;
use spacearm_fuzzy::{Engine, EngineOptions, FuzzyError, FuzzySystem, Resolution, parse_fis};

/// A small valid file; line 5 is NumInputs, 6 NumOutputs, 7 NumRules, 13 [Input1], 16 its
/// NumMFs, 26-27 the rules.
const SMALL: &str = "[System]
Name='small'
Type='mamdani'
Version=2.0
NumInputs=1
NumOutputs=1
NumRules=2
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'
[Input1]
Name='x'
Range=[0 1]
NumMFs=2
MF1='lo':'trimf',[0 0 1]
MF2='hi':'trimf',[0 1 1]
[Output1]
Name='y'
Range=[0 1]
NumMFs=2
MF1='lo':'trimf',[0 0 1]
MF2='hi':'trimf',[0 1 1]
[Rules]
1, 1 (1) : 1
2, 2 (1) : 1
";

fn with_line(n: usize, text: &str) -> String {
    SMALL
        .lines()
        .enumerate()
        .map(|(i, l)| if i + 1 == n { text } else { l })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Counts of 10⁹ and more are read as counts of entries that are missing, not as sizes to
/// reserve (which aborted the process: `memory allocation of … bytes failed`).
#[test]
fn huge_counts_in_a_file_are_errors_about_missing_entries() {
    for count in ["1000000000", "1000000000000000000", &usize::MAX.to_string()] {
        let cases = [
            (5, "NumInputs", 1, "a [Input2] section"),
            (6, "NumOutputs", 1, "a [Output2] section"),
            (7, "NumRules", 28, "rule lines"),
            (16, "NumMFs", 13, "an MF3= entry in [Input1]"),
        ];
        for (line, key, err_line, expected) in cases {
            let text = with_line(line, &format!("{key}={count}"));
            match parse_fis(&text) {
                Err(FuzzyError::Parse {
                    line: l,
                    expected: e,
                    ..
                }) => {
                    assert_eq!(l, err_line, "{key}={count}: {e}");
                    assert!(
                        e.contains(expected) && e.contains(count),
                        "{key}={count}: {e}"
                    );
                }
                other => panic!("{key}={count}: {other:?}"),
            }
        }
    }
    // Beyond what a count can hold: not a number.
    let text = with_line(7, "NumRules=100000000000000000000");
    let e = parse_fis(&text).unwrap_err().to_string();
    assert!(e.starts_with("line 7: expected a whole number"), "{e}");
}

/// Two inputs of 10⁵ terms each: the rule index by term pair would have 10¹⁰ cells. The
/// engine builds without it and still finds the rules that fire.
#[test]
fn pair_index_is_not_built_from_a_huge_product_of_term_counts() {
    let n = 100_000;
    let peaks = |name: &str| {
        let terms = (0..n)
            .map(|t| {
                let c = t as f64;
                term(&format!("P{t}"), "trimf", &[c - 1.0, c, c + 1.0])
            })
            .collect();
        input(name, [0.0, (n - 1) as f64], terms)
    };
    let mut s = FuzzySystem::mamdani("wide");
    s.inputs = vec![peaks("a"), peaks("b")];
    s.outputs = vec![output(
        "y",
        [0.0, 4.0],
        vec![
            term("low", "trimf", &[0.0, 1.0, 2.0]),
            term("high", "trimf", &[2.0, 3.0, 4.0]),
        ],
    )];
    s.rules = vec![
        rule(&[5, 7], &[1], 1.0, false),
        rule(&[70_000, 99_999], &[2], 1.0, false),
    ];
    for resolution in [Resolution::Exact, Resolution::Matlab(101)] {
        let e = Engine::new(
            &s,
            EngineOptions {
                resolution,
                ..Default::default()
            },
        )
        .unwrap();
        // Term k peaks at k - 1: rule 1 fires fully at (4, 6), rule 2 at (69 999, 99 998).
        let (y, ev) = e.evaluate_once(&[4.0, 6.0]).unwrap();
        assert!(
            (y[0] - 1.0).abs() < 1e-12 && ev.fallback_outputs().is_empty(),
            "{y:?}"
        );
        let (y, _) = e.evaluate_once(&[69_999.0, 99_998.0]).unwrap();
        assert!((y[0] - 3.0).abs() < 1e-12, "{y:?}");
        let (_, ev) = e.evaluate_once(&[4.0, 7.0]).unwrap();
        assert!(ev.no_rule_fired.contains(0));
    }
}

/// A one-input system whose output has `n` terms, all used; only rule 1 (term 1) fires at
/// x = 0, so the aggregate is term 1 clipped at 1 whatever the other terms are.
fn many_output_terms(n: usize, mf: &str, params: impl Fn(usize) -> Vec<f64>) -> FuzzySystem {
    let mut s = FuzzySystem::mamdani("many");
    s.inputs = vec![input(
        "x",
        [0.0, 1.0],
        vec![
            term("zero", "trimf", &[0.0, 0.0, 1.0]),
            term("one", "trimf", &[0.0, 1.0, 1.0]),
        ],
    )];
    let terms = (0..n)
        .map(|t| term(&format!("T{t}"), mf, &params(t)))
        .collect();
    s.outputs = vec![output("y", [0.0, 1.0], terms)];
    s.rules = (0..n)
        .map(|t| rule(&[if t == 0 { 1 } else { 2 }], &[t as i32 + 1], 1.0, false))
        .collect();
    s
}

/// matlab:10⁶ on an output with 5 000 terms: a table of 5·10⁹ samples (40 GB) was allocated
/// when the engine was built. Beyond the table limit the terms are sampled on each evaluation,
/// which gives the same numbers as the table does.
#[test]
fn sampled_outputs_beyond_the_table_limit_are_sampled_each_time() {
    let nested = |t: usize| vec![0.1, 0.5, 0.9 - 0.3 * t as f64 / 5000.0];
    let big = many_output_terms(5000, "trimf", nested);
    let small = many_output_terms(1, "trimf", nested);
    let opts = |n| EngineOptions {
        resolution: Resolution::Matlab(n),
        ..Default::default()
    };
    let (yb, _) = Engine::new(&big, opts(1_000_000))
        .unwrap()
        .evaluate_once(&[0.0])
        .unwrap();
    let (ys, _) = Engine::new(&small, opts(1_000_000))
        .unwrap()
        .evaluate_once(&[0.0])
        .unwrap();
    assert_eq!(yb[0].to_bits(), ys[0].to_bits(), "{yb:?} vs {ys:?}");
    // The sampled centroid of the triangle [0.1 0.5 0.9] is its middle, up to rounding.
    assert!((yb[0] - 0.5).abs() < 1e-12, "{yb:?}");
}

/// Exact integration tabulates every used term on every knot interval: 3 000 overlapping
/// terms need 1.8·10⁷ entries, beyond the limit, which is a clear error rather than hundreds
/// of megabytes (and 20 000 terms, 13 GB, an abort). Adaptive quadrature of 300 Gaussians
/// likewise (its split buffer would be 7·10⁶ long, its sample buffer 1 GB).
#[test]
fn exact_tables_beyond_the_limit_are_an_error_naming_the_output() {
    let nested = |t: usize| vec![0.1, 0.5, 0.9 - 0.3 * t as f64 / 3000.0];
    let s = many_output_terms(3000, "trimf", nested);
    let e = Engine::new(&s, EngineOptions::default()).unwrap_err();
    assert!(matches!(e, FuzzyError::TooLarge { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(
        msg.starts_with("output 'y': exact integration of 3000 terms")
            && msg.contains(&format!("limit of {}", spacearm_fuzzy::MAX_TABLE_ENTRIES))
            && msg.contains("matlab:N"),
        "{msg}"
    );
    // The same system sampled builds and evaluates.
    let opts = EngineOptions {
        resolution: Resolution::Matlab(101),
        ..Default::default()
    };
    let (y, _) = Engine::new(&s, opts)
        .unwrap()
        .evaluate_once(&[0.0])
        .unwrap();
    assert!((y[0] - 0.5).abs() < 1e-12, "{y:?}");

    let gauss = |t: usize| vec![0.05, t as f64 / 300.0];
    let s = many_output_terms(300, "gaussmf", gauss);
    let msg = Engine::new(&s, EngineOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        msg.starts_with("output 'y': adaptive quadrature of 300 contributions"),
        "{msg}"
    );
}

/// Runs `f` on another thread and fails if it takes longer than `limit`.
fn within<T: Send + 'static>(limit: Duration, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(limit)
        .unwrap_or_else(|_| panic!("took longer than {limit:?}"))
}

/// 10⁵ rules listed in the order furthest from the engine's rule index, every rule firing:
/// the rules were put back in order by an insertion sort per evaluation, ~2.5·10⁹ swaps
/// (more than a minute even optimised). Linear work takes milliseconds, even unoptimised;
/// the limit leaves a wide margin for a loaded machine.
#[test]
fn a_hundred_thousand_rules_evaluate_in_linear_time() {
    let y = within(Duration::from_secs(60), || {
        let s = large::large_sugeno([10, 10, 1000]);
        let e = Engine::new(&s, EngineOptions::default()).unwrap();
        let mut ws = e.workspace();
        let mut y = [0.0];
        let mut all = Vec::new();
        for x in [[0.1, -0.3, 0.7], [-0.9, 0.2, 0.0], [0.5, 0.5, -0.5]] {
            e.evaluate(&x, &mut y, &mut ws).unwrap();
            all.push((x, y[0]));
        }
        all
    });
    // Bit for bit MATLAB's weighted average, Σ wᵢzᵢ / Σ wᵢ summed in rule order: the rule
    // order fixes the rounding, and the speed-up must not change it.
    let s = large::large_sugeno([10, 10, 1000]);
    for (x, got) in y {
        let (mut num, mut den) = (0.0, 0.0);
        for (r, rule) in s.rules.iter().enumerate() {
            let mut w = 1.0;
            for (i, &a) in rule.antecedents.iter().enumerate() {
                let p = &s.inputs[i].terms[a as usize - 1].params;
                let t = (x[i] - p[1]) / p[0];
                w *= (-t * t / 2.0).exp();
            }
            let w = large::weight(r) * w;
            let z = s.outputs[0].terms[rule.consequents[0] as usize - 1].params[0];
            num += w * z;
            den += w;
        }
        assert_eq!(
            got.to_bits(),
            (num / den).to_bits(),
            "{x:?}: {got} vs {}",
            num / den
        );
    }
}

/// The same rule base as Mamdani with sum aggregation, integrated exactly: every fired rule
/// is its own contribution, each clipped at its own level, so a knot interval holds ~3·10⁴
/// of them; they were summed again at the ends of every piece (O(n²) per interval, hours
/// unoptimised).
#[test]
fn exact_sum_aggregation_of_many_rules_is_not_quadratic() {
    let x = [0.1, -0.3, 0.7];
    let y = within(Duration::from_secs(60), move || {
        let s = large::large_mamdani_sum([10, 10, 1000]);
        let e = Engine::new(&s, EngineOptions::default()).unwrap();
        e.evaluate_once(&x).unwrap().0[0]
    });
    // Under sum aggregation the centroid is Σ cᵢAᵢ / Σ Aᵢ over the rules' clipped triangles
    // (all inside the range): a triangle of half-width h clipped at w has area h·w·(2 − w)
    // and, being symmetric, its centre cᵢ as centroid.
    let s = large::large_mamdani_sum([10, 10, 1000]);
    let (mut num, mut den) = (0.0, 0.0);
    for (r, rule) in s.rules.iter().enumerate() {
        let mut w = 1.0f64;
        for (i, &a) in rule.antecedents.iter().enumerate() {
            let p = &s.inputs[i].terms[a as usize - 1].params;
            let t = (x[i] - p[1]) / p[0];
            w = w.min((-t * t / 2.0).exp());
        }
        let w = large::weight(r) * w;
        let (c, _) = large::triangle(rule.consequents[0] as usize - 1);
        let area = 0.25 * w * (2.0 - w);
        num += c * area;
        den += area;
    }
    assert!((y - num / den).abs() < 1e-12, "{y} vs {}", num / den);
}

/// Sample counts are capped at MAX_SAMPLES, in the option strings and in code, with a message
/// that states the limit.
#[test]
fn sample_counts_beyond_the_cap_are_clear_errors() {
    let max = spacearm_fuzzy::MAX_SAMPLES;
    for text in [
        format!("matlab:{}", max + 1),
        "midpoint:99999999999999999999".into(),
    ] {
        let msg = text.parse::<Resolution>().unwrap_err().to_string();
        assert!(msg.contains(&format!("N <= {max}")), "{msg}");
    }
    let s = parse_fis(SMALL).unwrap();
    for resolution in [
        Resolution::Matlab(usize::MAX),
        Resolution::Midpoint(max + 1),
    ] {
        let opts = EngineOptions {
            resolution,
            ..Default::default()
        };
        let msg = Engine::new(&s, opts).unwrap_err().to_string();
        assert!(msg.contains(&format!("N <= {max}")), "{msg}");
    }
}
