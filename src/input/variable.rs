//! The `variable` store: styles, redefinition rules, retrieval as text and as numbers, `next`.
//!
//! Semantics follow LAMMPS 29Sep2021 (checked with `lmp`):
//! - index, loop, world, universe, uloop, format and internal variables are *not* redefined:
//!   a second `variable` command for an existing name is ignored (this is how `-var` on the
//!   command line pre-defines index variables that the deck then leaves alone);
//! - string, equal and atom variables are replaced; changing the style is an error;
//! - `$name` of an equal-style variable is its value printed with `%.15g`;
//! - `v_name` in a formula is `atof` of that text (so precision stops at 15 digits), except
//!   internal variables, which are read directly;
//! - `next` advances index/loop variables; an exhausted variable is deleted and the caller
//!   skips the next `jump`.
//!
//! World/universe/uloop are single-partition: world takes exactly one value, universe and uloop
//! behave as index and loop. To add a style: extend `Style`, parse it in `define`, and give its
//! text in `text` and its number in `numeric`.

use std::cell::Cell;
use std::collections::HashMap;

use super::expr::{atof, Expr, ExprContext};
use super::words::{unknown, Command, Word};
use crate::error::{Error, Result, Span};
use crate::printf::format_number;

#[derive(Clone, Debug)]
enum Style {
    /// index, world, universe: a list of strings, one current.
    Index(Vec<String>),
    /// loop N | N1 N2, optional pad: integers first..=last.
    Loop {
        first: i64,
        last: i64,
        pad: bool,
    },
    Str(String),
    Equal(Expr),
    Atom(Expr),
    /// format: an equal-style variable printed with a C format.
    Format {
        var: String,
        fmt: String,
    },
    Internal(f64),
}

#[derive(Clone, Debug)]
struct Var {
    style: Style,
    /// Position in an index list or loop.
    pos: usize,
    /// Set while the variable is being evaluated (circular references are errors).
    busy: Cell<bool>,
}

/// What `next` did.
#[derive(Debug, PartialEq, Eq, Clone, Copy)]
pub enum Next {
    Advanced,
    /// At least one variable ran out: all named variables were deleted; skip the next jump.
    Exhausted,
}

pub const STYLES: &[&str] = &[
    "index", "loop", "world", "universe", "uloop", "string", "format", "equal", "atom", "internal",
    "delete",
];

/// All variables of a run, by name.
#[derive(Default, Debug)]
pub struct Variables {
    vars: HashMap<String, Var>,
}

fn valid_name(w: &Word) -> Result<()> {
    if w.text.is_empty()
        || !w
            .text
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_')
    {
        return Err(w.err(format!(
            "variable name '{}' must be alphanumeric or underscore characters",
            w.text
        )));
    }
    Ok(())
}

impl Variables {
    pub fn new() -> Variables {
        Variables::default()
    }

    /// True if `name` is an atom-style variable.
    pub fn is_atom_style(&self, name: &str) -> bool {
        matches!(self.vars.get(name).map(|v| &v.style), Some(Style::Atom(_)))
    }

    pub fn is_defined(&self, name: &str) -> bool {
        self.vars.contains_key(name)
    }

    /// `-var name value ...` from the command line: an index variable the deck cannot redefine.
    pub fn define_index(&mut self, name: &str, values: &[String]) {
        self.vars.entry(name.to_string()).or_insert(Var {
            style: Style::Index(values.to_vec()),
            pos: 0,
            busy: Cell::new(false),
        });
    }

    /// Set an internal-style variable (used by commands such as `fix adapt` or Python glue).
    pub fn set_internal(&mut self, name: &str, v: f64) {
        match self.vars.get_mut(name) {
            Some(var) => var.style = Style::Internal(v),
            None => {
                self.vars.insert(
                    name.to_string(),
                    Var {
                        style: Style::Internal(v),
                        pos: 0,
                        busy: Cell::new(false),
                    },
                );
            }
        }
    }

    /// Run a `variable` command. For `string` style the caller has already substituted `$`
    /// references inside the (quoted) value, as LAMMPS does.
    pub fn command(&mut self, cmd: &Command) -> Result<()> {
        let mut args = cmd.args();
        let name = args.word("name")?;
        let style = args.word("style")?;
        if style.text == "delete" {
            args.done()?;
            self.vars.remove(&name.text);
            return Ok(());
        }
        valid_name(name)?;
        let vals = args.rest();
        let need = |n: usize| -> Result<()> {
            if vals.len() < n {
                return Err(cmd.end_span_error(&format!(
                    "variable style '{}' needs at least {n} value(s)",
                    style.text
                )));
            }
            Ok(())
        };
        let exact = |n: usize| -> Result<()> {
            need(n)?;
            if let Some(w) = vals.get(n) {
                return Err(w.err(format!(
                    "unexpected argument '{}' for variable style '{}'",
                    w.text, style.text
                )));
            }
            Ok(())
        };
        let new = match style.text.as_str() {
            "index" | "universe" => {
                need(1)?;
                Style::Index(vals.iter().map(|w| w.text.clone()).collect())
            }
            "world" => {
                need(1)?;
                if vals.len() != 1 {
                    return Err(vals[1].err(
                        "world variable count doesn't match # of partitions (csh-dem runs one partition)",
                    ));
                }
                Style::Index(vec![vals[0].text.clone()])
            }
            "loop" | "uloop" => parse_loop(cmd, vals)?,
            "string" => {
                exact(1)?;
                Style::Str(vals[0].text.clone())
            }
            "equal" | "atom" => {
                exact(1)?;
                let e = Expr::parse(&vals[0].text, &vals[0].span)?;
                if style.text == "equal" {
                    Style::Equal(e)
                } else {
                    Style::Atom(e)
                }
            }
            "format" => {
                exact(2)?;
                crate::printf::check_format(&vals[1].text).map_err(|m| vals[1].err(m))?;
                Style::Format {
                    var: vals[0].text.clone(),
                    fmt: vals[1].text.clone(),
                }
            }
            "internal" => {
                exact(1)?;
                let v = super::words::parse_f64(&vals[0].text).ok_or_else(|| {
                    vals[0].err(format!(
                        "expected a number for internal variable, found '{}'",
                        vals[0].text
                    ))
                })?;
                Style::Internal(v)
            }
            _ => return Err(unknown(style, "variable style", STYLES)),
        };
        if let Some(old) = self.vars.get_mut(&name.text) {
            let replaceable = matches!(
                (&old.style, &new),
                (Style::Str(_), Style::Str(_))
                    | (Style::Equal(_), Style::Equal(_))
                    | (Style::Atom(_), Style::Atom(_))
            );
            if replaceable {
                old.style = new;
                return Ok(());
            }
            if matches!(old.style, Style::Str(_) | Style::Equal(_) | Style::Atom(_)) {
                return Err(style.err(format!(
                    "cannot redefine variable '{}' as a different style",
                    name.text
                )));
            }
            // index, loop, format, internal ...: LAMMPS keeps the first definition.
            return Ok(());
        }
        self.vars.insert(
            name.text.clone(),
            Var {
                style: new,
                pos: 0,
                busy: Cell::new(false),
            },
        );
        Ok(())
    }

    /// The text `$name` / `${name}` turns into; None if no such variable.
    pub fn text(&self, name: &str, ctx: &dyn ExprContext) -> Option<Result<String>> {
        let var = self.vars.get(name)?;
        Some(self.guarded(name, var, || self.text_of(name, var, ctx)))
    }

    fn guarded<T>(&self, name: &str, var: &Var, f: impl FnOnce() -> Result<T>) -> Result<T> {
        if var.busy.get() {
            return Err(Error::new(format!(
                "variable '{name}' has a circular dependency"
            )));
        }
        var.busy.set(true);
        let r = f();
        var.busy.set(false);
        r
    }

    fn text_of(&self, name: &str, var: &Var, ctx: &dyn ExprContext) -> Result<String> {
        Ok(match &var.style {
            Style::Index(v) => v[var.pos].clone(),
            Style::Loop { first, last, pad } => {
                let i = first + var.pos as i64;
                if *pad {
                    let width = last.to_string().len();
                    format!("{i:0width$}")
                } else {
                    i.to_string()
                }
            }
            Style::Str(s) => s.clone(),
            Style::Equal(e) => g15(e.eval(ctx)?),
            Style::Internal(v) => g15(*v),
            Style::Format { var: other, fmt } => {
                let v = self
                    .equal_value(other, ctx)
                    .map_err(|e| Error::new(format!("format variable '{name}': {}", e.msg)))?;
                format_number(fmt, v).map_err(Error::new)?
            }
            Style::Atom(_) => {
                return Err(Error::new(format!(
                    "atom-style variable '{name}' cannot be substituted as text"
                )))
            }
        })
    }

    /// Full-precision value of an equal-style (or internal) variable, as `format` style uses.
    fn equal_value(&self, name: &str, ctx: &dyn ExprContext) -> Result<f64> {
        let var = self
            .vars
            .get(name)
            .ok_or_else(|| Error::new(format!("variable '{name}' is not defined")))?;
        match &var.style {
            Style::Equal(e) => self.guarded(name, var, || e.eval(ctx)),
            Style::Internal(v) => Ok(*v),
            _ => Err(Error::new(format!("variable '{name}' is not equal-style"))),
        }
    }

    /// `v_name` (index None) or `v_name[i]` in a formula. For an atom-style variable, `[i]` is
    /// an atom ID.
    pub fn numeric(&self, name: &str, index: Option<usize>, ctx: &dyn ExprContext) -> Result<f64> {
        let var = self.vars.get(name).ok_or_else(|| {
            Error::new(format!(
                "invalid variable reference v_{name} in variable formula: no such variable"
            ))
        })?;
        match (&var.style, index) {
            (Style::Internal(v), None) => Ok(*v),
            (Style::Atom(e), Some(id)) => {
                let vals = self.guarded(name, var, || e.eval_atom(ctx))?;
                let ids = ctx
                    .atom_vector("id")
                    .ok_or_else(|| Error::new("atom IDs are not available"))?;
                ids.iter()
                    .position(|&x| x == id as f64)
                    .and_then(|k| vals.get(k).copied())
                    .ok_or_else(|| Error::new(format!("v_{name}[{id}]: no atom with ID {id}")))
            }
            (Style::Atom(_), None) => Err(Error::new(format!(
                "atom-style variable v_{name} in equal-style variable formula"
            ))),
            (_, Some(_)) => Err(Error::new(format!(
                "v_{name}[i] needs an atom-style variable"
            ))),
            // LAMMPS reads other styles back from their text with atof.
            _ => Ok(atof(
                &self.guarded(name, var, || self.text_of(name, var, ctx))?,
            )),
        }
    }

    /// Per-atom values of an atom-style variable; None if `name` is not atom-style.
    pub fn atom_values(&self, name: &str, ctx: &dyn ExprContext) -> Option<Result<Vec<f64>>> {
        let var = self.vars.get(name)?;
        match &var.style {
            Style::Atom(e) => Some(self.guarded(name, var, || e.eval_atom(ctx))),
            _ => None,
        }
    }

    /// The parsed formula of an equal- or atom-style variable (for fixes that evaluate it often).
    pub fn formula(&self, name: &str) -> Option<&Expr> {
        match &self.vars.get(name)?.style {
            Style::Equal(e) | Style::Atom(e) => Some(e),
            _ => None,
        }
    }

    /// `next name ...`: advance index/loop variables together.
    pub fn next(&mut self, names: &[Word]) -> Result<Next> {
        if names.is_empty() {
            return Err(Error::new("next needs at least one variable name"));
        }
        let mut exhausted = false;
        for w in names {
            let var = self
                .vars
                .get(&w.text)
                .ok_or_else(|| w.err(format!("invalid variable '{}' in next command", w.text)))?;
            let len = match &var.style {
                Style::Index(v) => v.len(),
                Style::Loop { first, last, .. } => (last - first + 1).max(0) as usize,
                _ => {
                    return Err(w.err(format!(
                        "invalid variable style for next: '{}' is not index or loop",
                        w.text
                    )))
                }
            };
            if var.pos + 1 >= len {
                exhausted = true;
            }
        }
        for w in names {
            if exhausted {
                self.vars.remove(&w.text);
            } else if let Some(v) = self.vars.get_mut(&w.text) {
                v.pos += 1;
            }
        }
        Ok(if exhausted {
            Next::Exhausted
        } else {
            Next::Advanced
        })
    }
}

fn parse_loop(cmd: &Command, vals: &[Word]) -> Result<Style> {
    let mut nums = Vec::new();
    let mut pad = false;
    for w in vals {
        if w.text == "pad" {
            pad = true;
        } else if pad {
            return Err(w.err(format!("unexpected argument '{}' after 'pad'", w.text)));
        } else {
            let n = w.text.parse::<i64>().map_err(|_| {
                w.err(format!(
                    "expected an integer loop bound, found '{}'",
                    w.text
                ))
            })?;
            nums.push((n, w));
        }
    }
    let (first, last) = match nums.as_slice() {
        [(n, w)] => {
            if *n <= 0 {
                return Err(w.err("loop count must be positive"));
            }
            (1, *n)
        }
        [(a, _), (b, w)] => {
            if b < a {
                return Err(w.err("loop end must not be less than loop start"));
            }
            (*a, *b)
        }
        [] => return Err(cmd.end_span_error("variable style 'loop' needs N or N1 N2")),
        [_, _, (_, w), ..] => return Err(w.err("loop takes N or N1 N2 (and optional pad)")),
    };
    Ok(Style::Loop { first, last, pad })
}

/// `%.15g`, how LAMMPS prints equal-style values for substitution.
pub fn g15(v: f64) -> String {
    format_number("%.15g", v).unwrap_or_default()
}

trait EndSpanError {
    fn end_span_error(&self, msg: &str) -> Error;
}
impl EndSpanError for Command {
    fn end_span_error(&self, msg: &str) -> Error {
        let s: Span = self.end_span();
        Error::at(&s, msg)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::expr::ExprContext;
    use std::sync::Arc;

    /// A context whose `v_` references read from the store itself (as the simulation will).
    struct Ctx<'a>(&'a Variables);
    impl ExprContext for Ctx<'_> {
        fn thermo_keyword(&self, name: &str) -> Option<Result<f64>> {
            (name == "step").then_some(Ok(10.0))
        }
        fn atom_value(&self, _: &str, _: i64) -> Result<f64> {
            Err(Error::new("no atoms"))
        }
        fn group_function(&self, _: &str, _: &str, _: &[&str]) -> Result<f64> {
            Err(Error::new("no groups"))
        }
        fn compute_value(&self, _: &str, _: &[usize]) -> Result<f64> {
            Err(Error::new("no computes"))
        }
        fn fix_value(&self, _: &str, _: &[usize]) -> Result<f64> {
            Err(Error::new("no fixes"))
        }
        fn variable_value(&self, name: &str, index: Option<usize>) -> Result<f64> {
            self.0.numeric(name, index, self)
        }
        fn natoms(&self) -> usize {
            2
        }
        fn atom_vector(&self, name: &str) -> Option<Vec<f64>> {
            match name {
                "id" => Some(vec![7.0, 3.0]),
                "x" => Some(vec![0.5, 1.5]),
                _ => None,
            }
        }
        fn compute_atom_vector(&self, _: &str, _: Option<usize>) -> Option<Result<Vec<f64>>> {
            None
        }
        fn fix_atom_vector(&self, _: &str, _: Option<usize>) -> Option<Result<Vec<f64>>> {
            None
        }
        fn variable_atom_vector(&self, name: &str) -> Option<Result<Vec<f64>>> {
            self.0.atom_values(name, self)
        }
    }

    fn cmd(line: &str) -> Command {
        let mut words = line.split_whitespace().enumerate().map(|(i, t)| {
            Word::new(
                t,
                Span {
                    file: Arc::from("in.v"),
                    line: 1,
                    col: 1 + i,
                    len: t.len(),
                    text: Arc::from(line),
                },
            )
        });
        let _ = words.next();
        Command {
            name: Word::new("variable", Span::synthetic("t")),
            args: words.collect(),
        }
    }

    fn define(v: &mut Variables, line: &str) {
        v.command(&cmd(line))
            .unwrap_or_else(|e| panic!("{line}: {e}"));
    }

    fn text(v: &Variables, name: &str) -> String {
        v.text(name, &Ctx(v)).unwrap().unwrap()
    }

    /// Texts checked with `lmp` 29Sep2021 `print "${name}"`.
    #[test]
    fn equal_style_prints_with_15_digits_and_v_reads_that_back() {
        let mut v = Variables::new();
        define(&mut v, "variable a equal 1/3");
        define(&mut v, "variable b equal 1e-20");
        define(&mut v, "variable c equal v_a*3");
        define(&mut v, "variable e equal 1e100");
        assert_eq!(text(&v, "a"), "0.333333333333333");
        assert_eq!(text(&v, "b"), "1e-20");
        assert_eq!(text(&v, "e"), "1e+100");
        // lmp: print "$(v_a*3)" gives 0.99999999999999888978, not 1.
        let c = v.formula("c").unwrap().eval(&Ctx(&v)).unwrap();
        assert_eq!(
            crate::printf::format_number("%.20g", c).unwrap(),
            "0.99999999999999888978"
        );
        assert_ne!(c, 1.0);
    }

    #[test]
    fn styles_give_their_text() {
        let mut v = Variables::new();
        define(&mut v, "variable l loop 3 pad");
        define(&mut v, "variable l2 loop 8 12 pad");
        define(&mut v, "variable n index x y z");
        define(&mut v, "variable s string 3abc");
        define(&mut v, "variable a equal 2.5");
        define(&mut v, "variable f format a %10.4f");
        define(&mut v, "variable i internal 3.5");
        assert_eq!(text(&v, "l"), "1");
        assert_eq!(text(&v, "l2"), "08");
        assert_eq!(text(&v, "n"), "x");
        assert_eq!(text(&v, "f"), "    2.5000");
        assert_eq!(text(&v, "i"), "3.5");
        assert_eq!(v.numeric("s", None, &Ctx(&v)).unwrap(), 3.0);
        assert_eq!(v.numeric("n", None, &Ctx(&v)).unwrap(), 0.0);
        assert!(v.text("zz", &Ctx(&v)).is_none());
    }

    #[test]
    fn redefinition_rules_match_lammps() {
        let mut v = Variables::new();
        v.define_index("a", &["1".into()]);
        define(&mut v, "variable a index 5");
        define(&mut v, "variable s string x");
        define(&mut v, "variable s string y");
        define(&mut v, "variable e equal 1");
        define(&mut v, "variable e equal 2");
        define(&mut v, "variable i internal 2");
        define(&mut v, "variable i internal 3");
        define(&mut v, "variable f format e %5.2f");
        define(&mut v, "variable f format e %6.1f");
        assert_eq!(text(&v, "a"), "1");
        assert_eq!(text(&v, "s"), "y");
        assert_eq!(text(&v, "e"), "2");
        assert_eq!(text(&v, "i"), "2");
        assert_eq!(text(&v, "f"), " 2.00");
        let e = v.command(&cmd("variable e string q")).unwrap_err();
        assert!(e.msg.contains("different style"));
        define(&mut v, "variable e delete");
        define(&mut v, "variable e index 7");
        assert_eq!(text(&v, "e"), "7");
    }

    #[test]
    fn next_advances_and_deletes_when_exhausted() {
        let mut v = Variables::new();
        define(&mut v, "variable a loop 2");
        define(&mut v, "variable n index p q");
        let names = cmd("next a n").args;
        assert_eq!(v.next(&names).unwrap(), Next::Advanced);
        assert_eq!(text(&v, "a"), "2");
        assert_eq!(text(&v, "n"), "q");
        assert_eq!(v.next(&names).unwrap(), Next::Exhausted);
        assert!(!v.is_defined("a") && !v.is_defined("n"));
        define(&mut v, "variable s string x");
        let e = v.next(&cmd("next s").args).unwrap_err();
        assert!(e.msg.contains("not index or loop"));
        assert!(v
            .next(&cmd("next zz").args)
            .unwrap_err()
            .msg
            .contains("invalid variable"));
    }

    #[test]
    fn atom_style_and_circular_references() {
        let mut v = Variables::new();
        define(&mut v, "variable p atom x*2+step");
        assert_eq!(
            v.atom_values("p", &Ctx(&v)).unwrap().unwrap(),
            vec![11.0, 13.0]
        );
        assert_eq!(v.numeric("p", Some(3), &Ctx(&v)).unwrap(), 13.0);
        assert!(v
            .numeric("p", None, &Ctx(&v))
            .unwrap_err()
            .msg
            .contains("atom-style"));
        assert!(v.text("p", &Ctx(&v)).unwrap().is_err());
        define(&mut v, "variable r equal v_r+1");
        let e = v.text("r", &Ctx(&v)).unwrap().unwrap_err();
        assert!(e.msg.contains("circular"), "{}", e.msg);
    }

    #[test]
    fn bad_definitions_are_errors_with_spans() {
        let mut v = Variables::new();
        let e = v.command(&cmd("variable a bogus 1")).unwrap_err();
        assert!(e.msg.contains("unknown variable style 'bogus'") && e.msg.contains("equal"));
        assert_eq!(e.span.unwrap().col, 3);
        assert!(v.command(&cmd("variable a loop 0")).is_err());
        assert!(v.command(&cmd("variable a loop 5 2")).is_err());
        assert!(v.command(&cmd("variable a loop x")).is_err());
        assert!(v.command(&cmd("variable a equal")).is_err());
        assert!(v.command(&cmd("variable a equal 1+")).is_err());
        assert!(v.command(&cmd("variable a format b %s")).is_err());
        assert!(v
            .command(&cmd("variable a-b equal 1"))
            .unwrap_err()
            .msg
            .contains("alphanumeric"));
        assert!(v.command(&cmd("variable w world 1 2")).is_err());
    }
}
