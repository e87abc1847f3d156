//! `fix ID group wall/gran model hertz|hooke [tangential ...] [cohesion ...]
//! [rolling_friction ...] [settings] primitive type N xplane|yplane|zplane POS |
//! xcylinder|ycylinder|zcylinder R C1 C2 [shear x|y|z V]` (LIGGGHTS 3.8.0 primitive walls).
//!
//! One primitive per fix. A plane at POS acts on spheres on either side of it; a cylinder of
//! radius R about an axis through (C1, C2) (the two other coordinates in x, y, z order) acts on
//! spheres inside or outside. The wall is flat for the contact law (R* = R_i, LIGGGHTS uses no
//! curvature for primitives), m* = m_i, and its material is atom type N: the coefficients are
//! those of the type pair (type of i, N) from fix property/global, resolved at each run start.
//! `shear DIM V` moves a plane's surface at V along DIM (in its own plane), a cylinder's along
//! its axis when DIM is the axis, and otherwise spins the cylinder at V rad/time about its axis
//! (surface velocity V e_axis x rdist, with LIGGGHTS's radial vector: for a ycylinder its x and
//! z parts are swapped, as LIGGGHTS 3.8.0 computes them).
//! `mesh n_meshes N meshes ID1 .. IDN`: the triangle meshes of fix mesh/surface[/stress]
//! (`crate::fix::wall_mesh`), each of its own material type.
//! To add a primitive: a `Primitive` variant, its parsing and its nearest point in `offset`.

use super::materials::Materials;
use super::pair::parse_models;
use crate::contact::{Contact, ContactModel, Law, LigModels, LiggghtsLaw};
use crate::error::{Error, Result};
use crate::fix::mesh_surface::find_mesh;
use crate::fix::wall_mesh::MeshWall;
use crate::fix::Fix;
use crate::input::words::{unknown, Args, Word};
use crate::math::Vec3;
use crate::sim::Simulation;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Primitive {
    Plane {
        dim: usize,
        pos: f64,
    },
    Cylinder {
        axis: usize,
        radius: f64,
        c1: f64,
        c2: f64,
    },
}

const PRIMITIVES: &[&str] = &[
    "xplane",
    "yplane",
    "zplane",
    "xcylinder",
    "ycylinder",
    "zcylinder",
];

impl Primitive {
    /// x_i minus the nearest wall point.
    #[inline]
    fn offset(&self, x: Vec3) -> Vec3 {
        match *self {
            Primitive::Plane { dim, pos } => {
                let mut d = Vec3::ZERO;
                d[dim] = x[dim] - pos;
                d
            }
            Primitive::Cylinder {
                axis,
                radius,
                c1,
                c2,
            } => {
                let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
                let (dy, dz) = (x[a] - c1, x[b] - c2);
                let dist = (dy * dy + dz * dz).sqrt();
                let mut d = Vec3::ZERO;
                if dist == 0.0 {
                    // on the axis: LIGGGHTS reports no direction and no contact
                    d[a] = f64::INFINITY;
                    return d;
                }
                let fact = (dist - radius) / dist;
                d[a] = dy * fact;
                d[b] = dz * fact;
                d
            }
        }
    }
}

pub struct LiggghtsWall {
    id: String,
    group: u32,
    models: LigModels,
    wall_type: usize,
    wall_type_word: Word,
    primitive: Primitive,
    /// Mesh walls (then `primitive` is unused).
    meshes: Vec<MeshWall>,
    mesh_laws: Vec<Vec<ContactModel>>,
    vwall: Vec3,
    /// `shear` of a cylinder about its own axis: spin rate.
    spin: Option<f64>,
    /// One law per particle type against the wall material, resolved at init.
    laws: Vec<ContactModel>,
    nhist: usize,
    history: Vec<f64>,
    setup: bool,
}

fn dim_of(w: &Word) -> Result<usize> {
    match w.as_str() {
        "x" => Ok(0),
        "y" => Ok(1),
        "z" => Ok(2),
        _ => Err(unknown(w, "direction", &["x", "y", "z"])),
    }
}

impl LiggghtsWall {
    pub fn parse(id: String, group: u32, sim: &Simulation, args: &mut Args) -> Result<Self> {
        let models = parse_models(args, sim.domain.dimension)?;
        let w = args.word("'primitive' (or 'mesh')")?;
        match w.as_str() {
            "primitive" => {}
            "mesh" => return Self::parse_mesh(id, group, models, w, sim, args),
            _ => {
                return Err(unknown(
                    w,
                    "fix wall/gran wall kind",
                    &["primitive", "mesh"],
                ))
            }
        }
        let tw = args.word("'type'")?;
        if tw.as_str() != "type" {
            return Err(tw.err("expected 'type N' after 'primitive'"));
        }
        let type_word = args.peek().cloned();
        let wall_type = args.usize("wall material type")?;
        let type_word = type_word.expect("usize consumed a word");
        if wall_type < 1 || wall_type > sim.atoms.ntypes {
            return Err(type_word.err(format!(
                "wall type {wall_type} is outside 1..{} (the atom types carry the materials)",
                sim.atoms.ntypes
            )));
        }
        let pw = args.word("primitive style")?;
        let primitive = match pw.as_str() {
            s @ ("xplane" | "yplane" | "zplane") => Primitive::Plane {
                dim: (s.as_bytes()[0] - b'x') as usize,
                pos: args.f64("plane position")?,
            },
            s @ ("xcylinder" | "ycylinder" | "zcylinder") => Primitive::Cylinder {
                axis: (s.as_bytes()[0] - b'x') as usize,
                radius: args.positive("cylinder radius")?,
                c1: args.f64("first centre coordinate")?,
                c2: args.f64("second centre coordinate")?,
            },
            _ => return Err(unknown(pw, "primitive wall style", PRIMITIVES)),
        };
        let mut vwall = Vec3::ZERO;
        let mut spin = None;
        while let Some(kw) = args.next_keyword() {
            match kw.as_str() {
                "shear" => {
                    let dw = args.word("shear direction")?;
                    let d = dim_of(dw)?;
                    let v = args.f64("shear velocity")?;
                    match primitive {
                        Primitive::Plane { dim, .. } if dim != d => vwall[d] = v,
                        Primitive::Plane { .. } => {
                            return Err(dw.err("a plane cannot shear along its own normal"))
                        }
                        Primitive::Cylinder { axis, .. } if axis == d => vwall[d] = v,
                        Primitive::Cylinder { .. } => spin = Some(v),
                    }
                }
                _ => return Err(unknown(kw, "fix wall/gran keyword", &["shear"])),
            }
        }
        let nhist = models.history_size();
        Ok(LiggghtsWall {
            id,
            group,
            models,
            wall_type,
            wall_type_word: type_word,
            primitive,
            meshes: Vec::new(),
            mesh_laws: Vec::new(),
            vwall,
            spin,
            laws: Vec::new(),
            nhist,
            history: vec![0.0; nhist * sim.atoms.len()],
            setup: false,
        })
    }
}

impl LiggghtsWall {
    /// `mesh n_meshes N meshes ID1 .. IDN` (after the `mesh` word).
    fn parse_mesh(
        id: String,
        group: u32,
        models: LigModels,
        mesh_word: &Word,
        sim: &Simulation,
        args: &mut Args,
    ) -> Result<Self> {
        let kw = args.word("'n_meshes'")?;
        if kw.as_str() != "n_meshes" {
            return Err(kw.err("expected 'n_meshes N' after 'mesh'"));
        }
        let nw = args.peek().cloned();
        let n = args.usize("number of meshes")?;
        if n == 0 {
            return Err(nw
                .expect("usize consumed a word")
                .err("n_meshes must be at least 1"));
        }
        let kw = args.word("'meshes'")?;
        if kw.as_str() != "meshes" {
            return Err(kw.err("expected 'meshes ID1 ...' after 'n_meshes N'"));
        }
        let nhist = models.history_size();
        let mut meshes = Vec::with_capacity(n.min(64));
        for _ in 0..n {
            let w = args.word("mesh fix ID")?;
            let state = find_mesh(sim, w)?;
            meshes.push(MeshWall::new(w.text.clone(), state, nhist));
        }
        if let Some(w) = args.next_word() {
            return Err(unknown(w, "fix wall/gran mesh keyword", &[]));
        }
        Ok(LiggghtsWall {
            id,
            group,
            models,
            wall_type: 1,
            wall_type_word: mesh_word.clone(),
            primitive: Primitive::Plane { dim: 0, pos: 0.0 },
            meshes,
            mesh_laws: Vec::new(),
            vwall: Vec3::ZERO,
            spin: None,
            laws: Vec::new(),
            nhist,
            history: Vec::new(),
            setup: false,
        })
    }

    /// One law per particle type against material `wall_type`.
    fn laws_against(&self, sim: &Simulation, wall_type: usize) -> Result<Vec<ContactModel>> {
        let mat = Materials::gather(sim);
        let c = (1..=sim.atoms.ntypes)
            .map(|t| mat.coeffs(&self.models, t, wall_type, "fix wall/gran"))
            .collect::<Result<Vec<_>>>()
            .map_err(|e| Error::new(format!("fix {}: {e}", self.id)))?;
        Ok(c.into_iter()
            .map(|c| ContactModel {
                law: Law::Liggghts(LiggghtsLaw {
                    models: self.models,
                    c,
                }),
                cutoff: None,
            })
            .collect())
    }
}

impl Fix for LiggghtsWall {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "wall/gran"
    }
    fn init(&mut self, sim: &mut Simulation) -> Result<()> {
        if !self.meshes.is_empty() {
            let types: Vec<usize> = self.meshes.iter().map(|m| m.atom_type()).collect();
            self.mesh_laws = types
                .into_iter()
                .map(|t| self.laws_against(sim, t))
                .collect::<Result<_>>()?;
            return Ok(());
        }
        if self.wall_type > sim.atoms.ntypes {
            return Err(self
                .wall_type_word
                .err("wall type is outside the atom types"));
        }
        self.laws = self.laws_against(sim, self.wall_type)?;
        Ok(())
    }
    fn setup(&mut self, sim: &mut Simulation) -> Result<()> {
        self.setup = true;
        let r = self.post_force(sim);
        self.setup = false;
        r
    }
    fn post_force(&mut self, sim: &mut Simulation) -> Result<()> {
        if !self.meshes.is_empty() {
            for (m, laws) in self.meshes.iter_mut().zip(&self.mesh_laws) {
                m.apply(sim, self.group, laws, self.setup);
            }
            return Ok(());
        }
        let n = sim.atoms.len();
        self.history.resize(self.nhist * n, 0.0);
        let a = &mut sim.atoms;
        for i in 0..n {
            if a.mask[i] & self.group == 0 {
                continue;
            }
            let ri = a.radius[i];
            let dx = self.primitive.offset(a.x[i]);
            let h = &mut self.history[i * self.nhist..(i + 1) * self.nhist];
            if dx.norm2() > ri * ri {
                h.iter_mut().for_each(|s| *s = 0.0);
                continue;
            }
            let vj = match (self.spin, self.primitive) {
                (Some(w), Primitive::Cylinder { axis, c1, c2, .. }) => {
                    let x = a.x[i];
                    let (p, q) = ((axis + 1) % 3, (axis + 2) % 3);
                    let mut rdist = Vec3::ZERO;
                    // LIGGGHTS's chooseCalcRadialDistance: y cylinders get x and z swapped
                    let (sp, sq) = if axis == 1 { (0, 2) } else { (p, q) };
                    rdist[sp] = x[p] - c1;
                    rdist[sq] = x[q] - c2;
                    let mut e = Vec3::ZERO;
                    e[axis] = w;
                    e.cross(rdist)
                }
                _ => self.vwall,
            };
            let c = Contact {
                dx,
                ri,
                rj: 0.0,
                meff: a.rmass[i],
                vi: a.v[i],
                vj,
                omegai: a.omega[i],
                omegaj: Vec3::ZERO,
                dt: sim.dt,
                history_update: !self.setup,
            };
            let cf = self.laws[a.type_[i] - 1].compute_wall(&c, h);
            a.f[i] += cf.f;
            a.torque[i] += cf.torque_i;
        }
        Ok(())
    }
    fn permute(&mut self, order: &[usize]) {
        for m in self.meshes.iter_mut() {
            m.permute(order);
        }
        let nh = self.nhist;
        let old = std::mem::take(&mut self.history);
        self.history = Vec::with_capacity(order.len() * nh);
        for &o in order {
            match old.get(o * nh..(o + 1) * nh) {
                Some(s) => self.history.extend_from_slice(s),
                None => self.history.extend(std::iter::repeat_n(0.0, nh)),
            }
        }
    }
    fn write_restart(&self, _: &Simulation, _: &mut crate::restart::Encoder) -> Result<bool> {
        if self.nhist == 0 && self.meshes.is_empty() {
            return Ok(false);
        }
        Err(Error::new(
            "LIGGGHTS-syntax fix wall/gran: restart files do not hold its contact histories yet",
        ))
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
