//! `read_data` and `write_data` for atom_style sphere, in the LAMMPS data file format.
//!
//! A data file is a title line, header lines (`N atoms`, `N atom types`, `lo hi xlo xhi`, ...)
//! and sections (`Atoms # sphere`, `Velocities`, coefficient sections), each a keyword line, a
//! blank line and one line per entry. Atoms lines are `id type diameter density x y z [ix iy iz]`,
//! Velocities lines `id vx vy vz wx wy wz`. Mass follows LAMMPS 29 Sep 2021 (also in 2d):
//! m = 4/3 pi r^3 density for r > 0, m = density for r = 0; write_data writes density = m / that
//! volume, numbers in shortest round-trip form (as LAMMPS's `{}`), so positions, velocities and
//! radii round-trip exactly and masses to within an ulp.
//!
//! Parsing ([`parse`]) is separate from applying ([`apply`]) so tools can read files without a
//! simulation. To support a new section, add an arm in `parse`'s section loop.
//!
//! Deliberate differences from lmp: lmp decides from the *first* Atoms line whether image flags
//! are present and silently ignores them on other lines; here all lines must agree. A `Masses`
//! section is an error, as in lmp ("Cannot set mass for this atom style").

use crate::atoms::Atoms;
use crate::domain::{Boundary, Domain};
use crate::error::{Error, Result, Span};
use crate::input::words::{parse_f64, parse_i64, unknown, Args, Command, Word};
use crate::math::Vec3;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::sync::Arc;

use super::shortest::push_shortest;

/// Volume factor of a sphere as LAMMPS computes it: 4 pi/3 r^3.
#[inline]
pub fn sphere_volume(r: f64) -> f64 {
    4.0 * PI / 3.0 * r * r * r
}

/// Mass of a sphere from its data-file diameter and density (LAMMPS AtomVecSphere).
#[inline]
pub fn mass_from_density(diameter: f64, density: f64) -> f64 {
    let r = 0.5 * diameter;
    if r > 0.0 {
        sphere_volume(r) * density
    } else {
        density
    }
}

/// The density write_data writes for a sphere of radius r and mass m.
#[inline]
pub fn density_from_mass(r: f64, m: f64) -> f64 {
    if r > 0.0 {
        m / sphere_volume(r)
    } else {
        m
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct AtomRecord {
    pub tag: i64,
    pub type_: usize,
    pub diameter: f64,
    pub density: f64,
    pub x: Vec3,
    pub image: Option<[i32; 3]>,
    /// 1-based line in the file, for errors found while applying.
    pub line: usize,
}

#[derive(Clone, Debug, PartialEq)]
pub struct VelocityRecord {
    pub tag: i64,
    pub v: Vec3,
    pub omega: Vec3,
    pub line: usize,
}

/// A parsed data file.
#[derive(Clone, Debug, Default)]
pub struct DataFile {
    pub path: String,
    pub title: String,
    pub natoms: usize,
    pub ntypes: usize,
    pub lo: Vec3,
    pub hi: Vec3,
    /// The `xy xz yz` header line of a triclinic box.
    pub tilt: Option<[f64; 3]>,
    pub atoms: Vec<AtomRecord>,
    pub velocities: Vec<VelocityRecord>,
    /// Coefficient sections (`Pair Coeffs`, `PairIJ Coeffs`, ...) as (name, lines) for the
    /// caller to apply as `pair_coeff` commands.
    pub coeffs: Vec<(String, Vec<String>)>,
}

struct Lines<'a> {
    path: Arc<str>,
    lines: Vec<&'a str>,
    pos: usize,
}

impl<'a> Lines<'a> {
    fn err(&self, line: usize, msg: impl Into<String>) -> Error {
        let text = self.lines.get(line.wrapping_sub(1)).copied().unwrap_or("");
        Error::at(
            &Span {
                file: self.path.clone(),
                line,
                col: 1,
                len: text.len().max(1),
                text: Arc::from(text),
            },
            msg,
        )
    }
    fn eof(&self, what: &str) -> Error {
        Error::new(format!(
            "{}: unexpected end of file after line {}: expected {what}",
            self.path,
            self.lines.len()
        ))
    }
    /// The next line that is not blank after stripping comments: (1-based number, content).
    fn next_content(&mut self) -> Option<(usize, &'a str)> {
        while self.pos < self.lines.len() {
            let l = self.lines[self.pos];
            self.pos += 1;
            let c = strip_comment(l).trim();
            if !c.is_empty() {
                return Some((self.pos, c));
            }
        }
        None
    }
    fn peek_content(&mut self) -> Option<(usize, &'a str)> {
        let save = self.pos;
        let r = self.next_content();
        self.pos = save;
        r
    }
}

fn strip_comment(l: &str) -> &str {
    l.split_once('#').map_or(l, |(a, _)| a)
}

const SECTIONS: &[&str] = &[
    "Atoms",
    "Velocities",
    "Masses",
    "Pair Coeffs",
    "PairIJ Coeffs",
    "Bond Coeffs",
    "Angle Coeffs",
    "Dihedral Coeffs",
    "Improper Coeffs",
    "Bonds",
    "Angles",
    "Dihedrals",
    "Impropers",
    "Ellipsoids",
    "Lines",
    "Triangles",
    "Bodies",
];

/// Read and parse a data file.
pub fn read(path: &str) -> Result<DataFile> {
    let text = crate::input::text::read(std::path::Path::new(path), "data file", |e| {
        Error::new(format!("read_data: cannot read '{path}': {e}"))
    })?;
    parse(path, &text)
}

/// Parse data-file text (`path` names it in errors).
pub fn parse(path: &str, text: &str) -> Result<DataFile> {
    let mut l = Lines {
        path: Arc::from(path),
        lines: text.lines().collect(),
        pos: 1,
    };
    let mut d = DataFile {
        path: path.to_string(),
        title: l.lines.first().copied().unwrap_or("").to_string(),
        lo: Vec3::new(-0.5, -0.5, -0.5),
        hi: Vec3::new(0.5, 0.5, 0.5),
        ..Default::default()
    };
    if l.lines.is_empty() {
        return Err(l.err(1, "empty data file (lmp: Unexpected end of data file)"));
    }
    // Header: until the first section keyword.
    while let Some((n, c)) = l.peek_content() {
        if SECTIONS.contains(&section_name(c)) {
            break;
        }
        l.next_content();
        header_line(&l, n, c, &mut d)?;
    }
    let mut seen_atoms = false;
    while let Some((n, c)) = l.next_content() {
        let name = section_name(c);
        match name {
            "Atoms" => {
                let raw = l.lines[n - 1];
                if let Some(style) = raw.split_once('#').map(|(_, s)| s.trim()) {
                    if !style.is_empty() && style != "sphere" {
                        return Err(l.err(n, format!("Atoms section is for atom_style '{style}'; csh-dem reads atom_style sphere")));
                    }
                }
                atoms_section(&mut l, &mut d)?;
                seen_atoms = true;
            }
            "Velocities" => velocities_section(&mut l, &mut d)?,
            "Masses" => {
                return Err(l.err(n, "Masses section: atom_style sphere has per-atom masses from the density column (lmp: Cannot set mass for this atom style)"))
            }
            "Pair Coeffs" | "PairIJ Coeffs" | "Bond Coeffs" | "Angle Coeffs" | "Dihedral Coeffs"
            | "Improper Coeffs" => {
                let count = match name {
                    "Pair Coeffs" => d.ntypes,
                    "PairIJ Coeffs" => d.ntypes * (d.ntypes + 1) / 2,
                    _ => return Err(l.err(n, format!("{name}: atom_style sphere has no bonds"))),
                };
                let mut lines = Vec::with_capacity(count);
                for k in 0..count {
                    let (_, c) = l
                        .next_content()
                        .ok_or_else(|| l.eof(&format!("{name} line {} of {count}", k + 1)))?;
                    lines.push(c.to_string());
                }
                d.coeffs.push((name.to_string(), lines));
            }
            s if SECTIONS.contains(&s) => {
                return Err(l.err(n, format!("section '{s}' is not supported for atom_style sphere")))
            }
            _ => {
                let w = Word::new(c, Span { file: l.path.clone(), line: n, col: 1, len: c.len(), text: Arc::from(c) });
                return Err(unknown(&w, "data file section or header line", SECTIONS));
            }
        }
    }
    if d.natoms > 0 && !seen_atoms {
        return Err(l.eof(&format!("an Atoms section with {} atoms", d.natoms)));
    }
    Ok(d)
}

fn section_name(c: &str) -> &str {
    strip_comment(c).trim()
}

fn header_line(l: &Lines, n: usize, c: &str, d: &mut DataFile) -> Result<()> {
    let w: Vec<&str> = c.split_whitespace().collect();
    let num = |k: usize| -> Result<f64> {
        parse_f64(w[k]).ok_or_else(|| l.err(n, format!("expected a number, found '{}'", w[k])))
    };
    let count = |s: &str| -> Result<usize> {
        parse_i64(s)
            .filter(|&v| v >= 0)
            .map(|v| v as usize)
            .ok_or_else(|| l.err(n, format!("expected a non-negative count, found '{s}'")))
    };
    let tail: Vec<&str> = w[1..].to_vec();
    match (w.len(), tail.as_slice()) {
        (4, [_, "xlo", "xhi"]) | (4, [_, "ylo", "yhi"]) | (4, [_, "zlo", "zhi"]) => {
            let k = match w[2] {
                "xlo" => 0,
                "ylo" => 1,
                _ => 2,
            };
            d.lo[k] = num(0)?;
            d.hi[k] = num(1)?;
            if d.lo[k] >= d.hi[k] {
                return Err(l.err(n, "box bounds: lo must be below hi"));
            }
        }
        (6, [_, _, "xy", "xz", "yz"]) => d.tilt = Some([num(0)?, num(1)?, num(2)?]),
        (2, ["atoms"]) => d.natoms = count(w[0])?,
        (3, ["atom", "types"]) => {
            d.ntypes = count(w[0])?;
            if d.ntypes > crate::atoms::MAX_TYPES {
                return Err(l.err(
                    n,
                    format!(
                        "{} atom types, more than the {} allowed",
                        d.ntypes,
                        crate::atoms::MAX_TYPES
                    ),
                ));
            }
        }
        (2, ["bonds" | "angles" | "dihedrals" | "impropers" | "ellipsoids" | "lines" | "triangles" | "bodies"])
        | (3, ["bond" | "angle" | "dihedral" | "improper", "types"]) => {
            if count(w[0])? != 0 {
                return Err(l.err(n, format!("'{}': atom_style sphere has none", tail.join(" "))));
            }
        }
        (_, ["extra", _, "per", "atom"]) => {
            count(w[0])?;
        }
        _ => {
            return Err(l.err(
                n,
                "unknown header line: expected 'N atoms', 'N atom types', 'lo hi xlo xhi' (ylo yhi, zlo zhi) or a section name",
            ))
        }
    }
    Ok(())
}

fn atoms_section(l: &mut Lines, d: &mut DataFile) -> Result<()> {
    let mut width = None;
    d.atoms.reserve(d.natoms);
    for k in 0..d.natoms {
        let (n, c) = l.next_content().ok_or_else(|| {
            l.eof(&format!(
                "Atoms line {} of {} (id type diameter density x y z [ix iy iz])",
                k + 1,
                d.natoms
            ))
        })?;
        let w: Vec<&str> = c.split_whitespace().collect();
        if w.len() != 7 && w.len() != 10 {
            return Err(l.err(n, format!("Atoms line: expected 7 or 10 values (id type diameter density x y z [ix iy iz]), found {}", w.len())));
        }
        if *width.get_or_insert(w.len()) != w.len() {
            return Err(l.err(n, format!("Atoms line has {} values but the first one had {}: image flags must be on all lines or none", w.len(), width.unwrap())));
        }
        let f = |i: usize, what: &str| -> Result<f64> {
            parse_f64(w[i]).ok_or_else(|| {
                l.err(
                    n,
                    format!("Atoms line: expected a number for {what}, found '{}'", w[i]),
                )
            })
        };
        let int = |i: usize, what: &str| -> Result<i64> {
            parse_i64(w[i]).ok_or_else(|| {
                l.err(
                    n,
                    format!(
                        "Atoms line: expected an integer for {what}, found '{}'",
                        w[i]
                    ),
                )
            })
        };
        let tag = int(0, "id")?;
        if tag <= 0 {
            return Err(l.err(
                n,
                format!("Atoms line: atom id must be positive, found {tag}"),
            ));
        }
        let t = int(1, "type")?;
        if t < 1 || t as usize > d.ntypes {
            return Err(l.err(
                n,
                format!("Atoms line: atom type {t} outside 1..{}", d.ntypes),
            ));
        }
        let diameter = f(2, "diameter")?;
        if diameter < 0.0 {
            return Err(l.err(n, "Atoms line: diameter must not be negative"));
        }
        let density = f(3, "density")?;
        if density <= 0.0 {
            return Err(l.err(n, "Atoms line: density must be positive"));
        }
        let x = Vec3::new(f(4, "x")?, f(5, "y")?, f(6, "z")?);
        let image = if w.len() == 10 {
            let mut im = [0i32; 3];
            for (a, imk) in im.iter_mut().enumerate() {
                *imk = int(7 + a, "image flag")?
                    .try_into()
                    .map_err(|_| l.err(n, "Atoms line: image flag out of range"))?;
            }
            Some(im)
        } else {
            None
        };
        d.atoms.push(AtomRecord {
            tag,
            type_: t as usize,
            diameter,
            density,
            x,
            image,
            line: n,
        });
    }
    Ok(())
}

fn velocities_section(l: &mut Lines, d: &mut DataFile) -> Result<()> {
    for k in 0..d.natoms {
        let (n, c) = l.next_content().ok_or_else(|| {
            l.eof(&format!(
                "Velocities line {} of {} (id vx vy vz wx wy wz)",
                k + 1,
                d.natoms
            ))
        })?;
        let w: Vec<&str> = c.split_whitespace().collect();
        if w.len() != 7 {
            return Err(l.err(
                n,
                format!(
                    "Velocities line: expected 7 values (id vx vy vz wx wy wz), found {}",
                    w.len()
                ),
            ));
        }
        let tag = parse_i64(w[0]).ok_or_else(|| {
            l.err(
                n,
                format!("Velocities line: expected an atom id, found '{}'", w[0]),
            )
        })?;
        let mut v = [0.0; 6];
        for (i, vi) in v.iter_mut().enumerate() {
            *vi = parse_f64(w[i + 1]).ok_or_else(|| {
                l.err(
                    n,
                    format!("Velocities line: expected a number, found '{}'", w[i + 1]),
                )
            })?;
        }
        d.velocities.push(VelocityRecord {
            tag,
            v: Vec3::new(v[0], v[1], v[2]),
            omega: Vec3::new(v[3], v[4], v[5]),
            line: n,
        });
    }
    Ok(())
}

/// `read_data add` modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Add {
    /// A fresh system: the box must not exist yet.
    #[default]
    None,
    /// Atom IDs offset by the current largest ID.
    Append,
    /// IDs kept as in the file.
    Merge,
    /// IDs offset by this value.
    Offset(i64),
}

#[derive(Clone, Debug, Default)]
pub struct ReadOptions {
    pub add: Add,
    /// `offset toff 0 0 0 0`: added to atom types.
    pub type_offset: usize,
    /// `extra/atom/types N`: types beyond the file's count.
    pub extra_types: usize,
    /// `nocoeff`: drop coefficient sections.
    pub nocoeff: bool,
}

pub const READ_KEYWORDS: &[&str] = &["add", "offset", "extra/atom/types", "nocoeff"];

/// Parse `read_data file [keyword value ...]`: the path and the options.
pub fn parse_read_data(cmd: &Command) -> Result<(String, ReadOptions)> {
    let mut a = cmd.args();
    let path = a.str("file")?.to_string();
    let mut o = ReadOptions::default();
    while let Some(kw) = a.next_keyword() {
        match kw.text.as_str() {
            "add" => {
                let w = a.word("append|merge|IDoffset")?;
                o.add = match w.text.as_str() {
                    "append" => Add::Append,
                    "merge" => Add::Merge,
                    s => Add::Offset(parse_i64(s).filter(|&v| v >= 0).ok_or_else(|| {
                        w.err(format!(
                            "expected append, merge or a non-negative ID offset, found '{s}'"
                        ))
                    })?),
                };
            }
            "offset" => {
                o.type_offset = a.usize("toff")?;
                for what in ["boff", "aoff", "doff", "ioff"] {
                    let w = a.peek().cloned();
                    if a.usize(what)? != 0 {
                        return Err(w
                            .unwrap()
                            .err(format!("{what} must be 0: atom_style sphere has no bonds")));
                    }
                }
            }
            "extra/atom/types" => o.extra_types = a.usize("N")?,
            "nocoeff" => o.nocoeff = true,
            _ => return Err(unknown(kw, "read_data keyword", READ_KEYWORDS)),
        }
    }
    Ok((path, o))
}

/// Put a parsed data file into the simulation: define the box (unless adding), set the type
/// count, create the atoms (wrapped into periodic dimensions), then set velocities.
pub fn apply(d: &DataFile, o: &ReadOptions, domain: &mut Domain, atoms: &mut Atoms) -> Result<()> {
    let at = |line: usize, msg: String| Error::new(format!("{}:{line}: {msg}", d.path));
    match o.add {
        Add::None => {
            if domain.defined {
                return Err(Error::new(format!(
                    "read_data {}: the box is already defined (use the add keyword)",
                    d.path
                )));
            }
            domain.lo = d.lo;
            domain.hi = d.hi;
            if let Some([xy, xz, yz]) = d.tilt {
                if domain.dimension == 2 && (xz != 0.0 || yz != 0.0) {
                    return Err(Error::new(format!(
                        "read_data {}: a 2d box cannot have a non-zero xz or yz tilt",
                        d.path
                    )));
                }
                (domain.triclinic, domain.xy, domain.xz, domain.yz) = (true, xy, xz, yz);
            }
            domain.min_lo = d.lo;
            domain.min_hi = d.hi;
            domain.defined = true;
        }
        _ if !domain.defined => {
            return Err(Error::new(format!(
                "read_data {} add: no box defined yet",
                d.path
            )))
        }
        _ => {}
    }
    let ntypes = d
        .ntypes
        .saturating_add(o.type_offset)
        .saturating_add(o.extra_types);
    if ntypes > crate::atoms::MAX_TYPES {
        return Err(Error::new(format!(
            "read_data {}: {ntypes} atom types with offset and extra/atom/types, more than the {} allowed",
            d.path,
            crate::atoms::MAX_TYPES
        )));
    }
    if ntypes > atoms.ntypes {
        atoms.ntypes = ntypes;
        atoms.type_mass.resize(ntypes + 1, None);
    }
    let id_off = match o.add {
        Add::Append => atoms.max_tag(),
        Add::Offset(k) => k,
        _ => 0,
    };
    for r in &d.atoms {
        let tag = r.tag + id_off;
        if atoms.index_of(tag).is_some() {
            return Err(at(r.line, format!("duplicate atom id {tag}")));
        }
        let mut x = r.x;
        let mut image = r.image.unwrap_or([0; 3]);
        domain.remap(&mut x, &mut image);
        for k in 0..domain.dimension {
            let shrink = matches!(
                domain.boundary[k][0],
                Boundary::Shrink | Boundary::ShrinkMin
            );
            if !domain.periodic(k) && !shrink && (x[k] < domain.lo[k] || x[k] > domain.hi[k]) {
                return Err(at(
                    r.line,
                    format!(
                        "atom {tag} lies outside the box in dimension {}",
                        ['x', 'y', 'z'][k]
                    ),
                ));
            }
        }
        let i = atoms.push(
            tag,
            r.type_ + o.type_offset,
            x,
            0.5 * r.diameter,
            mass_from_density(r.diameter, r.density),
        );
        atoms.image[i] = image;
    }
    for v in &d.velocities {
        let i = atoms.index_of(v.tag + id_off).ok_or_else(|| {
            at(
                v.line,
                format!("Velocities line: no atom with id {}", v.tag),
            )
        })?;
        atoms.v[i] = v.v;
        atoms.omega[i] = v.omega;
    }
    Ok(())
}

pub const WRITE_KEYWORDS: &[&str] = &["nocoeff", "nofix", "pair"];

/// Parse `write_data file [nocoeff] [nofix] [pair ii|ij]`: the path (no coefficients are written).
pub fn parse_write_data(cmd: &Command) -> Result<String> {
    let mut a: Args = cmd.args();
    let path = a.str("file")?.to_string();
    while let Some(kw) = a.next_keyword() {
        match kw.text.as_str() {
            "nocoeff" | "nofix" => {}
            "pair" => {
                a.choice("pair ii|ij", &["ii", "ij"])?;
            }
            _ => return Err(unknown(kw, "write_data keyword", WRITE_KEYWORDS)),
        }
    }
    Ok(path)
}

/// The text lmp's write_data writes for atom_style sphere (atoms in local order).
pub fn format_data(step: i64, domain: &Domain, atoms: &Atoms) -> String {
    let mut s = String::with_capacity(256 + atoms.len() * 160);
    let _ = write!(
        s,
        "LAMMPS data file via write_data, version 29 Sep 2021, timestep = {step}\n\n{} atoms\n{} atom types\n\n",
        atoms.len(),
        atoms.ntypes
    );
    for (k, name) in ["x", "y", "z"].iter().enumerate() {
        push_shortest(&mut s, domain.lo[k]);
        s.push(' ');
        push_shortest(&mut s, domain.hi[k]);
        let _ = writeln!(s, " {name}lo {name}hi");
    }
    if domain.triclinic {
        for t in [domain.xy, domain.xz, domain.yz] {
            push_shortest(&mut s, t);
            s.push(' ');
        }
        s.push_str("xy xz yz\n");
    }
    if atoms.is_empty() {
        return s;
    }
    s.push_str("\nAtoms # sphere\n\n");
    for i in 0..atoms.len() {
        let _ = write!(s, "{} {} ", atoms.tag[i], atoms.type_[i]);
        let r = atoms.radius[i];
        for v in [
            2.0 * r,
            density_from_mass(r, atoms.rmass[i]),
            atoms.x[i].x,
            atoms.x[i].y,
            atoms.x[i].z,
        ] {
            push_shortest(&mut s, v);
            s.push(' ');
        }
        let im = atoms.image[i];
        let _ = writeln!(s, "{} {} {}", im[0], im[1], im[2]);
    }
    s.push_str("\nVelocities\n\n");
    for i in 0..atoms.len() {
        let _ = write!(s, "{}", atoms.tag[i]);
        for v in atoms.v[i]
            .to_array()
            .into_iter()
            .chain(atoms.omega[i].to_array())
        {
            s.push(' ');
            push_shortest(&mut s, v);
        }
        s.push('\n');
    }
    s
}

/// Write a data file whole or not at all (temporary file, then rename).
pub fn write(path: &str, step: i64, domain: &Domain, atoms: &Atoms) -> Result<()> {
    let text = format_data(step, domain, atoms);
    super::atomic::write_file_or(std::path::Path::new(path), text.as_bytes(), "write_data")
}

#[cfg(test)]
#[allow(clippy::field_reassign_with_default)]
mod tests {
    use super::super::testutil::{cmd, lmp};
    use super::*;

    const DECK: &str = "units nano\natom_style sphere\nboundary p f m\nregion b block -1 10 0 10.5 0 1e-5\ncreate_box 2 b\n\
create_atoms 1 single 1.123456789 2.5 0.000003\ncreate_atoms 2 single 5.5 6.25 7.000000001e-6\n\
set atom 1 diameter 5 density 2.604e-3\nset atom 2 diameter 4 density 1.0\nvelocity all set 0.30000000000000004 -2.25 1e-7\n\
set atom 1 omega 0.1 0.2 1e16\nset atom 2 image -3 0 0\nrun 0\n";

    fn state() -> (Domain, Atoms) {
        let mut d = Domain::default();
        d.lo = Vec3::new(-1.0, 0.0, 0.0);
        d.hi = Vec3::new(10.0, 10.5, 1e-5);
        d.defined = true;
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
            Vec3::new(1.123456789, 2.5, 0.000003),
            2.5,
            mass_from_density(5.0, 2.604e-3),
        );
        a.push(
            2,
            2,
            Vec3::new(5.5, 6.25, 7.000000001e-6),
            2.0,
            mass_from_density(4.0, 1.0),
        );
        for i in 0..2 {
            a.v[i] = Vec3::new(0.30000000000000004, -2.25, 1e-7);
        }
        a.omega[0] = Vec3::new(0.1, 0.2, 1e16);
        a.image[1] = [-3, 0, 0];
        (d, a)
    }

    fn fresh() -> (Domain, Atoms) {
        let mut d = Domain::default();
        d.boundary = [
            [Boundary::Periodic; 2],
            [Boundary::Fixed; 2],
            [Boundary::ShrinkMin; 2],
        ];
        (d, Atoms::default())
    }

    #[test]
    fn write_data_matches_lmp_byte_for_byte() {
        let dir = tempfile::tempdir().unwrap();
        lmp(dir.path(), &format!("{DECK}write_data lmp.data\n"));
        let (d, a) = state();
        let ours = format_data(0, &d, &a);
        let theirs = std::fs::read_to_string(dir.path().join("lmp.data")).unwrap();
        assert_eq!(ours, theirs);
    }

    #[test]
    fn reads_a_file_written_by_lmp_and_round_trips_it() {
        let dir = tempfile::tempdir().unwrap();
        lmp(dir.path(), &format!("{DECK}write_data lmp.data\n"));
        let path = dir.path().join("lmp.data");
        let f = read(path.to_str().unwrap()).unwrap();
        let (mut d, mut a) = fresh();
        apply(&f, &ReadOptions::default(), &mut d, &mut a).unwrap();
        let (d0, a0) = state();
        assert_eq!((d.lo, d.hi, a.ntypes), (d0.lo, d0.hi, 2));
        assert_eq!(
            (&a.tag, &a.type_, &a.image),
            (&a0.tag, &a0.type_, &a0.image)
        );
        assert_eq!(
            (&a.x, &a.v, &a.omega, &a.radius),
            (&a0.x, &a0.v, &a0.omega, &a0.radius)
        );
        for i in 0..2 {
            // mass -> density -> mass may move by an ulp (lmp's own round trip does the same).
            assert!((a.rmass[i] - a0.rmass[i]).abs() <= 2.0 * f64::EPSILON * a0.rmass[i]);
        }
        // And our own write of what we read is the same text again.
        assert_eq!(
            format_data(0, &d, &a),
            std::fs::read_to_string(&path).unwrap()
        );
    }

    #[test]
    fn lmp_reads_what_we_write() {
        let dir = tempfile::tempdir().unwrap();
        let (d, a) = state();
        write(dir.path().join("ours.data").to_str().unwrap(), 0, &d, &a).unwrap();
        lmp(dir.path(), "units nano\natom_style sphere\nboundary p f m\nread_data ours.data\nwrite_data back.data\n");
        let back = std::fs::read_to_string(dir.path().join("back.data")).unwrap();
        assert_eq!(back, format_data(0, &d, &a));
    }

    #[test]
    fn density_to_mass_is_four_thirds_pi_r_cubed() {
        assert_eq!(mass_from_density(2.0, 3.0), 4.0 * PI / 3.0 * 3.0);
        assert_eq!(mass_from_density(0.0, 7.0), 7.0);
        let m = mass_from_density(5.0, 2.604e-3);
        assert!((m - 0.1704322).abs() < 1e-6, "{m}");
    }

    #[test]
    fn header_comments_images_offsets_and_wrap() {
        let text = "title # ignored\n\n 3 atoms # c\n2 atom types\n0 10 xlo xhi\n0 10 ylo yhi\n0 10 zlo zhi\n\
0 bonds\n\nPair Coeffs # granular\n\n1 a b\n2 c d\n\nAtoms # sphere\n\n1 1 1 2 12.5 1 1 0 0 0\n\
2 2 1 2 5 5 5 1 -1 2\n3 1 0 3 -0.5 9 9 0 0 0  # trailing\n\nVelocities\n\n3 1 2 3 4 5 6\n1 0 0 0 0 0 0\n2 0 0 0 0 0 1\n";
        let f = parse("t.data", text).unwrap();
        assert_eq!(
            f.coeffs,
            vec![(
                "Pair Coeffs".to_string(),
                vec!["1 a b".to_string(), "2 c d".to_string()]
            )]
        );
        let mut d = Domain::default();
        let mut a = Atoms::default();
        apply(&f, &ReadOptions::default(), &mut d, &mut a).unwrap();
        assert_eq!(a.x[0], Vec3::new(2.5, 1.0, 1.0));
        assert_eq!(a.image[0], [1, 0, 0]);
        assert_eq!(a.image[1], [1, -1, 2]);
        assert_eq!((a.x[2].x, a.image[2][0], a.rmass[2]), (9.5, -1, 3.0));
        assert_eq!(a.omega[1].z, 1.0);
        assert_eq!(a.v[a.index_of(3).unwrap()], Vec3::new(1.0, 2.0, 3.0));
        // add append + offset: IDs after the last, types shifted.
        let (path, o) = parse_read_data(&cmd(
            "read_data t.data add append offset 2 0 0 0 0 extra/atom/types 1",
        ))
        .unwrap();
        assert_eq!(path, "t.data");
        apply(&f, &o, &mut d, &mut a).unwrap();
        assert_eq!((a.len(), a.tag[3], a.type_[3], a.ntypes), (6, 4, 3, 5));
        // Without add a second read is refused.
        assert!(apply(&f, &ReadOptions::default(), &mut d, &mut a)
            .unwrap_err()
            .msg
            .contains("add"));
        assert!(parse_read_data(&cmd("read_data f shift 1 2 3"))
            .unwrap_err()
            .msg
            .contains("known:"));
    }

    fn bad(text: &str) -> String {
        let e = parse("bad.data", text).unwrap_err();
        format!("{e}")
    }

    #[test]
    fn corrupt_files_name_file_line_and_expectation() {
        let head = "t\n\n2 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms\n\n";
        let e = bad(&format!("{head}1 1 1 1 0.5 0.5 0.5\n"));
        assert!(
            e.contains("bad.data") && e.contains("end of file") && e.contains("Atoms line 2 of 2"),
            "{e}"
        );
        let e = bad(&format!("{head}1 1 1 1 0.5 0.5\n2 1 1 1 0.5 0.5 0.5\n"));
        assert!(
            e.starts_with("bad.data:11:") && e.contains("expected 7 or 10 values"),
            "{e}"
        );
        let e = bad(&format!("{head}1 1 1 1 0.5 0.5 0.5\n2 1 1 1 0.5 zz 0.5\n"));
        assert!(
            e.starts_with("bad.data:12:") && e.contains("for y, found 'zz'"),
            "{e}"
        );
        let e = bad(&format!("{head}1 1 1 1 0.5 0.5 0.5\n2 3 1 1 0.5 0.5 0.5\n"));
        assert!(e.contains("type 3 outside 1..1"), "{e}");
        let e = bad("t\n\n2 atoms\n9223372036854775807 atom types\n");
        assert!(
            e.starts_with("bad.data:4:") && e.contains("more than the 1000 allowed"),
            "{e}"
        );
        let e = bad(&format!(
            "{head}1 1 1 1 0.5 0.5 0.5 0 0 0\n2 1 1 1 0.5 0.5 0.5\n"
        ));
        assert!(e.contains("image flags must be on all lines"), "{e}");
        let e = bad(&format!("{head}1 1 1 0 0.5 0.5 0.5\n2 1 1 1 0.5 0.5 0.5\n"));
        assert!(e.contains("density must be positive"), "{e}");
        let e = bad("t\n\n2 atoms\n1 atom types\n0 1 xlo xhi\n\nMasses\n\n1 1\n");
        assert!(e.starts_with("bad.data:7:") && e.contains("Masses"), "{e}");
        let e = bad("t\n\n2 atoms\n1 atom tipes\n");
        assert!(
            e.starts_with("bad.data:4:") && e.contains("unknown header line"),
            "{e}"
        );
        let e = bad("t\n\n2 atoms\n1 atom types\n0 0 xy xz yz\n");
        assert!(e.contains("unknown header line"), "{e}");
        let e = bad("t\n\n1 atoms\n1 atom types\n\nAtoms # atomic\n\n1 1 0 0 0\n");
        assert!(e.contains("atom_style 'atomic'"), "{e}");
        let e = bad("t\n\n1 atoms\n1 atom types\n");
        assert!(e.contains("an Atoms section"), "{e}");
        let mut d = Domain::default();
        d.boundary = [[Boundary::Fixed; 2]; 3];
        let f = parse(
            "o.data",
            &format!("{head}1 1 1 1 0.5 0.5 0.5\n2 1 1 1 0.5 1.5 0.5\n"),
        )
        .unwrap();
        let e = apply(&f, &ReadOptions::default(), &mut d, &mut Atoms::default()).unwrap_err();
        assert!(
            e.msg.starts_with("o.data:12:") && e.msg.contains("outside the box in dimension y"),
            "{}",
            e.msg
        );
        assert!(read("/nonexistent/x.data")
            .unwrap_err()
            .msg
            .contains("/nonexistent/x.data"));
    }
}
