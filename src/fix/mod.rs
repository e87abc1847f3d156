//! Fixes: operations applied during a run at fixed points of the timestep, as in LAMMPS.
//!
//! A fix implements the hooks it needs. The step order (LAMMPS Verlet) is: initial_integrate,
//! neighbor check, force clear, pre_force, pair forces, post_force, final_integrate,
//! end_of_step, output; post_run once the run's last step is output. At run setup, the list
//! is built, `setup_pre_force` is called, forces are computed and `setup` is called (by
//! default: post_force).
//! Hooks get a [`Step`] (the state to change, the other fixes, computes and variables to read);
//! outputs read a [`View`]. To add a fix: write a module with a struct implementing `Fix`, and
//! add its style to `create` (src/fix/create.rs).

use crate::context::{Step, View};
use crate::error::Result;
use crate::input::words::Args;
use std::any::Any;

pub mod adapt;
pub mod addforce;
pub mod ave_time;
pub mod aveforce;
pub mod balance;
pub mod crack_detect;
pub mod create;
pub mod deform;
pub mod enforce2d;
pub mod fix_print;
pub mod freeze;
pub mod gravity;
pub mod group_dynamic;
pub mod halt;
pub mod mesh_surface;
pub mod move_fix;
pub mod move_mesh;
pub mod nh_sphere;
pub mod nve_sphere;
pub mod pour;
pub mod setforce;
pub mod value;
pub mod viscous;
pub mod wall_gran;
pub mod wall_mesh;
pub mod wall_region;

pub trait Fix: Send + Any {
    fn id(&self) -> &str;
    fn style(&self) -> &str;
    /// Called at the start of each run, before forces are computed.
    fn init(&mut self, _sim: &mut Step) -> Result<()> {
        Ok(())
    }
    /// Called once forces are computed at run setup; post_force fixes apply themselves here.
    fn setup(&mut self, sim: &mut Step) -> Result<()> {
        self.post_force(sim)
    }
    /// The step on which this fix needs the neighbor list rebuilt whatever the skin check
    /// says (LAMMPS force_reneighbor and next_reneighbor).
    fn next_reneighbor(&self) -> Option<i64> {
        None
    }
    /// On a step with a neighbor rebuild, before particles are wrapped and binned (LAMMPS
    /// pre_exchange): where particles are inserted.
    fn pre_exchange(&mut self, _sim: &mut Step) -> Result<()> {
        Ok(())
    }
    fn initial_integrate(&mut self, _sim: &mut Step) -> Result<()> {
        Ok(())
    }
    fn post_integrate(&mut self, _sim: &mut Step) -> Result<()> {
        Ok(())
    }
    /// At run setup, after the neighbor build and before the setup forces (LAMMPS
    /// setup_pre_force). Not called in an exact continuation (restart/exact.rs).
    fn setup_pre_force(&mut self, _sim: &mut Step) -> Result<()> {
        Ok(())
    }
    /// After the neighbor check (and rebuild), before the pair forces. A fix that changes
    /// radii here marks the list invalid when it no longer covers the contacts
    /// (`NeighList::covers_contacts`); the step then rebuilds it before the forces.
    fn pre_force(&mut self, _sim: &mut Step) -> Result<()> {
        Ok(())
    }
    fn post_force(&mut self, _sim: &mut Step) -> Result<()> {
        Ok(())
    }
    fn final_integrate(&mut self, _sim: &mut Step) -> Result<()> {
        Ok(())
    }
    fn end_of_step(&mut self, _sim: &mut Step) -> Result<()> {
        Ok(())
    }
    /// After the run's last step and its output (LAMMPS post_run).
    fn post_run(&mut self, _sim: &mut Step) -> Result<()> {
        Ok(())
    }
    /// `reset_timestep`: the step number jumps from `old` to `new` (LIGGGHTS
    /// Fix::reset_timestep); schedules kept as step numbers follow it.
    fn reset_timestep(&mut self, _new: i64, _old: i64) {}
    /// Global scalar (`f_ID`), vector element (`f_ID[i]`, 1-based) or array element.
    fn value(&self, _sim: &View, _index: &[usize]) -> Option<f64> {
        None
    }
    /// Per-atom values (`f_ID` or `f_ID[i]` in dumps and atom-style variables).
    fn per_atom(&self, _sim: &View, _col: Option<usize>) -> Option<Vec<f64>> {
        None
    }
    /// Particles were reordered: new index k holds old index order[k]. Per-atom state follows.
    fn permute(&mut self, _order: &[usize]) {}
    /// The group bit of a `fix freeze` (pair styles treat those particles as infinitely heavy).
    fn freeze_bit(&self) -> Option<u32> {
        None
    }
    /// Steps between updates of the global values (LAMMPS global_freq): readers must sample
    /// on multiples of it.
    fn global_freq(&self) -> i64 {
        1
    }
    /// The deck removes this fix (`unfix`; LAMMPS pre_delete): undo what it set up in shared
    /// state. An error keeps the fix.
    fn unfix(&mut self, _sim: &mut Step) -> Result<()> {
        Ok(())
    }
    /// `fix_modify` keywords.
    fn modify(&mut self, args: &mut Args) -> Result<()> {
        let w = args.word("fix_modify keyword")?;
        Err(w.err(format!(
            "fix {} takes no fix_modify keyword '{}'",
            self.style(),
            w.text
        )))
    }
    /// Restart (`crate::restart`): append the state this fix carries from step to step and the
    /// deck does not re-specify. `Ok(false)`: none (the default). An error: state it cannot
    /// save (write_restart, and a run after read_restart, then stop with that message).
    fn write_restart(
        &self,
        _sim: &View,
        _out: &mut crate::restart::format::Encoder,
    ) -> Result<bool> {
        Ok(false)
    }
    /// Restore what `write_restart` wrote, in the fix the deck re-created after read_restart
    /// (same ID and style), at the first run's setup.
    fn read_restart(
        &mut self,
        _sim: &View,
        inp: &mut crate::restart::format::Decoder,
    ) -> Result<()> {
        Err(inp.error(format!("fix style {} keeps no restart state", self.style())))
    }
    fn as_any(&self) -> &dyn Any;
}
