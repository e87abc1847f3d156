//! Output to files: `dump custom` text frames, VTK PolyData frames, and LAMMPS data files.
//!
//! - [`dump`]: `dump ID group custom N file cols...`, its `dump_modify` keywords, `write_dump`.
//! - [`local`]: `dump ID group local N file index c_ID[N] ...`, per-pair rows.
//! - [`vtk`]: `dump ID group vtk N file.vtp [cols...]` (or LIGGGHTS's `custom/vtk`), one .vtp
//!   per frame plus a .pvd index.
//! - [`mesh_stl`]: LIGGGHTS's `dump ID group mesh/stl N file*.stl [meshes]`, the mesh walls'
//!   triangles per step; [`mesh_vtk`]: its `dump mesh/gran/VTK`, one mesh's triangles with
//!   their stress and wear per step, as legacy VTK.
//! - [`dump_file`]: what the three share: `N file`, the `dump_modify` keywords of when and where
//!   (append, delay, every, first, flush, pad) and the one write path (.gz included).
//! - [`data`]: `read_data` / `write_data` for atom_style sphere.
//! - [`columns`]: the per-atom quantities both dump styles can write, by their LAMMPS names.
//!
//! [`Dump`] is what the simulation keeps per `dump` command: the shared [`DumpFile`] and the
//! style. To add a dump style, write a module with `parse`/`modify`/`format_frame`, add a variant
//! to `Style` and its name to [`DUMP_STYLES`].
//!
//! Every writer formats a whole frame into memory and writes it through [`atomic`]: one
//! `write_all` on an unbuffered file for a frame appended to a growing file, a temporary file
//! and a rename for a file written whole (one file per frame, write_data), so a run killed
//! mid-way never leaves half a frame behind.

pub mod atomic;
pub mod columns;
pub mod data;
pub mod dump;
pub mod dump_file;
pub mod frame;
pub mod local;
pub mod mesh_stl;
pub mod mesh_vtk;
pub mod shortest;
pub mod vtk;

use crate::error::Result;
use crate::input::words::{unknown, Args, Command};
pub use columns::ColumnRef;
pub use dump_file::DumpFile;
pub use frame::{no_extra, Frame, GroupLookup};
pub use mesh_stl::{no_meshes, MeshLookup};

pub const DUMP_STYLES: &[&str] = &[
    "custom",
    "local",
    "vtk",
    "custom/vtk",
    "mesh/stl",
    "mesh/gran/VTK",
    "mesh/vtk",
];

/// One `dump` command's writer.
pub struct Dump {
    pub file: DumpFile,
    style: Style,
}

enum Style {
    Custom(dump::DumpCustom),
    Local(local::DumpLocal),
    Vtk(vtk::DumpVtk),
    MeshStl(mesh_stl::DumpMeshStl),
    MeshVtk(mesh_vtk::DumpMeshVtk),
}

impl Dump {
    /// Parse `dump ID group style N file args...`; `meshes` finds the mesh/surface fixes a
    /// mesh/stl dump writes.
    pub fn parse(cmd: &Command, group: GroupLookup, meshes: MeshLookup) -> Result<Dump> {
        let mut a = cmd.args();
        let id = a.str("dump ID")?;
        let g = a.word("group-ID")?;
        let style = a.word("dump style")?;
        if !DUMP_STYLES.contains(&style.text.as_str()) {
            return Err(unknown(style, "dump style", DUMP_STYLES));
        }
        let groupbit = group(g)?;
        // custom/vtk: LIGGGHTS's name for vtk
        let vtk = style.text.ends_with("vtk");
        let mesh = style.text.starts_with("mesh/");
        let (file, fw) = DumpFile::parse(id, &mut a, !vtk && !mesh)?;
        let style = match style.text.as_str() {
            "custom" => Style::Custom(dump::DumpCustom::parse(groupbit, fw, &mut a)?),
            // the computes choose their pairs: the group is accepted, as LAMMPS does
            "local" => Style::Local(local::DumpLocal::parse(fw, &mut a)?),
            "mesh/stl" => Style::MeshStl(mesh_stl::DumpMeshStl::parse(fw, meshes, &mut a)?),
            "mesh/gran/VTK" | "mesh/vtk" => {
                Style::MeshVtk(mesh_vtk::DumpMeshVtk::parse(fw, meshes, &mut a)?)
            }
            _ => Style::Vtk(vtk::DumpVtk::parse(groupbit, fw, &mut a)?),
        };
        a.done()?;
        Ok(Dump { file, style })
    }

    /// `write_dump`'s one-off dump custom: `file cols...`, up to `modify` or the end.
    pub fn custom(id: &str, groupbit: u32, a: &mut Args) -> Result<Dump> {
        let fw = a.word("file")?;
        let file = DumpFile::new(id, 1, fw, true)?;
        let style = Style::Custom(dump::DumpCustom::parse(groupbit, fw, a)?);
        Ok(Dump { file, style })
    }

    pub fn id(&self) -> &str {
        &self.file.id
    }

    /// Apply `dump_modify ID keyword value ...`: `a` is positioned after the ID. Each keyword
    /// goes to the style first, then to the shared ones.
    pub fn modify(&mut self, a: &mut Args) -> Result<()> {
        if a.is_empty() {
            return Err(a.missing("dump_modify keyword"));
        }
        while let Some(kw) = a.next_keyword() {
            let (own, what, known) = match &mut self.style {
                Style::Custom(d) => (d.modify(kw, a)?, "dump custom", dump::MODIFY_KEYWORDS),
                Style::Local(d) => (d.modify(kw, a)?, "dump local", local::MODIFY_KEYWORDS),
                Style::Vtk(d) => (d.modify(kw, a)?, "dump vtk", vtk::MODIFY_KEYWORDS),
                Style::MeshStl(d) => (d.modify(kw, a)?, "dump mesh/stl", mesh_stl::MODIFY_KEYWORDS),
                Style::MeshVtk(d) => {
                    let known = mesh_vtk::MODIFY_KEYWORDS;
                    (d.modify(kw, a)?, "dump mesh/gran/VTK", known)
                }
            };
            if !own && !self.file.modify(kw, a)? {
                let mut all = [dump_file::SHARED_KEYWORDS, known].concat();
                all.sort_unstable();
                return Err(unknown(kw, &format!("dump_modify keyword ({what})"), &all));
            }
        }
        Ok(())
    }

    /// Should a frame be written on this step? (every N, `first yes`, never twice per step.)
    pub fn wants(&self, step: i64) -> bool {
        self.file.sched.wants(step)
    }
    pub fn every(&self) -> i64 {
        self.file.sched.every
    }

    pub fn write(&mut self, fr: &Frame) -> Result<()> {
        let f = &mut self.file;
        match &mut self.style {
            Style::Custom(d) => {
                let starts_file = f.starts_file();
                f.write_text(fr.step, |out, id| d.format_frame(fr, id, starts_file, out))
            }
            Style::Local(d) => f.write_text(fr.step, |out, id| d.format_frame(fr, id, out)),
            Style::Vtk(d) => d.write(fr, f),
            Style::MeshStl(d) => whole_frame(f, fr.step, &d.format_frame(fr)?),
            Style::MeshVtk(d) => whole_frame(f, fr.step, &d.format_frame(fr)?),
        }
    }
}

/// A file per step, written whole (the mesh dumps).
fn whole_frame(f: &mut DumpFile, step: i64, bytes: &[u8]) -> Result<()> {
    f.write_whole(&f.frame_name(step), bytes)?;
    f.sched.written(step);
    Ok(())
}

/// `write_dump group custom file cols... [modify keyword value ...]`: one frame now, unless
/// `write` is false (`-check`).
pub fn write_dump(cmd: &Command, group: GroupLookup, fr: &Frame, write: bool) -> Result<()> {
    let mut a = cmd.args();
    let g = a.word("group-ID")?;
    let groupbit = group(g)?;
    let style = a.word("dump style")?;
    if style.text != "custom" {
        return Err(unknown(style, "write_dump style", &["custom"]));
    }
    let mut d = Dump::custom("write_dump", groupbit, &mut a)?;
    if let Some(m) = a.next_word() {
        debug_assert_eq!(m.text, "modify");
        d.modify(&mut a)?;
    }
    if !write {
        return Ok(());
    }
    d.write(fr)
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
