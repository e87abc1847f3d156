//! From input text to commands, by the LAMMPS parsing rules (manual page "Commands_parse").
//!
//! Stages, each usable alone (a `-check` mode can stop after any of them):
//! 1. [`Source::logical_line`]: physical lines joined by a trailing `&` (the `&` and line
//!    break removed) or by an open `"""` (line breaks kept);
//! 2. [`strip_comment`]: from the first `#` outside quotes onward;
//! 3. [`substitute`]: `$x`, `${name}`, `$(expr)`, `$(expr:%fmt)` outside quotes; substituted
//!    text is not scanned again;
//! 4. [`split_words`]: whitespace-separated words, `'...'`, `"..."`, `"""..."""` group words
//!    and lose their quotes; a closing quote must be followed by white space.
//!
//! Every character carries its origin, so a [`Word`]'s span points at the user's text; the
//! characters of a substituted value all point at the `$...` that produced them.

use std::sync::Arc;

use super::words::{Command, Word};
use crate::error::{Error, Result, Span};

/// Where one character of a logical line came from.
#[derive(Clone, Debug)]
struct Origin {
    line: usize,
    col: usize,
    len: usize,
    text: Arc<str>,
}

/// One command's worth of text with per-character origins.
#[derive(Clone, Debug)]
pub struct Logical {
    file: Arc<str>,
    chars: Vec<(char, Origin)>,
}

impl Logical {
    /// The text as a string.
    pub fn text(&self) -> String {
        self.chars.iter().map(|c| c.0).collect()
    }

    pub fn is_blank(&self) -> bool {
        self.chars.iter().all(|c| c.0.is_whitespace())
    }

    /// Text not read from a file (a command-line `-var`, an `if` body without a known span).
    pub fn synthetic(file: &str, text: &str) -> Logical {
        Logical::embedded(text, &Span::synthetic(file))
    }

    /// Text that sits inside `at` (e.g. the quoted command list of an `if`): characters map
    /// one-to-one onto the source when they can, else they all point at `at`.
    pub fn embedded(text: &str, at: &Span) -> Logical {
        let n = text.chars().count();
        let skip = match at.len.checked_sub(n) {
            Some(0) => Some(0),
            Some(2) => Some(1),
            Some(6) => Some(3),
            _ => None,
        }
        .filter(|_| !text.contains('\n') && at.line > 0);
        let chars = text
            .chars()
            .enumerate()
            .map(|(i, c)| {
                let (col, len) = match skip {
                    Some(s) => (at.col + s + i, 1),
                    None => (at.col, at.len),
                };
                (
                    c,
                    Origin {
                        line: at.line,
                        col,
                        len,
                        text: at.text.clone(),
                    },
                )
            })
            .collect();
        Logical {
            file: at.file.clone(),
            chars,
        }
    }

    fn span(&self, a: usize, b: usize) -> Span {
        let Some((_, first)) = self.chars.get(a) else {
            return self.end_span();
        };
        let last = &self.chars[b.max(a + 1) - 1].1;
        let len = if last.line == first.line && last.col >= first.col {
            last.col + last.len - first.col
        } else {
            first
                .text
                .chars()
                .count()
                .saturating_sub(first.col - 1)
                .max(1)
        };
        Span {
            file: self.file.clone(),
            line: first.line,
            col: first.col,
            len,
            text: first.text.clone(),
        }
    }

    fn end_span(&self) -> Span {
        match self.chars.last() {
            Some((_, o)) => Span {
                file: self.file.clone(),
                line: o.line,
                col: o.col + o.len,
                len: 1,
                text: o.text.clone(),
            },
            None => Span::synthetic(&self.file),
        }
    }
}

/// A file (or string) split into physical lines; a cursor for `jump` to move.
#[derive(Debug)]
pub struct Source {
    pub file: Arc<str>,
    lines: Vec<Arc<str>>,
    /// Index of the next physical line to read.
    pub pos: usize,
}

impl Source {
    pub fn new(file: &str, text: &str) -> Source {
        Source {
            file: Arc::from(file),
            lines: text.lines().map(Arc::from).collect(),
            pos: 0,
        }
    }

    pub fn rewind(&mut self) {
        self.pos = 0;
    }

    /// The next command's text (stage 1), or None at the end of the input.
    pub fn logical_line(&mut self) -> Option<Result<Logical>> {
        if self.pos >= self.lines.len() {
            return None;
        }
        let mut out = Logical {
            file: self.file.clone(),
            chars: Vec::new(),
        };
        let start = self.pos;
        let mut triples = 0usize;
        loop {
            let Some(text) = self.lines.get(self.pos).cloned() else {
                if triples % 2 == 1 {
                    let s = out.span(0, 1);
                    return Some(Err(Error::at(
                        &s,
                        format!("unterminated triple quote (opened on line {})", start + 1),
                    )));
                }
                break;
            };
            let line_no = self.pos + 1;
            self.pos += 1;
            let chars: Vec<char> = text.chars().collect();
            triples += count_triples(&chars);
            let last = chars.iter().rposition(|c| !c.is_whitespace());
            let cont = last.filter(|&k| chars[k] == '&');
            let keep = cont.unwrap_or(chars.len());
            for (i, &c) in chars[..keep].iter().enumerate() {
                out.chars.push((
                    c,
                    Origin {
                        line: line_no,
                        col: i + 1,
                        len: 1,
                        text: text.clone(),
                    },
                ));
            }
            if cont.is_some() {
                continue;
            }
            if triples % 2 == 1 {
                out.chars.push((
                    '\n',
                    Origin {
                        line: line_no,
                        col: chars.len() + 1,
                        len: 1,
                        text: text.clone(),
                    },
                ));
                continue;
            }
            break;
        }
        Some(Ok(out))
    }

    /// Number of physical lines.
    pub fn line_count(&self) -> usize {
        self.lines.len()
    }
}

fn count_triples(c: &[char]) -> usize {
    let mut n = 0;
    let mut i = 0;
    while i + 3 <= c.len() {
        if c[i] == '"' && c[i + 1] == '"' && c[i + 2] == '"' {
            n += 1;
            i += 3;
        } else {
            i += 1;
        }
    }
    n
}

/// Quote state while scanning: none, single, double, triple (LAMMPS quoteflag).
#[derive(Clone, Copy, PartialEq, Debug)]
enum Quote {
    None,
    Single,
    Double,
    Triple,
}

/// Advance the quote state at position `i`; returns how many chars the quote token spans.
fn quote_step(c: &[(char, Origin)], i: usize, q: &mut Quote) -> usize {
    let triple = i + 2 < c.len() && c[i].0 == '"' && c[i + 1].0 == '"' && c[i + 2].0 == '"';
    match *q {
        Quote::None if triple => {
            *q = Quote::Triple;
            3
        }
        Quote::None if c[i].0 == '"' => {
            *q = Quote::Double;
            1
        }
        Quote::None if c[i].0 == '\'' => {
            *q = Quote::Single;
            1
        }
        Quote::Triple if triple => {
            *q = Quote::None;
            3
        }
        Quote::Double if c[i].0 == '"' => {
            *q = Quote::None;
            1
        }
        Quote::Single if c[i].0 == '\'' => {
            *q = Quote::None;
            1
        }
        _ => 1,
    }
}

/// Stage 2: drop everything from the first `#` outside quotes.
pub fn strip_comment(l: &mut Logical) {
    let mut q = Quote::None;
    let mut i = 0;
    while i < l.chars.len() {
        if l.chars[i].0 == '#' && q == Quote::None {
            l.chars.truncate(i);
            return;
        }
        i += quote_step(&l.chars, i, &mut q);
    }
}

/// What substitution needs from the interpreter.
pub trait Substituter {
    /// Text of variable `name`; None if there is no such variable.
    fn variable_text(&self, name: &str) -> Option<Result<String>>;
    /// Value of an immediate `$(expr)`; `span` locates the formula text in the source.
    fn immediate(&self, expr: &str, span: &Span) -> Result<f64>;
}

/// Stage 3: replace `$` references outside quotes. Returns the new text and whether anything
/// was replaced (LAMMPS echoes the substituted line when it changed).
pub fn substitute(l: &Logical, sub: &dyn Substituter) -> Result<(Logical, bool)> {
    let c = &l.chars;
    let mut out = Logical {
        file: l.file.clone(),
        chars: Vec::with_capacity(c.len()),
    };
    let mut changed = false;
    let mut q = Quote::None;
    let mut i = 0;
    while i < c.len() {
        if c[i].0 != '$' || q != Quote::None {
            let n = quote_step(c, i, &mut q);
            out.chars.extend_from_slice(&c[i..i + n]);
            i += n;
            continue;
        }
        let start = i;
        let (value, end) = match c.get(i + 1).map(|x| x.0) {
            Some('{') => {
                let close = (i + 2..c.len()).find(|&k| c[k].0 == '}').ok_or_else(|| {
                    Error::at(
                        &l.span(i, c.len()),
                        "invalid variable name: '${' without '}'",
                    )
                })?;
                let name: String = c[i + 2..close].iter().map(|x| x.0).collect();
                (lookup(sub, &name, &l.span(start, close + 1))?, close + 1)
            }
            Some('(') => {
                let mut depth = 0;
                let mut close = None;
                for (k, item) in c.iter().enumerate().skip(i + 1) {
                    match item.0 {
                        '(' => depth += 1,
                        ')' => {
                            depth -= 1;
                            if depth == 0 {
                                close = Some(k);
                                break;
                            }
                        }
                        _ => {}
                    }
                }
                let close = close.ok_or_else(|| {
                    Error::at(
                        &l.span(i, c.len()),
                        "invalid immediate variable: '$(' without matching ')'",
                    )
                })?;
                let inner = &c[i + 2..close];
                // LAMMPS: the last ':' followed by '%' starts a format.
                let colon = inner
                    .iter()
                    .enumerate()
                    .rev()
                    .find(|(k, x)| x.0 == ':' && inner.get(k + 1).map(|y| y.0) == Some('%'))
                    .map(|(k, _)| k);
                let (expr_end, fmt) = match colon {
                    Some(k) => (k, inner[k + 1..].iter().map(|x| x.0).collect::<String>()),
                    None => (inner.len(), "%.20g".to_string()),
                };
                let expr: String = inner[..expr_end].iter().map(|x| x.0).collect();
                let espan = if expr_end > 0 {
                    l.span(i + 2, i + 2 + expr_end)
                } else {
                    l.span(start, close + 1)
                };
                let v = sub.immediate(&expr, &espan)?;
                let text = crate::printf::format_number(&fmt, v)
                    .map_err(|m| Error::at(&l.span(start, close + 1), m))?;
                (text, close + 1)
            }
            Some(ch) if !ch.is_whitespace() => {
                let name = ch.to_string();
                (lookup(sub, &name, &l.span(start, i + 2))?, i + 2)
            }
            _ => {
                return Err(Error::at(
                    &l.span(i, i + 1),
                    "'$' must be followed by a variable name, {name} or (expression)",
                ))
            }
        };
        let span = l.span(start, end);
        let o = Origin {
            line: span.line,
            col: span.col,
            len: span.len,
            text: span.text.clone(),
        };
        out.chars.extend(value.chars().map(|ch| (ch, o.clone())));
        changed = true;
        i = end;
    }
    Ok((out, changed))
}

fn lookup(sub: &dyn Substituter, name: &str, span: &Span) -> Result<String> {
    match sub.variable_text(name) {
        Some(r) => r.map_err(|e| e.or_at(span)),
        None => Err(Error::at(
            span,
            format!("substitution for illegal variable '{name}'"),
        )),
    }
}

/// Stage 4: words, quotes removed. Each word's span covers its quotes.
pub fn split_words(l: &Logical) -> Result<Vec<Word>> {
    let c = &l.chars;
    let mut words = Vec::new();
    let mut i = 0;
    while i < c.len() {
        if c[i].0.is_whitespace() {
            i += 1;
            continue;
        }
        let start = i;
        let triple = i + 2 < c.len() && c[i].0 == '"' && c[i + 1].0 == '"' && c[i + 2].0 == '"';
        let (text, end) = if triple {
            let close = (i + 3..c.len().saturating_sub(2))
                .find(|&k| c[k].0 == '"' && c[k + 1].0 == '"' && c[k + 2].0 == '"')
                .ok_or_else(|| {
                    Error::at(&l.span(i, i + 3), "unbalanced triple quotes in input line")
                })?;
            (collect(&c[i + 3..close]), close + 3)
        } else if c[i].0 == '"' || c[i].0 == '\'' {
            let qc = c[i].0;
            let close = (i + 1..c.len())
                .find(|&k| c[k].0 == qc)
                .ok_or_else(|| Error::at(&l.span(i, i + 1), "unbalanced quotes in input line"))?;
            (collect(&c[i + 1..close]), close + 1)
        } else {
            let mut k = i;
            while k < c.len() && !c[k].0.is_whitespace() {
                k += 1;
            }
            (collect(&c[i..k]), k)
        };
        if end < c.len() && !c[end].0.is_whitespace() {
            return Err(Error::at(
                &l.span(end - 1, end + 1),
                "input line quote not followed by white space",
            ));
        }
        words.push(Word::new(text, l.span(start, end)));
        i = end;
    }
    Ok(words)
}

fn collect(c: &[(char, Origin)]) -> String {
    c.iter().map(|x| x.0).collect()
}

/// Words to a command (None for a blank line).
pub fn to_command(mut words: Vec<Word>) -> Option<Command> {
    if words.is_empty() {
        return None;
    }
    let name = words.remove(0);
    Some(Command { name, args: words })
}

/// Stages 2-4 on one logical line: the command (None if blank) and the substituted text
/// when substitution changed it.
pub fn parse_logical(
    mut l: Logical,
    sub: Option<&dyn Substituter>,
) -> Result<(Option<Command>, Option<String>)> {
    strip_comment(&mut l);
    let (l, changed) = match sub {
        Some(s) => substitute(&l, s)?,
        None => (l, false),
    };
    let shown = changed.then(|| l.text());
    Ok((to_command(split_words(&l)?), shown))
}

/// Lex a whole text without substitution: every command, for `-check` style validation.
pub fn lex_all(file: &str, text: &str) -> Result<Vec<Command>> {
    let mut src = Source::new(file, text);
    let mut out = Vec::new();
    while let Some(l) = src.logical_line() {
        if let (Some(cmd), _) = parse_logical(l?, None)? {
            out.push(cmd);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Sub;
    impl Substituter for Sub {
        fn variable_text(&self, name: &str) -> Option<Result<String>> {
            match name {
                "a" => Some(Ok("2.5".into())),
                "long" => Some(Ok("one two".into())),
                "q" => Some(Ok("'x y'".into())),
                "bad" => Some(Err(Error::new("cannot evaluate"))),
                _ => None,
            }
        }
        fn immediate(&self, expr: &str, span: &Span) -> Result<f64> {
            match expr.trim() {
                "1/3" => Ok(1.0 / 3.0),
                "2^0.5" => Ok(2f64.sqrt()),
                "(1+1)" => Ok(2.0),
                _ => Err(Error::at(span, format!("bad formula '{expr}'"))),
            }
        }
    }

    fn lines(text: &str) -> Vec<(Command, Option<String>)> {
        let mut src = Source::new("in.t", text);
        let mut out = Vec::new();
        while let Some(l) = src.logical_line() {
            if let (Some(c), shown) = parse_logical(l.unwrap(), Some(&Sub)).unwrap() {
                out.push((c, shown));
            }
        }
        out
    }

    fn texts(c: &Command) -> Vec<String> {
        std::iter::once(&c.name)
            .chain(&c.args)
            .map(|w| w.text.clone())
            .collect()
    }

    fn err(text: &str) -> Error {
        let mut src = Source::new("in.t", text);
        let l = src.logical_line().unwrap();
        match l.and_then(|l| parse_logical(l, Some(&Sub))) {
            Ok(r) => panic!("{text}: expected an error, got {:?}", r.0),
            Err(e) => e,
        }
    }

    #[test]
    fn words_comments_and_continuations() {
        let c = lines(
            "fix 1 all   nve # comment\n\n  # only comment\nregion r block &\n  0 1 &\n 0 1\n",
        );
        assert_eq!(c.len(), 2);
        assert_eq!(texts(&c[0].0), ["fix", "1", "all", "nve"]);
        assert_eq!(texts(&c[1].0), ["region", "r", "block", "0", "1", "0", "1"]);
        let w = &c[1].0.args[2];
        assert_eq!((w.span.line, w.span.col), (5, 3));
        assert_eq!(c[0].0.args[2].span.col, 13);
        // `&` glues directly: no space is inserted.
        assert_eq!(texts(&lines("print ab&\ncd")[0].0), ["print", "abcd"]);
    }

    #[test]
    fn quotes_group_words_and_protect_hash_and_dollar() {
        let c = lines("print '$a # not a comment' \"x  y\" 'it\"s'\n");
        assert_eq!(
            texts(&c[0].0),
            ["print", "$a # not a comment", "x  y", "it\"s"]
        );
        assert!(c[0].1.is_none());
        let s = &c[0].0.args[0].span;
        assert_eq!((s.col, s.len), (7, 20));
        let c = lines("print \"\"\"\nx $a\ny\"\"\" screen no\nnext");
        assert_eq!(texts(&c[0].0), ["print", "\nx $a\ny", "screen", "no"]);
        assert_eq!(texts(&c[1].0), ["next"]);
        let c = lines("if \"1 > 0\" then 'print \"yes # ok\"'");
        assert_eq!(
            texts(&c[0].0),
            ["if", "1 > 0", "then", "print \"yes # ok\""]
        );
    }

    #[test]
    fn substitution_of_all_three_forms() {
        let c = lines("print $a ${long} $(1/3) $(2^0.5:%10.4f)x $((1+1))\n");
        assert_eq!(
            texts(&c[0].0),
            [
                "print",
                "2.5",
                "one",
                "two",
                "0.33333333333333331483",
                "1.4142x",
                "2"
            ]
        );
        assert_eq!(
            c[0].1.as_deref(),
            Some("print 2.5 one two 0.33333333333333331483     1.4142x 2")
        );
        // Substituted words point at the `$...` that made them.
        let two = &c[0].0.args[2].span;
        assert_eq!((two.col, two.len), (10, 7));
        // `$aa` is variable a followed by "a"; substituted quotes group words.
        assert_eq!(texts(&lines("print $aa")[0].0), ["print", "2.5a"]);
        assert_eq!(texts(&lines("print $q")[0].0), ["print", "x y"]);
    }

    #[test]
    fn errors_point_at_the_problem() {
        let e = err("print ${nope} x");
        assert!(e.msg.contains("illegal variable 'nope'"), "{}", e.msg);
        let s = e.span.clone().unwrap();
        assert_eq!((s.line, s.col, s.len), (1, 7, 7));
        assert!(e
            .to_string()
            .starts_with("in.t:1:7: error: substitution for illegal variable"));
        assert!(err("print $z").msg.contains("'z'"));
        assert!(err("print ${bad}").msg.contains("cannot evaluate"));
        assert_eq!(err("print ${bad}").span.unwrap().col, 7);
        let e = err("print $(1+");
        assert!(e.msg.contains("without matching ')'"));
        let e = err("print $(foo)");
        assert_eq!(e.span.unwrap().col, 9);
        assert!(err("print ${abc").msg.contains("without '}'"));
        assert!(err("print $").msg.contains("must be followed"));
        assert!(err("print 'abc").msg.contains("unbalanced quotes"));
        assert!(err("print 'abc'x")
            .msg
            .contains("not followed by white space"));
        assert!(err("print $(1/3:%s)")
            .msg
            .contains("unsupported conversion"));
        let mut src = Source::new("in.t", "print \"\"\"abc\nmore\n");
        assert!(src
            .logical_line()
            .unwrap()
            .unwrap_err()
            .msg
            .contains("unterminated triple"));
    }

    #[test]
    fn embedded_text_maps_back_into_the_source() {
        let c = lines("if \"1 > 0\" then 'print $zz'");
        let body = &c[0].0.args[2];
        let l = Logical::embedded(&body.text, &body.span);
        let e = parse_logical(l, Some(&Sub)).unwrap_err();
        assert_eq!(e.span.unwrap().col, 24);
        let cmds = lex_all("x", "a 1\nb 2 # c\n\n").unwrap();
        assert_eq!(cmds.len(), 2);
    }
}
