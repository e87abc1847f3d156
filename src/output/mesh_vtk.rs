//! `dump ID group mesh/gran/VTK N file*.vtk values... [mesh-ID]` (= `mesh/vtk`, LIGGGHTS
//! 3.8.0 dump_mesh_vtk): one mesh's triangles and per-triangle values as a legacy VTK file per
//! step, as LIGGGHTS writes it through VTK 9 (`# vtk DataFile Version 5.1`): the nodes of each
//! triangle as its own three points (single precision, `%g`), the triangles as POLYGONS with
//! OFFSETS and CONNECTIVITY, then the values as CELL_DATA fields (`%.11g`), nine numbers a line.
//!
//! Values, written in this order whatever the order given: `stress` (normal_stress_average and
//! shear_stress_average of a mesh/surface/stress mesh), `stresscomponents` (the force on each
//! triangle over its area, "stress", 3 components), `wear` (of `wear finnie`), `owner` (the
//! rank: 0), `area`. LIGGGHTS's other values, several meshes in one file, and `output
//! interpolate|original` are errors. The group is accepted and not used (as LIGGGHTS).

use super::Frame;
use crate::error::{Error, Result};
use crate::input::words::{unknown, Args, Word};
use crate::mesh::surface::MeshState;
use crate::printf::Printf;
use std::fmt::Write;

pub const MODIFY_KEYWORDS: &[&str] = &[];

/// The values csh-dem writes, in LIGGGHTS's order.
const VALUES: &[&str] = &["stress", "stresscomponents", "wear", "owner", "area"];
/// LIGGGHTS's values csh-dem does not write.
const OTHERS: &[&str] = &[
    "id", "vel", "temp", "aedges", "acorners", "index", "nneighs", "liquid", "distaa",
];

pub struct DumpMeshVtk {
    mesh: String,
    /// Which of [`VALUES`] to write.
    values: [bool; 5],
}

impl DumpMeshVtk {
    pub fn parse(fw: &Word, meshes: super::MeshLookup, a: &mut Args) -> Result<DumpMeshVtk> {
        if !fw.text.contains('*') || !fw.text.ends_with(".vtk") {
            return Err(fw.err(
                "dump mesh/gran/VTK writes one legacy VTK file per step: give a name with '*' \
                 ending in .vtk (e.g. post/mesh_*.vtk)",
            ));
        }
        let mut values = [false; 5];
        let mut named = Vec::new();
        while let Some(w) = a.next_word() {
            if let Some(k) = VALUES.iter().position(|v| *v == w.text) {
                values[k] = true;
            } else if w.text == "output" {
                let m = a.choice(
                    "face, interpolate or original",
                    &["face", "interpolate", "original"],
                )?;
                if m.text != "face" {
                    return Err(m.err("csh-dem writes the values per face only (output face)"));
                }
            } else if OTHERS.contains(&w.text.as_str()) {
                return Err(w.err("this dump mesh/gran/VTK value is not written by csh-dem"));
            } else {
                named.extend(meshes(Some(w)).map_err(|_| {
                    let known = [VALUES, &["output"]].concat();
                    unknown(w, "dump mesh/gran/VTK value or fix mesh/surface", &known)
                })?);
            }
        }
        if !values.iter().any(|&v| v) {
            return Err(fw.err("dump mesh/gran/VTK: no value to dump (e.g. stress wear)"));
        }
        let all = if named.is_empty() {
            meshes(None)?
        } else {
            named
        };
        let [mesh] = <[String; 1]>::try_from(all).map_err(|all| {
            fw.err(format!(
                "dump mesh/gran/VTK writes one mesh per file in csh-dem: name one of {all:?}"
            ))
        })?;
        Ok(DumpMeshVtk { mesh, values })
    }

    pub fn modify(&mut self, _kw: &Word, _a: &mut Args) -> Result<bool> {
        Ok(false)
    }

    /// The cell fields: name, components and values (per triangle).
    fn fields(&self, st: &MeshState) -> Result<Vec<(&'static str, usize, Vec<f64>)>> {
        let need = |what: &str| {
            Error::new(format!(
                "dump mesh/gran/VTK {what}: fix '{}' is not a mesh/surface/stress{}",
                self.mesh,
                if what == "wear" {
                    " with wear finnie"
                } else {
                    ""
                }
            ))
        };
        let mesh = &st.mesh;
        let mut out = Vec::new();
        if self.values[0] {
            let l = st.loads.as_ref().ok_or_else(|| need("stress"))?;
            out.push(("normal_stress_average", 1, l.sigma_n.clone()));
            out.push(("shear_stress_average", 1, l.sigma_t.clone()));
        }
        if self.values[1] {
            let l = st.loads.as_ref().ok_or_else(|| need("stresscomponents"))?;
            let per_area = l.f.iter().enumerate().flat_map(|(t, f)| {
                let inv = 1.0 / mesh.area(t);
                [f.x * inv, f.y * inv, f.z * inv]
            });
            out.push(("stress", 3, per_area.collect()));
        }
        if self.values[2] {
            let l = st.loads.as_ref().and_then(|l| l.wear.as_ref());
            let (wear, _) = l.ok_or_else(|| need("wear"))?;
            out.push(("wear", 1, wear.clone()));
        }
        if self.values[3] {
            out.push(("owner", 1, vec![0.0; mesh.len()]));
        }
        if self.values[4] {
            out.push(("area", 1, (0..mesh.len()).map(|t| mesh.area(t)).collect()));
        }
        Ok(out)
    }

    /// The file of one step.
    pub fn format_frame(&self, fr: &Frame) -> Result<Vec<u8>> {
        let st = fr.meshes.get(&self.mesh).ok_or_else(|| {
            Error::new(format!(
                "dump mesh/gran/VTK: fix mesh/surface '{}' was removed",
                self.mesh
            ))
        })?;
        let n = st.mesh.len();
        let mut s = String::from(
            "# vtk DataFile Version 5.1\nGenerated by LIGGGHTS\nASCII\nDATASET POLYDATA\n",
        );
        let _ = writeln!(s, "POINTS {} float", 3 * n);
        let g = Printf::parse("%g").expect("valid format");
        let points = st.mesh.nodes.iter().flatten().flat_map(|p| [p.x, p.y, p.z]);
        lines(&mut s, points, |s, x| g.push_number(s, x as f32 as f64));
        s.push('\n');
        let _ = writeln!(s, "POLYGONS {} {}", n + 1, 3 * n);
        s.push_str("OFFSETS vtktypeint64\n");
        let int = |s: &mut String, k: usize| {
            let _ = write!(s, "{k}");
        };
        lines(&mut s, (0..=n).map(|t| 3 * t), int);
        s.push_str("CONNECTIVITY vtktypeint64\n");
        lines(&mut s, 0..3 * n, int);
        let fields = self.fields(st)?;
        let _ = writeln!(s, "CELL_DATA {n}\nFIELD FieldData {}", fields.len());
        let g11 = Printf::parse("%.11g").expect("valid format");
        for (name, ncomp, values) in fields {
            let kind = if name == "owner" { "int" } else { "double" };
            let _ = writeln!(s, "{name} {ncomp} {n} {kind}");
            lines(&mut s, values, |s, x| g11.push_number(s, x));
        }
        Ok(s.into_bytes())
    }
}

/// VTK's legacy layout of an array: each value followed by a space, nine to a line.
fn lines<T>(
    s: &mut String,
    values: impl IntoIterator<Item = T>,
    mut put: impl FnMut(&mut String, T),
) {
    let mut k = 0;
    for v in values {
        put(s, v);
        s.push(' ');
        k += 1;
        if k % 9 == 0 {
            s.push('\n');
        }
    }
    if k % 9 != 0 {
        s.push('\n');
    }
}
