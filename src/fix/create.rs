//! The fix style table: `fix ID group style args...` to the style's parser.

use super::*;
use crate::error::Result;
use crate::input::words::{unknown, Args, Word};
use crate::sim::Simulation;

/// Styles `create` knows.
pub const STYLES: &[&str] = &[
    "nve/sphere",
    "setforce",
    "freeze",
    "viscous",
    "addforce",
    "aveforce",
    "gravity",
    "halt",
    "move",
    "print",
    "ave/time",
    "wall/gran",
    "wall/gran/region",
    "property/global",
    "check/timestep/gran",
    "mesh/surface",
    "mesh/surface/stress",
    "move/mesh",
    "crack/detect",
    "balance",
    "pour",
    "enforce2d",
    "deform",
    "nph/sphere",
    "particletemplate/sphere",
    "particledistribution/discrete",
    "insert/pack",
    "insert/rate/region",
    "insert/stream",
    "adapt",
];

/// Common head of every fix command: `fix ID group style ...`.
pub struct FixHead<'a> {
    pub id: &'a Word,
    pub group: &'a Word,
    pub group_bit: u32,
    pub style: &'a Word,
}

/// Build a fix from `fix ID group style args...`.
pub fn create(sim: &mut Simulation, head: &FixHead, args: &mut Args) -> Result<Box<dyn Fix>> {
    let id = head.id.text.clone();
    let bit = head.group_bit;
    Ok(match head.style.text.as_str() {
        "nve/sphere" => Box::new(nve_sphere::NveSphere::parse(id, bit, sim, args)?),
        "setforce" => Box::new(setforce::SetForce::parse(id, bit, sim, args)?),
        "freeze" => Box::new(freeze::Freeze::parse(id, bit, args)?),
        "viscous" => Box::new(viscous::Viscous::parse(id, bit, sim, args)?),
        "addforce" => Box::new(addforce::AddForce::parse(id, bit, sim, args)?),
        "aveforce" => Box::new(aveforce::AveForce::parse(id, bit, sim, args)?),
        "gravity" => Box::new(gravity::Gravity::parse(id, bit, sim, args)?),
        "halt" => Box::new(halt::Halt::parse(id, args)?),
        "move" => Box::new(move_fix::Move::parse(id, bit, sim, args)?),
        "print" => Box::new(fix_print::FixPrint::parse(id, sim, args)?),
        "ave/time" => Box::new(ave_time::AveTime::parse(id, sim, args)?),
        // LIGGGHTS syntax: `wall/gran model ...`
        "wall/gran" if args.peek().is_some_and(|w| w.as_str() == "model") => Box::new(
            crate::liggghts::wall::LiggghtsWall::parse(id, bit, sim, args)?,
        ),
        "wall/gran" => Box::new(wall_gran::WallGran::parse(id, bit, sim, args)?),
        "wall/gran/region" => Box::new(wall_region::WallGranRegion::parse(id, bit, sim, args)?),
        "property/global" => Box::new(crate::liggghts::materials::PropertyGlobal::parse(
            id, sim, args,
        )?),
        "check/timestep/gran" => Box::new(crate::liggghts::timestep::CheckTimestepGran::parse(
            id, bit, args,
        )?),
        "mesh/surface" => Box::new(mesh_surface::MeshSurface::parse(id, bit, false, sim, args)?),
        "mesh/surface/stress" => {
            Box::new(mesh_surface::MeshSurface::parse(id, bit, true, sim, args)?)
        }
        "move/mesh" => Box::new(move_mesh::MoveMesh::parse(id, sim, args)?),
        "crack/detect" => Box::new(crack_detect::CrackDetect::parse(id, bit, sim, args)?),
        "balance" => Box::new(balance::Balance::parse(id, args)?),
        "pour" => Box::new(pour::Pour::parse(id, bit, sim, args)?),
        "enforce2d" => Box::new(enforce2d::Enforce2d::parse(id, bit, sim, args)?),
        "deform" => Box::new(deform::Deform::parse(id, bit, sim, args)?),
        "nph/sphere" => Box::new(nh_sphere::NphSphere::parse(id, bit, sim, args)?),
        "particletemplate/sphere" => Box::new(crate::liggghts::templates::ParticleTemplate::parse(
            id, bit, sim, args,
        )?),
        "particledistribution/discrete" => Box::new(
            crate::liggghts::templates::ParticleDistribution::parse(id, bit, sim, args)?,
        ),
        "insert/pack" => Box::new(crate::liggghts::insert_pack::InsertPack::parse(
            id, bit, sim, args,
        )?),
        "insert/rate/region" => Box::new(
            crate::liggghts::insert_pack::InsertPack::parse_rate_region(id, bit, sim, args)?,
        ),
        "insert/stream" => Box::new(crate::liggghts::insert_stream::InsertStream::parse(
            id, bit, sim, args,
        )?),
        "adapt" => Box::new(adapt::Adapt::parse(id, bit, sim, args)?),
        _ => return Err(unknown(head.style, "fix style", STYLES)),
    })
}
