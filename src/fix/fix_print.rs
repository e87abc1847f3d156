//! `fix ID group print N "text" [file F | append F] [screen yes|no] [title T]`: every N steps
//! (and at run setup, when the step is a multiple of N) substitute the `$` references of the text
//! against the current state and write it to the screen/log and/or a file, as LAMMPS fix print.
//!
//! N may be `v_name`, an equal-style variable giving the next step to print on (LAMMPS: it must
//! return a step after the current one). A file starts with `title` or
//! `# Fix print output for fix ID`, and is flushed after every line.
//! To extend: keywords go in the `parse` loop; the output itself is `emit`.

use super::Fix;
use crate::context::{Step, View};
use crate::error::{Error, Result};
use crate::input::expr::{Expr, ExprContext};
use crate::input::lexer::{self, Logical, Substituter};
use crate::input::variable::Variables;
use crate::input::words::{parse_i64, unknown, Args, Word};
use crate::sim::Simulation;
use std::fs::File;

pub struct FixPrint {
    id: String,
    /// Print interval, or None when `v_name` decides the next step.
    every: Option<i64>,
    every_var: Option<Word>,
    text: Word,
    screen: bool,
    file: Option<(File, String)>,
    next: i64,
}

/// `$` substitution against the live simulation (what LAMMPS input->substitute does at run time).
pub struct LiveSub<'a> {
    pub vars: &'a Variables,
    pub ctx: &'a dyn ExprContext,
}

impl Substituter for LiveSub<'_> {
    fn variable_text(&self, name: &str) -> Option<Result<String>> {
        self.vars.text(name, self.ctx)
    }
    fn immediate(&self, expr: &str, span: &crate::error::Span) -> Result<f64> {
        Expr::parse(expr, span)?.eval(self.ctx)
    }
}

/// The text of `w` with its `$x`, `${name}` and `$(expr)` references replaced now.
pub fn substitute_now(sim: &View, w: &Word) -> Result<String> {
    let sub = LiveSub {
        vars: sim.vars,
        ctx: sim,
    };
    let (l, _) = lexer::substitute(&Logical::embedded(&w.text, &w.span), &sub)?;
    Ok(l.text())
}

/// Open an output file for `file` (truncate) or `append` (keep), with the name's span in errors.
pub fn open_output(kw: &Word, name: &Word, what: &str) -> Result<File> {
    let append = kw.text == "append";
    crate::output::atomic::open_records(std::path::Path::new(&name.text), append)
        .map_err(|e| name.err(format!("cannot open {what} file {}: {e}", name.text)))
}

impl FixPrint {
    pub fn parse(id: String, sim: &Simulation, args: &mut Args) -> Result<Self> {
        let nw = args.word("N")?;
        let (every, every_var) = if nw.text.starts_with("v_") {
            (None, Some(nw.clone()))
        } else {
            match parse_i64(&nw.text) {
                Some(n) if n > 0 => (Some(n), None),
                _ => {
                    return Err(nw.err(format!(
                        "fix print N must be a positive integer or v_name, found '{}'",
                        nw.text
                    )))
                }
            }
        };
        let text = args.word("text")?.clone();
        let mut screen = true;
        let mut file: Option<(File, String)> = None;
        let mut title: Option<String> = None;
        while let Some(kw) = args.next_keyword() {
            match kw.text.as_str() {
                "file" | "append" => {
                    let name = args.word("file name")?;
                    if !sim.control.check_only {
                        file = Some((open_output(kw, name, "fix print")?, name.text.clone()));
                    }
                }
                "screen" => screen = args.yes_no("screen")?,
                "title" => title = Some(args.word("title")?.text.clone()),
                _ => {
                    return Err(unknown(
                        kw,
                        "fix print keyword",
                        &["file", "append", "screen", "title"],
                    ))
                }
            }
        }
        if let Some((f, name)) = file.as_mut() {
            let head = title.unwrap_or_else(|| format!("# Fix print output for fix {id}"));
            crate::output::atomic::append_record(f, format!("{head}\n").as_bytes())
                .map_err(|e| write_error(name, e))?;
        }
        Ok(FixPrint {
            id,
            every,
            every_var,
            text,
            screen,
            file,
            next: 0,
        })
    }

    /// Next print step after (or at, with `now`) the current one.
    fn schedule(&self, sim: &View) -> Result<i64> {
        match (self.every, &self.every_var) {
            (Some(n), _) => Ok((sim.state.step / n) * n + n),
            (None, Some(w)) => {
                let v = sim
                    .eval_equal_variable(&w.text[2..])
                    .map_err(|e| e.or_at(&w.span))? as i64;
                if v <= sim.state.step {
                    return Err(w.err(format!(
                        "fix print timestep variable returned {v}, not a step after {}",
                        sim.state.step
                    )));
                }
                Ok(v)
            }
            _ => unreachable!("parse sets every or every_var"),
        }
    }

    fn emit(&mut self, sim: &View) -> Result<()> {
        let line = substitute_now(sim, &self.text)?;
        if self.screen {
            sim.screen.line(&line);
        }
        if let Some((f, name)) = self.file.as_mut() {
            // One write per line: a killed run leaves whole lines only.
            crate::output::atomic::append_record(f, format!("{line}\n").as_bytes())
                .map_err(|e| write_error(name, e))?;
        }
        Ok(())
    }
}

fn write_error(name: &str, e: std::io::Error) -> Error {
    Error::new(format!("cannot write fix print file {name}: {e}"))
}

impl Fix for FixPrint {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "print"
    }
    fn init(&mut self, sim: &mut Step) -> Result<()> {
        self.next = match self.every {
            Some(n) if sim.state.step % n == 0 => sim.state.step,
            _ => self.schedule(&sim.view())?,
        };
        Ok(())
    }
    fn setup(&mut self, sim: &mut Step) -> Result<()> {
        self.end_of_step(sim)
    }
    fn end_of_step(&mut self, sim: &mut Step) -> Result<()> {
        if sim.state.step != self.next {
            return Ok(());
        }
        self.emit(&sim.view())?;
        self.next = self.schedule(&sim.view())?;
        Ok(())
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(line: &str) -> Result<FixPrint> {
        let mut sim = Simulation::new(crate::screen::Screen::new(None, false));
        sim.control.check_only = true; // no files
        let cmd = crate::input::lexer::lex_all("t", line).unwrap().remove(0);
        let mut a = cmd.args();
        FixPrint::parse("p".into(), &sim, &mut a)
    }

    #[test]
    fn interval_must_be_positive_or_a_variable() {
        assert!(parse("x 0 \"t\"").err().unwrap().msg.contains("positive"));
        assert!(parse("x abc \"t\"").err().unwrap().msg.contains("positive"));
        let f = parse("x v_n \"t\" screen no title T").unwrap();
        assert!(f.every.is_none() && f.every_var.is_some() && !f.screen);
        assert!(parse("x 5").err().unwrap().msg.contains("text"));
        assert!(parse("x 5 \"t\" bogus 1")
            .err()
            .unwrap()
            .msg
            .contains("known"));
    }

    #[test]
    fn first_print_is_the_next_multiple_of_n() {
        let mut sim = Simulation::new(crate::screen::Screen::new(None, false));
        sim.fixes.push(Box::new(parse("x 5 \"t\"").unwrap()));
        let print = |sim: &Simulation| {
            let f = sim.fixes[0].as_any().downcast_ref::<FixPrint>().unwrap();
            (f.next, f.schedule(&sim.view()).unwrap())
        };
        sim.state.step = 7;
        sim.with_fix(0, |f, s| f.init(s)).unwrap();
        assert_eq!(print(&sim).0, 10);
        sim.state.step = 10;
        sim.with_fix(0, |f, s| f.init(s)).unwrap();
        assert_eq!(print(&sim).0, 10);
        assert_eq!(print(&sim).1, 15);
    }
}
