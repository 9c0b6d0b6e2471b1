//! Helpers shared by the integration tests: small systems built in code.
#![allow(dead_code)]

use spacearm_fuzzy::{Connection, FuzzySystem, InputVariable, OutputVariable, Rule, Term};

pub fn term(name: &str, mf: &str, p: &[f64]) -> Term {
    Term::new(name, mf, p.to_vec())
}

pub fn input(name: &str, range: [f64; 2], terms: Vec<Term>) -> InputVariable {
    InputVariable {
        name: name.into(),
        range,
        terms,
    }
}

pub fn output(name: &str, range: [f64; 2], terms: Vec<Term>) -> OutputVariable {
    OutputVariable {
        name: name.into(),
        range,
        terms,
    }
}

pub fn rule(a: &[i32], c: &[i32], weight: f64, or: bool) -> Rule {
    Rule {
        antecedents: a.to_vec(),
        consequents: c.to_vec(),
        weight,
        connection: if or { Connection::Or } else { Connection::And },
        hedges: Vec::new(),
        consequent_hedges: Vec::new(),
        premise: Vec::new(),
    }
}

/// Seven evenly spaced triangles NB..PB on [-s, s], shoulders at the ends.
pub fn seven(s: f64) -> Vec<Term> {
    let names = ["NB", "NM", "NS", "ZO", "PS", "PM", "PB"];
    let h = s / 3.0;
    (0..7)
        .map(|i| {
            let c = -s + h * i as f64;
            term(names[i], "trimf", &[(c - h).max(-s), c, (c + h).min(s)])
        })
        .collect()
}

/// A Mamdani system with one input `x` on [0, 1] whose term `one` (trimf [0 1 2]) equals x,
/// so the firing strength of rule `1` is the input value itself, and one output.
pub fn single_rule(out_range: [f64; 2], out_terms: Vec<Term>, consequent: i32) -> FuzzySystem {
    let mut s = FuzzySystem::mamdani("single");
    s.inputs = vec![input(
        "x",
        [0.0, 1.0],
        vec![term("one", "trimf", &[0.0, 1.0, 2.0])],
    )];
    s.outputs = vec![output("y", out_range, out_terms)];
    s.rules = vec![rule(&[1], &[consequent], 1.0, false)];
    s
}

/// Midpoint-rule reference with `n` cells: (centroid, bisector) of `f` on [lo, hi].
pub fn reference_centroid_bisector(
    f: impl Fn(f64) -> f64,
    lo: f64,
    hi: f64,
    n: usize,
) -> (f64, f64) {
    let h = (hi - lo) / n as f64;
    let vals: Vec<f64> = (0..n).map(|i| f(lo + (i as f64 + 0.5) * h)).collect();
    let area: f64 = vals.iter().sum::<f64>() * h;
    let moment: f64 = vals
        .iter()
        .enumerate()
        .map(|(i, v)| v * (lo + (i as f64 + 0.5) * h))
        .sum::<f64>()
        * h;
    let mut cum = 0.0;
    let mut bis = hi;
    for (i, v) in vals.iter().enumerate() {
        let a = v * h;
        if cum + a >= area / 2.0 {
            // Linear interpolation inside the cell.
            bis = lo
                + i as f64 * h
                + if a > 0.0 {
                    (area / 2.0 - cum) / a * h
                } else {
                    0.0
                };
            break;
        }
        cum += a;
    }
    (moment / area, bis)
}
