//! Large generated rule bases, shared by the tests and the benchmarks
//! (`#[path = "../tests/common/large.rs"]`). Only the public API is used.
#![allow(dead_code)]

use spacearm_fuzzy::{Connection, FuzzySystem, InputVariable, OutputVariable, Rule, Term};

/// An input of a large system: `n` Gaussian terms spread over [-1, 1], each so wide (σ = 0.5)
/// that it is above e⁻⁸ everywhere on the range: every rule fires on every evaluation.
fn gaussians(name: &str, n: usize) -> InputVariable {
    let sigma = 0.5;
    let terms = (0..n)
        .map(|t| {
            let c = -1.0 + 2.0 * (t as f64 + 0.5) / n as f64;
            Term::new(format!("G{t}"), "gaussmf", vec![sigma, c])
        })
        .collect();
    InputVariable {
        name: name.into(),
        range: [-1.0, 1.0],
        terms,
    }
}

/// A rule weight in (0.5, 1] that differs from rule to rule (golden-ratio sequence).
pub fn weight(r: usize) -> f64 {
    1.0 - 0.5 * ((r as f64 * 0.618_033_988_749_894_8) % 1.0)
}

/// Three inputs with `n[0]`, `n[1]`, `n[2]` Gaussian terms and one rule per term triple,
/// listed with input 0's term varying fastest: the order furthest from the one in which the
/// engine's rule index (by input-0 term, then input-1 term) lists them. Sugeno (prod AND,
/// weighted average of 7 constants), so rules must be summed in rule order.
pub fn large_sugeno(n: [usize; 3]) -> FuzzySystem {
    let mut s = FuzzySystem::sugeno("large");
    s.inputs = vec![
        gaussians("a", n[0]),
        gaussians("b", n[1]),
        gaussians("c", n[2]),
    ];
    s.outputs = vec![OutputVariable {
        name: "y".into(),
        range: [-1.0, 1.0],
        terms: (0..7)
            .map(|t| Term::new(format!("K{t}"), "constant", vec![-1.0 + t as f64 / 3.0]))
            .collect(),
    }];
    s.rules = grid_rules(n, 7);
    s
}

/// Output term `t` of [`large_mamdani_sum`]: a symmetric triangle of half-width 1/4 centred
/// at −3/4 + t/4, inside the range [−1, 1].
pub fn triangle(t: usize) -> (f64, [f64; 3]) {
    let c = -0.75 + 0.25 * t as f64;
    (c, [c - 0.25, c, c + 0.25])
}

/// The same rule base as Mamdani (min AND) with sum aggregation and min implication over 7
/// triangles: exact integration takes every fired rule as a separate contribution.
pub fn large_mamdani_sum(n: [usize; 3]) -> FuzzySystem {
    let mut s = FuzzySystem::mamdani("large");
    s.aggregation_method = "sum".into();
    s.inputs = vec![
        gaussians("a", n[0]),
        gaussians("b", n[1]),
        gaussians("c", n[2]),
    ];
    s.outputs = vec![OutputVariable {
        name: "y".into(),
        range: [-1.0, 1.0],
        terms: (0..7)
            .map(|t| Term::new(format!("T{t}"), "trimf", triangle(t).1.to_vec()))
            .collect(),
    }];
    s.rules = grid_rules(n, 7);
    s
}

fn grid_rules(n: [usize; 3], n_out: usize) -> Vec<Rule> {
    let mut rules = Vec::with_capacity(n[0] * n[1] * n[2]);
    for c in 0..n[2] {
        for b in 0..n[1] {
            for a in 0..n[0] {
                let r = rules.len();
                rules.push(Rule {
                    antecedents: vec![a as i32 + 1, b as i32 + 1, c as i32 + 1],
                    consequents: vec![((a + b + c) % n_out) as i32 + 1],
                    weight: weight(r),
                    connection: Connection::And,
                    hedges: Vec::new(),
                    consequent_hedges: Vec::new(),
                    premise: Vec::new(),
                });
            }
        }
    }
    rules
}
