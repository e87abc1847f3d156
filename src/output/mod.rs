//! Output to files: `dump custom` text frames, VTK PolyData frames, and LAMMPS data files.
//!
//! - [`dump`]: `dump ID group custom N file cols...`, `dump_modify`, `write_dump`.
//! - [`local`]: `dump ID group local N file index c_ID[N] ...`, per-pair rows.
//! - [`vtk`]: `dump ID group vtk N file.vtp [cols...]` (or LIGGGHTS's `custom/vtk`), one .vtp
//!   per frame plus a .pvd index.
//! - [`data`]: `read_data` / `write_data` for atom_style sphere.
//! - [`columns`]: the per-atom quantities both dump styles can write, by their LAMMPS names.
//!
//! [`Dump`] is what the simulation keeps per `dump` command: it dispatches on the style word.
//! To add a dump style, write a module with `parse`/`modify`/`write`, add a variant to [`Dump`]
//! and its name to [`DUMP_STYLES`].
//!
//! Every writer formats a whole frame into memory and writes it through [`atomic`]: one
//! `write_all` on an unbuffered file for a frame appended to a growing file, a temporary file
//! and a rename for a file written whole (one file per frame, write_data), so a run killed
//! mid-way never leaves half a frame behind.

pub mod atomic;
pub mod columns;
pub mod data;
pub mod dump;
pub mod local;
pub mod vtk;

use crate::atoms::Atoms;
use crate::domain::Domain;
use crate::error::Result;
use crate::input::words::{unknown, Args, Command, Word};
pub use columns::ColumnRef;

/// What a writer needs to know about the current state.
pub struct Frame<'a> {
    pub step: i64,
    /// Simulated time (step times dt, summed over runs), for `dump_modify time yes` and VTK.
    pub time: f64,
    /// The `units` style name, for `dump_modify units yes`.
    pub units: &'a str,
    pub domain: &'a Domain,
    pub atoms: &'a Atoms,
    /// Per-atom values of `c_ID`, `c_ID[i]`, `f_ID`, `f_ID[i]`, `v_name` columns, one value per
    /// local atom index (length `atoms.len()`), provided by the simulation.
    pub extra: &'a dyn Fn(&ColumnRef) -> Result<Vec<f64>>,
}

/// A source for frames without compute/fix/variable columns (tests, tools).
pub fn no_extra(c: &ColumnRef) -> Result<Vec<f64>> {
    Err(c
        .word
        .err(format!("no per-atom source for '{}'", c.word.text)))
}

/// The group lookup a dump parser needs: group name -> mask bit(s).
pub type GroupLookup<'a> = &'a dyn Fn(&Word) -> Result<u32>;

pub const DUMP_STYLES: &[&str] = &["custom", "local", "vtk", "custom/vtk"];

/// One `dump` command's writer.
pub enum Dump {
    Custom(dump::DumpCustom),
    Local(local::DumpLocal),
    Vtk(vtk::DumpVtk),
}

impl Dump {
    /// Parse `dump ID group style N file args...`.
    pub fn parse(cmd: &Command, group: GroupLookup) -> Result<Dump> {
        let mut a = cmd.args();
        a.word("dump ID")?;
        a.word("group-ID")?;
        let style = a.word("dump style")?;
        match style.text.as_str() {
            "custom" => Ok(Dump::Custom(dump::DumpCustom::parse(cmd, group)?)),
            "local" => Ok(Dump::Local(local::DumpLocal::parse(cmd, group)?)),
            // custom/vtk: LIGGGHTS's name for it
            "vtk" | "custom/vtk" => Ok(Dump::Vtk(vtk::DumpVtk::parse(cmd, group)?)),
            _ => Err(unknown(style, "dump style", DUMP_STYLES)),
        }
    }
    pub fn id(&self) -> &str {
        match self {
            Dump::Custom(d) => &d.id,
            Dump::Local(d) => &d.id,
            Dump::Vtk(d) => &d.id,
        }
    }
    /// Apply `dump_modify ID keyword value ...`: `a` is positioned after the ID.
    pub fn modify(&mut self, a: &mut Args) -> Result<()> {
        match self {
            Dump::Custom(d) => d.modify(a),
            Dump::Local(d) => d.modify(a),
            Dump::Vtk(d) => d.modify(a),
        }
    }
    /// Should a frame be written on this step? (every N, `first yes`, never twice per step.)
    pub fn wants(&self, step: i64) -> bool {
        match self {
            Dump::Custom(d) => d.sched.wants(step),
            Dump::Local(d) => d.sched.wants(step),
            Dump::Vtk(d) => d.sched.wants(step),
        }
    }
    pub fn every(&self) -> i64 {
        match self {
            Dump::Custom(d) => d.sched.every,
            Dump::Local(d) => d.sched.every,
            Dump::Vtk(d) => d.sched.every,
        }
    }
    pub fn write(&mut self, frame: &Frame) -> Result<()> {
        match self {
            Dump::Custom(d) => d.write(frame),
            Dump::Local(d) => d.write(frame),
            Dump::Vtk(d) => d.write(frame),
        }
    }
}

/// When a dump writes: every N steps, optionally on the first step it sees, once per step.
#[derive(Clone, Debug)]
pub struct Schedule {
    pub every: i64,
    pub first: bool,
    /// `delay Dstep`: nothing before this step.
    pub delay: i64,
    last: Option<i64>,
}

impl Schedule {
    pub fn new(every: i64) -> Schedule {
        Schedule {
            every,
            first: false,
            delay: i64::MIN,
            last: None,
        }
    }
    pub fn wants(&self, step: i64) -> bool {
        if self.last == Some(step) || step < self.delay {
            return false;
        }
        step % self.every == 0 || (self.first && self.last.is_none())
    }
    pub fn written(&mut self, step: i64) {
        self.last = Some(step);
    }
}

/// The file name of a frame: `*` becomes the step, zero-padded to `pad` digits (`dump_modify pad`).
pub fn frame_name(file: &str, step: i64, pad: usize) -> String {
    file.replacen('*', &format!("{step:0pad$}"), 1)
}

/// Write one dump frame's text: to `pattern` with `*` replaced by the step (a file per frame,
/// written whole through a temporary file), or appended with one write to the file kept open
/// in `out` (opened on first use, truncated unless `append`). A name ending in `.gz` gets the
/// text gzip-compressed, as lmp's gzip pipe: a file per frame is one gzip file; a growing file
/// is one gzip stream (OVITO reads only a file's first gzip member), see [`Records`].
pub fn emit_frame(
    out: &mut Option<Records>,
    id: &str,
    pattern: &str,
    pad: usize,
    append: bool,
    step: i64,
    text: &str,
) -> crate::error::Result<()> {
    let name = frame_name(pattern, step, pad);
    let io = |e: std::io::Error| {
        crate::error::Error::new(format!("dump {id}: cannot write '{name}': {e}"))
    };
    let gz = pattern.ends_with(".gz");
    if pattern.contains('*') {
        let bytes = if gz {
            let mut z = gzip_stream();
            z.write_all(text.as_bytes()).map_err(io)?;
            z.finish().map_err(io)?
        } else {
            text.as_bytes().to_vec()
        };
        return atomic::write_file(std::path::Path::new(&name), &bytes).map_err(io);
    }
    if out.is_none() {
        let file = atomic::open_records(std::path::Path::new(&name), append).map_err(io)?;
        *out = Some(Records {
            file,
            gz: gz.then(gzip_stream),
        });
    }
    out.as_mut().expect("opened above").append(text).map_err(io)
}

use std::io::Write as _;

/// gzip's default level 6, as lmp's `gzip -6` pipe.
fn gzip_stream() -> flate2::write::GzEncoder<Vec<u8>> {
    flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::new(6))
}

/// A growing dump file, plain or one gzip stream. Each frame is compressed and sync-flushed to a
/// byte boundary, and its bytes go out in one write, so a killed run leaves every frame written
/// decodable (only the gzip trailer is missing); the trailer is written when the dump closes
/// (undump, end of the deck).
pub struct Records {
    file: std::fs::File,
    gz: Option<flate2::write::GzEncoder<Vec<u8>>>,
}

impl Records {
    fn append(&mut self, text: &str) -> std::io::Result<()> {
        let Some(z) = &mut self.gz else {
            return atomic::append_record(&mut self.file, text.as_bytes());
        };
        z.write_all(text.as_bytes())?;
        z.flush()?;
        let bytes = std::mem::take(z.get_mut());
        atomic::append_record(&mut self.file, &bytes)
    }
}

impl Drop for Records {
    fn drop(&mut self) {
        if let Some(tail) = self.gz.take().and_then(|z| z.finish().ok()) {
            let _ = atomic::append_record(&mut self.file, &tail);
        }
    }
}

/// Refuse file names we cannot honour, at the file word; `gzip`: the style writes `.gz`.
pub fn check_file_name(w: &Word, gzip: bool) -> Result<()> {
    let f = &w.text;
    if (f.ends_with(".gz") && !gzip) || f.ends_with(".zst") || f.ends_with(".bin") {
        return Err(w.err(format!(
            "compressed/binary dump files are not supported here ('{f}'): dump custom and dump \
             local write .gz; dump vtk compresses inside the file (dump_modify binary yes)"
        )));
    }
    if f.contains('%') {
        return Err(w.err("'%' (one file per processor) is not supported: csh-dem writes one file"));
    }
    Ok(())
}

/// A double the way LAMMPS's fmt `{}` writes it (write_data, ...): the shortest digits that
/// read back to the same value, in fixed notation when the decimal exponent is in [-4, 16),
/// otherwise as `d.ddde+XX` with at least two exponent digits.
pub fn shortest(v: f64) -> String {
    let mut s = String::new();
    push_shortest(&mut s, v);
    s
}

/// [`shortest`], appended to a buffer.
pub fn push_shortest(out: &mut String, v: f64) {
    use std::fmt::Write;
    if !v.is_finite() {
        out.push_str(if v.is_nan() {
            "nan"
        } else if v > 0.0 {
            "inf"
        } else {
            "-inf"
        });
        return;
    }
    if v == 0.0 {
        out.push_str(if v.is_sign_negative() { "-0" } else { "0" });
        return;
    }
    // Rust's `{:e}` gives the shortest round-trip digits: "-d.ddde-X".
    let sci = format!("{v:e}");
    let (mant, exp) = sci.split_once('e').unwrap();
    let exp: i32 = exp.parse().unwrap();
    let neg = mant.starts_with('-');
    let digits: String = mant.chars().filter(|c| c.is_ascii_digit()).collect();
    if neg {
        out.push('-');
    }
    let n = digits.len() as i32;
    if (-4..16).contains(&exp) {
        if exp < 0 {
            out.push_str("0.");
            for _ in 0..(-exp - 1) {
                out.push('0');
            }
            out.push_str(&digits);
        } else if exp + 1 >= n {
            out.push_str(&digits);
            for _ in 0..(exp + 1 - n) {
                out.push('0');
            }
        } else {
            let (a, b) = digits.split_at((exp + 1) as usize);
            out.push_str(a);
            out.push('.');
            out.push_str(b);
        }
    } else {
        out.push_str(&digits[..1]);
        if n > 1 {
            out.push('.');
            out.push_str(&digits[1..]);
        }
        let _ = write!(out, "e{}{:02}", if exp < 0 { '-' } else { '+' }, exp.abs());
    }
}

/// Shared by the output tests: run the reference `lmp` on a deck in a directory.
#[cfg(test)]
pub(crate) mod testutil {
    use crate::error::Span;
    use crate::input::words::{Command, Word};
    use std::path::Path;
    use std::process::Command as Proc;

    /// Run `lmp -in deck -log none` in `dir`; panics (fails the test) if lmp is missing or fails.
    pub fn lmp(dir: &Path, deck: &str) {
        std::fs::write(dir.join("in.deck"), deck).unwrap();
        let out = Proc::new("lmp")
            .args(["-in", "in.deck", "-log", "none", "-screen", "none"])
            .current_dir(dir)
            .output()
            .expect("the reference binary `lmp` must be installed for this test");
        assert!(
            out.status.success(),
            "lmp failed: {}",
            String::from_utf8_lossy(&out.stdout)
        );
    }

    /// A command from a line of words (quoted strings kept whole, quotes removed).
    pub fn cmd(line: &str) -> Command {
        let mut words = Vec::new();
        let mut rest = line.trim();
        while !rest.is_empty() {
            let (w, r) = if let Some(q) = rest.strip_prefix('"') {
                let e = q.find('"').unwrap();
                (&q[..e], &q[e + 1..])
            } else {
                let e = rest.find(' ').unwrap_or(rest.len());
                (&rest[..e], &rest[e..])
            };
            words.push(Word::new(w, Span::synthetic("test")));
            rest = r.trim_start();
        }
        let name = words.remove(0);
        Command { name, args: words }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shortest_matches_lammps_fmt_output() {
        // Pairs observed in data files written by lmp 29 Sep 2021.
        let cases = [
            (0.0, "0"),
            (-0.0, "-0"),
            (10.0, "10"),
            (1e-5, "1e-05"),
            (-1.5e-6, "-1.5e-06"),
            (0.000123456789, "0.000123456789"),
            (0.002604, "0.002604"),
            (1e15, "1000000000000000"),
            (1e16, "1e+16"),
            (-1e17, "-1e+17"),
            (1e300, "1e+300"),
            (1e-300, "1e-300"),
            (123456.789, "123456.789"),
            (1234567890123456.7, "1234567890123456.8"),
            (0.30000000000000004, "0.30000000000000004"),
            (-3.0000000000000004, "-3.0000000000000004"),
            (1.2345678901234567, "1.2345678901234567"),
            (7.000000001, "7.000000001"),
        ];
        for (v, s) in cases {
            assert_eq!(shortest(v), s, "{v:e}");
        }
    }

    #[test]
    fn shortest_round_trips() {
        let mut x = 0.1234567891234f64;
        for _ in 0..2000 {
            x = (x * 7.31 + 0.37).fract() * 10f64.powi(((x * 1e6) as i32 % 40) - 20);
            let s = shortest(x);
            assert_eq!(s.parse::<f64>().unwrap(), x, "{s}");
        }
    }

    #[test]
    fn schedule_every_first_once() {
        let mut s = Schedule::new(5);
        assert!(s.wants(0) && !s.wants(3) && s.wants(10));
        s.first = true;
        assert!(s.wants(3));
        s.written(3);
        assert!(!s.wants(3) && !s.wants(4) && s.wants(5));
        s.written(5);
        assert!(!s.wants(5));
    }

    #[test]
    fn frame_names_pad_the_step() {
        assert_eq!(frame_name("d.*.txt", 120, 0), "d.120.txt");
        assert_eq!(frame_name("d.*.txt", 120, 6), "d.000120.txt");
        assert_eq!(frame_name("d.txt", 120, 6), "d.txt");
    }
}
