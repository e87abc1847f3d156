//! String comparison in the Boolean of `if` (LAMMPS 29Sep2021 `Variable::evaluate_boolean`).
//!
//! LAMMPS's `if` has its own small grammar: operands are numbers (C `atof`) or strings (a
//! letter or `_`, then letters, digits and `_`), operators `( ) ! == != < <= > >= && || |^`.
//! Two strings compare with `==` and `!=` (exact, case-sensitive); any other use of a string
//! is an error in LAMMPS. csh-dem's `if` otherwise evaluates the full equal-style formula (an
//! extension: arithmetic, math functions, thermo keywords), which agrees with LAMMPS on
//! numbers. So this module answers only a condition that has strings and is valid in LAMMPS's
//! grammar; for everything else [`evaluate`] returns None and the caller uses the formula.

use super::expr::atof;

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f64),
    Str(String),
    Op(&'static str),
    Open,
    Close,
}

#[derive(Clone, Debug, PartialEq)]
enum Val {
    Num(f64),
    Str(String),
}

const OPS: &[&str] = &["==", "!=", "<=", ">=", "&&", "||", "|^", "<", ">", "!"];

fn tokens(text: &str) -> Option<Vec<Tok>> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c.is_ascii_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || c == b'.' {
            let start = i;
            while i < b.len() && (b[i].is_ascii_digit() || b".eE".contains(&b[i])) {
                // an exponent's sign belongs to the number
                let sign = matches!(b[i], b'e' | b'E') && matches!(b.get(i + 1), Some(b'+' | b'-'));
                i += if sign { 2 } else { 1 };
            }
            out.push(Tok::Num(atof(&text[start..i])));
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let start = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            out.push(Tok::Str(text[start..i].to_string()));
        } else if c == b'(' {
            out.push(Tok::Open);
            i += 1;
        } else if c == b')' {
            out.push(Tok::Close);
            i += 1;
        } else {
            let op = OPS.iter().find(|o| text[i..].starts_with(**o))?;
            out.push(Tok::Op(op));
            i += op.len();
        }
    }
    Some(out)
}

fn precedence(op: &str) -> u8 {
    match op {
        "||" | "|^" => 1,
        "&&" => 2,
        "==" | "!=" => 3,
        _ => 4,
    }
}

struct Parser {
    toks: Vec<Tok>,
    pos: usize,
}

impl Parser {
    fn next(&mut self) -> Option<Tok> {
        let t = self.toks.get(self.pos).cloned();
        self.pos += 1;
        t
    }

    fn operand(&mut self) -> Option<Val> {
        match self.next()? {
            Tok::Num(x) => Some(Val::Num(x)),
            Tok::Str(s) => Some(Val::Str(s)),
            Tok::Op("!") => Some(Val::Num(truth(!nonzero(num(self.operand()?)?)))),
            Tok::Open => {
                let v = self.binary(0)?;
                (self.next()? == Tok::Close).then_some(v)
            }
            _ => None,
        }
    }

    fn binary(&mut self, min: u8) -> Option<Val> {
        let mut lhs = self.operand()?;
        while let Some(Tok::Op(op)) = self.toks.get(self.pos).cloned() {
            let p = precedence(op);
            if p <= min {
                break;
            }
            self.pos += 1;
            let rhs = self.binary(p)?;
            lhs = apply(op, lhs, rhs)?;
        }
        Some(lhs)
    }
}

fn truth(b: bool) -> f64 {
    if b {
        1.0
    } else {
        0.0
    }
}

fn nonzero(x: f64) -> bool {
    x != 0.0
}

fn num(v: Val) -> Option<f64> {
    match v {
        Val::Num(x) => Some(x),
        Val::Str(_) => None,
    }
}

fn apply(op: &str, a: Val, b: Val) -> Option<Val> {
    if let (Val::Str(x), Val::Str(y)) = (&a, &b) {
        return match op {
            "==" => Some(Val::Num(truth(x == y))),
            "!=" => Some(Val::Num(truth(x != y))),
            _ => None,
        };
    }
    let (x, y) = (num(a)?, num(b)?);
    let r = match op {
        "==" => x == y,
        "!=" => x != y,
        "<" => x < y,
        "<=" => x <= y,
        ">" => x > y,
        ">=" => x >= y,
        "&&" => nonzero(x) && nonzero(y),
        "||" => nonzero(x) || nonzero(y),
        _ => nonzero(x) != nonzero(y),
    };
    Some(Val::Num(truth(r)))
}

/// The condition's value (1 or 0) when it compares strings in LAMMPS's `if` grammar; None
/// when it has no string, or is not valid there (the caller evaluates it as a formula).
pub fn evaluate(text: &str) -> Option<f64> {
    let toks = tokens(text)?;
    if !toks.iter().any(|t| matches!(t, Tok::Str(_))) {
        return None;
    }
    let mut p = Parser { toks, pos: 0 };
    let v = p.binary(0)?;
    if p.pos != p.toks.len() {
        return None;
    }
    num(v)
}

#[cfg(test)]
mod tests {
    use super::evaluate;

    #[test]
    fn strings_compare_with_eq_and_ne_as_in_lammps() {
        // each as `lmp` 29Sep2021 prints it (T = 1, F = 0)
        assert_eq!(evaluate("si == si"), Some(1.0));
        assert_eq!(evaluate("si==si"), Some(1.0));
        assert_eq!(evaluate("si != si"), Some(0.0));
        assert_eq!(evaluate("si == SI"), Some(0.0));
        assert_eq!(evaluate("a != b"), Some(1.0));
        assert_eq!(evaluate("x_1 == x_1"), Some(1.0));
        assert_eq!(evaluate("(si == si) && (2 > 1)"), Some(1.0));
        assert_eq!(evaluate("(nano == si) || 1.5e+1 == 15"), Some(1.0));
        assert_eq!(evaluate("!(si == si)"), Some(0.0));
    }

    #[test]
    fn numbers_only_and_what_lammps_rejects_go_to_the_formula() {
        for text in [
            "1 == 1",
            "2 > 0.5*3",
            "si < si",
            "2 == si",
            "sqrt(4) == 2",
            "a-b == a-b",
            "s.i == s.i",
            "si",
            "(si == si",
            "si == si)",
        ] {
            assert_eq!(evaluate(text), None, "{text}");
        }
    }
}
