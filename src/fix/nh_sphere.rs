//! `fix ID group nph/sphere iso Pstart Pstop Pdamp [drag D] [pchain N] [ploop N]
//! [mtk yes|no] [dilate all] [fixedpoint x y z] [disc]`: LAMMPS's isenthalpic
//! integrator of finite-size spheres (fix_nh.cpp with fix_nh_sphere.cpp's rotation).
//!
//! The barostat of Martyna, Tobias and Klein with the MTK correction and a Nose-Hoover chain
//! of `pchain` thermostats on the barostat (no thermostat on the particles: nph). Each step, as
//! LAMMPS: the chain half step, the barostat velocity omega_dot from the pressure
//! (`(P - P_target) V / W + mtk_term1 / W`, W = N k T0 / f_p^2), the velocities scaled by
//! exp(-dt/4 (omega_dot + mtk_term2)) twice, the velocity-Verlet kick, the box dilated by
//! exp(dt/2 omega_dot) about `fixedpoint` before and after the drift (all particles remapped in
//! lamda coordinates); mirrored in the second half. In 2d `iso` couples x and y. `aniso`,
//! `tri` and the per-dimension pressures are refused.
//! Pressure and temperature are the fix's own `compute temp/sphere` and `compute pressure` on
//! all particles, as LAMMPS's nph/sphere makes them: translation and rotation (moment 0.4 m r^2),
//! dof = 3 N - 2 in 2d (6 N - 3 in 3d), P = (dof k T + virial) / (dim V); the barostat mass is
//! W = (N + 1) k T0 / f_p^2.

use super::Fix;
use crate::context::{Step, View};
use crate::error::{Error, Result};
use crate::input::words::{unknown, Args};
use crate::math::Vec3;
use crate::sim::Simulation;

const KEYWORDS: &[&str] = &[
    "iso",
    "drag",
    "pchain",
    "ploop",
    "mtk",
    "dilate",
    "fixedpoint",
    "disc",
];

/// LAMMPS's bound on a tilt factor reached in one step (fix_nh.cpp TILTMAX).
const TILTMAX: f64 = 1.5;

pub struct NphSphere {
    id: String,
    group: u32,
    /// Which of x, y, z are barostatted (x, y and in 3d z: `iso`).
    p_flag: [bool; 3],
    p_start: [f64; 3],
    p_stop: [f64; 3],
    p_freq: [f64; 3],
    drag: f64,
    /// Barostat thermostat chain length and its sub-steps (pchain, ploop).
    mpchain: usize,
    nc_pchain: usize,
    mtk: bool,
    fixedpoint: Vec3,
    /// Moment of inertia factor: 0.4 for spheres, 0.5 for `disc`.
    inertia: f64,
    /// Tilt factors scaled with the box (LAMMPS scalexy/xz/yz: on when a tilt is set).
    scale_tilt: [bool; 3],
    // The barostat state, carried from step to step and run to run.
    omega: [f64; 3],
    omega_dot: [f64; 3],
    omega_mass: [f64; 3],
    etap: Vec<f64>,
    /// One extra dummy element, always 0 (the chain's end).
    etap_dot: Vec<f64>,
    etap_dotdot: Vec<f64>,
    etap_mass: Vec<f64>,
    vol0: f64,
    t0: f64,
    // Per-step values.
    t_target: f64,
    t_current: f64,
    tdof: f64,
    p_target: [f64; 3],
    p_hydro: f64,
    p_current: [f64; 3],
    mtk_term2: f64,
    pdrag_factor: f64,
}

impl NphSphere {
    pub fn parse(id: String, group: u32, sim: &Simulation, args: &mut Args) -> Result<Self> {
        let dom = &sim.state.domain;
        let dim = dom.dimension;
        let mut p = [None; 3];
        let (mut drag, mut mpchain, mut nc_pchain, mut mtk) = (0.0, 3, 1, true);
        let mut fixedpoint = (dom.lo + dom.hi) * 0.5;
        let mut inertia = crate::atoms::SPHERE_INERTIA;
        let name = args.command().name.clone();
        while let Some(kw) = args.next_keyword() {
            match kw.as_str() {
                "iso" => {
                    let v = (
                        args.f64("Pstart")?,
                        args.f64("Pstop")?,
                        args.positive("Pdamp")?,
                    );
                    for d in p.iter_mut().take(dim) {
                        *d = Some(v);
                    }
                }
                "aniso" | "tri" | "x" | "y" | "z" | "xy" | "xz" | "yz" | "couple" => {
                    return Err(kw.err(format!(
                        "fix nph/sphere {}: only the iso barostat is supported",
                        kw.text
                    )))
                }
                "drag" => drag = args.non_negative("drag")?,
                "pchain" => mpchain = args.usize("pchain")?,
                "ploop" => nc_pchain = args.usize("ploop")?.max(1),
                "mtk" => mtk = args.yes_no("mtk")?,
                "dilate" => {
                    args.choice("dilate", &["all"])?;
                }
                "fixedpoint" => {
                    fixedpoint = Vec3::new(args.f64("x")?, args.f64("y")?, args.f64("z")?)
                }
                "disc" => {
                    if dim != 2 {
                        return Err(kw.err("fix nph/sphere disc needs a 2d simulation"));
                    }
                    inertia = 0.5;
                }
                "temp" => return Err(kw.err(
                    "fix nph/sphere has no thermostat (temp is for fix npt/sphere, not in csh-dem)",
                )),
                _ => return Err(unknown(kw, "fix nph/sphere keyword", KEYWORDS)),
            }
        }
        if p.iter().all(|d| d.is_none()) {
            return Err(name.err("fix nph/sphere needs a pressure setting (iso)"));
        }
        let mut p_flag = [false; 3];
        let (mut p_start, mut p_stop, mut p_freq) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        for d in 0..3 {
            if let Some((a, b, damp)) = p[d] {
                if !dom.periodic(d) {
                    return Err(name.err(format!(
                        "fix nph/sphere: dimension {} is not periodic",
                        ["x", "y", "z"][d]
                    )));
                }
                p_flag[d] = true;
                (p_start[d], p_stop[d], p_freq[d]) = (a, b, 1.0 / damp);
            }
        }
        // As LAMMPS: a tilt present at creation is scaled with its box length.
        let scale_tilt = [
            dom.periodic(1) && dom.xy != 0.0,
            dim == 3 && dom.periodic(2) && dom.xz != 0.0,
            dim == 3 && dom.periodic(2) && dom.yz != 0.0,
        ];
        Ok(NphSphere {
            id,
            group,
            p_flag,
            p_start,
            p_stop,
            p_freq,
            drag,
            mpchain,
            nc_pchain,
            mtk,
            fixedpoint,
            inertia,
            scale_tilt,
            omega: [0.0; 3],
            omega_dot: [0.0; 3],
            omega_mass: [0.0; 3],
            etap: vec![0.0; mpchain],
            etap_dot: vec![0.0; mpchain + 1],
            etap_dotdot: vec![0.0; mpchain],
            etap_mass: vec![0.0; mpchain],
            vol0: 0.0,
            t0: 0.0,
            t_target: 0.0,
            t_current: 0.0,
            tdof: 0.0,
            p_target: [0.0; 3],
            p_hydro: 0.0,
            p_current: [0.0; 3],
            mtk_term2: 0.0,
            pdrag_factor: 1.0,
        })
    }

    fn pdim(&self) -> f64 {
        self.p_flag.iter().filter(|&&f| f).count() as f64
    }

    /// The fix's compute temp/sphere on all particles: (sum m v^2 + 0.4 m r^2 w^2) mvv2e /
    /// (dof k), in LAMMPS's order of operations.
    fn temperature(&self, sim: &View) -> f64 {
        let a = &sim.state.atoms;
        let mut t = 0.0;
        for i in 0..a.len() {
            let (v, w, m, r) = (a.v[i], a.omega[i], a.rmass[i], a.radius[i]);
            t += (v.x * v.x + v.y * v.y + v.z * v.z) * m;
            t += (w.x * w.x + w.y * w.y + w.z * w.z) * crate::atoms::SPHERE_INERTIA * m * r * r;
        }
        if self.tdof <= 0.0 {
            return 0.0;
        }
        t * (sim.state.units.mvv2e / (self.tdof * sim.state.units.boltz))
    }

    /// Its compute pressure's scalar with temperature `t`, the current pressure of every
    /// barostatted dimension (LAMMPS couple() of iso).
    fn couple(&mut self, sim: &View, t: f64) {
        let d = &sim.state.domain;
        let u = &sim.state.units;
        let vir = sim.state.virial;
        let inv_volume = 1.0 / d.volume();
        let p = if d.dimension == 3 {
            (self.tdof * u.boltz * t + vir[0] + vir[1] + vir[2]) / 3.0 * inv_volume * u.nktv2p
        } else {
            (self.tdof * u.boltz * t + vir[0] + vir[1]) / 2.0 * inv_volume * u.nktv2p
        };
        self.p_current = [p; 3];
    }

    fn compute_press_target(&mut self, sim: &View) {
        let begin = sim.thermo.begin.unwrap_or(sim.control.run_first);
        let end = sim.thermo.end.unwrap_or(sim.control.run_last);
        let mut delta = (sim.state.step - begin) as f64;
        if delta != 0.0 {
            delta /= (end - begin) as f64;
        }
        self.p_hydro = 0.0;
        for d in 0..3 {
            if self.p_flag[d] {
                self.p_target[d] = self.p_start[d] + delta * (self.p_stop[d] - self.p_start[d]);
                self.p_hydro += self.p_target[d];
            }
        }
        self.p_hydro /= self.pdim();
    }

    fn nh_omega_dot(&mut self, sim: &View) {
        let d = &sim.state.domain;
        let volume = d.volume();
        let natoms = sim.state.atoms.len() as f64;
        let dthalf = 0.5 * sim.state.dt;
        let mut mtk_term1 = 0.0;
        if self.mtk {
            mtk_term1 = self.tdof * sim.state.units.boltz * self.t_current;
            mtk_term1 /= self.pdim() * natoms;
        }
        let nktv2p = sim.state.units.nktv2p;
        for i in 0..3 {
            if self.p_flag[i] {
                let f_omega = (self.p_current[i] - self.p_hydro) * volume
                    / (self.omega_mass[i] * nktv2p)
                    + mtk_term1 / self.omega_mass[i];
                self.omega_dot[i] += f_omega * dthalf;
                self.omega_dot[i] *= self.pdrag_factor;
            }
        }
        self.mtk_term2 = 0.0;
        if self.mtk {
            for i in 0..3 {
                if self.p_flag[i] {
                    self.mtk_term2 += self.omega_dot[i];
                }
            }
            self.mtk_term2 /= self.pdim() * natoms;
        }
    }

    /// Half step of the barostat's thermostat chain, scaling omega_dot (LAMMPS
    /// nhc_press_integrate).
    fn nhc_press_integrate(&mut self, sim: &View) {
        let dt = sim.state.dt;
        let (dthalf, dt4, dt8) = (0.5 * dt, 0.25 * dt, 0.125 * dt);
        let kt = sim.state.units.boltz * self.t_target;
        let m = self.mpchain;
        let kinetic = |s: &Self| {
            (0..3)
                .filter(|&i| s.p_flag[i])
                .map(|i| s.omega_mass[i] * s.omega_dot[i] * s.omega_dot[i])
                .fold(0.0, |a, b| a + b)
        };
        let lkt_press = kt;
        self.etap_dotdot[0] = (kinetic(self) - lkt_press) / self.etap_mass[0];
        let ncfac = 1.0 / self.nc_pchain as f64;
        for _ in 0..self.nc_pchain {
            for ich in (1..m).rev() {
                let expfac = (-ncfac * dt8 * self.etap_dot[ich + 1]).exp();
                self.etap_dot[ich] *= expfac;
                self.etap_dot[ich] += self.etap_dotdot[ich] * ncfac * dt4;
                self.etap_dot[ich] *= self.pdrag_factor;
                self.etap_dot[ich] *= expfac;
            }
            let expfac = (-ncfac * dt8 * self.etap_dot[1]).exp();
            self.etap_dot[0] *= expfac;
            self.etap_dot[0] += self.etap_dotdot[0] * ncfac * dt4;
            self.etap_dot[0] *= self.pdrag_factor;
            self.etap_dot[0] *= expfac;
            for ich in 0..m {
                self.etap[ich] += ncfac * dthalf * self.etap_dot[ich];
            }
            let factor_etap = (-ncfac * dthalf * self.etap_dot[0]).exp();
            for i in 0..3 {
                if self.p_flag[i] {
                    self.omega_dot[i] *= factor_etap;
                }
            }
            self.etap_dotdot[0] = (kinetic(self) - lkt_press) / self.etap_mass[0];
            self.etap_dot[0] *= expfac;
            self.etap_dot[0] += self.etap_dotdot[0] * ncfac * dt4;
            self.etap_dot[0] *= expfac;
            for ich in 1..m {
                let expfac = (-ncfac * dt8 * self.etap_dot[ich + 1]).exp();
                self.etap_dot[ich] *= expfac;
                self.etap_dotdot[ich] =
                    (self.etap_mass[ich - 1] * self.etap_dot[ich - 1] * self.etap_dot[ich - 1]
                        - kt)
                        / self.etap_mass[ich];
                self.etap_dot[ich] += self.etap_dotdot[ich] * ncfac * dt4;
                self.etap_dot[ich] *= expfac;
            }
        }
    }

    /// Barostat scaling of the velocities, exp(-dt/4 (omega_dot + mtk_term2)) twice.
    fn nh_v_press(&self, sim: &mut Step) {
        let dt4 = 0.25 * sim.state.dt;
        let factor: [f64; 3] =
            std::array::from_fn(|d| (-dt4 * (self.omega_dot[d] + self.mtk_term2)).exp());
        let a = &mut sim.state.atoms;
        for i in 0..a.len() {
            if a.mask[i] & self.group != 0 {
                let v = &mut a.v[i];
                for _ in 0..2 {
                    v.x *= factor[0];
                    v.y *= factor[1];
                    v.z *= factor[2];
                }
            }
        }
    }

    /// Velocity-Verlet half kick of v and omega (fix_nh_sphere nve_v).
    fn nve_v(&self, sim: &mut Step) {
        let dtf = 0.5 * sim.state.dt;
        let dtfrotate = dtf / self.inertia;
        let a = &mut sim.state.atoms;
        for i in 0..a.len() {
            if a.mask[i] & self.group != 0 {
                let dtfm = dtf / a.rmass[i];
                a.v[i] += a.f[i] * dtfm;
                let dtirotate = dtfrotate / (a.radius[i] * a.radius[i] * a.rmass[i]);
                a.omega[i] += a.torque[i] * dtirotate;
            }
        }
    }

    fn nve_x(&self, sim: &mut Step) {
        let dtv = sim.state.dt;
        let a = &mut sim.state.atoms;
        for i in 0..a.len() {
            if a.mask[i] & self.group != 0 {
                a.x[i] += a.v[i] * dtv;
            }
        }
    }

    /// Dilate the box by half a step of omega_dot about the fixed point, every particle
    /// following in lamda coordinates (LAMMPS remap with dilate all).
    fn remap(&mut self, sim: &mut Step) -> Result<()> {
        let dto = 0.5 * sim.state.dt;
        for i in 0..3 {
            self.omega[i] += dto * self.omega_dot[i];
        }
        let old = sim.state.domain.clone();
        let lamda: Vec<Vec3> = sim.state.atoms.x.iter().map(|&x| old.x2lamda(x)).collect();
        let dom = &mut sim.state.domain;
        for d in 0..3 {
            if !self.p_flag[d] {
                continue;
            }
            let expfac = (dto * self.omega_dot[d]).exp();
            let fp = self.fixedpoint[d];
            dom.lo[d] = (dom.lo[d] - fp) * expfac + fp;
            dom.hi[d] = (dom.hi[d] - fp) * expfac + fp;
            if d == 1 && self.scale_tilt[0] {
                dom.xy *= expfac;
            }
            if d == 2 {
                if self.scale_tilt[1] {
                    dom.xz *= expfac;
                }
                if self.scale_tilt[2] {
                    dom.yz *= expfac;
                }
            }
        }
        let l = dom.length();
        if dom.yz.abs() > TILTMAX * l.y
            || dom.xz.abs() > TILTMAX * l.x
            || dom.xy.abs() > TILTMAX * l.x
        {
            return Err(Error::new(format!(
                "step {}: fix {} tilted the box too far in one step: the periodic cell is too far from equilibrium",
                sim.state.step, self.id
            )));
        }
        let new = dom.clone();
        for (x, s) in sim.state.atoms.x.iter_mut().zip(lamda) {
            *x = new.lamda2x(s);
        }
        Ok(())
    }
}

impl Fix for NphSphere {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "nph/sphere"
    }
    fn init(&mut self, sim: &mut Step) -> Result<()> {
        let dt = sim.state.dt;
        for f in sim.fixes.iter() {
            if let Some(def) = f.as_any().downcast_ref::<super::deform::Deform>() {
                if (0..3).any(|d| self.p_flag[d] && def.controls(d)) {
                    return Err(Error::new(format!(
                        "fix {}: fix nph/sphere and fix deform {} control the same box length",
                        self.id,
                        f.id()
                    )));
                }
            }
        }
        if sim.state.atoms.radius.iter().any(|&r| r <= 0.0) {
            return Err(Error::new(format!(
                "fix {} nph/sphere needs finite-size particles (a radius for each)",
                self.id
            )));
        }
        let p_freq_max = self.p_freq.iter().cloned().fold(0.0, f64::max);
        self.pdrag_factor = 1.0 - (dt * p_freq_max * self.drag / self.nc_pchain as f64);
        if self.vol0 == 0.0 {
            self.vol0 = sim.state.domain.volume();
        }
        // temp/sphere: 3 (2d) or 6 (3d) dof a sphere, less the centre of mass.
        let dim = sim.state.domain.dimension;
        let per = if dim == 2 { 3.0 } else { 6.0 };
        self.tdof = per * sim.state.atoms.len() as f64 - dim as f64;
        Ok(())
    }
    fn setup(&mut self, sim: &mut Step) -> Result<()> {
        let view = sim.view();
        let t = self.temperature(&view);
        // The reference temperature of the barostat masses: the particles' at the first run
        // (1 in lj units, 300 otherwise, if they are at rest).
        if self.t0 == 0.0 {
            self.t0 = t;
            if self.t0 == 0.0 {
                self.t0 = if sim.state.units.name == "lj" {
                    1.0
                } else {
                    300.0
                };
            }
        }
        self.t_target = self.t0;
        self.compute_press_target(&view);
        self.t_current = t;
        self.couple(&view, t);
        let kt = sim.state.units.boltz * self.t_target;
        let nkt = (sim.state.atoms.len() as f64 + 1.0) * kt;
        for i in 0..3 {
            if self.p_flag[i] {
                self.omega_mass[i] = nkt / (self.p_freq[i] * self.p_freq[i]);
            }
        }
        let p_freq_max = self.p_freq.iter().cloned().fold(0.0, f64::max);
        if self.mpchain > 0 {
            for ich in 0..self.mpchain {
                self.etap_mass[ich] = kt / (p_freq_max * p_freq_max);
            }
            for ich in 1..self.mpchain {
                self.etap_dotdot[ich] =
                    (self.etap_mass[ich - 1] * self.etap_dot[ich - 1] * self.etap_dot[ich - 1]
                        - kt)
                        / self.etap_mass[ich];
            }
        }
        Ok(())
    }
    fn initial_integrate(&mut self, sim: &mut Step) -> Result<()> {
        if self.mpchain > 0 {
            self.nhc_press_integrate(&sim.view());
        }
        // The pressure with the kinetic energy of now (the temperature used by the MTK term
        // stays the one of the last final_integrate, as LAMMPS's t_current).
        let view = sim.view();
        let t = self.temperature(&view);
        self.couple(&view, t);
        self.compute_press_target(&view);
        self.nh_omega_dot(&view);
        self.nh_v_press(sim);
        self.nve_v(sim);
        self.remap(sim)?;
        self.nve_x(sim);
        self.remap(sim)
    }
    fn final_integrate(&mut self, sim: &mut Step) -> Result<()> {
        self.nve_v(sim);
        self.nh_v_press(sim);
        let view = sim.view();
        self.t_current = self.temperature(&view);
        self.couple(&view, self.t_current);
        self.nh_omega_dot(&view);
        if self.mpchain > 0 {
            self.nhc_press_integrate(&view);
        }
        Ok(())
    }
    /// LAMMPS's fix nh vector starts with omega and omega_dot (one each for iso).
    fn value(&self, _sim: &View, index: &[usize]) -> Option<f64> {
        match index {
            [1] => Some(self.omega[0]),
            [2] => Some(self.omega_dot[0]),
            _ => None,
        }
    }
    fn write_restart(
        &self,
        _sim: &View,
        _out: &mut crate::restart::format::Encoder,
    ) -> Result<bool> {
        Err(Error::new(format!(
            "fix {} nph/sphere: its barostat state cannot be written to a restart file yet",
            self.id
        )))
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
