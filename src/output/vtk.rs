//! `dump ID group vtk N file.vtp [col ...]`: VTK XML PolyData, one `.vtp` file per frame, and a
//! `.pvd` collection listing every frame with its simulated time (what ParaView opens).
//!
//! File names: with a `*` in the name, `*` becomes the step (`dump_modify pad` applies) and the
//! collection is the name without the `*` (and a separator before it) with extension `.pvd`:
//! `out/p.*.vtp` -> `out/p.120.vtp` ... and `out/p.pvd`. Without a `*`, frames are named
//! `stem_STEP.vtp` and the collection `stem.pvd`. Both are written to a temporary file and renamed,
//! so a reader (or a killed run) never sees a half-written frame or an invalid collection.
//!
//! Every point carries the arrays id, type, radius, velocity, force, omega, torque; extra columns
//! (any `dump custom` column name, `c_ID`, `f_ID[i]`, `v_name`, ...) become scalar Float64 arrays.
//! Data are ASCII, doubles in shortest round-trip form. To add a default array, extend `vectors`.

use super::atomic::write_file_or;
use super::columns::Column;
use super::dump::fetch_ref;
use super::{check_file_name, frame_name, push_shortest, Frame, GroupLookup, Schedule};
use crate::error::Result;
use crate::input::words::{unknown, Args, Command, Word};
use crate::math::Vec3;
use std::fmt::Write as _;
use std::path::Path;

pub const MODIFY_KEYWORDS: &[&str] = &["delay", "every", "first", "flush", "pad"];

pub struct DumpVtk {
    pub id: String,
    pub groupbit: u32,
    pub sched: Schedule,
    pub file: String,
    pub pad: usize,
    pub extra: Vec<(Column, String)>,
    /// (time, frame file name relative to the collection) of every frame written so far.
    pub frames: Vec<(f64, String)>,
}

impl DumpVtk {
    pub fn parse(cmd: &Command, group: GroupLookup) -> Result<DumpVtk> {
        let mut a = cmd.args();
        let id = a.str("dump ID")?.to_string();
        let groupbit = group(a.word("group-ID")?)?;
        a.word("dump style")?;
        let nw = a.peek().cloned();
        let every = a.i64("N")?;
        if every <= 0 {
            return Err(nw.unwrap().err("dump frequency N must be > 0"));
        }
        let fw = a.word("file")?;
        check_file_name(fw)?;
        if !fw.text.ends_with(".vtp") {
            return Err(fw.err(format!(
                "dump vtk writes PolyData: the file name must end in .vtp, found '{}'",
                fw.text
            )));
        }
        let mut extra = Vec::new();
        for w in a.rest() {
            extra.push((Column::parse(w)?, w.text.clone()));
        }
        Ok(DumpVtk {
            id,
            groupbit,
            sched: Schedule::new(every),
            file: fw.text.clone(),
            pad: 0,
            extra,
            frames: Vec::new(),
        })
    }

    pub fn modify(&mut self, a: &mut Args) -> Result<()> {
        if a.is_empty() {
            return Err(a.missing("dump_modify keyword"));
        }
        while let Some(kw) = a.next_keyword() {
            match kw.text.as_str() {
                "first" => self.sched.first = a.yes_no("first")?,
                "flush" => {
                    a.yes_no("flush")?;
                }
                "delay" => self.sched.delay = a.i64("Dstep")?,
                "every" => {
                    let w = a.peek().cloned();
                    let n = a.i64("every N")?;
                    if n <= 0 {
                        return Err(w.unwrap().err("dump_modify every N must be > 0"));
                    }
                    self.sched.every = n;
                }
                "pad" => self.pad = a.usize("pad Nchar")?,
                _ => {
                    return Err(unknown(
                        kw,
                        "dump_modify keyword for dump vtk",
                        MODIFY_KEYWORDS,
                    ))
                }
            }
        }
        Ok(())
    }

    /// Frame file name and collection file name for a step.
    pub fn names(&self, step: i64) -> (String, String) {
        let stem = self.file.strip_suffix(".vtp").unwrap_or(&self.file);
        if self.file.contains('*') {
            let (pre, post) = stem.split_once('*').unwrap();
            let pre = pre.trim_end_matches(['.', '_', '-']);
            let base = if pre.is_empty() || pre.ends_with('/') {
                format!("{pre}dump")
            } else {
                pre.to_string()
            };
            (
                frame_name(&self.file, step, self.pad),
                format!("{base}{post}.pvd"),
            )
        } else {
            (
                format!("{stem}_{step:0w$}.vtp", w = self.pad),
                format!("{stem}.pvd"),
            )
        }
    }

    pub fn write(&mut self, fr: &Frame) -> Result<()> {
        let (frame, pvd) = self.names(fr.step);
        let text = self.format_frame(fr)?;
        write_file_or(
            Path::new(&frame),
            text.as_bytes(),
            &format!("dump {}", self.id),
        )?;
        let rel = Path::new(&frame)
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or(frame.clone());
        self.frames.push((fr.time, rel));
        write_file_or(
            Path::new(&pvd),
            self.collection().as_bytes(),
            &format!("dump {}", self.id),
        )?;
        self.sched.written(fr.step);
        Ok(())
    }

    /// The `.pvd` text listing all frames so far.
    pub fn collection(&self) -> String {
        let mut s = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
        );
        for (t, f) in &self.frames {
            s.push_str("    <DataSet timestep=\"");
            push_shortest(&mut s, *t);
            let _ = writeln!(s, "\" group=\"\" part=\"0\" file=\"{}\"/>", xml_escape(f));
        }
        s.push_str("  </Collection>\n</VTKFile>\n");
        s
    }

    /// One frame as VTK XML PolyData text.
    pub fn format_frame(&self, fr: &Frame) -> Result<String> {
        let atoms = fr.atoms;
        let sel: Vec<usize> = (0..atoms.len())
            .filter(|&i| atoms.mask[i] & self.groupbit != 0)
            .collect();
        let n = sel.len();
        let mut s = String::with_capacity(200 + n * 200);
        let _ = write!(
            s,
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <PolyData>\n    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n"
        );
        open_array(&mut s, "Int64", "id", 1);
        for &i in &sel {
            let _ = write!(s, "{} ", atoms.tag[i]);
        }
        close_array(&mut s);
        open_array(&mut s, "Int32", "type", 1);
        for &i in &sel {
            let _ = write!(s, "{} ", atoms.type_[i]);
        }
        close_array(&mut s);
        open_array(&mut s, "Float64", "radius", 1);
        for &i in &sel {
            push_shortest(&mut s, atoms.radius[i]);
            s.push(' ');
        }
        close_array(&mut s);
        let vectors: [(&str, &[Vec3]); 4] = [
            ("velocity", &atoms.v),
            ("force", &atoms.f),
            ("omega", &atoms.omega),
            ("torque", &atoms.torque),
        ];
        for (name, v) in vectors {
            vec_array(&mut s, name, sel.iter().map(|&i| v[i]));
        }
        for (col, name) in &self.extra {
            let vals: Vec<f64> = match col {
                Column::Attr(a) => sel
                    .iter()
                    .map(|&i| Column::attr_value(*a, i, fr.domain, atoms))
                    .collect(),
                Column::Ref(r) => {
                    let all = fetch_ref(r, fr)?;
                    sel.iter().map(|&i| all[i]).collect()
                }
            };
            open_array(&mut s, "Float64", &xml_escape(name), 1);
            for v in vals {
                push_shortest(&mut s, v);
                s.push(' ');
            }
            close_array(&mut s);
        }
        s.push_str("      </PointData>\n      <Points>\n");
        vec_array(&mut s, "Points", sel.iter().map(|&i| atoms.x[i]));
        s.push_str("      </Points>\n      <Verts>\n");
        open_array(&mut s, "Int64", "connectivity", 1);
        for k in 0..n {
            let _ = write!(s, "{k} ");
        }
        close_array(&mut s);
        open_array(&mut s, "Int64", "offsets", 1);
        for k in 1..=n {
            let _ = write!(s, "{k} ");
        }
        close_array(&mut s);
        s.push_str("      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
        Ok(s)
    }
}

fn open_array(s: &mut String, ty: &str, name: &str, ncomp: usize) {
    let _ = write!(s, "        <DataArray type=\"{ty}\" Name=\"{name}\"");
    if ncomp > 1 {
        let _ = write!(s, " NumberOfComponents=\"{ncomp}\"");
    }
    s.push_str(" format=\"ascii\">\n          ");
}

fn close_array(s: &mut String) {
    s.push_str("\n        </DataArray>\n");
}

fn vec_array(s: &mut String, name: &str, it: impl Iterator<Item = Vec3>) {
    open_array(s, "Float64", name, 3);
    for v in it {
        for d in 0..3 {
            push_shortest(s, v[d]);
            s.push(' ');
        }
    }
    close_array(s);
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Words as a `Command` named `dump`, for tests and callers holding bare words.
pub fn dump_command(words: &[Word]) -> Command {
    super::dump::as_command("dump", words)
}

#[cfg(test)]
#[allow(clippy::field_reassign_with_default)]
mod tests {
    use super::super::testutil::cmd;
    use super::super::{Dump, Frame};
    use super::*;
    use crate::atoms::Atoms;
    use crate::domain::Domain;
    use crate::error::Result;
    use crate::output::ColumnRef;

    fn groups(w: &Word) -> Result<u32> {
        match w.text.as_str() {
            "all" => Ok(1),
            "odd" => Ok(2),
            _ => Err(w.err("no such group")),
        }
    }

    /// Check a .vtp/.pvd pair with Python's XML parser: well-formed, counts and lengths right.
    const CHECK: &str = r#"
import sys, xml.etree.ElementTree as ET
pvd = ET.parse(sys.argv[1]).getroot()
sets = pvd.findall('./Collection/DataSet')
assert [float(s.get('timestep')) for s in sets] == [float(t) for t in sys.argv[2].split(',')], sets
import os
for s in sets:
    root = ET.parse(os.path.join(os.path.dirname(sys.argv[1]), s.get('file'))).getroot()
    assert root.get('type') == 'PolyData'
    piece = root.find('./PolyData/Piece')
    n = int(piece.get('NumberOfPoints'))
    assert n == int(sys.argv[3]), n
    names = []
    for a in root.iter('DataArray'):
        k = int(a.get('NumberOfComponents', '1'))
        vals = a.text.split()
        names.append(a.get('Name'))
        assert len(vals) == n * k, (a.get('Name'), len(vals), n, k)
        [float(v) for v in vals]
    assert names == sys.argv[4].split(','), names
print('ok')
"#;

    #[test]
    fn vtp_frames_and_pvd_collection_are_valid_vtk_xml() {
        let dir = tempfile::tempdir().unwrap();
        let base = dir.path().join("p.*.vtp");
        let mut dump = Dump::parse(
            &cmd(&format!("dump v odd vtk 2 {} c_ke x", base.display())),
            &groups,
        )
        .unwrap();
        let mut a = Atoms::default();
        for k in 0..5 {
            let i = a.push(k + 1, 1, Vec3::new(k as f64, 0.5, 1e-9), 2.5, 1.0);
            a.v[i] = Vec3::new(1.0, -2.0, 3.0e-300);
            if k % 2 == 0 {
                a.mask[i] |= 2;
            }
        }
        let d = Domain::default();
        let extra = |_: &ColumnRef| -> Result<Vec<f64>> { Ok(vec![0.25; 5]) };
        for step in 0..5 {
            if dump.wants(step) {
                let fr = Frame {
                    step,
                    time: step as f64 * 0.5,
                    units: "nano",
                    domain: &d,
                    atoms: &a,
                    extra: &extra,
                };
                dump.write(&fr).unwrap();
            }
        }
        let pvd = dir.path().join("p.pvd");
        assert!(dir.path().join("p.4.vtp").exists() && !dir.path().join("p.4.vtp.tmp").exists());
        let out = std::process::Command::new("python3")
            .args([
                "-c",
                CHECK,
                pvd.to_str().unwrap(),
                "0,1,2",
                "3",
                "id,type,radius,velocity,force,omega,torque,c_ke,x,Points,connectivity,offsets",
            ])
            .output()
            .expect("python3 needed to validate the XML");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let frame = std::fs::read_to_string(dir.path().join("p.2.vtp")).unwrap();
        assert!(frame.contains("\n          1 3 5 \n"), "ids of the group");
        assert!(
            frame.contains("0 0.5 1e-09 2 0.5 1e-09 4 0.5 1e-09"),
            "points at full precision"
        );
    }

    #[test]
    fn names_without_star_and_errors() {
        let d = DumpVtk::parse(&cmd("dump v all vtk 10 out/run.vtp"), &groups).unwrap();
        assert_eq!(
            d.names(30),
            ("out/run_30.vtp".to_string(), "out/run.pvd".to_string())
        );
        let d = DumpVtk::parse(&cmd("dump v all vtk 10 out/*.vtp"), &groups).unwrap();
        assert_eq!(
            d.names(30),
            ("out/30.vtp".to_string(), "out/dump.pvd".to_string())
        );
        let e = |l: &str| DumpVtk::parse(&cmd(l), &groups).err().unwrap().msg;
        assert!(e("dump v all vtk 10 out.vtk").contains(".vtp"));
        assert!(e("dump v all vtk 10 out.vtp.gz").contains("compressed"));
        assert!(e("dump v all vtk 10 o.vtp nope").contains("known:"));
    }
}
