//! Where messages go: the screen (stdout, or a file, or nowhere) and the log file, like LAMMPS's
//! `-screen` and `-log`; plus a progress bar with an ETA when the screen is a terminal.

use std::fs::File;
use std::io::{IsTerminal, Write};
use std::sync::Mutex;
use std::time::Instant;

pub struct Screen {
    screen: Mutex<Option<Box<dyn Write + Send>>>,
    log: Mutex<Option<File>>,
    terminal: bool,
}

impl Screen {
    pub fn new(screen: Option<Box<dyn Write + Send>>, terminal: bool) -> Screen {
        Screen {
            screen: Mutex::new(screen),
            log: Mutex::new(None),
            terminal,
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
        if let Some(s) = self.screen.lock().unwrap().as_mut() {
            let _ = writeln!(s, "{text}");
            let _ = s.flush();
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

/// A one-line progress bar on stderr, shown only on a terminal and for runs long enough to need it.
pub struct Progress {
    total: i64,
    done: i64,
    start: Instant,
    last_draw: Instant,
    active: bool,
}

impl Progress {
    pub fn new(screen: &Screen, total: i64) -> Progress {
        let now = Instant::now();
        Progress {
            total,
            done: 0,
            start: now,
            last_draw: now,
            active: screen.is_terminal() && std::io::stderr().is_terminal() && total > 0,
        }
    }
    pub fn tick(&mut self, _screen: &Screen) {
        self.done += 1;
        if !self.active || self.last_draw.elapsed().as_millis() < 250 {
            return;
        }
        self.last_draw = Instant::now();
        let frac = self.done as f64 / self.total as f64;
        let el = self.start.elapsed().as_secs_f64();
        let eta = if frac > 0.0 {
            el * (1.0 - frac) / frac
        } else {
            0.0
        };
        let width = 30;
        let filled = (frac * width as f64) as usize;
        eprint!(
            "\r[{}{}] {:5.1}% step {}/{} ETA {}   ",
            "#".repeat(filled),
            " ".repeat(width - filled.min(width)),
            100.0 * frac,
            self.done,
            self.total,
            hms(eta)
        );
    }
    pub fn finish(&mut self, _screen: &Screen) {
        if self.active && self.start.elapsed().as_millis() >= 250 {
            eprint!("\r{}\r", " ".repeat(70));
        }
    }
}

pub fn hms(secs: f64) -> String {
    let s = secs.max(0.0).round() as u64;
    format!("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
}
