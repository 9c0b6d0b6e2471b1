//! [`Expr`] as text fuzzylite 6 reads: `~` for negation, numbers without a signed exponent,
//! the constants as numbers, parentheses only where precedence needs them.

use super::{Binary, Expr, Unary, constant};

/// Binding power of prefix operators, and of what never needs parentheses.
const PREFIX: u8 = 100;
const ATOM: u8 = 255;

impl Expr {
    /// The expression in fuzzylite 6's syntax. A name `keep` says is a variable is written as
    /// it is; the others among `pi` and `e` as their values.
    pub fn to_fuzzylite(&self, keep: &dyn Fn(&str) -> bool) -> String {
        let mut out = String::new();
        self.write(&mut out, keep);
        out
    }

    fn power(&self) -> u8 {
        match self {
            Expr::Num(v) if *v < 0.0 => PREFIX,
            Expr::Unary(Unary::Neg | Unary::Not, _) => PREFIX,
            Expr::Binary(b, _, _) => b.operator().map_or(ATOM, |o| o.1),
            _ => ATOM,
        }
    }

    fn write(&self, out: &mut String, keep: &dyn Fn(&str) -> bool) {
        match self {
            Expr::Num(v) => out.push_str(&number(*v)),
            Expr::Name(n) => match constant(n) {
                Some(v) if !keep(n) => out.push_str(&number(v)),
                _ => out.push_str(n),
            },
            Expr::Unary(u @ (Unary::Neg | Unary::Not), a) => {
                out.push(if *u == Unary::Neg { '~' } else { '!' });
                a.operand(out, keep, a.power() < PREFIX);
            }
            Expr::Unary(u, a) => {
                out.push_str(u.name().unwrap_or("?"));
                a.operand(out, keep, true);
            }
            Expr::Binary(b, l, r) => match b.operator() {
                Some((sym, bp)) => {
                    let right_assoc = *b == Binary::Pow;
                    let (lp, rp) = (l.power(), r.power());
                    l.operand(out, keep, lp < bp || (lp == bp && right_assoc));
                    out.push(' ');
                    out.push_str(sym);
                    out.push(' ');
                    r.operand(out, keep, rp < bp || (rp == bp && !right_assoc));
                }
                None => {
                    out.push_str(b.name().unwrap_or("?"));
                    out.push('(');
                    l.write(out, keep);
                    out.push_str(", ");
                    r.write(out, keep);
                    out.push(')');
                }
            },
        }
    }

    fn operand(&self, out: &mut String, keep: &dyn Fn(&str) -> bool, parens: bool) {
        if parens {
            out.push('(');
        }
        self.write(out, keep);
        if parens {
            out.push(')');
        }
    }
}

/// A number as fuzzylite 6 reads it: `nan`, `inf`, `~` before a negative one, and no signed
/// exponent (fuzzylite splits `1e-7` at its `-`), exactly.
fn number(v: f64) -> String {
    if v.is_nan() {
        return "nan".into();
    }
    if v < 0.0 {
        return format!("~{}", number(-v));
    }
    if v.is_infinite() {
        return "inf".into();
    }
    let s = crate::number::format_number(v);
    if s.contains("e-") { format!("{v}") } else { s }
}
