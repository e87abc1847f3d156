//! `fix ID group mesh/surface file F.stl type T [keywords]` and `mesh/surface/stress` (LIGGGHTS
//! 3.8.0): a triangle mesh wall read from an ASCII or binary STL file, of material type T.
//!
//! Keywords: `scale s`, `move dx dy dz`, `rotate axis ax ay az angle deg` (about the origin;
//! LIGGGHTS converts degrees with pi = 3.14159265, so does csh-dem), applied in the order
//! given; `curvature deg` (0 < deg <= 60: neighbours whose normals differ by less are
//! coplanar, default acos(1 - 1e-5)), `precision p` (node equality, default 1e-8),
//! `curvature_tolerant yes|no`, `verbose yes|no` (accepted), `surface_vel vx vy vz` (a
//! conveyor: the wall velocity along each face, the mesh stays; numbers only, and no
//! move/mesh on such a mesh, which in LIGGGHTS would overwrite it). mesh/surface/stress adds
//! `reference_point x y z` (default the origin, in the manipulated frame; it moves with the
//! mesh) and `stress on|off`, and the global vector f_ID[1..9]: the total force the group's
//! particles exert on the mesh (1-3), its torque about the reference point (4-6), and the
//! reference point (7-9), summed over this step's contacts as LIGGGHTS does. During a run's
//! setup (step 0 output) they still show the previous step's totals (zero at the first run),
//! as LIGGGHTS.
//!
//! The fix registers its mesh in `sim.state.meshes` under its ID (removed at `unfix`): fix
//! move/mesh moves it there and the mesh walls read it there. The topology (active edges and
//! corners, `crate::mesh::trimesh`) is built once at creation.
//! To add a keyword: parse it in `parse` and store it in [`MeshState`].

use crate::context::{Step, View};
use crate::error::Result;
use crate::fix::Fix;
use crate::input::words::Word;
use crate::input::words::{unknown, Args};
use crate::math::Vec3;
use crate::mesh::stress::TriangleLoads;
use crate::mesh::surface::{MeshState, Meshes};
use crate::mesh::trimesh::TriMesh;
use crate::sim::Simulation;

/// LIGGGHTS's degree conversion in fix mesh `rotate` (pi truncated to 9 digits, on purpose).
#[allow(clippy::approx_constant)]
const LIGGGHTS_PI: f64 = 3.14159265;

pub const KEYWORDS: &[&str] = &[
    "scale",
    "move",
    "rotate",
    "curvature",
    "curvature_tolerant",
    "precision",
    "verbose",
    "reference_point",
    "stress",
    "surface_vel",
    "wear",
];

pub struct MeshSurface {
    id: String,
    stress: bool,
}

/// Check that `w` names a registered mesh, or an error naming the mesh fixes that exist.
pub fn find_mesh<'a>(meshes: &'a Meshes, w: &Word) -> Result<&'a MeshState> {
    meshes.get(w.as_str()).ok_or_else(|| {
        let known: Vec<&str> = meshes.ids().collect();
        unknown(w, "fix mesh/surface", &known)
    })
}

/// The mesh of fix `id` while a fix that uses it runs.
pub fn mesh_mut<'a>(meshes: &'a mut Meshes, id: &str) -> Result<&'a mut MeshState> {
    meshes
        .get_mut(id)
        .ok_or_else(|| crate::error::Error::new(format!("fix mesh/surface '{id}' was removed")))
}

impl MeshSurface {
    pub fn parse(
        id: String,
        group: u32,
        stress: bool,
        sim: &mut Simulation,
        args: &mut Args,
    ) -> Result<Self> {
        let fw = args.word("'file'")?;
        if fw.as_str() != "file" {
            return Err(fw.err("expected 'file F.stl' (csh-dem reads STL meshes only)"));
        }
        let pw = args.word("mesh file")?;
        let stl = crate::mesh::stl::read_file(std::path::Path::new(pw.as_str()))
            .map_err(|e| e.or_at(&pw.span))?;
        if stl.triangles.is_empty() {
            return Err(pw.err("the mesh file has no triangles"));
        }
        let tw = args.word("'type'")?;
        if tw.as_str() != "type" {
            return Err(tw.err("expected 'type T' after the mesh file"));
        }
        let ty_word = args.peek().cloned();
        let atom_type = args.usize("mesh material type")?;
        if atom_type < 1 || atom_type > sim.state.atoms.ntypes {
            let w = ty_word.expect("usize consumed a word");
            return Err(w.err(format!(
                "mesh type {atom_type} is outside 1..{} (the atom types carry the materials)",
                sim.state.atoms.ntypes
            )));
        }
        let mut mesh = TriMesh::new(stl.triangles);
        let mut p_ref = Vec3::ZERO;
        let mut surface_vel = None;
        let mut wear = false;
        while let Some(kw) = args.next_keyword() {
            match kw.as_str() {
                "scale" => mesh.scale(args.positive("scale factor")?),
                "move" => {
                    let d = Vec3::new(args.f64("dx")?, args.f64("dy")?, args.f64("dz")?);
                    mesh.translate(d);
                }
                "rotate" => {
                    let a = args.word("'axis'")?;
                    if a.as_str() != "axis" {
                        return Err(a.err("expected 'axis ax ay az angle deg' after 'rotate'"));
                    }
                    let ax = Vec3::new(args.f64("ax")?, args.f64("ay")?, args.f64("az")?);
                    if ax.norm() < 1e-5 {
                        return Err(a.err("illegal magnitude of rotation axis"));
                    }
                    let g = args.word("'angle'")?;
                    if g.as_str() != "angle" {
                        return Err(g.err("expected 'angle deg' after the rotation axis"));
                    }
                    let deg = args.f64("angle")?;
                    mesh.rotate(deg * LIGGGHTS_PI / 180.0, ax / ax.norm(), Vec3::ZERO);
                }
                "curvature" => {
                    let w = args.peek().cloned();
                    let deg = args.f64("curvature")?;
                    if deg <= 0.0 || deg > 60.0 {
                        return Err(w
                            .expect("f64 consumed a word")
                            .err("0 < curvature <= 60 degrees required"));
                    }
                    mesh.curvature = (deg * std::f64::consts::PI / 180.0).cos();
                }
                "precision" => {
                    let w = args.peek().cloned();
                    let p = args.f64("precision")?;
                    if !(0.0..=0.001).contains(&p) {
                        return Err(w
                            .expect("f64 consumed a word")
                            .err("0 < precision < 0.001 required"));
                    }
                    if p > 0.0 {
                        mesh.precision = p;
                    }
                }
                "surface_vel" => {
                    let mut v = Vec3::ZERO;
                    for d in 0..3 {
                        let w = args.peek().cloned();
                        if let Some(w) = w.filter(|w| w.as_str().starts_with("v_")) {
                            return Err(w.err(
                                "surface_vel takes numbers (csh-dem has no v_name belt velocities)",
                            ));
                        }
                        v[d] = args.f64("surface velocity")?;
                    }
                    surface_vel = Some(v);
                }
                "curvature_tolerant" | "verbose" => {
                    args.choice("yes or no", &["yes", "no"])?;
                }
                "reference_point" if stress => {
                    p_ref = Vec3::new(args.f64("x")?, args.f64("y")?, args.f64("z")?);
                }
                "stress" if stress => {
                    args.choice("on or off", &["on", "off"])?;
                }
                "wear" if stress => {
                    wear = args.choice("finnie or off", &["finnie", "off"])?.as_str() == "finnie";
                }
                _ => return Err(unknown(kw, "fix mesh/surface keyword", KEYWORDS)),
            }
        }
        mesh.build_topology(sim.state.domain.lo, sim.state.domain.hi);
        let ntri = mesh.len();
        // after the placement keywords, as LIGGGHTS's initVel at post_create
        if let Some(v) = surface_vel {
            mesh.set_surface_velocity(v);
        }
        sim.state.meshes.insert(
            &id,
            MeshState {
                mesh,
                atom_type,
                group,
                p_ref,
                force: Vec3::ZERO,
                torque: Vec3::ZERO,
                old: [Vec3::ZERO; 2],
                summed: true,
                movers: 0,
                surface_vel: surface_vel.is_some(),
                loads: stress.then(|| TriangleLoads::new(ntri, wear)),
            },
        );
        Ok(MeshSurface { id, stress })
    }
}

impl MeshSurface {
    /// `wear finnie`: k_finnie of the mesh's type with each particle type (none without wear).
    fn k_finnie(&self, sim: &Step) -> Result<Vec<f64>> {
        let s = sim.state.meshes.get(&self.id);
        let Some(s) = s.filter(|s| s.loads.as_ref().is_some_and(|l| l.wear.is_some())) else {
            return Ok(Vec::new());
        };
        let mat = sim.state.material_lookup();
        let caller = format!("fix {} mesh/surface/stress wear finnie", self.id);
        (1..=sim.state.atoms.ntypes)
            .map(|t| mat.per_pair("k_finnie", &caller, s.atom_type, t))
            .collect()
    }
}

impl Fix for MeshSurface {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        if self.stress {
            "mesh/surface/stress"
        } else {
            "mesh/surface"
        }
    }
    /// LIGGGHTS clears the totals in pre_force, which run setup does not call; the
    /// per-triangle forces and wear are cleared (setup_pre_force), and k_finnie read.
    fn setup(&mut self, sim: &mut Step) -> Result<()> {
        let k_finnie = self.k_finnie(sim)?;
        let s = mesh_mut(&mut sim.state.meshes, &self.id)?;
        if let Some(l) = &mut s.loads {
            l.clear_step();
            l.k_finnie = k_finnie;
        }
        Ok(())
    }
    /// Runs before the walls (it is defined before them): this step's totals start at zero.
    fn post_force(&mut self, sim: &mut Step) -> Result<()> {
        let s = mesh_mut(&mut sim.state.meshes, &self.id)?;
        s.old = [s.force, s.torque];
        s.summed = false;
        s.force = Vec3::ZERO;
        s.torque = Vec3::ZERO;
        if let Some(l) = &mut s.loads {
            l.clear_step();
        }
        Ok(())
    }
    /// The step's totals are complete once the walls ran (LIGGGHTS calc_total_force).
    fn final_integrate(&mut self, sim: &mut Step) -> Result<()> {
        let s = mesh_mut(&mut sim.state.meshes, &self.id)?;
        s.summed = true;
        if let Some(l) = &mut s.loads {
            l.finish_step(&s.mesh);
        }
        Ok(())
    }
    fn value(&self, sim: &View, index: &[usize]) -> Option<f64> {
        if !self.stress {
            return None;
        }
        let s = sim.state.meshes.get(&self.id)?;
        let [force, torque] = if s.summed { [s.force, s.torque] } else { s.old };
        match index {
            [i @ 1..=3] => Some(force[i - 1]),
            [i @ 4..=6] => Some(torque[i - 4]),
            [i @ 7..=9] => Some(s.p_ref[i - 7]),
            _ => None,
        }
    }
    fn unfix(&mut self, sim: &mut Step) -> Result<()> {
        sim.state.meshes.remove(&self.id);
        Ok(())
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
