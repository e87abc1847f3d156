//! `fix ID group move/mesh mesh MESH-ID STYLE ...` (LIGGGHTS 3.8.0): prescribed motion of a
//! fix mesh/surface, applied at the start of every step (initial_integrate, before forces).
//!
//! Styles (t is the time since the fix was defined, advanced by dt before each move):
//! - `linear vx vy vz`: nodes += v dt, node velocity v;
//! - `linear/variable v_x v_y v_z`: the same with equal-style variables evaluated each step;
//! - `wiggle amplitude ax ay az period T`: velocity A w cos(w t), w = 2 pi/T, nodes += v dt;
//! - `rotate origin px py pz axis ax ay az period T`: nodes turn by w dt about the (normalised)
//!   axis through the origin, node velocity w axis x (node - origin).
//!
//! Several movers on one mesh add their velocities (the first clears them each step). At run
//! setup the first mover sets the node velocities to zero, as LIGGGHTS does. `unfix` of a mover
//! (LIGGGHTS pre_delete) zeroes the node velocities and unregisters it, so that a mover defined
//! afterwards is the first again (the usual way to reverse an indenter between runs); the mesh
//! keeps its position. Superposed movers are unfixed in reverse order of creation.
//! To add a style: a `Style` variant, its parsing, its step in `initial_integrate`.

use super::mesh_surface::{find_mesh, mesh_mut};
use super::value::ValueArg;
use crate::context::{Step, View};
use crate::error::Result;
use crate::fix::Fix;
use crate::input::words::{unknown, Args};
use crate::math::Vec3;
use crate::sim::Simulation;

const STYLES: &[&str] = &["linear", "linear/variable", "wiggle", "rotate"];

enum Style {
    Linear(Vec3),
    LinearVariable([ValueArg; 3]),
    Wiggle {
        amplitude: Vec3,
        omega: f64,
    },
    Rotate {
        origin: Vec3,
        axis: Vec3,
        omega: f64,
    },
}

pub struct MoveMesh {
    id: String,
    /// The ID of the mesh fix (the mesh is in `sim.state.meshes`).
    mesh: String,
    style: Style,
    first: bool,
    time: f64,
}

fn vec3(args: &mut Args, what: &str) -> Result<Vec3> {
    Ok(Vec3::new(args.f64(what)?, args.f64(what)?, args.f64(what)?))
}

fn keyword(args: &mut Args, kw: &str) -> Result<()> {
    let w = args.word(kw)?;
    if w.as_str() != kw {
        return Err(w.err(format!("expected keyword '{kw}'")));
    }
    Ok(())
}

impl MoveMesh {
    pub fn parse(id: String, sim: &mut Simulation, args: &mut Args) -> Result<Self> {
        keyword(args, "mesh")?;
        let mw = args.word("mesh fix ID")?;
        find_mesh(&sim.state.meshes, mw)?;
        let sw = args.word("move/mesh style")?;
        let style = match sw.as_str() {
            "linear" => Style::Linear(vec3(args, "velocity")?),
            "linear/variable" => {
                let mut v = Vec::new();
                for _ in 0..3 {
                    let w = args.word("v_name")?;
                    if !w.text.starts_with("v_") {
                        return Err(w.err("linear/variable takes three v_name variables"));
                    }
                    v.push(ValueArg::parse(w, "velocity", false)?);
                }
                let [a, b, c]: [ValueArg; 3] = v.try_into().expect("three values");
                Style::LinearVariable([a, b, c])
            }
            "wiggle" => {
                keyword(args, "amplitude")?;
                let amplitude = vec3(args, "amplitude")?;
                keyword(args, "period")?;
                let omega = 2.0 * std::f64::consts::PI / args.positive("period")?;
                Style::Wiggle { amplitude, omega }
            }
            "rotate" => {
                keyword(args, "origin")?;
                let origin = vec3(args, "origin")?;
                keyword(args, "axis")?;
                let aw = args.peek().cloned();
                let axis = vec3(args, "axis")?;
                if axis.norm() == 0.0 {
                    return Err(aw.expect("axis word").err("the rotation axis is zero"));
                }
                keyword(args, "period")?;
                let omega = 2.0 * std::f64::consts::PI / args.positive("period")?;
                Style::Rotate {
                    origin,
                    axis: axis / axis.norm(),
                    omega,
                }
            }
            _ => return Err(unknown(sw, "move/mesh style", STYLES)),
        };
        if let Some(w) = args.next_word() {
            return Err(w.err("unexpected argument after the move/mesh style"));
        }
        let s = mesh_mut(&mut sim.state.meshes, &mw.text)?;
        if s.surface_vel {
            return Err(mw.err(
                "this mesh has a surface_vel (a conveyor): move/mesh would replace its velocity",
            ));
        }
        s.movers += 1;
        let first = s.movers == 1;
        Ok(MoveMesh {
            id,
            mesh: mw.text.clone(),
            style,
            first,
            time: 0.0,
        })
    }
}

impl Fix for MoveMesh {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "move/mesh"
    }
    fn setup(&mut self, sim: &mut Step) -> Result<()> {
        if self.first {
            let s = mesh_mut(&mut sim.state.meshes, &self.mesh)?;
            s.mesh.vel.iter_mut().for_each(|v| *v = [Vec3::ZERO; 3]);
        }
        Ok(())
    }
    fn initial_integrate(&mut self, sim: &mut Step) -> Result<()> {
        let dt = sim.state.dt;
        self.time += dt;
        let lin = match &self.style {
            Style::Linear(v) => Some(*v),
            Style::LinearVariable(a) => {
                let mut v = Vec3::ZERO;
                for (d, x) in a.iter().enumerate() {
                    v[d] = x.scalar(&sim.view())?.unwrap_or(0.0);
                }
                Some(v)
            }
            Style::Wiggle { amplitude, omega } => {
                Some(*amplitude * (omega * (omega * self.time).cos()))
            }
            Style::Rotate { .. } => None,
        };
        let s = mesh_mut(&mut sim.state.meshes, &self.mesh)?;
        if self.first {
            s.mesh.vel.iter_mut().for_each(|v| *v = [Vec3::ZERO; 3]);
        }
        match (lin, &self.style) {
            (Some(v), _) => {
                s.translate(v * dt);
                for n in s.mesh.vel.iter_mut() {
                    for x in n.iter_mut() {
                        *x += v;
                    }
                }
            }
            (
                None,
                Style::Rotate {
                    origin,
                    axis,
                    omega,
                },
            ) => {
                let (origin, axis, omega) = (*origin, *axis, *omega);
                s.rotate(omega * dt, axis, origin);
                let w = axis * omega;
                let st = &mut *s;
                for (n, vel) in st.mesh.nodes.iter().zip(st.mesh.vel.iter_mut()) {
                    for k in 0..3 {
                        vel[k] += w.cross(n[k] - origin);
                    }
                }
            }
            (None, _) => unreachable!("only rotate has no linear velocity"),
        }
        Ok(())
    }
    fn unfix(&mut self, sim: &mut Step) -> Result<()> {
        let s = mesh_mut(&mut sim.state.meshes, &self.mesh)?;
        if self.first && s.movers > 1 {
            return Err(crate::error::Error::new(
                "another fix move/mesh moves the same mesh: superposed move/mesh fixes are \
                 unfixed in reverse order of creation",
            ));
        }
        s.movers -= 1;
        s.mesh.vel.iter_mut().for_each(|v| *v = [Vec3::ZERO; 3]);
        Ok(())
    }
    fn write_restart(&self, _: &View, _: &mut crate::restart::Encoder) -> Result<bool> {
        Err(crate::error::Error::new(
            "fix move/mesh: restart files do not hold moved meshes yet",
        ))
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
