//! The physical state a deck builds and a run advances: units, the box, the particles, groups,
//! regions, the clock, and the registries the styles share (LIGGGHTS materials, meshes). It
//! knows no style: fixes, computes and the pair style read and change it through the step
//! context (`crate::context`).

use crate::atoms::Atoms;
use crate::domain::Domain;
use crate::error::Result;
use crate::group::Groups;
use crate::input::words::Word;
use crate::mesh::surface::Meshes;
use crate::pair::materials::{Materials, Registry, Settings};
use crate::region::Region;
use crate::units::Units;
use std::time::Instant;

pub struct State {
    pub units: Units,
    pub units_set: bool,
    pub domain: Domain,
    pub atoms: Atoms,
    pub atom_style: Option<String>,
    pub groups: Groups,
    pub regions: Vec<Region>,
    /// `region` commands run so far (numbers each definition).
    pub region_definitions: u64,
    pub lattice: Option<crate::lattice::Lattice>,
    pub dt: f64,
    pub dt_set: bool,
    pub step: i64,
    /// Simulated time at `time_step` (LAMMPS atime/atimestep: time survives dt changes).
    pub time_at: f64,
    pub time_step: i64,
    /// Pair virial sum_i r_i . F_i split into xx yy zz xy xz yz.
    pub virial: [f64; 6],
    /// LIGGGHTS-only settings (soft_particles, hard_particles).
    pub liggghts: Settings,
    /// The material properties the `fix property/global` commands registered.
    pub materials: Registry,
    /// The meshes of the `fix mesh/surface` commands, by fix ID.
    pub meshes: Meshes,
}

/// How the current run is driven: its span, its clocks, and the switches that stop it.
pub struct RunControl {
    /// First and last step of the current run (for thermo `cpuremain`, fixes with start/stop).
    pub run_first: i64,
    pub run_last: i64,
    pub run_start: Instant,
    pub start: Instant,
    /// Set by `-check`: parse and validate every command, but do not run.
    pub check_only: bool,
    /// False while a `run ... pre no` sets up: the run continues the previous one's list.
    pub run_pre: bool,
    /// Whether particles may be lost through fixed boundaries (`thermo_modify lost`).
    pub lost_ok: bool,
    /// Set by `fix halt`: the run in progress ends after this step.
    pub halt_now: bool,
    /// `-skiprun` and `fix halt ... error soft`: later `run` commands do nothing (lmp's timeout).
    pub skip_runs: bool,
}

impl Default for RunControl {
    fn default() -> RunControl {
        RunControl {
            run_first: 0,
            run_last: 0,
            run_start: Instant::now(),
            start: Instant::now(),
            check_only: false,
            run_pre: true,
            lost_ok: false,
            halt_now: false,
            skip_runs: false,
        }
    }
}

impl Default for State {
    fn default() -> State {
        let units = Units::default();
        State {
            units,
            units_set: false,
            domain: Domain::default(),
            atoms: Atoms::default(),
            atom_style: None,
            groups: Groups::default(),
            regions: Vec::new(),
            region_definitions: 0,
            lattice: None,
            dt: units.default_dt,
            dt_set: false,
            step: 0,
            time_at: 0.0,
            time_step: 0,
            virial: [0.0; 6],
            liggghts: Settings::default(),
            materials: Registry::default(),
            meshes: Meshes::default(),
        }
    }
}

impl State {
    /// Simulated time now.
    pub fn time(&self) -> f64 {
        self.time_at + (self.step - self.time_step) as f64 * self.dt
    }

    pub fn group_bit(&self, w: &Word) -> Result<u32> {
        self.groups.bit(&w.text).ok_or_else(|| {
            w.err(format!(
                "unknown group '{}' (known: {})",
                w.text,
                self.groups.names().collect::<Vec<_>>().join(", ")
            ))
        })
    }

    pub fn require_box(&self, w: &Word) -> Result<()> {
        if !self.domain.defined {
            return Err(w.err(format!(
                "'{}' needs a simulation box: use create_box or read_data first",
                w.text
            )));
        }
        Ok(())
    }

    pub fn region_index(&self, w: &Word) -> Result<usize> {
        self.regions
            .iter()
            .position(|r| r.name == w.text)
            .ok_or_else(|| {
                let names: Vec<&str> = self.regions.iter().map(|r| r.name.as_str()).collect();
                w.err(format!(
                    "unknown region '{}' (defined: {})",
                    w.text,
                    names.join(", ")
                ))
            })
    }

    /// The registered materials as the LIGGGHTS laws read them.
    pub fn material_lookup(&self) -> Materials<'_> {
        Materials::new(
            &self.materials,
            self.atoms.ntypes,
            self.units.name,
            self.liggghts,
            self.domain.dimension,
        )
    }

    /// Shrink-wrapped boundaries follow the particles (and the LIGGGHTS meshes).
    pub fn shrink_wrap(&mut self) {
        use crate::domain::Boundary::{Shrink, ShrinkMin};
        let meshes = self.meshes.extent();
        if self.atoms.is_empty() && meshes.is_none() {
            return;
        }
        for d in 0..3 {
            for side in 0..2 {
                let b = self.domain.boundary[d][side];
                if b != Shrink && b != ShrinkMin {
                    continue;
                }
                let ext = if side == 0 {
                    let m = meshes.map_or(f64::INFINITY, |(lo, _)| lo[d]);
                    self.atoms.x.iter().map(|x| x[d]).fold(m, f64::min)
                } else {
                    let m = meshes.map_or(f64::NEG_INFINITY, |(_, hi)| hi[d]);
                    self.atoms.x.iter().map(|x| x[d]).fold(m, f64::max)
                };
                // LAMMPS pads shrink-wrapped bounds by a small fraction of the box as it was
                // defined (set_initial_box), not as it has grown since.
                let initial = self.domain.min_hi[d] - self.domain.min_lo[d];
                let small = 1.0e-4 * initial.abs().max(1e-300);
                if side == 0 {
                    let mut v = ext - small;
                    if b == ShrinkMin {
                        v = v.min(self.domain.min_lo[d]);
                    }
                    self.domain.lo[d] = v;
                } else {
                    let mut v = ext + small;
                    if b == ShrinkMin {
                        v = v.max(self.domain.min_hi[d]);
                    }
                    self.domain.hi[d] = v;
                }
            }
        }
    }
}
