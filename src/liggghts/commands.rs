//! LIGGGHTS-only commands: `soft_particles yes|no` and `hard_particles yes|no`, which lift the
//! youngsModulus range check of fix property/global (si: 5e6 <= E <= 1e9 Pa; cgs: 5e7, 1e10).

use crate::error::Result;
use crate::input::words::Command;
use crate::sim::Simulation;

pub const COMMANDS: &[&str] = &["hard_particles", "soft_particles"];

pub fn soft_particles(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    let mut a = cmd.args();
    sim.liggghts.soft_particles = a.yes_no("soft_particles")?;
    a.done()
}

pub fn hard_particles(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    let mut a = cmd.args();
    sim.liggghts.hard_particles = a.yes_no("hard_particles")?;
    a.done()
}
