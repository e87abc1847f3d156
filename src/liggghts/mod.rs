//! The LIGGGHTS 3.8.0 deck dialect: what LIGGGHTS users' decks need beyond LAMMPS.
//!
//! - `pair_style gran model ...` + `pair_coeff * *` ([`pair`]), a pair sub-style whose laws
//!   are the LIGGGHTS family of `crate::contact` (`liggghts.rs`);
//! - `fix ID all property/global NAME style ...` ([`materials`]): the material properties;
//! - `fix ID group wall/gran model ... primitive type N ...` ([`wall`]);
//! - `fix ID group check/timestep/gran N fr fh` ([`timestep`]);
//! - the commands `soft_particles yes|no` and `hard_particles yes|no` ([`commands`]).
//!
//! `atom_style granular`, `communicate single vel yes`, `neigh_modify delay`, `run N upto`,
//! `fix nve/sphere` and `compute erotate/sphere` are LAMMPS commands csh-dem already has.
//! Materials are resolved at each run start ([`init`], called by the run setup before the pair
//! style initialises): a deck may define fix property/global before or after `pair_style`.
//! To add a LIGGGHTS command or fix: a module here, its row in the command or fix table.

pub mod commands;
pub mod materials;
pub mod pair;
pub mod timestep;
pub mod wall;

use crate::error::Result;
use crate::sim::Simulation;

/// Settings of LIGGGHTS-only commands.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Settings {
    /// `soft_particles yes`: allow youngsModulus below 5e6 Pa (si).
    pub soft_particles: bool,
    /// `hard_particles yes`: allow youngsModulus above 1e9 Pa (si).
    pub hard_particles: bool,
}

/// Resolve the per-type-pair laws of every `pair_style gran` from the property/global fixes.
pub fn init(sim: &mut Simulation) -> Result<()> {
    let Some(mut pair) = sim.pair.take() else {
        return Ok(());
    };
    let r = (|| {
        let mat = materials::Materials::gather(sim);
        for sub in pair.subs.iter_mut() {
            if let crate::pair::SubStyle::Liggghts(g) = sub {
                g.resolve(&mat)?;
            }
        }
        Ok(())
    })();
    sim.pair = Some(pair);
    r
}
