//! The LIGGGHTS 3.8.0 deck dialect: what LIGGGHTS users' decks need beyond LAMMPS.
//!
//! - `pair_style gran model ...` + `pair_coeff * *` ([`pair`]), a pair sub-style whose laws
//!   are the LIGGGHTS family of `crate::contact` (`liggghts.rs`);
//! - `fix ID all property/global NAME style ...` ([`materials`]): the material properties;
//! - `fix ID group wall/gran model ... primitive type N ...` ([`wall`]);
//! - `fix ID group check/timestep/gran N fr fh` ([`timestep`]);
//! - the commands `soft_particles yes|no` and `hard_particles yes|no` ([`commands`]);
//! - insertion: `fix particletemplate/sphere`, `fix particledistribution/discrete`
//!   ([`templates`]), `fix insert/pack` and `fix insert/rate/region` ([`insert_pack`]) and
//!   `fix insert/stream` through a mesh face ([`insert_stream`]).
//!
//! `atom_style granular`, `communicate single vel yes`, `neigh_modify delay`, `run N upto`,
//! `fix nve/sphere` and `compute erotate/sphere` are LAMMPS commands csh-dem already has.
//! Each fix property/global registers its property in `sim.state.materials`; the pair style resolves
//! its laws from them at each run start (`Pair::init`): a deck may define fix property/global
//! before or after `pair_style`.
//! To add a LIGGGHTS command or fix: a module here, its row in the command or fix table.

pub mod commands;
pub mod insert_pack;
pub mod insert_stream;
pub mod materials;
pub mod pair;
pub mod templates;
pub mod timestep;
pub mod wall;

/// Settings of LIGGGHTS-only commands (soft_particles, hard_particles).
pub use crate::pair::materials::Settings;

#[cfg(test)]
mod tests {
    use crate::input::script::run_str;
    use crate::screen::Screen;
    use crate::sim::Simulation;

    /// A one-type deck in si with a sphere of radius 1 mm, density 2500, at rest or moving.
    fn deck(head: &str, props: &str, pair: &str, tail: &str) -> String {
        format!(
            "atom_style granular\nunits si\n{head}\nregion b block -0.01 0.01 -0.01 0.01 -0.01 0.01\n\
             create_box 1 b\ncreate_atoms 1 single 0 0 0\nset atom 1 diameter 2e-3 density 2500\n\
             {props}\npair_style {pair}\npair_coeff * *\ntimestep 1e-7\nfix i all nve/sphere\n{tail}\n"
        )
    }

    const PROPS: &str = "fix m1 all property/global youngsModulus peratomtype 5e7\n\
        fix m2 all property/global poissonsRatio peratomtype 0.25\n\
        fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5\n\
        fix m4 all property/global coefficientFriction peratomtypepair 1 0.5\n\
        fix m5 all property/global coefficientRollingFriction peratomtypepair 1 0.1";

    fn run(text: &str) -> Result<Simulation, String> {
        let mut sim = Simulation::new(Screen::new(None, false));
        match run_str(&mut sim, "t.in", text) {
            Ok(_) => Ok(sim),
            Err(e) => Err(e.to_string()),
        }
    }

    fn err_of(text: &str) -> String {
        match run(text) {
            Ok(_) => panic!("deck ran, an error was expected:\n{text}"),
            Err(e) => e,
        }
    }

    const HERTZ: &str = "gran model hertz tangential history rolling_friction epsd2";

    #[test]
    fn a_complete_deck_runs() {
        run(&deck("", PROPS, HERTZ, "run 2")).unwrap();
    }

    /// `gran` as a sub-style of hybrid/overlay: the same force as alone (zero adds nothing).
    #[test]
    fn gran_under_hybrid_overlay_gives_the_same_force() {
        let two = "create_atoms 1 single 1.9e-3 0 0\nset atom 2 diameter 2e-3 density 2500\nrun 0";
        let alone = run(&deck("", PROPS, HERTZ, two)).unwrap();
        let text = deck(
            "",
            PROPS,
            &format!("hybrid/overlay {HERTZ} zero 0.004"),
            &format!("pair_coeff * * zero\n{two}"),
        )
        .replace("pair_coeff * *\n", "pair_coeff * * gran\n");
        let hybrid = run(&text).unwrap();
        assert!(alone.state.atoms.f[0].x.abs() > 0.1);
        assert_eq!(alone.state.atoms.f[0], hybrid.state.atoms.f[0]);
    }

    #[test]
    fn compute_modify_dynamic_is_thermo_temps_and_only_yes_elsewhere() {
        // thermo_temp counts its atoms at run setup (LAMMPS's default, `dynamic no`) or at every
        // evaluation (`dynamic yes`); a user temperature always recounts, so `no` is refused there
        for v in ["yes", "no"] {
            let line = format!("compute_modify thermo_temp dynamic {v}");
            run(&deck("", PROPS, HERTZ, &line)).unwrap();
        }
        let e = err_of(&deck(
            "",
            PROPS,
            HERTZ,
            "compute t all temp\ncompute_modify t dynamic no",
        ));
        assert!(e.contains("dynamic yes"), "{e}");
        let e = err_of(&deck("", PROPS, HERTZ, "compute_modify nosuch dynamic yes"));
        assert!(e.contains("unknown compute"), "{e}");
    }

    #[test]
    fn sub_models_out_of_liggghts_order_are_an_error() {
        let e = err_of(&deck(
            "",
            PROPS,
            "gran model hertz tangential history rolling_friction epsd2 cohesion sjkr",
            "",
        ));
        assert!(e.contains("wrong keyword order"), "{e}");
    }

    #[test]
    fn unknown_rolling_model_lists_the_known_ones() {
        let e = err_of(&deck(
            "",
            PROPS,
            "gran model hertz rolling_friction sds",
            "",
        ));
        assert!(e.contains("epsd2") && e.contains("cdt"), "{e}");
    }

    #[test]
    fn stiff_particles_need_hard_particles_yes_as_in_liggghts() {
        let stiff = PROPS.replace("peratomtype 5e7", "peratomtype 5e9");
        let e = err_of(&deck("", &stiff, HERTZ, "run 1"));
        assert!(e.contains("hard_particles yes"), "{e}");
        run(&deck("hard_particles yes", &stiff, HERTZ, "run 1")).unwrap();
        let soft = PROPS.replace("peratomtype 5e7", "peratomtype 1e6");
        let e = err_of(&deck("", &soft, HERTZ, "run 1"));
        assert!(e.contains("soft_particles yes"), "{e}");
        run(&deck("soft_particles yes", &soft, HERTZ, "run 1")).unwrap();
    }

    #[test]
    fn a_missing_material_property_is_named() {
        let props = PROPS.replace(
            "fix m4 all property/global coefficientFriction peratomtypepair 1 0.5\n",
            "",
        );
        let e = err_of(&deck("", &props, HERTZ, "run 1"));
        assert!(e.contains("coefficientFriction"), "{e}");
        let e = err_of(&deck("", PROPS, "gran model hooke", "run 1"));
        assert!(e.contains("characteristicVelocity"), "{e}");
    }

    #[test]
    fn peratomtypepair_must_be_symmetric_and_square() {
        let e = err_of(&deck(
            "",
            "fix m all property/global coefficientFriction peratomtypepair 2 0.1 0.2 0.3 0.1",
            HERTZ,
            "",
        ));
        assert!(e.contains("symmetric"), "{e}");
        let e = err_of(&deck(
            "",
            "fix m all property/global coefficientFriction peratomtypepair 2 0.1 0.2 0.2",
            HERTZ,
            "",
        ));
        assert!(e.contains("nCols"), "{e}");
    }

    #[test]
    fn mesh_walls_name_the_known_mesh_fixes() {
        let e = err_of(&deck(
            "",
            PROPS,
            HERTZ,
            "fix w all wall/gran model hertz tangential history mesh n_meshes 1 meshes cad",
        ));
        assert!(e.contains("unknown fix mesh/surface"), "{e}");
    }

    #[test]
    fn property_global_values_are_f_references() {
        let sim = run(&deck(
            "",
            &format!(
                "{PROPS}\nfix c all property/global cohesionEnergyDensity peratomtypepair 1 7e4"
            ),
            HERTZ,
            "variable a equal f_c[1][1]\nvariable b equal f_m1[1]",
        ))
        .unwrap();
        let f = sim.fix("c").unwrap();
        assert_eq!(f.value(&sim.view(), &[1, 1]), Some(7e4));
        assert_eq!(sim.fix("m1").unwrap().value(&sim.view(), &[1]), Some(5e7));
    }

    /// fix check/timestep/gran against the closed forms of its Rayleigh and Hertz times.
    #[test]
    fn check_timestep_gran_fractions_are_dt_over_rayleigh_and_hertz_times() {
        let sim = run(&deck(
            "",
            PROPS,
            HERTZ,
            "velocity all set 0.5 0 0\nfix ts all check/timestep/gran 2 0.5 0.5\nrun 4",
        ))
        .unwrap();
        let f = sim.fix("ts").unwrap();
        let pi = std::f64::consts::PI;
        let (r, rho, e, nu, dt) = (1e-3f64, 2500.0f64, 5e7f64, 0.25f64, 1e-7f64);
        let g = e / (2.0 * (1.0 + nu));
        let t_r = pi * r * (rho / g).sqrt() / (0.1631 * nu + 0.8766);
        let m = 4.0 / 3.0 * pi * r.powi(3) * rho;
        let ystar = 1.0 / (2.0 * (1.0 - nu * nu) / e);
        let t_h = 2.87 * (m * m / (r / 2.0 * ystar * ystar * 1.0)).powf(0.2);
        let fr = f.value(&sim.view(), &[1]).unwrap();
        let fh = f.value(&sim.view(), &[2]).unwrap();
        assert!((fr - dt / t_r).abs() < 1e-12 * fr, "{fr} {}", dt / t_r);
        assert!((fh - dt / t_h).abs() < 1e-12 * fh, "{fh} {}", dt / t_h);
    }
}
