//! fuzzylite's `activation:` line of a rule block (`General`, `First 2 0.5`, `Highest 1`,
//! `Threshold >= 0.25`, …), read and written.

use crate::number::format_number;
use crate::system::{Activation, Comparison};

/// The methods and what they take, for messages.
const FORMS: &str = "General, Proportional, First [N T], Last [N T], Highest N, Lowest N, \
     Threshold [<|<=|==|!=|>=|> V]";

/// The activation `text` names, or what was expected instead.
pub(crate) fn parse_activation(text: &str) -> Result<Activation, String> {
    let words: Vec<&str> = text.split_whitespace().collect();
    let Some((&class, params)) = words.split_first() else {
        return Err(format!("an activation method ({FORMS})"));
    };
    let rules = |w: &str| -> Result<u32, String> {
        w.parse::<f64>()
            .ok()
            .filter(|n| n.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(n))
            .map(|n| n as u32)
            .ok_or_else(|| {
                format!("a number of rules (a whole number >= 0) for {class}, not '{w}'")
            })
    };
    let number = |w: &str| -> Result<f64, String> {
        w.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("a threshold (a finite number) for {class}, not '{w}'"))
    };
    let a = match (class, params) {
        ("General", []) => Activation::General,
        ("Proportional", []) => Activation::Proportional,
        ("First" | "Last", []) => first_last(class, 1, 0.0),
        ("First" | "Last", [n, t]) => first_last(class, rules(n)?, number(t)?),
        ("Highest", [n]) => Activation::Highest { rules: rules(n)? },
        ("Lowest", [n]) => Activation::Lowest { rules: rules(n)? },
        ("Threshold", []) => Activation::Threshold {
            comparison: Comparison::GreaterOrEqual,
            value: 0.0,
        },
        ("Threshold", [c, v]) => Activation::Threshold {
            comparison: Comparison::from_symbol(c)
                .ok_or_else(|| format!("a comparison (<, <=, ==, !=, >=, >), not '{c}'"))?,
            value: number(v)?,
        },
        ("General" | "Proportional" | "First" | "Last" | "Highest" | "Lowest" | "Threshold", _) => {
            return Err(format!(
                "one of: {FORMS} ({class} with {} parameters)",
                params.len()
            ));
        }
        _ => {
            return Err(format!("an activation method, one of: {FORMS}"));
        }
    };
    Ok(a)
}

fn first_last(class: &str, rules: u32, threshold: f64) -> Activation {
    if class == "First" {
        Activation::First { rules, threshold }
    } else {
        Activation::Last { rules, threshold }
    }
}

/// The `activation:` value of `a`.
pub(crate) fn activation_text(a: Activation) -> String {
    match a {
        Activation::General => "General".into(),
        Activation::Proportional => "Proportional".into(),
        Activation::First { rules, threshold } => {
            format!("First {rules} {}", format_number(threshold))
        }
        Activation::Last { rules, threshold } => {
            format!("Last {rules} {}", format_number(threshold))
        }
        Activation::Highest { rules } => format!("Highest {rules}"),
        Activation::Lowest { rules } => format!("Lowest {rules}"),
        Activation::Threshold { comparison, value } => {
            format!("Threshold {} {}", comparison.symbol(), format_number(value))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_form_reads_back_as_written() {
        for text in [
            "General",
            "Proportional",
            "First 2 0.5",
            "Last 1 0",
            "Highest 3",
            "Lowest 1",
            "Threshold < 0.25",
            "Threshold != 1",
        ] {
            let a = parse_activation(text).unwrap();
            assert_eq!(activation_text(a), text);
        }
        assert_eq!(
            parse_activation("First").unwrap(),
            Activation::First {
                rules: 1,
                threshold: 0.0
            }
        );
        for bad in [
            "",
            "Highest",
            "First 2",
            "Highest 1.5",
            "Threshold ~ 1",
            "Most 1",
        ] {
            assert!(parse_activation(bad).is_err(), "{bad}");
        }
    }
}
