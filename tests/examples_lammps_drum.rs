//! granular/in.pour.drum of lammps-examples (4000 spheres, cohesive and not, poured into a
//! cylinder whose gravity is then turned sideways while it rotates), against lmp. Only the
//! two `run N` are shortened (2000 + 3000 to 600 + 400 steps) to keep this target within a
//! minute; csh-dem runs that copy unchanged otherwise.
//!
//! Where the runs part, and why (measured, docs/reference-codes.md): lmp's wall/gran/region
//! has two defects on this deck. (1) hertz/material walls use E/(2(1-nu)) and 0.598x the
//! Mindlin stiffness (REFERENCE-NOTES defect 1): from the first contact with the drum's top
//! cap (step 43) lmp pushes 1.3x harder. (7) `damping tsuji` is converted again at every
//! `run`: walls 3 and 4, defined before the first run, damp the second with
//! alpha(alpha(0.1)) = 0.033 instead of alpha(0.1) = 0.94, almost elastically, and lmp's
//! kinetic energy climbs where it should fall (the "final KinEng 8610 vs 2.39" seen before).
//! The rotating walls' surface velocity is not involved. The lmp copy therefore gets
//! E_w = E/(1+nu), kt = 8 G* and walls 3 and 4 re-made before the second run (which also
//! drops their tangential springs at that step); csh-dem runs the deck as written.

mod common;
use common::examples::{
    beds, edit, history_error, lammps_example, rel, rows, run_decks, same_insertions_and_mass,
};
use common::{lmp, out_dir, read_thermo, Thermo};
use std::path::{Path, PathBuf};

/// The wall law of the deck's three wall/gran/region fixes.
const WALL_LAW: &str = "hertz/material 1e5 0.1 0.3 tangential mindlin NULL 1.0 0.5";

/// The shortened copy csh-dem runs, and lmp's copy with its wall defects worked around.
fn decks(dir: &Path) -> (PathBuf, PathBuf) {
    let text = std::fs::read_to_string(lammps_example("granular/in.pour.drum")).unwrap();
    let short = edit(&text, "run             2000", "run             600", 1);
    let short = edit(&short, "run             3000", "run             400", 1);
    let (e, nu) = (1e5_f64, 0.3_f64);
    let g_star = e / (2.0 * (1.0 + nu)) / (2.0 * (2.0 - nu));
    let law = format!(
        "hertz/material {:.17} 0.1 0.3 tangential mindlin {:.17} 1.0 0.5",
        e / (1.0 + nu),
        8.0 * g_star
    );
    let lmp = edit(&short, WALL_LAW, &law, 3);
    let remade: Vec<&str> = lmp
        .lines()
        .filter(|l| l.starts_with("fix             3 ") || l.starts_with("fix             4 "))
        .collect();
    assert_eq!(remade.len(), 2);
    let before = "unfix           grav\n";
    let lmp = edit(
        &lmp,
        before,
        &format!("unfix 3\nunfix 4\n{}\n{before}", remade.join("\n")),
        1,
    );
    let (c, l) = (dir.join("in.pour.drum.short"), dir.join("in.pour.drum.lmp"));
    std::fs::write(&c, short).unwrap();
    std::fs::write(&l, lmp).unwrap();
    (c, l)
}

/// Same insertions (4000 at step 1) and mass; the kinetic energy of the turned, rotating
/// drum (the first run prints 0: thermo counts its degrees of freedom at setup, with no
/// atoms, in both codes) within 5e-3 of its peak (measured 1.4e-3); the bed's mean position
/// along the turned gravity within 1e-2 (measured 1.7e-4). And lmp on csh-dem's copy, without the
/// workarounds, ends with more than twice csh-dem's kinetic energy: the defects are what
/// parts the codes on the unchanged example.
#[test]
fn pour_drum_agrees_with_lmp_once_its_wall_defects_are_worked_around() {
    let dir = out_dir("example_pour_drum");
    let (csh, lmp_deck) = decks(&dir);
    let pair = run_decks("example_pour_drum/run", (&lmp_deck, "lmp"), &csh);
    same_insertions_and_mass(&pair, 1);
    let (_, l) = rows(&pair.reference.0);
    assert_eq!(
        l.last().unwrap()[0],
        1000.0,
        "the shortened runs end at step 1000"
    );
    let ke = history_error(&pair, "KinEng");
    println!("KinEng history within {ke:.3e} of its peak");
    assert!(ke < 5e-3, "kinetic energy history {ke:.3e} of its peak");
    let (l, c) = beds(&pair, 1);
    assert!(rel(l.mean_height, c.mean_height) < 1e-2, "mean y");

    // Control: lmp on csh-dem's copy, without the workarounds, ends with more than twice
    // csh-dem's kinetic energy (measured 140.5 vs 34.7).
    let control = dir.join("lmp-unchanged");
    std::fs::create_dir_all(&control).unwrap();
    let run = lmp(&csh, &[], &control, 1, "lmp");
    let final_ke = |t: &[Thermo]| *t.last().unwrap().column("KinEng").last().unwrap();
    let (unchanged, ours) = (final_ke(&read_thermo(&run.log)), final_ke(&pair.csh.0));
    println!("final KinEng: lmp unchanged {unchanged}, csh-dem {ours}");
    assert!(unchanged > 2.0 * ours, "lmp's wall defects no longer show");
}
