//! Equal-style and atom-style formulas of the LAMMPS `variable` command.
//!
//! A formula is parsed once into an [`Expr`] (an AST) and evaluated many times, either to one
//! number ([`Expr::eval`]) or to one number per local atom ([`Expr::eval_atom`]). Everything
//! that is not pure math (thermo keywords, atoms, groups, computes, fixes, other variables)
//! goes through the [`ExprContext`] trait, which the simulation implements.
//!
//! Grammar and precedence follow LAMMPS 29Sep2021 `Variable::evaluate`: all binary operators
//! are left-associative (so `2^3^2` is 64), and unary `-` and `!` bind tighter than `^`
//! (so `-2^2` is 4). From low to high: `|| |^`, `&&`, `== !=`, `< <= > >=`, `+ -`,
//! `* / %`, `^`, unary `- !`. Operands: numbers (parsed like C `atof`), constants
//! (`PI version on off true false yes no`), math functions, group functions, thermo keywords,
//! atom values `x[ID]`, atom vectors `x` (atom-style only), `c_ID`, `c_ID[i]`, `c_ID[i][j]`,
//! `f_...`, `v_name`, `v_name[i]`. Indices are passed to the context 1-based, as written.
//!
//! To add a math function: add it to `MATH`, give its arity in `math_arity` and its value
//! in `apply_math`. Group functions are forwarded by name (add the name to `GROUP_FUNCS`).

use crate::error::{Error, Result, Span};

/// What a formula can ask of the running simulation.
pub trait ExprContext {
    /// Thermo keyword value (step, time, dt, atoms, ke, temp, ...); None if the name is unknown.
    fn thermo_keyword(&self, name: &str) -> Option<Result<f64>>;
    /// `x[ID]`, `vx[ID]`, `mass[ID]`, `radius[ID]`, ... for the atom with this ID.
    fn atom_value(&self, name: &str, id: i64) -> Result<f64>;
    /// `count(g)`, `mass(g)`, `xcm(g,x)`, `bound(g,xmin)`, ...: `args` are the words after the group.
    fn group_function(&self, func: &str, group: &str, args: &[&str]) -> Result<f64>;
    /// `c_ID` (index empty), `c_ID[i]`, `c_ID[i][j]` as a global value.
    fn compute_value(&self, id: &str, index: &[usize]) -> Result<f64>;
    /// `f_ID`, `f_ID[i]`, `f_ID[i][j]` as a global value.
    fn fix_value(&self, id: &str, index: &[usize]) -> Result<f64>;
    /// `v_name` (None) or `v_name[i]` as a number.
    fn variable_value(&self, name: &str, index: Option<usize>) -> Result<f64>;
    /// Number of local atoms (length of every per-atom vector).
    fn natoms(&self) -> usize;
    /// Per-atom property by name (x, vx, mass, radius, type, id, ...), None if unknown.
    fn atom_vector(&self, name: &str) -> Option<Vec<f64>>;
    /// Per-atom compute data, or None if the compute has no per-atom output (then it is global).
    fn compute_atom_vector(&self, id: &str, col: Option<usize>) -> Option<Result<Vec<f64>>>;
    /// Per-atom fix data, or None if the fix has no per-atom output.
    fn fix_atom_vector(&self, id: &str, col: Option<usize>) -> Option<Result<Vec<f64>>>;
    /// An atom-style variable's values, or None if the variable is not atom-style.
    fn variable_atom_vector(&self, name: &str) -> Option<Result<Vec<f64>>>;
    /// The run clock for the time functions `ramp`, `vdisplace`, `swiggle`, `cwiggle`:
    /// (current step, first step, last step, dt); None outside a simulation.
    fn run_clock(&self) -> Option<(i64, i64, i64, f64)> {
        None
    }
}

/// Bare names that are per-atom vectors (LAMMPS "atom vectors").
pub const ATOM_VECTORS: &[&str] = &[
    "id", "mass", "type", "mol", "radius", "q", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz",
];

/// Math functions, LAMMPS 2021 plus `min`, `max`, `ternary` (extensions: LAMMPS 2021 rejects them).
pub const MATH: &[&str] = &[
    "sqrt",
    "exp",
    "ln",
    "log",
    "abs",
    "sin",
    "cos",
    "tan",
    "asin",
    "acos",
    "atan",
    "atan2",
    "ceil",
    "floor",
    "round",
    "min",
    "max",
    "ternary",
    "ramp",
    "vdisplace",
    "swiggle",
    "cwiggle",
];

/// Math functions of the run clock (LAMMPS's ramp, vdisplace, swiggle, cwiggle).
const TIME_FUNCS: &[&str] = &["ramp", "vdisplace", "swiggle", "cwiggle"];

/// LAMMPS math functions that need a random generator or run bookkeeping: not supported.
const MATH_UNSUPPORTED: &[&str] = &[
    "random", "normal", "stagger", "logfreq", "logfreq2", "logfreq3", "stride", "stride2",
];

/// Group functions, forwarded to [`ExprContext::group_function`].
pub const GROUP_FUNCS: &[&str] = &[
    "count", "mass", "charge", "xcm", "vcm", "fcm", "bound", "gyration", "ke", "angmom", "torque",
    "inertia", "omega",
];

/// LAMMPS special functions (sum(c_ID), gmask(g), is_defined(...)...): not supported yet.
const SPECIAL_UNSUPPORTED: &[&str] = &[
    "sum",
    "ave",
    "trap",
    "slope",
    "gmask",
    "rmask",
    "grmask",
    "next",
    "is_active",
    "is_defined",
    "is_available",
    "is_file",
    "extract_setting",
    "label2type",
    "is_os",
];

#[derive(Clone, Copy, Debug, PartialEq)]
enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    Mod,
    Pow,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    And,
    Or,
    Xor,
}

impl BinOp {
    fn precedence(self) -> u8 {
        use BinOp::*;
        match self {
            Or | Xor => 1,
            And => 2,
            Eq | Ne => 3,
            Lt | Le | Gt | Ge => 4,
            Add | Sub => 5,
            Mul | Div | Mod => 6,
            Pow => 7,
        }
    }
}

/// Where a node came from inside the formula text (byte offset and length).
#[derive(Clone, Copy, Debug)]
struct At {
    off: u32,
    len: u32,
}

#[derive(Clone, Debug)]
enum Node {
    Num(f64),
    Neg(Box<Node>),
    Not(Box<Node>),
    Bin(BinOp, Box<Node>, Box<Node>, At),
    Math(&'static str, Vec<Node>, At),
    Group(String, String, Vec<String>, At),
    Thermo(String, At),
    AtomValue(String, i64, At),
    AtomVector(String, At),
    Compute(String, Vec<usize>, At),
    Fix(String, Vec<usize>, At),
    Var(String, Option<usize>, At),
}

/// A parsed formula. Cheap to evaluate repeatedly.
#[derive(Clone, Debug)]
pub struct Expr {
    root: Node,
    text: String,
    span: Span,
    /// Byte offset of the formula text inside `span` when it maps 1:1 onto the source.
    skip: Option<usize>,
}

/// Value of a sub-expression in atom-style evaluation.
enum Val {
    S(f64),
    V(Vec<f64>),
}

impl Expr {
    /// Parse `text`; `span` is where the text sits in the user's file (for error carets).
    pub fn parse(text: &str, span: &Span) -> Result<Expr> {
        let skip = text_offset_in_span(text, span);
        let mut e = Expr {
            root: Node::Num(0.0),
            text: text.to_string(),
            span: span.clone(),
            skip,
        };
        let mut p = Parser {
            s: text.as_bytes(),
            i: 0,
            expr: &e,
            operands: 0,
        };
        let root = p.expr(0)?;
        p.ws();
        if p.i < p.s.len() {
            return Err(p.err_at(p.i, 1, "invalid syntax in variable formula"));
        }
        e.root = root;
        Ok(e)
    }

    /// The formula as written.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// True if the formula refers to per-atom data by name (x, vx, ...), so it needs `eval_atom`.
    pub fn uses_atom_vectors(&self) -> bool {
        fn walk(n: &Node) -> bool {
            match n {
                Node::AtomVector(..) => true,
                Node::Neg(a) | Node::Not(a) => walk(a),
                Node::Bin(_, a, b, _) => walk(a) || walk(b),
                Node::Math(_, args, _) => args.iter().any(walk),
                _ => false,
            }
        }
        walk(&self.root)
    }

    /// Span of a piece of the formula, as precise as the source mapping allows.
    fn span_of(&self, at: At) -> Span {
        let mut s = self.span.clone();
        if let Some(skip) = self.skip {
            // Byte offsets may land inside a multi-byte character (a stray 'é' in a formula):
            // widen to whole characters rather than slicing through one.
            let t = &self.text;
            let mut off = (at.off as usize).min(t.len());
            while !t.is_char_boundary(off) {
                off -= 1;
            }
            let mut end = (at.off as usize + at.len as usize).clamp(off, t.len());
            while !t.is_char_boundary(end) {
                end += 1;
            }
            s.col += skip + t[..off].chars().count();
            s.len = t[off..end].chars().count().max(1);
        }
        s
    }

    fn err(&self, at: At, msg: impl Into<String>) -> Error {
        Error::at(&self.span_of(at), msg)
    }

    /// Evaluate as an equal-style formula: one number.
    pub fn eval(&self, ctx: &dyn ExprContext) -> Result<f64> {
        self.scalar(&self.root, ctx)
    }

    /// Evaluate as an atom-style formula: one number per local atom, scalars broadcast.
    pub fn eval_atom(&self, ctx: &dyn ExprContext) -> Result<Vec<f64>> {
        match self.atom(&self.root, ctx)? {
            Val::S(v) => Ok(vec![v; ctx.natoms()]),
            Val::V(v) => Ok(v),
        }
    }

    fn scalar(&self, n: &Node, ctx: &dyn ExprContext) -> Result<f64> {
        Ok(match n {
            Node::Num(v) => *v,
            Node::Neg(a) => -self.scalar(a, ctx)?,
            Node::Not(a) => bool_f(self.scalar(a, ctx)? == 0.0),
            Node::Bin(op, a, b, at) => {
                let x = self.scalar(a, ctx)?;
                let y = self.scalar(b, ctx)?;
                binop(*op, x, y).map_err(|m| self.err(*at, m))?
            }
            Node::Math(f, args, at) => {
                let mut v = [0.0; 3];
                for (k, a) in args.iter().enumerate() {
                    v[k] = self.scalar(a, ctx)?;
                }
                if TIME_FUNCS.contains(f) {
                    time_function(f, &v, ctx).map_err(|m| self.err(*at, m))?
                } else {
                    apply_math(f, &v[..args.len()]).map_err(|m| self.err(*at, m))?
                }
            }
            Node::AtomVector(name, at) => {
                return Err(self.err(
                    *at,
                    format!("atom vector '{name}' in equal-style variable formula"),
                ))
            }
            _ => self.leaf(n, ctx)?,
        })
    }

    /// Operands that are scalars in both styles.
    fn leaf(&self, n: &Node, ctx: &dyn ExprContext) -> Result<f64> {
        match n {
            Node::Thermo(name, at) => match ctx.thermo_keyword(name) {
                Some(r) => r.map_err(|e| e.or_at(&self.span_of(*at))),
                None => Err(self.err(
                    *at,
                    format!("invalid thermo keyword '{name}' in variable formula"),
                )),
            },
            Node::AtomValue(name, id, at) => ctx
                .atom_value(name, *id)
                .map_err(|e| e.or_at(&self.span_of(*at))),
            Node::Group(f, g, args, at) => {
                let a: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
                ctx.group_function(f, g, &a)
                    .map_err(|e| e.or_at(&self.span_of(*at)))
            }
            Node::Compute(id, idx, at) => ctx
                .compute_value(id, idx)
                .map_err(|e| e.or_at(&self.span_of(*at))),
            Node::Fix(id, idx, at) => ctx
                .fix_value(id, idx)
                .map_err(|e| e.or_at(&self.span_of(*at))),
            Node::Var(name, idx, at) => ctx
                .variable_value(name, *idx)
                .map_err(|e| e.or_at(&self.span_of(*at))),
            _ => self.scalar(n, ctx),
        }
    }

    fn atom(&self, n: &Node, ctx: &dyn ExprContext) -> Result<Val> {
        let per_atom = |r: Option<Result<Vec<f64>>>, at: At| -> Option<Result<Val>> {
            r.map(|r| r.map(Val::V).map_err(|e| e.or_at(&self.span_of(at))))
        };
        Ok(match n {
            Node::Num(v) => Val::S(*v),
            Node::Neg(a) => map1(self.atom(a, ctx)?, |x| Ok(-x)).map_err(|m| self.err(at0(), m))?,
            Node::Not(a) => map1(self.atom(a, ctx)?, |x| Ok(bool_f(x == 0.0)))
                .map_err(|m| self.err(at0(), m))?,
            Node::Bin(op, a, b, at) => {
                let x = self.atom(a, ctx)?;
                let y = self.atom(b, ctx)?;
                map2(x, y, |x, y| binop(*op, x, y)).map_err(|m| self.err(*at, m))?
            }
            Node::Math(f, args, at) => {
                let vals = args
                    .iter()
                    .map(|a| self.atom(a, ctx))
                    .collect::<Result<Vec<_>>>()?;
                math_atom(f, vals, ctx.natoms(), ctx).map_err(|m| self.err(*at, m))?
            }
            Node::AtomVector(name, at) => match ctx.atom_vector(name) {
                Some(v) => Val::V(v),
                None => return Err(self.err(*at, format!("atom vector '{name}' is not available"))),
            },
            Node::Compute(id, idx, at) if idx.len() <= 1 => {
                match per_atom(ctx.compute_atom_vector(id, idx.first().copied()), *at) {
                    Some(r) => r?,
                    None => Val::S(self.leaf(n, ctx)?),
                }
            }
            Node::Fix(id, idx, at) if idx.len() <= 1 => {
                match per_atom(ctx.fix_atom_vector(id, idx.first().copied()), *at) {
                    Some(r) => r?,
                    None => Val::S(self.leaf(n, ctx)?),
                }
            }
            Node::Var(name, None, at) => match per_atom(ctx.variable_atom_vector(name), *at) {
                Some(r) => r?,
                None => Val::S(self.leaf(n, ctx)?),
            },
            _ => Val::S(self.leaf(n, ctx)?),
        })
    }
}

fn at0() -> At {
    At { off: 0, len: 0 }
}

/// Where the formula text starts inside its word's span (0, or past a quote), if it maps 1:1.
fn text_offset_in_span(text: &str, span: &Span) -> Option<usize> {
    let n = text.chars().count();
    if text.contains('\n') || span.line == 0 {
        return None;
    }
    match span.len.checked_sub(n)? {
        0 => Some(0),
        2 => Some(1),
        6 => Some(3),
        _ => None,
    }
}

#[inline]
fn bool_f(b: bool) -> f64 {
    if b {
        1.0
    } else {
        0.0
    }
}

/// One binary operation with LAMMPS's checks.
#[inline]
fn binop(op: BinOp, x: f64, y: f64) -> std::result::Result<f64, String> {
    use BinOp::*;
    Ok(match op {
        Add => x + y,
        Sub => x - y,
        Mul => x * y,
        Div => {
            if y == 0.0 {
                return Err("divide by 0 in variable formula".into());
            }
            x / y
        }
        Mod => {
            if y == 0.0 {
                return Err("modulo 0 in variable formula".into());
            }
            x % y
        }
        Pow => {
            if y == 0.0 {
                1.0
            } else if x == 0.0 && y < 0.0 {
                return Err(
                    "invalid power expression in variable formula (0 to a negative power)".into(),
                );
            } else {
                x.powf(y)
            }
        }
        Lt => bool_f(x < y),
        Le => bool_f(x <= y),
        Gt => bool_f(x > y),
        Ge => bool_f(x >= y),
        Eq => bool_f(x == y),
        Ne => bool_f(x != y),
        And => bool_f(x != 0.0 && y != 0.0),
        Or => bool_f(x != 0.0 || y != 0.0),
        Xor => bool_f((x == 0.0) != (y == 0.0)),
    })
}

fn math_arity(f: &str) -> usize {
    match f {
        "atan2" | "min" | "max" | "ramp" | "vdisplace" => 2,
        "ternary" | "swiggle" | "cwiggle" => 3,
        _ => 1,
    }
}

/// LAMMPS's time functions, from the step count since the run began (delta) and dt:
/// ramp(x,y) = x + (y-x) delta/(end-begin); vdisplace(x,y) = x + y dt delta;
/// swiggle(x,y,T) = x + y sin(2 pi dt delta/T); cwiggle(x,y,T) = x + y (1 - cos(2 pi dt delta/T)).
fn time_function(f: &str, a: &[f64], ctx: &dyn ExprContext) -> std::result::Result<f64, String> {
    let Some((step, begin, end, dt)) = ctx.run_clock() else {
        return Err(format!(
            "cannot use {f}() in variable formula outside a simulation"
        ));
    };
    let delta = (step - begin) as f64;
    Ok(match f {
        "ramp" => {
            let span = (end - begin) as f64;
            let frac = if span > 0.0 { delta / span } else { 0.0 };
            a[0] + (a[1] - a[0]) * frac
        }
        "vdisplace" => a[0] + a[1] * dt * delta,
        _ => {
            if a[2] == 0.0 {
                return Err(format!("invalid {f}() period of 0 in variable formula"));
            }
            let w = 2.0 * std::f64::consts::PI * dt * delta / a[2];
            if f == "swiggle" {
                a[0] + a[1] * w.sin()
            } else {
                a[0] + a[1] * (1.0 - w.cos())
            }
        }
    })
}

fn apply_math(f: &str, a: &[f64]) -> std::result::Result<f64, String> {
    let x = a[0];
    Ok(match f {
        "sqrt" => {
            if x < 0.0 {
                return Err("sqrt of negative value in variable formula".into());
            }
            x.sqrt()
        }
        "exp" => x.exp(),
        "ln" | "log" => {
            if x <= 0.0 {
                return Err("log of zero/negative value in variable formula".into());
            }
            if f == "ln" {
                x.ln()
            } else {
                x.log10()
            }
        }
        "abs" => x.abs(),
        "sin" => x.sin(),
        "cos" => x.cos(),
        "tan" => x.tan(),
        "asin" | "acos" => {
            if !(-1.0..=1.0).contains(&x) {
                let name = if f == "asin" { "arcsin" } else { "arccos" };
                return Err(format!("{name} of invalid value in variable formula"));
            }
            if f == "asin" {
                x.asin()
            } else {
                x.acos()
            }
        }
        "atan" => x.atan(),
        "atan2" => x.atan2(a[1]),
        "ceil" => x.ceil(),
        "floor" => x.floor(),
        // LAMMPS MYROUND: halves go up (toward +inf), so round(-2.5) is -2.
        "round" => {
            if x - x.floor() >= 0.5 {
                x.ceil()
            } else {
                x.floor()
            }
        }
        "min" => x.min(a[1]),
        "max" => x.max(a[1]),
        "ternary" => {
            if x != 0.0 {
                a[1]
            } else {
                a[2]
            }
        }
        _ => return Err(format!("unknown math function '{f}()'")),
    })
}

type R<T> = std::result::Result<T, String>;

fn map1(v: Val, f: impl Fn(f64) -> R<f64>) -> R<Val> {
    Ok(match v {
        Val::S(x) => Val::S(f(x)?),
        Val::V(mut xs) => {
            for x in xs.iter_mut() {
                *x = f(*x)?;
            }
            Val::V(xs)
        }
    })
}

fn map2(a: Val, b: Val, f: impl Fn(f64, f64) -> R<f64>) -> R<Val> {
    Ok(match (a, b) {
        (Val::S(x), Val::S(y)) => Val::S(f(x, y)?),
        (Val::V(mut xs), Val::S(y)) => {
            for x in xs.iter_mut() {
                *x = f(*x, y)?;
            }
            Val::V(xs)
        }
        (Val::S(x), Val::V(mut ys)) => {
            for y in ys.iter_mut() {
                *y = f(x, *y)?;
            }
            Val::V(ys)
        }
        (Val::V(mut xs), Val::V(ys)) => {
            if xs.len() != ys.len() {
                return Err("per-atom vectors of different lengths in variable formula".into());
            }
            for (x, y) in xs.iter_mut().zip(ys) {
                *x = f(*x, y)?;
            }
            Val::V(xs)
        }
    })
}

fn math_atom(f: &str, vals: Vec<Val>, n: usize, ctx: &dyn ExprContext) -> R<Val> {
    let eval = |a: &[f64]| {
        if TIME_FUNCS.contains(&f) {
            time_function(f, a, ctx)
        } else {
            apply_math(f, a)
        }
    };
    if vals.iter().all(|v| matches!(v, Val::S(_))) {
        let a: Vec<f64> = vals
            .iter()
            .map(|v| if let Val::S(x) = v { *x } else { 0.0 })
            .collect();
        return Ok(Val::S(eval(&a)?));
    }
    let mut out = vec![0.0; n];
    let mut a = [0.0; 3];
    for (i, o) in out.iter_mut().enumerate() {
        for (k, v) in vals.iter().enumerate() {
            a[k] = match v {
                Val::S(x) => *x,
                Val::V(xs) => *xs
                    .get(i)
                    .ok_or("per-atom vector shorter than the number of atoms")?,
            };
        }
        *o = eval(&a[..vals.len()])?;
    }
    Ok(Val::V(out))
}

/// C `atof`: the longest numeric prefix, 0 if there is none.
pub fn atof(s: &str) -> f64 {
    let t = s.trim_start();
    let b = t.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let lower = t[i..].to_ascii_lowercase();
    for special in ["infinity", "inf", "nan"] {
        if lower.starts_with(special) {
            return t[..i + special.len()].parse().unwrap_or(0.0);
        }
    }
    let mut best = 0.0;
    let mut end = i;
    while end < b.len()
        && (b[end].is_ascii_digit() || matches!(b[end], b'.' | b'e' | b'E' | b'+' | b'-'))
    {
        end += 1;
        if let Ok(v) = t[..end].parse::<f64>() {
            best = v;
        }
    }
    best
}

/// The most operands a formula may have. Every operand is one node and one level of parse
/// recursion at most, so this bounds the tree's size, its depth and the recursion of parsing,
/// evaluating and dropping it: hostile input such as 100k nested parentheses or a 100k-term
/// sum gets an error instead of overflowing the stack. Real formulas have tens of operands.
pub const MAX_OPERANDS: usize = 1000;

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
    expr: &'a Expr,
    /// Operands parsed so far, shared with the sub-parsers of function arguments.
    operands: usize,
}

impl Parser<'_> {
    fn err_at(&self, off: usize, len: usize, msg: impl Into<String>) -> Error {
        self.expr.err(
            At {
                off: off.min(self.s.len()) as u32,
                len: len as u32,
            },
            msg,
        )
    }

    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }

    fn peek(&self) -> u8 {
        self.s.get(self.i).copied().unwrap_or(0)
    }

    fn text(&self, a: usize, b: usize) -> String {
        String::from_utf8_lossy(&self.s[a..b]).into_owned()
    }

    /// Precedence climbing; every binary operator is left-associative, as in LAMMPS.
    fn expr(&mut self, min_prec: u8) -> Result<Node> {
        let mut lhs = self.unary()?;
        loop {
            self.ws();
            let start = self.i;
            let Some((op, len)) = self.binop() else { break };
            if op.precedence() <= min_prec {
                break;
            }
            self.i += len;
            let rhs = self.expr(op.precedence())?;
            let at = At {
                off: start as u32,
                len: len as u32,
            };
            lhs = Node::Bin(op, Box::new(lhs), Box::new(rhs), at);
        }
        Ok(lhs)
    }

    fn binop(&self) -> Option<(BinOp, usize)> {
        use BinOp::*;
        let c = self.peek();
        let d = self.s.get(self.i + 1).copied().unwrap_or(0);
        Some(match (c, d) {
            (b'+', _) => (Add, 1),
            (b'-', _) => (Sub, 1),
            (b'*', _) => (Mul, 1),
            (b'/', _) => (Div, 1),
            (b'%', _) => (Mod, 1),
            (b'^', _) => (Pow, 1),
            (b'<', b'=') => (Le, 2),
            (b'<', _) => (Lt, 1),
            (b'>', b'=') => (Ge, 2),
            (b'>', _) => (Gt, 1),
            (b'=', b'=') => (Eq, 2),
            (b'!', b'=') => (Ne, 2),
            (b'&', b'&') => (And, 2),
            (b'|', b'|') => (Or, 2),
            (b'|', b'^') => (Xor, 2),
            _ => return None,
        })
    }

    fn unary(&mut self) -> Result<Node> {
        self.ws();
        self.operands += 1;
        if self.operands > MAX_OPERANDS {
            return Err(self.err_at(
                self.i,
                1,
                format!("variable formula too long or too deeply nested (more than {MAX_OPERANDS} operands)"),
            ));
        }
        match self.peek() {
            b'-' => {
                self.i += 1;
                Ok(Node::Neg(Box::new(self.unary()?)))
            }
            b'!' if self.s.get(self.i + 1) != Some(&b'=') => {
                self.i += 1;
                Ok(Node::Not(Box::new(self.unary()?)))
            }
            _ => self.primary(),
        }
    }

    fn primary(&mut self) -> Result<Node> {
        self.ws();
        let start = self.i;
        let c = self.peek();
        if c == b'(' {
            self.i += 1;
            let e = self.expr(0)?;
            self.ws();
            if self.peek() != b')' {
                return Err(self.err_at(start, 1, "unbalanced parentheses in variable formula"));
            }
            self.i += 1;
            return Ok(e);
        }
        if c.is_ascii_digit() || c == b'.' {
            // LAMMPS: digits and dots, then an optional exponent, converted with atof.
            while self.peek().is_ascii_digit() || self.peek() == b'.' {
                self.i += 1;
            }
            if matches!(self.peek(), b'e' | b'E') {
                self.i += 1;
                if matches!(self.peek(), b'+' | b'-') {
                    self.i += 1;
                }
                while self.peek().is_ascii_digit() {
                    self.i += 1;
                }
            }
            return Ok(Node::Num(atof(&self.text(start, self.i))));
        }
        if c.is_ascii_alphabetic() || c == b'_' {
            while self.peek().is_ascii_alphanumeric() || self.peek() == b'_' {
                self.i += 1;
            }
            let word = self.text(start, self.i);
            return self.named(word, start);
        }
        if c == 0 {
            return Err(self.err_at(
                start,
                1,
                "invalid syntax in variable formula: operand expected at the end",
            ));
        }
        if c == b')' {
            return Err(self.err_at(start, 1, "unbalanced parentheses in variable formula"));
        }
        Err(self.err_at(
            start,
            1,
            format!(
                "invalid syntax in variable formula at '{}'",
                String::from_utf8_lossy(&self.s[start..])
                    .chars()
                    .next()
                    .unwrap_or('?')
            ),
        ))
    }

    /// Integer indices `[i][j]` after a reference.
    fn brackets(&mut self, max: usize) -> Result<Vec<usize>> {
        let mut idx = Vec::new();
        while self.peek() == b'[' {
            let open = self.i;
            self.i += 1;
            let a = self.i;
            while self.peek().is_ascii_digit() {
                self.i += 1;
            }
            if self.peek() != b']' || a == self.i {
                return Err(self.err_at(
                    open,
                    self.i - open + 1,
                    "invalid index in variable formula: expected [integer]",
                ));
            }
            let v: usize = self
                .text(a, self.i)
                .parse()
                .map_err(|_| self.err_at(a, self.i - a, "index too large"))?;
            if v == 0 {
                return Err(self.err_at(a, 1, "indices in variable formulas start at 1"));
            }
            self.i += 1;
            idx.push(v);
            if idx.len() > max {
                return Err(self.err_at(
                    open,
                    self.i - open,
                    format!("at most {max} indices allowed here"),
                ));
            }
        }
        Ok(idx)
    }

    fn named(&mut self, word: String, start: usize) -> Result<Node> {
        let prefix = word.get(..2).unwrap_or("");
        if matches!(prefix, "c_" | "f_" | "v_") && word.len() > 2 {
            let name = word[2..].to_string();
            let max = if prefix == "v_" { 1 } else { 2 };
            let idx = self.brackets(max)?;
            let at = self.at_from(start);
            return Ok(match prefix {
                "c_" => Node::Compute(name, idx, at),
                "f_" => Node::Fix(name, idx, at),
                _ => Node::Var(name, idx.first().copied(), at),
            });
        }
        if self.peek() == b'(' {
            return self.function(word, start);
        }
        if self.peek() == b'[' {
            let open = self.i;
            self.i += 1;
            let a = self.i;
            if self.peek() == b'-' {
                self.i += 1;
            }
            while self.peek().is_ascii_digit() {
                self.i += 1;
            }
            let id = self.text(a, self.i).parse::<i64>();
            if self.peek() != b']' || id.is_err() {
                return Err(self.err_at(open, self.i - open + 1, format!("invalid atom reference '{word}[...]': expected {word}[ID] with an integer ID")));
            }
            self.i += 1;
            return Ok(Node::AtomValue(word, id.unwrap_or(0), self.at_from(start)));
        }
        let at = self.at_from(start);
        if ATOM_VECTORS.contains(&word.as_str()) {
            return Ok(Node::AtomVector(word, at));
        }
        Ok(match word.as_str() {
            "PI" => Node::Num(std::f64::consts::PI),
            "version" => Node::Num(20210929.0),
            "on" | "true" | "yes" => Node::Num(1.0),
            "off" | "false" | "no" => Node::Num(0.0),
            _ => Node::Thermo(word, at),
        })
    }

    fn at_from(&self, start: usize) -> At {
        At {
            off: start as u32,
            len: (self.i - start) as u32,
        }
    }

    /// The text of each comma-separated argument inside `( ... )`, with its offset.
    fn raw_args(&mut self, open: usize) -> Result<Vec<(usize, usize)>> {
        let mut depth = 0;
        let mut args = Vec::new();
        let mut a = self.i + 1;
        let mut j = self.i;
        loop {
            match self.s.get(j) {
                None => {
                    return Err(self.err_at(
                        open,
                        j - open,
                        "unbalanced parentheses in variable formula",
                    ))
                }
                Some(b'(') => depth += 1,
                Some(b')') => {
                    depth -= 1;
                    if depth == 0 {
                        args.push((a, j));
                        break;
                    }
                }
                Some(b',') if depth == 1 => {
                    args.push((a, j));
                    a = j + 1;
                }
                _ => {}
            }
            j += 1;
        }
        self.i = j + 1;
        Ok(args)
    }

    fn function(&mut self, name: String, start: usize) -> Result<Node> {
        let open = self.i;
        let args = self.raw_args(open)?;
        let at = self.at_from(start);
        if let Some(&f) = MATH.iter().find(|&&m| m == name) {
            let want = math_arity(f);
            if args.len() != want {
                return Err(self.err_at(
                    start,
                    self.i - start,
                    format!(
                        "math function '{f}()' takes {want} argument(s), got {}",
                        args.len()
                    ),
                ));
            }
            let mut nodes = Vec::new();
            for (a, b) in args {
                if self.s[a..b].iter().all(|c| c.is_ascii_whitespace()) {
                    return Err(self.err_at(
                        a,
                        (b - a).max(1),
                        format!("empty argument to '{f}()'"),
                    ));
                }
                let mut sub = Parser {
                    s: &self.s[..b],
                    i: a,
                    expr: self.expr,
                    operands: self.operands,
                };
                let n = sub.expr(0)?;
                self.operands = sub.operands;
                sub.ws();
                if sub.i < b {
                    return Err(self.err_at(sub.i, 1, "invalid syntax in variable formula"));
                }
                nodes.push(n);
            }
            return Ok(Node::Math(f, nodes, at));
        }
        if GROUP_FUNCS.contains(&name.as_str()) {
            let words: Vec<String> = args
                .iter()
                .map(|&(a, b)| self.text(a, b).trim().to_string())
                .collect();
            if words.is_empty() || words[0].is_empty() {
                return Err(self.err_at(
                    start,
                    self.i - start,
                    format!("group function '{name}()' needs a group ID"),
                ));
            }
            return Ok(Node::Group(name, words[0].clone(), words[1..].to_vec(), at));
        }
        let span_len = self.i - start;
        if MATH_UNSUPPORTED.contains(&name.as_str()) || SPECIAL_UNSUPPORTED.contains(&name.as_str())
        {
            return Err(self.err_at(
                start,
                span_len,
                format!("function '{name}()' is not supported by csh-dem"),
            ));
        }
        let mut known: Vec<&str> = MATH.to_vec();
        known.extend_from_slice(GROUP_FUNCS);
        Err(self.err_at(
            start,
            span_len,
            format!(
                "unknown function '{name}()' in variable formula (known: {})",
                known.join(", ")
            ),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    /// A tiny world: 3 atoms, a few keywords, one compute, one variable.
    struct Mock;
    impl ExprContext for Mock {
        fn thermo_keyword(&self, name: &str) -> Option<Result<f64>> {
            match name {
                "step" => Some(Ok(100.0)),
                "dt" => Some(Ok(0.005)),
                "temp" => Some(Err(Error::new("temp needs a box"))),
                _ => None,
            }
        }
        fn atom_value(&self, name: &str, id: i64) -> Result<f64> {
            match (name, id) {
                ("x", 1..=3) => Ok(id as f64 * 10.0),
                _ => Err(Error::new(format!("no atom {id} for {name}"))),
            }
        }
        fn group_function(&self, func: &str, group: &str, args: &[&str]) -> Result<f64> {
            match (func, group, args) {
                ("count", "all", []) => Ok(3.0),
                ("xcm", "all", ["x"]) => Ok(20.0),
                _ => Err(Error::new("bad group function")),
            }
        }
        fn compute_value(&self, id: &str, index: &[usize]) -> Result<f64> {
            match (id, index) {
                ("ke", []) => Ok(1.5),
                ("p", [2]) => Ok(7.0),
                ("m", [2, 3]) => Ok(23.0),
                _ => Err(Error::new(format!("unknown compute {id}"))),
            }
        }
        fn fix_value(&self, _id: &str, index: &[usize]) -> Result<f64> {
            Ok(index.iter().sum::<usize>() as f64)
        }
        fn variable_value(&self, name: &str, index: Option<usize>) -> Result<f64> {
            match (name, index) {
                ("a", None) => Ok(2.0),
                ("pa", Some(i)) => Ok(i as f64),
                _ => Err(Error::new(format!("invalid variable reference v_{name}"))),
            }
        }
        fn natoms(&self) -> usize {
            3
        }
        fn atom_vector(&self, name: &str) -> Option<Vec<f64>> {
            match name {
                "x" => Some(vec![10.0, 20.0, 30.0]),
                "mass" => Some(vec![1.0, 2.0, 4.0]),
                _ => None,
            }
        }
        fn compute_atom_vector(&self, id: &str, _col: Option<usize>) -> Option<Result<Vec<f64>>> {
            (id == "peratom").then(|| Ok(vec![1.0, 0.0, -1.0]))
        }
        fn fix_atom_vector(&self, _id: &str, _col: Option<usize>) -> Option<Result<Vec<f64>>> {
            None
        }
        fn variable_atom_vector(&self, name: &str) -> Option<Result<Vec<f64>>> {
            (name == "pa").then(|| Ok(vec![5.0, 6.0, 7.0]))
        }
    }

    fn span(text: &str) -> Span {
        Span {
            file: Arc::from("in.test"),
            line: 4,
            col: 20,
            len: text.chars().count(),
            text: Arc::from(format!("{:19}{text}", "variable a equal").as_str()),
        }
    }

    fn ev(text: &str) -> f64 {
        Expr::parse(text, &span(text))
            .unwrap_or_else(|e| panic!("{text}: {e}"))
            .eval(&Mock)
            .unwrap_or_else(|e| panic!("{text}: {e}"))
    }

    fn err(text: &str) -> Error {
        match Expr::parse(text, &span(text)).and_then(|e| e.eval(&Mock)) {
            Ok(v) => panic!("{text} gave {v}, expected an error"),
            Err(e) => e,
        }
    }

    /// Values checked with `lmp` 29Sep2021: `print "$(expr)"`.
    #[test]
    fn precedence_and_associativity_match_lammps() {
        assert_eq!(ev("2^3^2"), 64.0);
        assert_eq!(ev("-2^2"), 4.0);
        assert_eq!(ev("2^-2^2"), 0.0625);
        assert_eq!(ev("-(2)^2"), 4.0);
        assert_eq!(ev("2*-3"), -6.0);
        assert_eq!(ev("10-2-3"), 5.0);
        assert_eq!(ev("2--3"), 5.0);
        assert_eq!(ev("1<2<3"), 1.0);
        assert_eq!(ev("1+2*3^2"), 19.0);
        assert_eq!(ev("-7%3"), -1.0);
        assert_eq!(ev("7%3"), 1.0);
        assert_eq!(ev("5 |^ 3"), 0.0);
        assert_eq!(ev("1 |^ 0"), 1.0);
        assert_eq!(ev("!!2"), 1.0);
        assert_eq!(ev("!3"), 0.0);
        assert_eq!(ev("1 || 0 && 0"), 1.0);
        assert_eq!(ev("1 == 1.0"), 1.0);
        assert_eq!(ev("1!=2"), 1.0);
        assert_eq!(ev("3 >= 3"), 1.0);
        assert_eq!(ev("0^0"), 1.0);
        assert!(ev("-2^0.5").is_nan());
        assert_eq!(ev("2^0.5^2"), 2.0000000000000004);
        assert_eq!(ev("0.1+0.2"), 0.30000000000000004);
    }

    #[test]
    fn numbers_and_constants_parse_like_atof() {
        assert_eq!(ev("2.e3"), 2000.0);
        assert_eq!(ev(".5"), 0.5);
        assert_eq!(ev("1.5e+3"), 1500.0);
        assert_eq!(ev("1e"), 1.0);
        assert_eq!(ev("PI"), std::f64::consts::PI);
        assert_eq!(ev("version"), 20210929.0);
        assert_eq!(ev("yes + on + true + off"), 3.0);
        assert_eq!(atof("3abc"), 3.0);
        assert_eq!(atof("abc"), 0.0);
        assert_eq!(atof(" -1.5e2x"), -150.0);
    }

    #[test]
    fn math_functions_match_lammps() {
        assert_eq!(ev("round(2.5)"), 3.0);
        assert_eq!(ev("round(-2.5)"), -2.0);
        assert_eq!(ev("floor(-2.5)"), -3.0);
        assert_eq!(ev("ceil(2.1)"), 3.0);
        assert_eq!(ev("log(100)"), 2.0);
        assert_eq!(ev("ln(2.718281828459045)"), 1.0);
        assert_eq!(ev("atan2(1,2)"), 0.4636476090008061);
        assert_eq!(ev("sqrt(2)"), std::f64::consts::SQRT_2);
        assert_eq!(ev("abs(-3)"), 3.0);
        assert_eq!(ev("tan(PI/2)"), 16331239353195370.0);
        assert_eq!(ev("acos(-1)"), std::f64::consts::PI);
        assert_eq!(ev("sin(1)+cos(1)+tan(1)"), 2.939181015330939);
        assert_eq!(ev("min(3,4) + max(3, 4)"), 7.0);
        assert_eq!(ev("ternary(0, 5, 6)"), 6.0);
        assert_eq!(ev("sqrt((1+3)*(2+2))"), 4.0);
    }

    #[test]
    fn references_go_through_the_context() {
        assert_eq!(ev("step*dt"), 0.5);
        assert_eq!(ev("x[2]"), 20.0);
        assert_eq!(ev("count(all)"), 3.0);
        assert_eq!(ev("xcm(all,x)"), 20.0);
        assert_eq!(ev("c_ke + c_p[2] + c_m[2][3]"), 31.5);
        assert_eq!(ev("f_w[1][2]"), 3.0);
        assert_eq!(ev("v_a*v_pa[4]"), 8.0);
    }

    #[test]
    fn atom_style_mixes_scalars_and_vectors_elementwise() {
        let p = |t: &str| Expr::parse(t, &span(t)).unwrap().eval_atom(&Mock).unwrap();
        assert_eq!(p("x*mass + 1"), vec![11.0, 41.0, 121.0]);
        assert_eq!(p("v_pa - v_a"), vec![3.0, 4.0, 5.0]);
        assert_eq!(p("c_peratom > 0"), vec![1.0, 0.0, 0.0]);
        assert_eq!(p("sqrt(mass)"), vec![1.0, 2f64.sqrt(), 2.0]);
        assert_eq!(p("step"), vec![100.0; 3]);
        assert_eq!(p("-x"), vec![-10.0, -20.0, -30.0]);
        assert!(Expr::parse("x+1", &span("x+1"))
            .unwrap()
            .uses_atom_vectors());
        let e = Expr::parse("1/(x-20)", &span("1/(x-20)")).unwrap();
        assert!(e.eval_atom(&Mock).unwrap_err().msg.contains("divide by 0"));
    }

    #[test]
    fn errors_name_the_problem_and_point_at_it() {
        let e = err("1 + foo(2)");
        assert!(e.msg.contains("unknown function 'foo()'"), "{}", e.msg);
        assert!(e.msg.contains("sqrt"), "lists known names: {}", e.msg);
        let s = e.span.unwrap();
        assert_eq!((s.line, s.col, s.len), (4, 24, 6));
        let shown = err("1 + foo(2)").to_string();
        assert!(
            shown.starts_with("in.test:4:24: error: unknown function"),
            "{shown}"
        );

        let e = err("(1+2");
        assert!(e.msg.contains("unbalanced parentheses"));
        assert_eq!(e.span.unwrap().col, 20);
        assert!(err("1+2)").msg.contains("invalid syntax"));
        assert!(err("3 +").msg.contains("operand expected"));
        assert!(err("2 3").msg.contains("invalid syntax"));
        assert!(err("sqrt(1,2)").msg.contains("takes 1 argument"));
        assert!(err("1/0").msg.contains("divide by 0"));
        assert_eq!(err("1/0").span.unwrap().col, 21);
        assert!(err("3%0").msg.contains("modulo 0"));
        assert!(err("0^-1").msg.contains("invalid power"));
        assert!(err("sqrt(-1)").msg.contains("sqrt of negative"));
        assert!(err("ln(0)").msg.contains("log of zero"));
        assert!(err("asin(2)").msg.contains("arcsin"));
        assert!(err("x").msg.contains("atom vector 'x' in equal-style"));
        assert!(err("bogus").msg.contains("invalid thermo keyword 'bogus'"));
        assert!(err("temp").msg.contains("temp needs a box"));
        assert_eq!(err("1+temp").span.unwrap().col, 22);
        assert!(err("v_zz").msg.contains("v_zz"));
        assert!(err("random(1,2,3)").msg.contains("not supported"));
        assert!(err("c_p[0]").msg.contains("start at 1"));
        assert!(err("x[a]").msg.contains("integer ID"));
        assert!(err("1 = 2").msg.contains("invalid syntax"));
    }

    #[test]
    fn hostile_formulas_are_errors_not_stack_overflows() {
        let n = 100_000;
        let nested = format!("{}1{}", "(".repeat(n), ")".repeat(n));
        let sum = vec!["1"; n].join("+");
        let negs = format!("{}1", "-".repeat(n));
        let calls = format!("{}1{}", "sqrt(".repeat(n), ")".repeat(n));
        for f in [&nested, &sum, &negs, &calls] {
            let e = err(f);
            assert!(e.msg.contains("too long or too deeply nested"), "{}", e.msg);
        }
        // Just under the bound still parses and evaluates.
        let ok = vec!["1"; MAX_OPERANDS].join("+");
        assert_eq!(ev(&ok), MAX_OPERANDS as f64);
        let deep = format!("{}2{}", "(".repeat(300), ")".repeat(300));
        assert_eq!(ev(&deep), 2.0);
    }
}
