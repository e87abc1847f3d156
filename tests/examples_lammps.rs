//! The granular examples of the Debian package lammps-examples, run unchanged in lmp and
//! csh-dem (the quick ones; the long ones are tests/examples_lammps_slow.rs), and fix pour's
//! insertions against lmp on the examples' own settings (reference/pour_insert.in).
//! Agreement measured (docs/reference-codes.md, "The reference codes' examples"):
//! insertions byte-identical; pour/in.pour.2d thermo identical to the printed digits until
//! step 8000 of 25000, then chaotic.

mod common;
use common::examples::{history_error, identical_until, rel, run_both, same_insertions_and_mass};
use common::{csh_dem, deck, lmp, out_dir};

/// The same seed inserts the same particles: positions, radii, masses and velocities in the
/// dumps of the first and the second insertion are byte-identical to lmp's, for the 2d
/// block, 3d block and z-cylinder (two fixes, diam range, dens range) settings.
#[test]
fn fix_pour_inserts_what_lmp_inserts() {
    for case in ["2d", "block", "cylinder"] {
        let dir = out_dir(&format!("pour_insert_{case}"));
        let (ld, cd) = (dir.join("lmp"), dir.join("csh"));
        std::fs::create_dir_all(&ld).unwrap();
        std::fs::create_dir_all(&cd).unwrap();
        let vars = [("case", case)];
        lmp(&deck("pour_insert.in"), &vars, &ld, 1, "lmp");
        csh_dem(&deck("pour_insert.in"), &vars, &cd, "csh");
        for which in ["first", "second"] {
            let name = format!("dump.pour_{case}.{which}");
            let l = std::fs::read_to_string(ld.join(&name)).unwrap();
            let c = std::fs::read_to_string(cd.join(&name)).unwrap();
            let n = l.lines().nth(3).unwrap().to_string();
            assert!(l == c, "{name}: csh-dem's insertion differs from lmp's");
            println!("{case} {which} insertion: {n} particles, byte-identical");
        }
    }
}

/// pour/in.pour.2d (1000 spheres poured in 2d, 25,000 steps): every printed thermo value
/// identical to lmp's until the pour turns chaotic (step 8000), the same insertion counts
/// throughout, kinetic energy within 3 % of its peak at every step and the final bed within
/// 1 % in mass and 3 % in height.
#[test]
fn pour_2d_runs_and_agrees_with_lmp() {
    let pair = run_both("example_pour_2d", "pour/in.pour.2d");
    let (until, _) = identical_until(&pair);
    assert!(until >= 8000.0, "thermo identical only until step {until}");
    let ke = history_error(&pair, "KinEng");
    let rot = history_error(&pair, "c_1");
    println!("KinEng history within {ke:.3e} of its peak, c_1 within {rot:.3e}");
    assert!(ke < 0.03, "kinetic energy history {ke:.3e} of its peak");
    let (l, c) = same_insertions_and_mass(&pair, 1);
    assert!(rel(l.mean_height, c.mean_height) < 0.03);
    assert!(rel(l.top, c.top) < 0.03);
}

/// granregion/in.granregion.box (100 spheres poured into a box that then rotates about z and
/// about (1,1,1), 25,000 steps): same insertion counts, final bed within 1 % in mass.
#[test]
fn granregion_box_runs_and_agrees_with_lmp() {
    let pair = run_both("example_granregion_box", "granregion/in.granregion.box");
    same_insertions_and_mass(&pair, 2);
}

/// multi/in.granular (3290 discs of diameters 1 and 20 in a 2d box made triclinic, sheared by
/// fix deform xy erate 1e-3 under fix nph/sphere iso 0 -> 1, drag 1, 2000 steps): every printed
/// thermo value (temp, press, vol, etotal) identical to lmp's at every row to step 2000, and the
/// final dump's header a tilted box as lmp writes it, with the same tilt.
#[test]
fn multi_granular_sheared_triclinic_box_agrees_with_lmp() {
    let pair = run_both("example_multi_granular", "multi/in.granular");
    let (until, n) = identical_until(&pair);
    println!("thermo identical until step {until} ({n} rows)");
    assert!(until >= 2000.0, "thermo identical only until step {until}");
    let header = |code: &str| -> Vec<String> {
        let path = common::root().join(format!(
            "tests/out/example_multi_granular/{code}/final.dump"
        ));
        let text = std::fs::read_to_string(&path).unwrap();
        text.lines().skip(4).take(4).map(str::to_string).collect()
    };
    let (l, c) = (header("lmp"), header("csh"));
    assert_eq!(l[0], "ITEM: BOX BOUNDS xy xz yz pp pp pp");
    assert_eq!(c[0], l[0]);
    let tilt = |h: &[String]| -> f64 { h[1].split_whitespace().nth(2).unwrap().parse().unwrap() };
    println!("final xy {} (lmp {})", tilt(&c), tilt(&l));
    assert!(tilt(&l) > 0.0 && rel(tilt(&l), tilt(&c)) < 1e-12);
}
