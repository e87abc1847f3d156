//! Errors that point at the user's input: `FILE:LINE:COL: error: ...` with the line and a caret.

use std::fmt;
use std::sync::Arc;

/// Where a word came from: the file, the 1-based line and column, its length, and the line text.
#[derive(Clone, Debug, PartialEq)]
pub struct Span {
    pub file: Arc<str>,
    pub line: usize,
    pub col: usize,
    pub len: usize,
    pub text: Arc<str>,
}

impl Span {
    /// A span for text that has no source line (command-line variables, generated commands).
    pub fn synthetic(what: &str) -> Span {
        Span {
            file: Arc::from(what),
            line: 0,
            col: 0,
            len: 0,
            text: Arc::from(""),
        }
    }
}

#[derive(Clone, Debug)]
pub struct Error {
    pub msg: String,
    pub span: Option<Span>,
}

pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    pub fn new(msg: impl Into<String>) -> Error {
        Error {
            msg: msg.into(),
            span: None,
        }
    }
    pub fn at(span: &Span, msg: impl Into<String>) -> Error {
        Error {
            msg: msg.into(),
            span: Some(span.clone()),
        }
    }
    /// Attach a span if the error has none yet (the innermost location wins).
    pub fn or_at(mut self, span: &Span) -> Error {
        if self.span.is_none() {
            self.span = Some(span.clone());
        }
        self
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.span {
            Some(s) if s.line > 0 => {
                writeln!(f, "{}:{}:{}: error: {}", s.file, s.line, s.col, self.msg)?;
                let num = s.line.to_string();
                writeln!(f, " {num} | {}", s.text)?;
                let pad = " ".repeat(num.len());
                let col = s.col.max(1) - 1;
                // Keep the caret under the right character when the line holds tabs.
                let lead: String = s
                    .text
                    .chars()
                    .take(col)
                    .map(|c| if c == '\t' { '\t' } else { ' ' })
                    .collect();
                write!(f, " {pad} | {lead}{}", "^".repeat(s.len.max(1)))
            }
            Some(s) => write!(f, "{}: error: {}", s.file, self.msg),
            None => write!(f, "error: {}", self.msg),
        }
    }
}

impl std::error::Error for Error {}

impl From<std::io::Error> for Error {
    fn from(e: std::io::Error) -> Error {
        Error::new(e.to_string())
    }
}

/// `bail!(span, "fmt", args)` returns an error at a span.
#[macro_export]
macro_rules! bail {
    ($span:expr, $($arg:tt)*) => {
        return Err($crate::error::Error::at($span, format!($($arg)*)))
    };
}
