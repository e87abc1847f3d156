//! Where messages go: the screen (stdout, or a file, or nowhere) and the log file, like LAMMPS's
//! `-screen` and `-log`; plus a progress bar with an ETA when the screen is a terminal.
//! The bar is indicatif's: a screen line written while it shows goes through its `suspend`, which
//! clears the bar, writes the line and redraws it, so thermo lines never come out glued to it.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::fs::File;
use std::io::{IsTerminal, Write};
use std::sync::Mutex;
use std::time::Instant;

pub struct Screen {
    screen: Mutex<Option<Box<dyn Write + Send>>>,
    log: Mutex<Option<File>>,
    terminal: bool,
    /// The progress bar of the run in progress, while it is drawn.
    bar: Mutex<Option<ProgressBar>>,
}

impl Screen {
    pub fn new(screen: Option<Box<dyn Write + Send>>, terminal: bool) -> Screen {
        Screen {
            screen: Mutex::new(screen),
            log: Mutex::new(None),
            terminal,
            bar: Mutex::new(None),
        }
    }
    pub fn stdout() -> Screen {
        let t = std::io::stdout().is_terminal();
        Screen::new(Some(Box::new(std::io::stdout())), t)
    }
    pub fn set_log(&self, file: Option<File>) {
        *self.log.lock().unwrap() = file;
    }
    /// A line to the screen and the log.
    pub fn line(&self, text: &str) {
        self.to_screen(text);
        self.to_log(text);
    }
    pub fn to_screen(&self, text: &str) {
        let write = || {
            if let Some(s) = self.screen.lock().unwrap().as_mut() {
                let _ = writeln!(s, "{text}");
                let _ = s.flush();
            }
        };
        let bar = self.bar.lock().unwrap().clone();
        match bar {
            Some(b) => b.suspend(write),
            None => write(),
        }
    }
    /// One line to the log with one write (crate::output::atomic): a killed run leaves whole lines.
    pub fn to_log(&self, text: &str) {
        if let Some(l) = self.log.lock().unwrap().as_mut() {
            let mut line = String::with_capacity(text.len() + 1);
            line.push_str(text);
            line.push('\n');
            let _ = crate::output::atomic::append_record(l, line.as_bytes());
        }
    }
    pub fn flush(&self) {
        if let Some(l) = self.log.lock().unwrap().as_mut() {
            let _ = l.flush();
        }
    }
    pub fn is_terminal(&self) -> bool {
        self.terminal
    }
}

/// A one-line progress bar on stderr, shown only when both the screen and stderr are a terminal,
/// and only once a run has lasted 250 ms (short runs draw nothing).
pub struct Progress {
    total: u64,
    done: u64,
    start: Instant,
    active: bool,
    bar: Option<ProgressBar>,
}

impl Progress {
    pub fn new(screen: &Screen, total: i64) -> Progress {
        Progress {
            total: total.max(0) as u64,
            done: 0,
            start: Instant::now(),
            active: screen.is_terminal() && std::io::stderr().is_terminal() && total > 0,
            bar: None,
        }
    }
    pub fn tick(&mut self, screen: &Screen) {
        self.done += 1;
        if let Some(b) = &self.bar {
            b.set_position(self.done);
        } else if self.active && self.start.elapsed().as_millis() >= 250 {
            let b = ProgressBar::with_draw_target(Some(self.total), ProgressDrawTarget::stderr());
            b.set_style(
                ProgressStyle::with_template(
                    "[{bar:30}] {percent:>3}% step {pos}/{len} ETA {eta_precise}",
                )
                .expect("a valid template")
                .progress_chars("#> "),
            );
            b.set_position(self.done);
            *screen.bar.lock().unwrap() = Some(b.clone());
            self.bar = Some(b);
        }
    }
    pub fn finish(&mut self, screen: &Screen) {
        if let Some(b) = self.bar.take() {
            *screen.bar.lock().unwrap() = None;
            b.finish_and_clear();
        }
    }
}

pub fn hms(secs: f64) -> String {
    let s = secs.max(0.0).round() as u64;
    format!("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
}
