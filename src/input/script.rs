//! The script driver: reads commands, substitutes variables, and runs the flow-control
//! commands itself (variable, next, label, jump, include, print, if, quit); every other
//! command goes to the [`Executor`] (the simulation).
//!
//! Flow follows LAMMPS `Input::file`: `jump SELF label` rewinds the current file and skips
//! commands (without substituting them) until `label label`; `jump file` replaces the current
//! file; `include` nests; an exhausted `next` makes the following `jump` a no-op; the command
//! lists of `if` run through the same dispatch, so they may jump or quit.
//! To add a flow command: add a match arm in `Runner::dispatch` and its name to `FLOW`.

use std::path::Path;

use super::expr::{Expr, ExprContext};
use super::lexer::{self, parse_logical, Logical, Source, Substituter};
use super::variable::{Next, Variables};
use super::words::{Command, Word};
use crate::error::{Error, Result, Span};

/// What the driver needs from the simulation.
pub trait Executor {
    /// Every command that is not flow control (including `echo`, `log`, `clear`).
    fn execute(&mut self, cmd: &Command) -> Result<()>;
    fn variables(&self) -> &Variables;
    fn variables_mut(&mut self) -> &mut Variables;
    /// Context for `$()` and `if` formulas.
    fn context(&self) -> Box<dyn ExprContext + '_>;
    /// `print` output: to the log always, to the screen if `screen`.
    fn print(&mut self, text: &str, screen: bool);
    /// An input line, per the executor's echo setting.
    fn echo(&mut self, line: &str);
    /// `-check`: validate without running. Each `jump` is then followed once, so loops whose
    /// exit depends on a run's results (which are not computed) end.
    fn check_only(&self) -> bool {
        false
    }
}

/// How a script ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exit {
    End,
    /// `quit N`.
    Quit(i32),
}

/// How deep `include` may nest: a file that includes itself stops here with an error.
pub const MAX_INCLUDE_DEPTH: usize = 64;

/// Commands the driver handles itself.
pub const FLOW: &[&str] = &[
    "variable", "next", "label", "jump", "include", "print", "if", "quit",
];

pub fn run_file(exec: &mut dyn Executor, path: &Path) -> Result<Exit> {
    let src = open(path, None)?;
    Runner::new(src).run(exec)
}

pub fn run_str(exec: &mut dyn Executor, name: &str, text: &str) -> Result<Exit> {
    Runner::new(Source::new(name, text)).run(exec)
}

/// `-check`: lex every command and parse every equal/atom formula, without running anything.
/// Variable references cannot be resolved here, so `$` is left alone.
pub fn check_str(name: &str, text: &str) -> Result<Vec<Command>> {
    let cmds = lexer::lex_all(name, text)?;
    for c in &cmds {
        if c.name.text == "variable" && c.args.len() == 3 {
            let f = &c.args[2];
            if matches!(c.args[1].text.as_str(), "equal" | "atom") && !f.text.contains('$') {
                Expr::parse(&f.text, &f.span)?;
            }
        }
    }
    Ok(cmds)
}

pub fn check_file(path: &Path) -> Result<Vec<Command>> {
    let text = read_script(path, None)?;
    check_str(&path.to_string_lossy(), &text)
}

/// The text of an input script; a byte that is not UTF-8 is an error at its line and column.
pub fn read_script(path: &Path, at: Option<&Span>) -> Result<String> {
    super::text::read(path, "input script", |e| {
        let msg = format!("cannot open input script {}: {e}", path.display());
        match at {
            Some(s) => Error::at(s, msg),
            None => Error::new(msg),
        }
    })
}

fn open(path: &Path, at: Option<&Span>) -> Result<Source> {
    let text = read_script(path, at)?;
    Ok(Source::new(&path.to_string_lossy(), &text))
}

/// Variables + context, for the lexer's `$` substitution.
struct Sub<'a> {
    vars: &'a Variables,
    ctx: &'a dyn ExprContext,
}

impl Substituter for Sub<'_> {
    fn variable_text(&self, name: &str) -> Option<Result<String>> {
        self.vars.text(name, self.ctx)
    }
    fn immediate(&self, expr: &str, span: &Span) -> Result<f64> {
        Expr::parse(expr, span)?.eval(self.ctx)
    }
}

struct Runner {
    stack: Vec<Source>,
    /// Label being searched for after `jump`, and the jump word (for the not-found error).
    label: Option<Word>,
    skip_jump: bool,
    /// Jumps already followed (file:line:col of the jump), for `-check`.
    jumped: std::collections::HashSet<(std::sync::Arc<str>, usize, usize)>,
}

/// Text with `$` references replaced (print, if, string variables substitute their own args).
fn substitute_word(exec: &dyn Executor, w: &Word) -> Result<String> {
    let ctx = exec.context();
    let sub = Sub {
        vars: exec.variables(),
        ctx: &*ctx,
    };
    let (l, _) = lexer::substitute(&Logical::embedded(&w.text, &w.span), &sub)?;
    Ok(l.text())
}

impl Runner {
    fn new(src: Source) -> Runner {
        Runner {
            stack: vec![src],
            label: None,
            skip_jump: false,
            jumped: Default::default(),
        }
    }

    fn run(&mut self, exec: &mut dyn Executor) -> Result<Exit> {
        while let Some(top) = self.stack.last_mut() {
            let Some(line) = top.logical_line() else {
                if let Some(w) = self.label.take() {
                    return Err(w.err(format!(
                        "label '{}' wasn't found in input script {}",
                        w.text, top.file
                    )));
                }
                self.stack.pop();
                continue;
            };
            let line = line?;
            if let Some(want) = &self.label {
                // Searching for a label: no substitution (variables may not exist yet).
                if let (Some(c), _) = parse_logical(line, None)? {
                    if c.name.text == "label" && c.args.first().map(|w| &w.text) == Some(&want.text)
                    {
                        self.label = None;
                    }
                }
                continue;
            }
            if line.is_blank() {
                continue;
            }
            exec.echo(&line.text());
            let (cmd, shown) = {
                let ctx = exec.context();
                let sub = Sub {
                    vars: exec.variables(),
                    ctx: &*ctx,
                };
                parse_logical(line, Some(&sub))?
            };
            if let Some(s) = shown {
                exec.echo(&s);
            }
            if let Some(cmd) = cmd {
                if let Some(q) = self.dispatch(exec, &cmd)? {
                    return Ok(q);
                }
            }
        }
        Ok(Exit::End)
    }

    /// Run one command; Some(exit) on `quit`.
    fn dispatch(&mut self, exec: &mut dyn Executor, cmd: &Command) -> Result<Option<Exit>> {
        let mut args = cmd.args();
        match cmd.name.text.as_str() {
            "variable" => {
                if cmd.args.get(1).map(|w| w.text.as_str()) == Some("string") && cmd.args.len() == 3
                {
                    let mut c = cmd.clone();
                    c.args[2].text = substitute_word(exec, &cmd.args[2])?;
                    exec.variables_mut().command(&c)?;
                } else {
                    exec.variables_mut().command(cmd)?;
                }
            }
            "next" => {
                if exec
                    .variables_mut()
                    .next(&cmd.args)
                    .map_err(|e| e.or_at(&cmd.name.span))?
                    == Next::Exhausted
                {
                    self.skip_jump = true;
                }
            }
            "label" => {
                args.word("label ID")?;
                args.done()?;
            }
            "jump" => {
                let file = args.word("file")?;
                let label = args.next_word().cloned();
                args.done()?;
                if std::mem::take(&mut self.skip_jump) {
                    return Ok(None);
                }
                let sp = &cmd.name.span;
                if exec.check_only() && !self.jumped.insert((sp.file.clone(), sp.line, sp.col)) {
                    return Ok(None);
                }
                if file.text == "SELF" {
                    if let Some(s) = self.stack.last_mut() {
                        s.rewind();
                    }
                } else {
                    let src = open(Path::new(&file.text), Some(&file.span))?;
                    self.stack.pop();
                    self.stack.push(src);
                }
                self.label = label;
            }
            "include" => {
                let file = args.word("file")?;
                args.done()?;
                if self.stack.len() >= MAX_INCLUDE_DEPTH {
                    return Err(file.err(format!(
                        "include nested more than {MAX_INCLUDE_DEPTH} deep (does a file include itself?)"
                    )));
                }
                self.stack
                    .push(open(Path::new(&file.text), Some(&file.span))?);
            }
            "print" => self.print(exec, cmd)?,
            "if" => return self.if_command(exec, cmd),
            "quit" => {
                let status = match args.next_word() {
                    Some(w) => w.text.parse::<i32>().map_err(|_| {
                        w.err(format!(
                            "expected an integer exit status, found '{}'",
                            w.text
                        ))
                    })?,
                    None => 0,
                };
                args.done()?;
                return Ok(Some(Exit::Quit(status)));
            }
            _ => exec.execute(cmd)?,
        }
        Ok(None)
    }

    fn print(&mut self, exec: &mut dyn Executor, cmd: &Command) -> Result<()> {
        let mut args = cmd.args();
        let text_word = args.word("text")?;
        let text = substitute_word(exec, text_word)?;
        let mut screen = true;
        let mut file: Option<(std::fs::File, &Word)> = None;
        while let Some(kw) = args.next_keyword() {
            match kw.text.as_str() {
                "file" | "append" => {
                    let w = args.word("file name")?;
                    if exec.check_only() {
                        continue;
                    }
                    let append = kw.text == "append";
                    let f =
                        crate::output::atomic::open_records(std::path::Path::new(&w.text), append)
                            .map_err(|e| {
                                w.err(format!("cannot open print file {}: {e}", w.text))
                            })?;
                    file = Some((f, w));
                }
                "screen" => screen = args.yes_no("screen")?,
                "universe" => {
                    args.yes_no("universe")?;
                }
                _ => {
                    return Err(super::words::unknown(
                        kw,
                        "print keyword",
                        &["file", "append", "screen", "universe"],
                    ))
                }
            }
        }
        exec.print(&text, screen);
        if let Some((mut f, w)) = file {
            crate::output::atomic::append_record(&mut f, format!("{text}\n").as_bytes())
                .map_err(|e| w.err(format!("cannot write {}: {e}", w.text)))?;
        }
        Ok(())
    }

    /// `if bool then cmds... [elif bool cmds...]... [else cmds...]`.
    fn if_command(&mut self, exec: &mut dyn Executor, cmd: &Command) -> Result<Option<Exit>> {
        let a = &cmd.args;
        if a.len() < 3 || a[1].text != "then" {
            let at = a
                .get(1)
                .map(|w| w.span.clone())
                .unwrap_or_else(|| cmd.end_span());
            return Err(Error::at(
                &at,
                "if needs: if \"condition\" then \"command\" ...",
            ));
        }
        // Branches: (condition word or None for else, command words).
        let mut branches: Vec<(Option<&Word>, Vec<&Word>)> = vec![(Some(&a[0]), Vec::new())];
        let mut i = 2;
        while i < a.len() {
            match a[i].text.as_str() {
                "elif" => {
                    let c = a
                        .get(i + 1)
                        .ok_or_else(|| a[i].err("elif needs a condition"))?;
                    branches.push((Some(c), Vec::new()));
                    i += 2;
                }
                "else" => {
                    branches.push((None, Vec::new()));
                    i += 1;
                }
                _ => {
                    if let Some(b) = branches.last_mut() {
                        b.1.push(&a[i]);
                    }
                    i += 1;
                }
            }
        }
        for (cond, body) in branches {
            let take = match cond {
                None => true,
                Some(w) => {
                    let text = substitute_word(exec, w)?;
                    match super::boolean::evaluate(&text) {
                        Some(v) => v != 0.0,
                        None => Expr::parse(&text, &w.span)?.eval(&*exec.context())? != 0.0,
                    }
                }
            };
            if !take {
                continue;
            }
            for w in body {
                let l = Logical::embedded(&w.text, &w.span);
                let (c, _) = {
                    let ctx = exec.context();
                    let sub = Sub {
                        vars: exec.variables(),
                        ctx: &*ctx,
                    };
                    parse_logical(l, Some(&sub))?
                };
                if let Some(c) = c {
                    if let Some(q) = self.dispatch(exec, &c)? {
                        return Ok(Some(q));
                    }
                }
            }
            break;
        }
        Ok(None)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Records what the driver hands over; formulas see only `step`.
    #[derive(Default)]
    struct Mock {
        vars: Variables,
        out: Vec<String>,
        ran: Vec<String>,
        echoed: Vec<String>,
    }

    impl ExprContext for &Mock {
        fn thermo_keyword(&self, name: &str) -> Option<Result<f64>> {
            (name == "step").then_some(Ok(42.0))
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
            self.vars.numeric(name, index, self)
        }
        fn natoms(&self) -> usize {
            0
        }
        fn atom_vector(&self, _: &str) -> Option<Vec<f64>> {
            None
        }
        fn compute_atom_vector(&self, _: &str, _: Option<usize>) -> Option<Result<Vec<f64>>> {
            None
        }
        fn fix_atom_vector(&self, _: &str, _: Option<usize>) -> Option<Result<Vec<f64>>> {
            None
        }
        fn variable_atom_vector(&self, name: &str) -> Option<Result<Vec<f64>>> {
            self.vars.atom_values(name, self)
        }
    }

    impl Executor for Mock {
        fn execute(&mut self, cmd: &Command) -> Result<()> {
            if cmd.name.text == "bogus" {
                return Err(cmd.name.err("unknown command 'bogus'"));
            }
            let mut s = cmd.name.text.clone();
            for a in &cmd.args {
                s.push(' ');
                s.push_str(&a.text);
            }
            self.ran.push(s);
            Ok(())
        }
        fn variables(&self) -> &Variables {
            &self.vars
        }
        fn variables_mut(&mut self) -> &mut Variables {
            &mut self.vars
        }
        fn context(&self) -> Box<dyn ExprContext + '_> {
            Box::new(self)
        }
        fn print(&mut self, text: &str, screen: bool) {
            self.out.push(if screen {
                text.to_string()
            } else {
                format!("(log) {text}")
            });
        }
        fn echo(&mut self, line: &str) {
            self.echoed.push(line.to_string());
        }
    }

    fn run(text: &str) -> (Mock, Result<Exit>) {
        let mut m = Mock::default();
        let r = run_str(&mut m, "in.t", text);
        (m, r)
    }

    fn out(text: &str) -> Vec<String> {
        let (m, r) = run(text);
        r.unwrap_or_else(|e| panic!("{e}"));
        m.out
    }

    /// Expected output produced by `lmp -in` on the same text (29Sep2021).
    #[test]
    fn print_formats_like_lammps() {
        let o = out(concat!(
            "variable a equal 1/3\nvariable b equal 1e-20\nvariable c string hello\n",
            "print \"${a} ${b} $c\"\n",
            "print \"$(1/3) $(1e-20) $(2^0.5:%10.4f)\"\n",
            "print $a\nprint \"$(v_a*3)\"\n",
            "variable e equal 1e100\n",
            "print \"$e $(1e100) $(2^70) $(-0.0) $(7%3) $(-7%3) $(2^-1) $(-2^2)\"\n",
            "print \"$(5/2) $(floor(-2.5)) $(round(2.5)) $(round(-2.5)) $(ceil(2.1)) $(log(100)) $(ln(2.718281828459045))\"\n",
            "print \"$(-2^0.5) $(tan(PI/2)) $(1e-320) $(ceil(-0.5))\"\n",
        ));
        assert_eq!(
            o,
            [
                "0.333333333333333 1e-20 hello",
                "0.33333333333333331483 9.9999999999999994515e-21     1.4142",
                "0.333333333333333",
                "0.99999999999999888978",
                "1e+100 1.0000000000000000159e+100 1.1805916207174113034e+21 -0 1 -1 0.5 4",
                "2.5 -3 3 -2 3 2 1",
                "-nan 16331239353195370 9.9998886718268300541e-321 -0",
            ]
        );
    }

    #[test]
    fn quotes_string_variables_and_formats() {
        let o = out(concat!(
            "variable a equal 2.5\n",
            "print '$a # not a comment'\n",
            "print \"\"\"x $a\ny ${a}\"\"\"\n",
            "variable s string \"v=$a\"\nprint \"${s}\"\n",
            "variable f format a %10.4f\nprint \"[${f}]\"\n",
            "variable l loop 3 pad\nvariable l2 loop 8 12 pad\nprint \"$l ${l2}\"\n",
            "print hidden screen no\n",
        ));
        assert_eq!(
            o,
            [
                "2.5 # not a comment",
                "x 2.5\ny 2.5",
                "v=2.5",
                "[    2.5000]",
                "1 08",
                "(log) hidden"
            ]
        );
    }

    #[test]
    fn loop_with_label_and_jump_self() {
        let o = out(concat!(
            "variable a loop 3\nlabel lp\nprint \"a=$a\"\nnext a\njump SELF lp\nprint after\n",
            "variable n index x y\nlabel again\nprint n=$n\nnext n\njump SELF again\n",
        ));
        assert_eq!(o, ["a=1", "a=2", "a=3", "after", "n=x", "n=y"]);
    }

    #[test]
    fn jump_skips_unknown_variables_while_searching() {
        let o = out("jump SELF there\nprint ${undefined}\nlabel there\nprint ok\n");
        assert_eq!(o, ["ok"]);
    }

    #[test]
    fn if_elif_else_and_nested_quotes() {
        let o = out(concat!(
            "variable x equal 3\n",
            "if \"$x > 2 && $x < 5\" then \"print in\"\n",
            "if \"${x} == 4\" then \"print four\" elif \"$x == 3\" \"print three\" \"print 3b\" else \"print other\"\n",
            "if \"step == 1\" then \"print no\" else 'print \"else # kept\"'\n",
            "if \"1\" then \"variable y equal 7\" 'print \"y=$y\"'\n",
        ));
        assert_eq!(o, ["in", "three", "3b", "else # kept", "y=7"]);
    }

    #[test]
    fn quit_stops_with_status_and_other_commands_reach_the_executor() {
        let (m, r) = run("units nano\nfix 1 all nve # c\nquit 3\nprint nope\n");
        assert_eq!(r.unwrap(), Exit::Quit(3));
        assert_eq!(m.ran, ["units nano", "fix 1 all nve"]);
        assert!(m.out.is_empty());
        let (m, r) = run("if 1 then \"quit\" \"print no\"\nprint no\n");
        assert_eq!(r.unwrap(), Exit::Quit(0));
        assert!(m.out.is_empty());
    }

    #[test]
    fn echo_shows_raw_and_substituted_lines() {
        let (m, _) = run("variable a equal 2\nprint $a\n");
        assert_eq!(m.echoed, ["variable a equal 2", "print $a", "print 2"]);
    }

    #[test]
    fn include_and_print_to_files() {
        let dir = tempfile::tempdir().unwrap();
        let inc = dir.path().join("in.inc");
        let txt = dir.path().join("p.txt");
        std::fs::write(&inc, "print included\nvariable z equal 5\n").unwrap();
        let deck = format!(
            "include {}\nprint \"z=$z\" file {t}\nprint b append {t} screen no\n",
            inc.display(),
            t = txt.display()
        );
        assert_eq!(out(&deck), ["included", "z=5", "(log) b"]);
        assert_eq!(std::fs::read_to_string(&txt).unwrap(), "z=5\nb\n");
        // jump to another file replaces the current one.
        let other = dir.path().join("in.other");
        std::fs::write(&other, "print skipped\nlabel here\nprint there\n").unwrap();
        let deck = format!("jump {} here\nprint never\n", other.display());
        assert_eq!(out(&deck), ["there"]);
    }

    #[test]
    fn errors_carry_spans() {
        let (_, r) = run("print hi\njump SELF nowhere\n");
        let e = r.unwrap_err();
        assert!(e.msg.contains("label 'nowhere' wasn't found"), "{}", e.msg);
        assert!(e.to_string().starts_with("in.t:2:11: error"), "{e}");
        let (_, r) = run("\nprint \"${nope}\"\n");
        let e = r.unwrap_err();
        assert!(e.msg.contains("illegal variable 'nope'"));
        let s = e.span.unwrap();
        assert_eq!((s.line, s.col, s.len), (2, 8, 7));
        let (_, r) = run("variable a equal sqrt(2\n");
        assert!(r
            .unwrap_err()
            .to_string()
            .starts_with("in.t:1:22: error: unbalanced parentheses"));
        let (_, r) = run("print \"$(foo(1))\"\n");
        let e = r.unwrap_err();
        assert!(e.msg.contains("unknown function 'foo()'"));
        assert_eq!(e.span.unwrap().col, 10);
        let (_, r) = run("print $(1+2\n");
        assert!(r.unwrap_err().msg.contains("without matching ')'"));
        let (_, r) = run("bogus 1\n");
        assert!(r
            .unwrap_err()
            .to_string()
            .starts_with("in.t:1:1: error: unknown command"));
        let (_, r) = run("print a b\n");
        assert!(r.unwrap_err().msg.contains("unknown print keyword 'b'"));
        let (_, r) = run("if 1 print x\n");
        assert!(r.unwrap_err().msg.contains("then"));
        let (_, r) = run("quit x\n");
        assert!(r.unwrap_err().msg.contains("exit status"));
        let (_, r) = run("include /nonexistent/in.x\n");
        assert!(r
            .unwrap_err()
            .to_string()
            .starts_with("in.t:1:9: error: cannot open"));
    }

    #[test]
    fn check_mode_lexes_and_parses_formulas_without_running() {
        let cmds = check_str("in.c", "variable a equal 1+2\nrun 10 # x\n").unwrap();
        assert_eq!(cmds.len(), 2);
        let e = check_str("in.c", "units nano\nvariable a equal 1+foo(2)\n").unwrap_err();
        assert!(
            e.to_string()
                .starts_with("in.c:2:20: error: unknown function"),
            "{e}"
        );
    }

    #[test]
    fn a_file_that_includes_itself_is_an_error_at_the_include() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("in.self");
        std::fs::write(&f, format!("print x\ninclude {}\n", f.display())).unwrap();
        let mut m = Mock::default();
        let e = run_file(&mut m, &f).unwrap_err();
        assert!(e.msg.contains("include nested more than 64 deep"), "{e}");
        let s = e.span.unwrap();
        assert_eq!((s.line, s.col), (2, 9));
        assert_eq!(m.out.len(), MAX_INCLUDE_DEPTH);
    }

    #[test]
    fn bytes_that_are_not_utf8_are_an_error_at_their_line() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("in.bin");
        std::fs::write(&f, b"print ok\nprint a\xffb\n").unwrap();
        let e = run_file(&mut Mock::default(), &f).unwrap_err();
        let s = e.span.clone().unwrap();
        assert_eq!((s.line, s.col), (2, 8), "{e}");
        assert!(e.msg.contains("0xff is not UTF-8 text"), "{e}");
    }
}
