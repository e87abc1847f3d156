//! The simulation as the script driver sees it: ordinary commands go to the command table,
//! `print` and `echo` to the screen and log, `log` switches the log file.

use crate::error::{Error, Result};
use crate::input::expr::ExprContext;
use crate::input::script::Executor;
use crate::input::variable::Variables;
use crate::input::words::Command;
use crate::sim::Simulation;

pub fn set_echo(sim: &mut Simulation, style: &str) -> Result<()> {
    sim.echo = match style {
        "none" => (false, false),
        "screen" => (true, false),
        "log" => (false, true),
        "both" => (true, true),
        _ => {
            return Err(Error::new(format!(
                "echo style must be none, screen, log or both, not '{style}'"
            )))
        }
    };
    Ok(())
}

impl Executor for Simulation {
    fn check_only(&self) -> bool {
        self.control.check_only
    }
    fn execute(&mut self, cmd: &Command) -> Result<()> {
        match cmd.name.text.as_str() {
            "log" => {
                let mut a = cmd.args();
                let w = a.word("file")?;
                let append = match a.next_keyword() {
                    Some(k) if k.text == "append" => true,
                    Some(k) => return Err(k.err("expected 'append'")),
                    None => false,
                };
                a.done()?;
                if w.text == "none" {
                    self.screen.set_log(None);
                    return Ok(());
                }
                if self.control.check_only {
                    return Ok(());
                }
                let f = crate::output::atomic::open_records(std::path::Path::new(&w.text), append)
                    .map_err(|e| w.err(format!("cannot open log file '{}': {e}", w.text)))?;
                self.screen.set_log(Some(f));
                Ok(())
            }
            "echo" => {
                let mut a = cmd.args();
                let w = a.choice("style", &["none", "screen", "log", "both"])?;
                a.done()?;
                set_echo(self, &w.text)
            }
            _ => crate::commands::execute(self, cmd),
        }
    }
    fn variables(&self) -> &Variables {
        &self.vars
    }
    fn variables_mut(&mut self) -> &mut Variables {
        &mut self.vars
    }
    fn context(&self) -> Box<dyn ExprContext + '_> {
        Box::new(self.view())
    }
    fn print(&mut self, text: &str, screen: bool) {
        if screen {
            self.screen.to_screen(text);
        }
        self.screen.to_log(text);
    }
    fn echo(&mut self, line: &str) {
        if self.echo.0 {
            self.screen.to_screen(line);
        }
        if self.echo.1 {
            self.screen.to_log(line);
        }
    }
}
