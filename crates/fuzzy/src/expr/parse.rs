//! Text to [`Expr`]: a tokenizer and a precedence-climbing parser, bounded in length, depth
//! and size before anything grows with them.

use std::fmt;

use super::{Binary, Expr, MAX_DEPTH, MAX_LEN, MAX_NODES, Unary, function};

/// Why an expression does not parse: at character `position` (1-based), what was expected
/// and what was found there.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParseError {
    pub position: usize,
    pub expected: String,
    pub found: String,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "at character {}: expected {}, found {}",
            self.position, self.expected, self.found
        )
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Tok<'a> {
    Num(f64),
    Name(&'a str),
    /// One of `+ - * / % ^ ~ ! ( ) ,`.
    Sym(u8),
    End,
}

struct Parser<'a> {
    text: &'a str,
    /// (token, byte offset)
    toks: Vec<(Tok<'a>, usize)>,
    at: usize,
    depth: usize,
    /// Whether a prefix `-` or `+` (or a signed exponent) was read: fuzzylite 6 reads neither.
    extended: bool,
}

/// Parse fuzzylite 6's infix `text` (see the module documentation for the language).
pub fn parse(text: &str) -> Result<Expr, ParseError> {
    parse_flagged(text).map(|(e, _)| e)
}

/// Whether fuzzylite 6 reads `text` as this parser does, as it is written: it parses, and
/// uses none of the extensions (prefix `-` or `+`, a signed exponent, a name `keep` does
/// not claim among `pi` and `e`).
pub fn fuzzylite_reads(text: &str, keep: &dyn Fn(&str) -> bool) -> bool {
    match parse_flagged(text) {
        Ok((e, extended)) => {
            !extended
                && !e
                    .names()
                    .iter()
                    .any(|n| super::constant(n).is_some() && !keep(n))
        }
        Err(_) => false,
    }
}

/// The expression, and whether it uses prefix `-`/`+` or a signed exponent.
fn parse_flagged(text: &str) -> Result<(Expr, bool), ParseError> {
    if text.len() > MAX_LEN {
        return Err(ParseError {
            position: 1,
            expected: format!("an expression of at most {MAX_LEN} bytes"),
            found: format!("{} bytes", text.len()),
        });
    }
    let (toks, signed_exponent) = tokenize(text)?;
    let mut p = Parser {
        text,
        toks,
        at: 0,
        depth: 0,
        extended: signed_exponent,
    };
    if p.peek() == Tok::End {
        return Err(p.error("an expression"));
    }
    let e = p.expr(0)?;
    if p.peek() != Tok::End {
        return Err(p.error("an operator or the end of the expression"));
    }
    Ok((e, p.extended))
}

/// The tokens with their byte offsets, and whether a number had a signed exponent.
fn tokenize(text: &str) -> Result<(Vec<(Tok<'_>, usize)>, bool), ParseError> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut signed_exponent = false;
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let start = i;
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        let tok =
            if c.is_ascii_digit() || (c == b'.' && b.get(i + 1).is_some_and(u8::is_ascii_digit)) {
                i = number_end(b, i);
                signed_exponent |= text[start..i].contains(['+', '-']);
                let v = text[start..i].parse::<f64>().map_err(|_| ParseError {
                    position: char_pos(text, start),
                    expected: "a number".into(),
                    found: format!("'{}'", crate::error::snip(&text[start..i])),
                })?;
                Tok::Num(v)
            } else if c.is_ascii_alphabetic() || c == b'_' {
                while i < b.len() && (b[i].is_ascii_alphanumeric() || matches!(b[i], b'_' | b'.')) {
                    i += 1;
                }
                match &text[start..i] {
                    "nan" => Tok::Num(f64::NAN),
                    "inf" => Tok::Num(f64::INFINITY),
                    name => Tok::Name(name),
                }
            } else if b"+-*/%^~!(),".contains(&c) {
                i += 1;
                Tok::Sym(c)
            } else {
                let ch = text[start..].chars().next().unwrap_or('?');
                return Err(ParseError {
                    position: char_pos(text, start),
                    expected: "a number, a name, an operator, '(', ')' or ','".into(),
                    found: format!("'{ch}'"),
                });
            };
        if out.len() >= 2 * MAX_NODES {
            return Err(ParseError {
                position: char_pos(text, start),
                expected: format!("at most {MAX_NODES} numbers, names and operators"),
                found: "more".into(),
            });
        }
        out.push((tok, start));
    }
    out.push((Tok::End, b.len()));
    Ok((out, signed_exponent))
}

/// The end of the number starting at `i`: digits, a fraction, an exponent with its sign
/// when digits follow it.
fn number_end(b: &[u8], mut i: usize) -> usize {
    let digits = |b: &[u8], mut i: usize| {
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        i
    };
    i = digits(b, i);
    if b.get(i) == Some(&b'.') {
        i = digits(b, i + 1);
    }
    if matches!(b.get(i), Some(b'e' | b'E')) {
        let mut j = i + 1;
        if matches!(b.get(j), Some(b'+' | b'-')) {
            j += 1;
        }
        if b.get(j).is_some_and(u8::is_ascii_digit) {
            i = digits(b, j);
        }
    }
    i
}

/// The 1-based character position of byte offset `byte`.
fn char_pos(text: &str, byte: usize) -> usize {
    text.get(..byte).map_or(byte, |s| s.chars().count()) + 1
}

/// Binding power of prefix `-` and `+`: looser than `^`, tighter than `*`.
const PREFIX_MINUS: u8 = 85;

impl<'a> Parser<'a> {
    fn peek(&self) -> Tok<'a> {
        self.toks[self.at].0
    }

    fn describe(&self) -> String {
        match self.peek() {
            Tok::End => "the end of the expression".into(),
            Tok::Num(_) | Tok::Name(_) | Tok::Sym(_) => {
                let start = self.toks[self.at].1;
                let end = self.toks[self.at + 1].1;
                format!("'{}'", crate::error::snip(self.text[start..end].trim_end()))
            }
        }
    }

    fn error(&self, expected: &str) -> ParseError {
        ParseError {
            position: char_pos(self.text, self.toks[self.at].1),
            expected: expected.into(),
            found: self.describe(),
        }
    }

    fn deeper(&mut self) -> Result<(), ParseError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(self.error(&format!(
                "at most {MAX_DEPTH} nested parentheses, prefix operators and powers"
            )));
        }
        Ok(())
    }

    /// The binary operator at the cursor, if any.
    fn binary(&self) -> Option<Binary> {
        Some(match self.peek() {
            Tok::Sym(b'+') => Binary::Add,
            Tok::Sym(b'-') => Binary::Sub,
            Tok::Sym(b'*') => Binary::Mul,
            Tok::Sym(b'/') => Binary::Div,
            Tok::Sym(b'%') => Binary::Mod,
            Tok::Sym(b'^') => Binary::Pow,
            Tok::Name("and") => Binary::And,
            Tok::Name("or") => Binary::Or,
            _ => return None,
        })
    }

    /// Operators binding at least as tightly as `min`.
    fn expr(&mut self, min: u8) -> Result<Expr, ParseError> {
        let mut lhs = self.prefix()?;
        while let Some(op) = self.binary() {
            let (_, bp) = op.operator().expect("binary() gives operators");
            if bp < min {
                break;
            }
            self.at += 1;
            let rhs = if op == Binary::Pow {
                self.deeper()?;
                let r = self.expr(bp)?;
                self.depth -= 1;
                r
            } else {
                self.expr(bp + 1)?
            };
            lhs = Expr::Binary(op, Box::new(lhs), Box::new(rhs));
        }
        Ok(lhs)
    }

    /// A prefix operator and its operand, or a primary.
    fn prefix(&mut self) -> Result<Expr, ParseError> {
        let Tok::Sym(op @ (b'~' | b'!' | b'-' | b'+')) = self.peek() else {
            return self.primary();
        };
        self.at += 1;
        // A prefix operator right before '(' is counted with the parenthesis, once: so `~(…)`,
        // as the writer spells `-x^2`, nests no deeper than what it was read from.
        let counted = self.peek() != Tok::Sym(b'(');
        if counted {
            self.deeper()?;
        }
        self.extended |= op == b'-' || op == b'+';
        let operand = match op {
            // fuzzylite's ~ and ! bind tighter than every binary operator.
            b'~' | b'!' => self.prefix()?,
            _ => self.expr(PREFIX_MINUS)?,
        };
        if counted {
            self.depth -= 1;
        }
        Ok(match op {
            b'+' => operand,
            b'!' => Expr::Unary(Unary::Not, Box::new(operand)),
            _ => Expr::Unary(Unary::Neg, Box::new(operand)),
        })
    }

    fn primary(&mut self) -> Result<Expr, ParseError> {
        match self.peek() {
            Tok::Num(v) => {
                self.at += 1;
                Ok(Expr::Num(v))
            }
            Tok::Name(n) if n == "and" || n == "or" => {
                Err(self.error("a number, a name, '(' or a prefix operator"))
            }
            Tok::Name(n) => {
                let called = self.toks[self.at + 1].0 == Tok::Sym(b'(');
                match (function(n), called) {
                    (Some(f), true) => self.call(n, f),
                    (Some(_), false) => {
                        self.at += 1;
                        Err(self.error(&format!("'(' after the function '{n}'")))
                    }
                    (None, true) => {
                        Err(self.error(&format!("a function (one of: {})", super::FUNCTIONS)))
                    }
                    (None, false) => {
                        self.at += 1;
                        Ok(Expr::Name(n.to_string()))
                    }
                }
            }
            Tok::Sym(b'(') => {
                self.at += 1;
                self.deeper()?;
                let e = self.expr(0)?;
                self.depth -= 1;
                self.close()?;
                Ok(e)
            }
            _ => Err(self.error("a number, a name, '(' or a prefix operator")),
        }
    }

    fn close(&mut self) -> Result<(), ParseError> {
        if self.peek() != Tok::Sym(b')') {
            return Err(self.error("')'"));
        }
        self.at += 1;
        Ok(())
    }

    /// `name(args…)` with the cursor on the name.
    fn call(&mut self, name: &str, f: Result<Unary, Binary>) -> Result<Expr, ParseError> {
        self.at += 2;
        self.deeper()?;
        let first = self.expr(0)?;
        let e = match f {
            Ok(u) => Expr::Unary(u, Box::new(first)),
            Err(b) => {
                if self.peek() != Tok::Sym(b',') {
                    return Err(self.error(&format!("',' and the second argument of '{name}'")));
                }
                self.at += 1;
                let second = self.expr(0)?;
                Expr::Binary(b, Box::new(first), Box::new(second))
            }
        };
        self.depth -= 1;
        if self.peek() == Tok::Sym(b',') {
            let n = if f.is_ok() {
                "one argument"
            } else {
                "two arguments"
            };
            return Err(self.error(&format!("')': '{name}' takes {n}")));
        }
        self.close()?;
        Ok(e)
    }
}
