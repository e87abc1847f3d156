//! `dump ID group custom N file col1 col2 ...` and its own `dump_modify` keywords (format, sort,
//! time, units; the shared ones are in [`super::dump_file`]).
//!
//! Text frames exactly as LAMMPS 29 Sep 2021 writes them: optional `ITEM: UNITS` and `ITEM: TIME`,
//! then `ITEM: TIMESTEP`, `ITEM: NUMBER OF ATOMS`, `ITEM: BOX BOUNDS` with the boundary letters
//! and `%-1.16e` bounds, `ITEM: ATOMS` with the column names, one line per atom with the
//! columns joined by single spaces; integers `%d`, floats `%g` unless `dump_modify format` says
//! otherwise. To add a `dump_modify` keyword, add an arm to `DumpCustom::modify` and its name to
//! [`MODIFY_KEYWORDS`].

use super::columns::{Column, ColumnRef};
use super::frame::Frame;
use crate::error::{Error, Result};
use crate::input::words::{Args, Word};
use crate::printf::{format_number, Printf};
use std::fmt::Write as _;

/// The keywords of dump custom's own (the shared ones: [`super::dump_file::SHARED_KEYWORDS`]).
pub const MODIFY_KEYWORDS: &[&str] = &["format", "sort", "time", "units"];

/// Order of the atom lines in a frame (`dump_modify sort`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sort {
    /// Local order (LAMMPS: "indeterminate").
    Off,
    Id,
    /// By the value of the 0-based column, ascending if true.
    Column(usize, bool),
}

/// The user's `dump_modify format` settings; precedence per column: M, then int/float, then line.
/// Shared by the text dumps (custom, local).
#[derive(Default)]
pub struct Formats {
    pub line: Option<Vec<String>>,
    pub int: Option<String>,
    pub float: Option<String>,
    pub column: Vec<Option<String>>,
    /// Every column's resolved format parsed once; `None` for a plain `%d`, which the writers
    /// print directly.
    printf: Vec<Option<Printf>>,
}

impl Formats {
    /// The default formats of `ncol` columns (`is_int(c)`: column c holds integers), at the
    /// file word `at`.
    pub fn new(ncol: usize, is_int: impl Fn(usize) -> bool, at: &Word) -> Result<Formats> {
        let mut f = Formats::default();
        f.compile(ncol, is_int).map_err(|e| at.err(e))?;
        Ok(f)
    }

    /// The parsed format of column c (`None`: plain `%d`).
    pub fn get(&self, c: usize) -> Option<&Printf> {
        self.printf[c].as_ref()
    }

    /// The printf format of column c.
    pub fn resolve(&self, c: usize, is_int: bool) -> String {
        if let Some(Some(f)) = self.column.get(c) {
            return f.clone();
        }
        let kind = if is_int { &self.int } else { &self.float };
        if let Some(f) = kind {
            return f.clone();
        }
        if let Some(l) = &self.line {
            return l[c].clone();
        }
        if is_int { "%d" } else { "%g" }.to_string()
    }

    fn compile(
        &mut self,
        ncol: usize,
        is_int: impl Fn(usize) -> bool,
    ) -> std::result::Result<(), String> {
        self.printf = (0..ncol)
            .map(|c| match self.resolve(c, is_int(c)) {
                f if f == "%d" => Ok(None),
                f => Printf::parse(&f).map(Some),
            })
            .collect::<std::result::Result<_, _>>()?;
        Ok(())
    }

    /// Parse `format line "..." | int fmt | float fmt | M fmt | none` (after the keyword `kw`)
    /// for `ncol` columns.
    pub fn modify(
        &mut self,
        kw: &Word,
        a: &mut Args,
        ncol: usize,
        is_int: impl Fn(usize) -> bool,
    ) -> Result<()> {
        let what = a.word("format kind")?;
        match what.text.as_str() {
            "none" => *self = Formats::default(),
            "line" => {
                let w = a.word("format line string")?;
                let words: Vec<String> = w.text.split_whitespace().map(String::from).collect();
                if words.len() < ncol {
                    return Err(w.err(format!(
                        "format line is too short: {} fields for {ncol} columns",
                        words.len()
                    )));
                }
                self.line = Some(words[..ncol].to_vec());
            }
            "int" => self.int = Some(a.str("int format")?.to_string()),
            "float" => self.float = Some(a.str("float format")?.to_string()),
            // the whole-line form of LAMMPS before 2017 and of LIGGGHTS: `format "%d %g ..."`
            line if line.contains('%') => {
                let words: Vec<String> = line.split_whitespace().map(String::from).collect();
                if words.len() < ncol {
                    return Err(what.err(format!(
                        "format string is too short: {} fields for {ncol} columns",
                        words.len()
                    )));
                }
                self.line = Some(words[..ncol].to_vec());
            }
            _ => {
                let m = what
                    .text
                    .parse::<usize>()
                    .ok()
                    .filter(|&m| m >= 1 && m <= ncol);
                let m = m.ok_or_else(|| {
                    what.err(format!(
                        "expected line, int, float, none or a column number 1..{ncol}, found '{}'",
                        what.text
                    ))
                })?;
                self.column.resize(ncol, None);
                self.column[m - 1] = Some(a.str("column format")?.to_string());
            }
        }
        self.compile(ncol, is_int).map_err(|e| kw.err(e))
    }
}

/// `ITEM: TIMESTEP`, `ITEM: NUMBER OF {what}` and `ITEM: BOX BOUNDS` of a text frame of `n` rows.
pub fn push_box_header(out: &mut String, fr: &Frame, id: &str, what: &str, n: usize) -> Result<()> {
    let dom = fr.domain;
    let b = dom.boundary_string();
    // A tilted box: its bounding box and the tilt factors, as LAMMPS writes them.
    let tilt = if dom.triclinic { "xy xz yz " } else { "" };
    let _ = write!(
        out,
        "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF {what}\n{n}\nITEM: BOX BOUNDS {tilt}{} {} {}\n",
        fr.step, b[0], b[1], b[2]
    );
    let (lo, hi) = if dom.triclinic {
        dom.bounding_box()
    } else {
        (dom.lo, dom.hi)
    };
    let f = |v: f64| format_number("%-1.16e", v).map_err(|e| fmt_err(id, e));
    for d in 0..3 {
        let _ = write!(out, "{} {}", f(lo[d])?, f(hi[d])?);
        if dom.triclinic {
            let _ = write!(out, " {}", f([dom.xy, dom.xz, dom.yz][d])?);
        }
        out.push('\n');
    }
    Ok(())
}

fn fmt_err(id: &str, e: String) -> Error {
    Error::new(format!("dump {id}: {e}"))
}

pub struct DumpCustom {
    pub groupbit: u32,
    pub columns: Vec<Column>,
    pub names: Vec<String>,
    pub formats: Formats,
    pub sort: Sort,
    pub time: bool,
    pub units: bool,
}

impl DumpCustom {
    /// The column words after the file word `fw`, up to the end or to `modify` (`write_dump`).
    pub fn parse(groupbit: u32, fw: &Word, a: &mut Args) -> Result<DumpCustom> {
        let mut columns = Vec::new();
        let mut names = Vec::new();
        while let Some(w) = a.peek() {
            if w.text == "modify" {
                break;
            }
            a.next_word();
            columns.push(Column::parse(w)?);
            names.push(w.text.clone());
        }
        if columns.is_empty() {
            return Err(a.missing("column"));
        }
        let formats = Formats::new(columns.len(), |c| columns[c].is_int(), fw)?;
        Ok(DumpCustom {
            groupbit,
            columns,
            names,
            formats,
            sort: Sort::Off,
            time: false,
            units: false,
        })
    }

    /// Apply `kw` if it is one of [`MODIFY_KEYWORDS`]; false if it is not.
    pub fn modify(&mut self, kw: &Word, a: &mut Args) -> Result<bool> {
        match kw.text.as_str() {
            "time" => self.time = a.yes_no("time")?,
            "units" => self.units = a.yes_no("units")?,
            "format" => {
                let cols = &self.columns;
                self.formats
                    .modify(kw, a, cols.len(), |c| cols[c].is_int())?;
            }
            "sort" => self.sort = parse_sort(a, self.columns.len())?,
            "precision" | "sfactor" | "tfactor" => {
                return Err(kw.err(format!("dump_modify {} applies only to dump xtc", kw.text)))
            }
            _ => return Ok(false),
        }
        Ok(true)
    }

    /// The whole frame as text; `starts_file`: the frame begins a file (units header).
    pub fn format_frame(
        &self,
        fr: &Frame,
        id: &str,
        starts_file: bool,
        out: &mut String,
    ) -> Result<()> {
        let atoms = fr.atoms;
        let dom = fr.domain;
        let sel: Vec<usize> = (0..atoms.len())
            .filter(|&i| atoms.mask[i] & self.groupbit != 0)
            .collect();
        let extra = self.extra_values(fr)?;
        let order = self.order(sel, fr, &extra);

        // LAMMPS writes the units once, at the top of each file.
        if self.units && starts_file {
            let _ = write!(out, "ITEM: UNITS\n{}\n", fr.units);
        }
        if self.time {
            let t = format_number("%.16g", fr.time).map_err(|e| fmt_err(id, e))?;
            let _ = write!(out, "ITEM: TIME\n{t}\n");
        }
        push_box_header(out, fr, id, "ATOMS", order.len())?;
        let _ = writeln!(out, "ITEM: ATOMS {}", self.names.join(" "));

        for &i in &order {
            for (c, col) in self.columns.iter().enumerate() {
                if c > 0 {
                    out.push(' ');
                }
                let f = self.formats.get(c);
                match col {
                    Column::Attr(a) if col.is_int() => {
                        let v = Column::attr_int(*a, i, atoms);
                        match f {
                            None => {
                                let _ = write!(out, "{v}");
                            }
                            Some(f) => f.push_int(out, v),
                        }
                    }
                    _ => {
                        let v = match col {
                            Column::Attr(a) => Column::attr_value(*a, i, dom, atoms),
                            Column::Ref(_) => extra[c].as_ref().unwrap()[i],
                        };
                        match f {
                            // a plain %d of a float column: C's cast, as format_number
                            None => {
                                let _ = write!(out, "{}", v as i64);
                            }
                            Some(f) => f.push_number(out, v),
                        }
                    }
                }
            }
            out.push('\n');
        }
        Ok(())
    }

    /// Values of the compute/fix/variable columns, checked for length.
    fn extra_values(&self, fr: &Frame) -> Result<Vec<Option<Vec<f64>>>> {
        self.columns
            .iter()
            .map(|c| match c {
                Column::Ref(r) => fetch_ref(r, fr).map(Some),
                Column::Attr(_) => Ok(None),
            })
            .collect()
    }

    fn order(&self, mut sel: Vec<usize>, fr: &Frame, extra: &[Option<Vec<f64>>]) -> Vec<usize> {
        match self.sort {
            Sort::Off => {}
            Sort::Id => sel.sort_by_key(|&i| fr.atoms.tag[i]),
            Sort::Column(c, asc) => {
                let key = |i: usize| match &self.columns[c] {
                    Column::Attr(a) => Column::attr_value(*a, i, fr.domain, fr.atoms),
                    Column::Ref(_) => extra[c].as_ref().unwrap()[i],
                };
                sel.sort_by(|&i, &j| {
                    let o = key(i).total_cmp(&key(j));
                    if asc {
                        o
                    } else {
                        o.reverse()
                    }
                });
            }
        }
        sel
    }
}

/// Ask the simulation for a reference column and check it has one value per atom.
pub fn fetch_ref(r: &ColumnRef, fr: &Frame) -> Result<Vec<f64>> {
    let v = (fr.extra)(r)?;
    if v.len() != fr.atoms.len() {
        return Err(r.word.err(format!(
            "'{}' gave {} values for {} atoms",
            r.word.text,
            v.len(),
            fr.atoms.len()
        )));
    }
    Ok(v)
}

fn parse_sort(a: &mut Args, ncol: usize) -> Result<Sort> {
    let w = a.word("sort off|id|N|-N")?;
    match w.text.as_str() {
        "off" => Ok(Sort::Off),
        "id" => Ok(Sort::Id),
        s => {
            let n = s
                .parse::<i64>()
                .ok()
                .filter(|&n| n != 0 && n.unsigned_abs() as usize <= ncol)
                .ok_or_else(|| {
                    w.err(format!(
                        "expected off, id or a column number +-1..{ncol}, found '{s}'"
                    ))
                })?;
            Ok(Sort::Column(n.unsigned_abs() as usize - 1, n > 0))
        }
    }
}

#[cfg(test)]
#[allow(clippy::field_reassign_with_default)]
mod tests {
    use super::super::testutil::{cmd, lmp};
    use super::super::{no_meshes, write_dump, Dump, Frame};
    use super::*;
    use crate::atoms::Atoms;
    use crate::domain::{Boundary, Domain};
    use crate::math::Vec3;
    use crate::output::columns::RefKind;
    use crate::output::data::mass_from_density;

    /// A tilted box's header as lmp writes it (multi/in.granular's box, tilted by xy -2.5):
    /// the bounding box in x and the tilt factors as a third column.
    #[test]
    fn triclinic_box_header_is_lammps_bounding_box_and_tilts() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let domain = Domain {
            lo: Vec3::new(0.0, 0.0, -h),
            hi: Vec3::new(84.8528137423857, 84.8528137423857, h),
            dimension: 2,
            triclinic: true,
            xy: -2.5,
            ..Domain::default()
        };
        let atoms = Atoms::default();
        let meshes = Default::default();
        let fr = Frame {
            step: 7,
            time: 0.0,
            units: "lj",
            domain: &domain,
            atoms: &atoms,
            extra: &crate::output::frame::no_extra,
            meshes: &meshes,
        };
        let mut out = String::new();
        push_box_header(&mut out, &fr, "d", "ATOMS", 0).unwrap();
        assert_eq!(
            out,
            "ITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n0\nITEM: BOX BOUNDS xy xz yz pp pp pp\n\
             -2.5000000000000000e+00 8.4852813742385706e+01 -2.5000000000000000e+00\n\
             0.0000000000000000e+00 8.4852813742385706e+01 0.0000000000000000e+00\n\
             -7.0710678118654757e-01 7.0710678118654757e-01 0.0000000000000000e+00\n"
        );
    }

    const DECK_HEAD: &str = "units nano\natom_style sphere\nboundary p f m\nregion b block 0 10 0 10 0 10\ncreate_box 2 b\n\
create_atoms 1 single 1.123456789 2.5 3.5\ncreate_atoms 2 single 5.5 6.25 7.000000001\ncreate_atoms 1 single 3 3 3\n\
set atom 1 diameter 5 density 2.604e-3\nset atom 2 diameter 4 density 1.0\nvelocity all set 1.5 -2.25 1e-7\n\
set atom 1 omega 0.1 0.2 0.3\nset atom 2 image 1 0 0\ngroup two id 2 3\ncompute ke all ke/atom\nvariable vv atom x*2\n";

    /// The state DECK_HEAD builds in lmp (3 atoms; atom 3 keeps lmp's default d = 1, rho = 1).
    fn state() -> (Domain, Atoms) {
        let mut d = Domain::default();
        d.lo = Vec3::ZERO;
        d.hi = Vec3::new(10.0, 10.0, 10.0);
        d.boundary = [
            [Boundary::Periodic; 2],
            [Boundary::Fixed; 2],
            [Boundary::ShrinkMin; 2],
        ];
        let mut a = Atoms::default();
        a.ntypes = 2;
        a.push(
            1,
            1,
            Vec3::new(1.123456789, 2.5, 3.5),
            2.5,
            mass_from_density(5.0, 2.604e-3),
        );
        a.push(
            2,
            2,
            Vec3::new(5.5, 6.25, 7.000000001),
            2.0,
            mass_from_density(4.0, 1.0),
        );
        a.push(
            3,
            1,
            Vec3::new(3.0, 3.0, 3.0),
            0.5,
            mass_from_density(1.0, 1.0),
        );
        for i in 0..3 {
            a.v[i] = Vec3::new(1.5, -2.25, 1e-7);
        }
        a.omega[0] = Vec3::new(0.1, 0.2, 0.3);
        a.image[1] = [1, 0, 0];
        a.mask[1] |= 2;
        a.mask[2] |= 2;
        (d, a)
    }

    fn groups(w: &Word) -> Result<u32> {
        match w.text.as_str() {
            "all" => Ok(1),
            "two" => Ok(2),
            _ => Err(w.err("no such group")),
        }
    }

    /// Write frames with our dump for `dump_line` (+ `modify_line`) at the given steps.
    fn ours(
        dir: &std::path::Path,
        dump_line: &str,
        modify_line: Option<&str>,
        steps: &[i64],
        dt: f64,
    ) {
        let (d, a) = state();
        let mut dump =
            Dump::parse(&cmd(&format!("dump {dump_line}")), &groups, &no_meshes).unwrap();
        if let Some(m) = modify_line {
            let c = cmd(&format!("dump_modify {m}"));
            let mut args = c.args();
            args.word("ID").unwrap();
            dump.modify(&mut args).unwrap();
        }
        let extra = |r: &ColumnRef| -> Result<Vec<f64>> {
            Ok(match r.kind {
                RefKind::Compute => (0..a.len())
                    .map(|i| 0.5 * a.rmass[i] * a.v[i].norm2())
                    .collect(),
                _ => a.x.iter().map(|x| x.x * 2.0).collect(),
            })
        };
        let _ = dir;
        for &s in steps {
            if dump.wants(s) {
                let fr = Frame {
                    step: s,
                    time: s as f64 * dt,
                    units: "nano",
                    domain: &d,
                    atoms: &a,
                    extra: &extra,
                    meshes: &Default::default(),
                };
                dump.write(&fr).unwrap();
            }
        }
    }

    fn same_file(a: &std::path::Path, b: &std::path::Path) {
        let x = std::fs::read_to_string(a).unwrap_or_else(|e| panic!("{}: {e}", a.display()));
        let y = std::fs::read_to_string(b).unwrap_or_else(|e| panic!("{}: {e}", b.display()));
        assert_eq!(x, y, "{} differs from lmp's {}", a.display(), b.display());
    }

    #[test]
    fn dump_custom_default_formats_match_lmp_byte_for_byte() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path();
        let cols = "id type x y z xu yu zu ix iy iz vx vy vz fx fy fz omegax omegay omegaz tqx tqy tqz radius diameter mass xs ys zs c_ke v_vv";
        lmp(
            p,
            &format!(
                "{DECK_HEAD}dump d all custom 1 lmp.txt {cols}\ndump_modify d sort id\n\
dump g two custom 1 lmpg.*.txt id x\nrun 0\n"
            ),
        );
        ours(
            p,
            &format!("d all custom 1 {}/ours.txt {cols}", p.display()),
            Some("d sort id"),
            &[0],
            0.0,
        );
        ours(
            p,
            &format!("g two custom 1 {}/oursg.*.txt id x", p.display()),
            None,
            &[0],
            0.0,
        );
        same_file(&p.join("ours.txt"), &p.join("lmp.txt"));
        same_file(&p.join("oursg.0.txt"), &p.join("lmpg.0.txt"));
    }

    #[test]
    fn dump_modify_formats_sort_time_units_pad_every_first_match_lmp() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path();
        let pd = p.display();
        lmp(p, &format!("{DECK_HEAD}timestep 0.000123456789\n\
dump a all custom 5 la.txt id type x y z vx\ndump_modify a sort -3 format line \"%5d %3d %20.15g %g %g %e\" time yes units yes\n\
dump b all custom 5 lb.*.txt id type x radius\ndump_modify b pad 6 format int %04d format float %.3f format 3 %10.4f sort id\n\
dump c all custom 5 lc.txt id type x\ndump_modify c format float %.10g first yes every 2 sort 3\nrun 7\n"));
        let steps: Vec<i64> = (0..=7).collect();
        let dt = 0.000123456789;
        ours(
            p,
            &format!("a all custom 5 {pd}/oa.txt id type x y z vx"),
            Some("a sort -3 format line \"%5d %3d %20.15g %g %g %e\" time yes units yes"),
            &steps,
            dt,
        );
        ours(
            p,
            &format!("b all custom 5 {pd}/ob.*.txt id type x radius"),
            Some("b pad 6 format int %04d format float %.3f format 3 %10.4f sort id"),
            &steps,
            dt,
        );
        ours(
            p,
            &format!("c all custom 5 {pd}/oc.txt id type x"),
            Some("c format float %.10g first yes every 2 sort 3"),
            &steps,
            dt,
        );
        same_file(&p.join("oa.txt"), &p.join("la.txt"));
        same_file(&p.join("ob.000000.txt"), &p.join("lb.000000.txt"));
        same_file(&p.join("ob.000005.txt"), &p.join("lb.000005.txt"));
        same_file(&p.join("oc.txt"), &p.join("lc.txt"));
    }

    #[test]
    fn write_dump_matches_lmp() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path();
        lmp(p, &format!("{DECK_HEAD}write_dump all custom lw.txt id type x mass modify sort id format float %.8g\n"));
        let (d, a) = state();
        let fr = Frame {
            step: 0,
            time: 0.0,
            units: "nano",
            domain: &d,
            atoms: &a,
            extra: &super::super::no_extra,
            meshes: &Default::default(),
        };
        let c = cmd(&format!(
            "write_dump all custom {}/ow.txt id type x mass modify sort id format float %.8g",
            p.display()
        ));
        write_dump(&c, &groups, &fr, true).unwrap();
        same_file(&p.join("ow.txt"), &p.join("lw.txt"));
    }

    #[test]
    fn bad_dump_commands_are_clear_errors() {
        let e = |l: &str| {
            Dump::parse(&cmd(l), &groups, &no_meshes)
                .err()
                .map(|e| e.msg)
                .unwrap_or_default()
        };
        assert!(e("dump d all custom 1 x.zst id").contains("compressed"));
        assert!(e("dump d all custom 0 x.txt id").contains("> 0"));
        assert!(e("dump d all custom 1 x.txt").contains("column"));
        assert!(e("dump d all custom 1 x.txt id bogus").contains("known:"));
        assert!(e("dump d nogroup custom 1 x.txt id").contains("no such group"));
        assert!(e("dump d all atom 1 x.txt").contains("known: custom, local, vtk"));
        let mut d =
            Dump::parse(&cmd("dump d all custom 1 x.txt id x"), &groups, &no_meshes).unwrap();
        let m = |d: &mut Dump, l: &str| {
            let c = cmd(l);
            let mut a = c.args();
            d.modify(&mut a).err().map(|e| e.msg).unwrap_or_default()
        };
        assert!(m(&mut d, "dump_modify sort 3").contains("+-1..2"));
        assert!(m(&mut d, "dump_modify format line \"%d\"").contains("too short"));
        assert!(m(&mut d, "dump_modify precision 100").contains("xtc"));
        assert!(m(&mut d, "dump_modify thresh x > 1").contains("known:"));
        assert!(m(&mut d, "dump_modify format 3 %g").contains("1..2"));
        assert_eq!(m(&mut d, "dump_modify sort -2 every 10"), "");
        assert_eq!(d.every(), 10);
    }

    #[test]
    fn frames_are_appended_whole_and_sorted_descending() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("s.txt");
        ours(
            dir.path(),
            &format!("s all custom 2 {} id x", f.display()),
            Some("s sort -1"),
            &[0, 1, 2, 3, 4],
            0.0,
        );
        let t = std::fs::read_to_string(&f).unwrap();
        assert_eq!(t.matches("ITEM: TIMESTEP").count(), 3);
        let frame: Vec<&str> = t.lines().skip(9).take(3).collect();
        assert_eq!(frame, ["3 3", "2 5.5", "1 1.12346"]);
        assert!(t.ends_with("1 1.12346\n"));
    }

    #[test]
    fn gz_dumps_hold_the_text_frames_in_one_gzip_stream() {
        let dir = tempfile::tempdir().unwrap();
        let run = |name: &str| {
            let f = dir.path().join(name);
            ours(
                dir.path(),
                &format!("s all custom 2 {} id x", f.display()),
                None,
                &[0, 1, 2, 3, 4],
                0.0,
            );
            f
        };
        let text = std::fs::read(run("s.txt")).unwrap();
        let gz = std::fs::read(run("s.txt.gz")).unwrap();
        // one gzip stream (a single-member reader sees every frame), trailer written at close
        let mut back = Vec::new();
        std::io::Read::read_to_end(&mut flate2::read::GzDecoder::new(&gz[..]), &mut back).unwrap();
        assert!(back == text, "decompressed .gz differs from the text dump");
    }
}
