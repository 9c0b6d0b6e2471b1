//! fuzzylite's term classes as MATLAB membership functions, both ways, where the two define
//! the same function (parameters reordered; fuzzylite's optional height must be 1).

use crate::FuzzyError;
use crate::system::Term;

/// fuzzylite classes that have an exact MATLAB counterpart here, with their parameter counts.
pub(crate) const FUZZYLITE_CLASSES: &str = "Triangle, Trapezoid, Ramp, Gaussian, GaussianProduct, Bell, \
     Sigmoid, SigmoidDifference, SigmoidProduct, SShape, ZShape, PiShape, Rectangle, Spike, \
     Cosine, Concave, Binary, Discrete, Constant, Linear";

/// fuzzylite classes known to fuzzylite but without a counterpart in this engine yet.
const FUZZYLITE_OTHERS: [&str; 2] = ["Function", "Activated"];

/// How many parameters fuzzylite's `class` takes (before an optional height), given `n`
/// parameters written and `n_inputs` inputs; `None` for a class without a counterpart.
fn arity(class: &str, n: usize, n_inputs: usize) -> Option<usize> {
    Some(match class {
        "Triangle" | "Bell" => 3,
        "Trapezoid" | "GaussianProduct" | "SigmoidDifference" | "SigmoidProduct" | "PiShape" => 4,
        "Ramp" | "Gaussian" | "Sigmoid" | "SShape" | "ZShape" => 2,
        "Rectangle" | "Spike" | "Cosine" | "Concave" | "Binary" => 2,
        "Constant" => 1,
        "Linear" => n_inputs + 1,
        // Pairs `x y`, and an odd last number is fuzzylite's height.
        "Discrete" => n & !1,
        _ => return None,
    })
}

/// The MATLAB term of fuzzylite class `class` with parameters `p` (fuzzylite's order), for a
/// system with `n_inputs` inputs. `format` and `what` (variable and term) label errors.
pub(crate) fn from_fuzzylite(
    format: &'static str,
    what: &str,
    name: &str,
    class: &str,
    p: &[f64],
    n_inputs: usize,
) -> Result<Term, FuzzyError> {
    let unsupported = |why: String| FuzzyError::Unsupported {
        format,
        what: format!("{what}: {why}"),
    };
    let arity = match arity(class, p.len(), n_inputs) {
        Some(n) => n,
        None if FUZZYLITE_OTHERS.contains(&class) => {
            return Err(unsupported(format!(
                "term class {class} has no counterpart in this engine (supported: {FUZZYLITE_CLASSES})"
            )));
        }
        None => {
            return Err(unsupported(format!(
                "unknown term class '{}' (expected one of: {FUZZYLITE_CLASSES})",
                crate::error::snip(class)
            )));
        }
    };
    let p = match p.len() {
        _ if class == "Discrete" && arity == 0 => {
            return Err(unsupported("a Discrete term without points".into()));
        }
        n if n == arity => p,
        n if n == arity + 1 && class != "Linear" && class != "Constant" => {
            if p[arity] != 1.0 {
                return Err(unsupported(format!(
                    "a height of {} (only height 1 is supported)",
                    crate::number::format_number(p[arity])
                )));
            }
            &p[..arity]
        }
        n => {
            return Err(FuzzyError::Unsupported {
                format,
                what: format!("{what}: {class} takes {arity} parameters, found {n}"),
            });
        }
    };
    let (mf, params): (&str, Vec<f64>) = match class {
        "Triangle" => ("trimf", p.to_vec()),
        "Trapezoid" => ("trapmf", p.to_vec()),
        "Ramp" if p[0] < p[1] => ("linsmf", p.to_vec()),
        "Ramp" if p[0] > p[1] => ("linzmf", vec![p[1], p[0]]),
        "Ramp" => {
            return Err(unsupported(
                "a Ramp with start = end (zero everywhere)".into(),
            ));
        }
        "Gaussian" => ("gaussmf", vec![p[1], p[0]]),
        "GaussianProduct" => ("gauss2mf", vec![p[1], p[0], p[3], p[2]]),
        "Bell" => ("gbellmf", vec![p[1], p[2], p[0]]),
        "Sigmoid" => ("sigmf", vec![p[1], p[0]]),
        "SigmoidDifference" => ("dsigmf", vec![p[1], p[0], p[2], p[3]]),
        "SigmoidProduct" => ("psigmf", vec![p[1], p[0], p[2], p[3]]),
        "SShape" | "ZShape" if p[0] >= p[1] => {
            return Err(unsupported(format!(
                "{class} with start >= end (fuzzylite's step differs from MATLAB's)"
            )));
        }
        "SShape" => ("smf", p.to_vec()),
        "ZShape" => ("zmf", p.to_vec()),
        "PiShape" if !(p[0] < p[1] && p[2] < p[3]) => {
            return Err(unsupported(
                "PiShape needs bottom-left < top-left and top-right < bottom-right".into(),
            ));
        }
        "PiShape" => ("pimf", p.to_vec()),
        "Rectangle" => ("rectangle", p.to_vec()),
        "Spike" => ("spike", p.to_vec()),
        "Cosine" => ("cosine", p.to_vec()),
        "Concave" => ("concave", p.to_vec()),
        "Binary" => ("binary", p.to_vec()),
        "Discrete" => ("discrete", p.to_vec()),
        "Constant" => ("constant", p.to_vec()),
        _ => ("linear", p.to_vec()),
    };
    if mf == "discrete" {
        crate::discrete::points(&params).map_err(|why| unsupported(why.into()))?;
    }
    // The same shapes differ where MATLAB and fuzzylite treat degenerate parameters apart.
    if mf == "trapmf" && p[1] > p[2] {
        return Err(unsupported(
            "a Trapezoid with its top vertices out of order (b > c)".into(),
        ));
    }
    Ok(Term::new(name, mf, params))
}

/// fuzzylite's class and parameters (its order) for a MATLAB term, or why there is none.
pub(crate) fn to_fuzzylite(term: &Term) -> Result<(&'static str, Vec<f64>), String> {
    let p = &term.params;
    let need = |n: usize| {
        if p.len() == n {
            Ok(())
        } else {
            Err(format!(
                "{} with {} parameters (expected {n})",
                term.mf_type,
                p.len()
            ))
        }
    };
    Ok(match term.mf_type.as_str() {
        "trimf" => {
            need(3)?;
            ("Triangle", p.clone())
        }
        "trapmf" => {
            need(4)?;
            if p[1] > p[2] {
                return Err(
                    "a trapmf with b > c (MATLAB lowers its top, fuzzylite does not)".into(),
                );
            }
            ("Trapezoid", p.clone())
        }
        "linsmf" | "linzmf" => {
            need(2)?;
            if p[0] >= p[1] {
                return Err(format!("a {} step (a = b)", term.mf_type));
            }
            if term.mf_type == "linsmf" {
                ("Ramp", p.clone())
            } else {
                ("Ramp", vec![p[1], p[0]])
            }
        }
        "gaussmf" => {
            need(2)?;
            ("Gaussian", vec![p[1], p[0]])
        }
        "gauss2mf" => {
            need(4)?;
            ("GaussianProduct", vec![p[1], p[0], p[3], p[2]])
        }
        "gbellmf" => {
            need(3)?;
            ("Bell", vec![p[2], p[0], p[1]])
        }
        "sigmf" => {
            need(2)?;
            ("Sigmoid", vec![p[1], p[0]])
        }
        "dsigmf" => {
            need(4)?;
            ("SigmoidDifference", vec![p[1], p[0], p[2], p[3]])
        }
        "psigmf" => {
            need(4)?;
            ("SigmoidProduct", vec![p[1], p[0], p[2], p[3]])
        }
        "smf" | "zmf" => {
            need(2)?;
            if p[0] >= p[1] {
                return Err(format!("a {} step (a >= b)", term.mf_type));
            }
            let class = if term.mf_type == "smf" {
                "SShape"
            } else {
                "ZShape"
            };
            (class, p.clone())
        }
        "pimf" => {
            need(4)?;
            if !(p[0] < p[1] && p[2] < p[3]) {
                return Err("a pimf with a >= b or c >= d".into());
            }
            ("PiShape", p.clone())
        }
        "rectangle" | "spike" | "cosine" | "concave" | "binary" => {
            need(2)?;
            (fuzzylite_class(&term.mf_type), p.clone())
        }
        "discrete" => ("Discrete", p.clone()),
        "constant" => {
            need(1)?;
            ("Constant", p.clone())
        }
        "linear" => ("Linear", p.clone()),
        other => {
            return Err(format!(
                "membership function type '{}'",
                crate::error::snip(other)
            ));
        }
    })
}

/// fuzzylite's class of one of its own shapes (`rectangle` … `binary`).
fn fuzzylite_class(mf_type: &str) -> &'static str {
    match mf_type {
        "rectangle" => "Rectangle",
        "spike" => "Spike",
        "cosine" => "Cosine",
        "concave" => "Concave",
        _ => "Binary",
    }
}

/// The Function term `name` of variable `var` computing `formula`, checked to parse.
pub(crate) fn function_term(var: &str, name: &str, formula: &str) -> Result<Term, FuzzyError> {
    let t = Term::function(name, formula);
    crate::function::parse_term(var, &t)?;
    Ok(t)
}

/// A Function term's formula as fuzzylite 6 reads it (`None` for other terms), or the
/// `Inexpressible` error of `format` when it does not parse.
pub(crate) fn function_text(
    system: &crate::system::FuzzySystem,
    var: &str,
    t: &Term,
    format: &'static str,
) -> Result<Option<String>, FuzzyError> {
    if t.mf_type != "function" {
        return Ok(None);
    }
    crate::function::fuzzylite_text(system, t)
        .map(Some)
        .ok_or_else(|| FuzzyError::Inexpressible {
            format,
            what: format!(
                "variable '{}', term '{}': a Function whose formula does not parse, or not within the bounds once spelled in fuzzylite 6's syntax ({})",
                crate::error::snip(var),
                crate::error::snip(&t.name),
                crate::error::snip(t.formula.as_deref().unwrap_or(""))
            ),
        })
}
