//! Thermodynamic output (the settings of `thermo`, `thermo_style`, `thermo_modify`, whose
//! commands are in src/commands/thermo.rs), and the thermo keywords that equal-style variables
//! read. Lines are formatted as LAMMPS 29Sep2021 formats them:
//! integers "%8d", floats "%12.8g", each followed by a space; the header names likewise.

use crate::context::View;
use crate::error::{Error, Result};
use crate::input::words::Word;
use crate::printf::{format_int, format_number};

#[derive(Clone, Debug)]
pub struct Thermo {
    pub every: i64,
    pub keywords: Vec<Word>,
    /// Per-column format overrides (`thermo_modify format N fmt`).
    pub col_format: Vec<Option<String>>,
    pub line_format: Option<Vec<String>>,
    pub int_format: String,
    pub float_format: String,
    /// `thermo_modify norm`; None: LAMMPS's default, yes under `units lj` only ([`Thermo::normed`]).
    pub norm: Option<bool>,
    pub flush: bool,
    /// `run ... start S`: the step `elaplong` counts from (lmp beginstep); None: the run's start.
    pub begin: Option<i64>,
    /// `run ... stop S`: the step `ramp()` ends at (lmp endstep); None: the run's last step.
    pub end: Option<i64>,
    /// `compute_modify thermo_temp dynamic/dof yes`: recount the particles at each evaluation.
    /// Otherwise (LAMMPS's default) the degrees of freedom are counted at each run's setup,
    /// `setup_dof`, and kept while particles are poured in or lost.
    pub temp_dynamic: bool,
    pub setup_dof: f64,
}

impl Thermo {
    /// Whether extensive values are divided by the atom count, as lmp decides at each run.
    pub fn normed(&self, units: &crate::units::Units) -> bool {
        self.norm
            .unwrap_or(units.style == crate::units::UnitStyle::Lj)
    }
}

impl Default for Thermo {
    fn default() -> Self {
        let kw = ["step", "temp", "epair", "emol", "etotal", "press"];
        Thermo {
            every: 0,
            keywords: kw
                .iter()
                .map(|k| Word::new(*k, crate::error::Span::synthetic("thermo_style")))
                .collect(),
            col_format: vec![None; kw.len()],
            line_format: None,
            int_format: "%8d".into(),
            float_format: "%12.8g".into(),
            norm: None,
            flush: false,
            temp_dynamic: false,
            setup_dof: 0.0,
            begin: None,
            end: None,
        }
    }
}

/// Keywords that print as integers.
const INT_KEYWORDS: &[&str] = &["step", "elapsed", "elaplong", "atoms", "nbuild", "ndanger"];

pub const KEYWORDS: &[&str] = &[
    "step",
    "elapsed",
    "elaplong",
    "dt",
    "time",
    "cpu",
    "tpcpu",
    "spcpu",
    "cpuremain",
    "part",
    "atoms",
    "temp",
    "press",
    "pe",
    "ke",
    "etotal",
    "enthalpy",
    "evdwl",
    "ecoul",
    "epair",
    "ebond",
    "eangle",
    "edihed",
    "eimp",
    "emol",
    "elong",
    "etail",
    "vol",
    "density",
    "lx",
    "ly",
    "lz",
    "xlo",
    "xhi",
    "ylo",
    "yhi",
    "zlo",
    "zhi",
    "xy",
    "xz",
    "yz",
    "pxx",
    "pyy",
    "pzz",
    "pxy",
    "pxz",
    "pyz",
    "fmax",
    "fnorm",
    "nbuild",
    "ndanger",
];

/// The header LAMMPS prints for a keyword.
fn header_name(k: &str) -> String {
    let h = match k {
        "step" => "Step",
        "elapsed" => "Elapsed",
        "elaplong" => "Elaplong",
        "dt" => "Dt",
        "time" => "Time",
        "cpu" => "CPU",
        "tpcpu" => "T/CPU",
        "spcpu" => "S/CPU",
        "cpuremain" => "CPULeft",
        "part" => "Part",
        "atoms" => "Atoms",
        "temp" => "Temp",
        "press" => "Press",
        "pe" => "PotEng",
        "ke" => "KinEng",
        "etotal" => "TotEng",
        "enthalpy" => "Enthalpy",
        "evdwl" => "E_vdwl",
        "ecoul" => "E_coul",
        "epair" => "E_pair",
        "ebond" => "E_bond",
        "eangle" => "E_angle",
        "edihed" => "E_dihed",
        "eimp" => "E_impro",
        "emol" => "E_mol",
        "elong" => "E_long",
        "etail" => "E_tail",
        "vol" => "Volume",
        "density" => "Density",
        "lx" => "Lx",
        "ly" => "Ly",
        "lz" => "Lz",
        "xlo" => "Xlo",
        "xhi" => "Xhi",
        "ylo" => "Ylo",
        "yhi" => "Yhi",
        "zlo" => "Zlo",
        "zhi" => "Zhi",
        "xy" => "Xy",
        "xz" => "Xz",
        "yz" => "Yz",
        "pxx" => "Pxx",
        "pyy" => "Pyy",
        "pzz" => "Pzz",
        "pxy" => "Pxy",
        "pxz" => "Pxz",
        "pyz" => "Pyz",
        "fmax" => "Fmax",
        "fnorm" => "Fnorm",
        "nbuild" => "Nbuild",
        "ndanger" => "Ndanger",
        other => other,
    };
    h.to_string()
}

/// Translational kinetic energy sum 1/2 m v^2 over a group.
pub fn kinetic_energy(sim: &View, group: u32) -> f64 {
    let a = &sim.state.atoms;
    let mut ke = 0.0;
    for i in 0..a.len() {
        if a.mask[i] & group != 0 {
            ke += a.rmass[i] * a.v[i].norm2();
        }
    }
    0.5 * sim.state.units.mvv2e * ke
}

/// Degrees of freedom of `compute temp` on a group (dim N - dim for `all`).
pub fn temp_dof(sim: &View, group: u32) -> f64 {
    let n = sim
        .state
        .atoms
        .mask
        .iter()
        .filter(|&&m| m & group != 0)
        .count() as f64;
    let dim = sim.state.domain.dimension as f64;
    (dim * n - dim).max(0.0)
}

/// Degrees of freedom of the thermo temperature (`thermo_temp`), negative with fewer than two
/// particles as in LAMMPS (its `ke` is then -0).
pub fn thermo_dof(sim: &View) -> f64 {
    if sim.thermo.temp_dynamic {
        count_dof(sim)
    } else {
        sim.thermo.setup_dof
    }
}

/// dim N - dim over all particles now.
pub fn count_dof(sim: &View) -> f64 {
    let dim = sim.state.domain.dimension as f64;
    dim * sim.state.atoms.len() as f64 - dim
}

pub fn temperature(sim: &View) -> f64 {
    let dof = thermo_dof(sim);
    if dof <= 0.0 {
        return 0.0;
    }
    2.0 * kinetic_energy(sim, 1) / (dof * sim.state.units.boltz)
}

fn pressure_tensor(sim: &View) -> [f64; 6] {
    // Kinetic part m v v over all particles, virial part from the pair forces.
    let a = &sim.state.atoms;
    let mut k = [0.0; 6];
    for i in 0..a.len() {
        let v = a.v[i];
        let m = a.rmass[i];
        k[0] += m * v.x * v.x;
        k[1] += m * v.y * v.y;
        k[2] += m * v.z * v.z;
        k[3] += m * v.x * v.y;
        k[4] += m * v.x * v.z;
        k[5] += m * v.y * v.z;
    }
    let inv_v = 1.0 / sim.state.domain.volume();
    let mut p = [0.0; 6];
    for c in 0..6 {
        p[c] =
            (k[c] * sim.state.units.mvv2e + sim.state.virial[c]) * inv_v * sim.state.units.nktv2p;
    }
    p
}

fn scalar_pressure(sim: &View) -> f64 {
    let dof = thermo_dof(sim);
    let t = temperature(sim);
    let dim = sim.state.domain.dimension as f64;
    let vir = if sim.state.domain.dimension == 3 {
        sim.state.virial[0] + sim.state.virial[1] + sim.state.virial[2]
    } else {
        sim.state.virial[0] + sim.state.virial[1]
    };
    (dof * sim.state.units.boltz * t + vir) / dim / sim.state.domain.volume()
        * sim.state.units.nktv2p
}

/// The value of a thermo keyword, or None if the name is not one.
pub fn keyword(sim: &View, name: &str) -> Option<Result<f64>> {
    let natoms = sim.state.atoms.len() as f64;
    let normed = sim.thermo.normed(&sim.state.units);
    let norm = |v: f64| {
        if normed && natoms > 0.0 {
            v / natoms
        } else {
            v
        }
    };
    let elapsed = sim.control.run_start.elapsed().as_secs_f64();
    let d = &sim.state.domain;
    let v = match name {
        "step" => sim.state.step as f64,
        "elapsed" => (sim.state.step - sim.control.run_first) as f64,
        "elaplong" => (sim.state.step - sim.thermo.begin.unwrap_or(sim.control.run_first)) as f64,
        "dt" => sim.state.dt,
        "time" => sim.state.time(),
        "cpu" => {
            if sim.state.step == sim.control.run_first {
                0.0
            } else {
                elapsed
            }
        }
        "tpcpu" | "spcpu" => {
            if elapsed > 0.0 && sim.state.step > sim.control.run_first {
                let steps = (sim.state.step - sim.control.run_first) as f64;
                if name == "spcpu" {
                    steps / elapsed
                } else {
                    steps * sim.state.dt / elapsed
                }
            } else {
                0.0
            }
        }
        "cpuremain" => {
            let done = (sim.state.step - sim.control.run_first) as f64;
            let left = (sim.control.run_last - sim.state.step) as f64;
            if done > 0.0 {
                elapsed * left / done
            } else {
                0.0
            }
        }
        "part" => 0.0,
        "atoms" => natoms,
        "temp" => temperature(sim),
        "press" => scalar_pressure(sim),
        "pe" | "evdwl" | "epair" => norm(pair_energy(sim)),
        "ecoul" | "ebond" | "eangle" | "edihed" | "eimp" | "emol" | "elong" | "etail" => norm(0.0),
        "ke" => norm(kinetic_energy_thermo(sim)),
        "etotal" => norm(kinetic_energy_thermo(sim) + pair_energy(sim)),
        "enthalpy" => {
            let e = kinetic_energy_thermo(sim) + pair_energy(sim);
            norm(e)
                + scalar_pressure(sim) * d.volume()
                    / sim.state.units.nktv2p
                    / if normed && natoms > 0.0 { natoms } else { 1.0 }
        }
        "vol" => d.volume(),
        "density" => sim.state.atoms.rmass.iter().sum::<f64>() / d.volume(),
        "lx" => d.hi.x - d.lo.x,
        "ly" => d.hi.y - d.lo.y,
        "lz" => d.hi.z - d.lo.z,
        "xlo" => d.lo.x,
        "xhi" => d.hi.x,
        "ylo" => d.lo.y,
        "yhi" => d.hi.y,
        "zlo" => d.lo.z,
        "zhi" => d.hi.z,
        "xy" => d.xy,
        "xz" => d.xz,
        "yz" => d.yz,
        "pxx" => pressure_tensor(sim)[0],
        "pyy" => pressure_tensor(sim)[1],
        "pzz" => pressure_tensor(sim)[2],
        "pxy" => pressure_tensor(sim)[3],
        "pxz" => pressure_tensor(sim)[4],
        "pyz" => pressure_tensor(sim)[5],
        "fmax" => sim
            .state
            .atoms
            .f
            .iter()
            .map(|f| f.x.abs().max(f.y.abs()).max(f.z.abs()))
            .fold(0.0, f64::max),
        "fnorm" => sim
            .state
            .atoms
            .f
            .iter()
            .map(|f| f.norm2())
            .sum::<f64>()
            .sqrt(),
        "nbuild" => sim.list.builds as f64,
        "ndanger" => 0.0,
        _ => return None,
    };
    Some(Ok(v))
}

/// Thermo `ke`: LAMMPS derives it from thermo_temp (its degrees of freedom counted at run
/// setup); LIGGGHTS (a deck with `atom_style granular`) sums 1/2 m v^2 over all particles, so
/// a pour into an empty box shows its kinetic energy from the first insertion on.
fn kinetic_energy_thermo(sim: &View) -> f64 {
    if sim.state.atom_style.as_deref() == Some("granular") {
        return kinetic_energy(sim, 1);
    }
    0.5 * thermo_dof(sim) * sim.state.units.boltz * temperature(sim)
}

fn value_of(sim: &View, w: &Word) -> Result<f64> {
    if let Some(r) = keyword(sim, &w.text) {
        return r.map_err(|e| e.or_at(&w.span));
    }
    let v = sim.reference_value(w)?;
    // thermo, not variables or fixes, divides an extensive compute by the atom count (lmp)
    let id = w
        .text
        .strip_prefix("c_")
        .map(|r| r.split('[').next().unwrap_or(""));
    let extensive = id
        .and_then(|id| sim.compute(id))
        .is_some_and(|c| c.extensive());
    Ok(
        if extensive && sim.thermo.normed(&sim.state.units) && !sim.state.atoms.is_empty() {
            v / sim.state.atoms.len() as f64
        } else {
            v
        },
    )
}

fn format_value(sim: &View, col: usize, w: &Word, v: f64) -> Result<String> {
    let is_int = INT_KEYWORDS.contains(&w.text.as_str());
    let th = &sim.thermo;
    let fmt = th
        .col_format
        .get(col)
        .cloned()
        .flatten()
        .or_else(|| th.line_format.as_ref().map(|l| l[col].clone()))
        .unwrap_or_else(|| {
            if is_int {
                th.int_format.clone()
            } else {
                th.float_format.clone()
            }
        });
    let s = if is_int {
        format_int(&fmt, v as i64)
    } else {
        format_number(&fmt, v)
    };
    s.map_err(|e| Error::at(&w.span, format!("bad thermo format '{fmt}': {e}")))
}

/// LAMMPS: a fix read by thermo must update on every thermo step (`thermo N`, N a multiple of
/// the fix's global frequency).
fn check_fix_frequencies(sim: &View) -> Result<()> {
    let every = sim.thermo.every;
    for w in &sim.thermo.keywords {
        let Some(rest) = w.text.strip_prefix("f_") else {
            continue;
        };
        let id = rest.split('[').next().unwrap_or("");
        if let Some(f) = sim.fix(id) {
            let freq = f.global_freq();
            if every > 0 && every % freq != 0 {
                return Err(w.err(format!(
                    "thermo every {every} steps and fix '{id}' (computed every {freq} steps) are not computed at compatible times"
                )));
            }
        }
    }
    Ok(())
}

/// Print the header and the first line of a run.
pub fn header_and_first(sim: &View) -> Result<()> {
    check_fix_frequencies(sim)?;
    let mut h = String::new();
    for w in &sim.thermo.keywords {
        h.push_str(&header_name(&w.text));
        h.push(' ');
    }
    sim.screen.line(&h);
    line(sim)
}

/// One thermo line for the current step.
pub fn line(sim: &View) -> Result<()> {
    let mut s = String::new();
    for (col, w) in sim.thermo.keywords.iter().enumerate() {
        let v = value_of(sim, w)?;
        s.push_str(&format_value(sim, col, w, v)?);
        s.push(' ');
    }
    if sim
        .thermo
        .keywords
        .iter()
        .any(|w| w.text == "temp" || w.text == "press")
        && s.contains("nan")
    {
        return Err(Error::new(format!(
            "step {}: thermo output is not a number: the run blew up",
            sim.state.step
        )));
    }
    sim.screen.line(&s);
    if sim.thermo.flush {
        sim.screen.flush();
    }
    Ok(())
}

/// The summary LAMMPS prints after a run.
pub fn finish_run(sim: &View) -> Result<()> {
    let t = sim.control.run_start.elapsed().as_secs_f64();
    let steps = sim.control.run_last - sim.control.run_first;
    let rate = if t > 0.0 {
        steps as f64 * sim.state.atoms.len() as f64 / t
    } else {
        0.0
    };
    sim.screen.line(&format!(
        "Loop time of {} on {} threads for {} steps with {} atoms",
        format_number("%g", t).unwrap_or_default(),
        rayon::current_num_threads(),
        steps,
        sim.state.atoms.len()
    ));
    sim.screen.line(&format!(
        "Performance: {} particle-steps/s, {} neighbor list builds",
        format_number("%.4g", rate).unwrap_or_default(),
        sim.list.builds
    ));
    if crate::parallel::active() {
        let c = crate::parallel::take_comm();
        let g = |v: f64| format_number("%.3g", v).unwrap_or_default();
        let share = |s: f64| g(100.0 * s / t.max(1e-300));
        sim.screen.line(&format!(
            "MPI: {} ranks; pair pass 1 {} s ({} % of the loop); force gather: {} s moving data \
             ({} %, {} MB a step), {} s waiting for the slowest rank ({} %)",
            crate::parallel::size(),
            g(c.pass1),
            share(c.pass1),
            g(c.moving),
            share(c.moving),
            g(c.bytes * 1e-6 / (steps.max(1) as f64)),
            g(c.wait),
            share(c.wait)
        ));
    }
    sim.screen.line("");
    Ok(())
}

/// The pair style's potential energy (table and vdw/hamaker; granular has none).
fn pair_energy(sim: &View) -> f64 {
    sim.pair
        .as_ref()
        .map(|p| p.energy(&sim.state.atoms, sim.list))
        .unwrap_or(0.0)
}
