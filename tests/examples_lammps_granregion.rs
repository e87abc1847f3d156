//! granregion/in.granregion.funnel and in.granregion.mixer of lammps-examples against lmp,
//! with only their `run N` shortened (docs/reference-codes.md gives the full runs).
//!
//! Funnel: 2000 spheres poured (step 1) into a cone over a plugged cylinder (a union of two
//! open regions); the plug is then re-made with `open 1` and the hopper drains through the
//! bottom (`thermo_modify lost warn`). Runs 20000 + 150000 + 100000 become 20000 + 20000 +
//! 25000: the spheres falling along the axis reach the plug from step ~35000 and the first
//! drained ones leave the box (z < -20) from step ~60000. The codes part at the first
//! contact with the cone (step 2060): csh-dem gives the cone its geometric curvature,
//! radius 2 rho/cos(beta) from inside, lmp 2 rho (docs/indenter.md), 0.1 % in that force.
//!
//! Mixer: 444 spheres poured into a cylinder with two crossed blades rotating about its axis
//! (the intersect of the cylinder and two rotating `side out` blocks). Runs 200000 + 200000
//! become 30000 + 15000 (the blades first touch a sphere at step ~26000). lmp 2021 gives the
//! walls of an intersect (or union) the velocity of the combined region, which does not move,
//! instead of that of the rotating member: its blades push the spheres but do not drag them
//! by friction. The lmp copy therefore has one wall per member (the cylinder and each blade,
//! the same contacts as the intersect except over the blades' crossing); csh-dem runs the
//! deck as written.

mod common;
use common::examples::{beds, edit, history_error, identical_until, lammps_example, rel};
use common::examples::{rows, run_decks, Pair};
use common::{lmp, out_dir, read_thermo, Thermo};
use std::path::{Path, PathBuf};

/// The example with its runs shortened (`runs`: each `(as written, shortened)`), written to
/// `dir`.
fn shortened(example: &str, runs: &[(&str, &str)], dir: &Path) -> (String, PathBuf) {
    let mut text = std::fs::read_to_string(lammps_example(example)).unwrap();
    for (from, to) in runs {
        text = edit(&text, from, to, 1);
    }
    let name = Path::new(example).file_name().unwrap().to_string_lossy();
    let path = dir.join(format!("{name}.short"));
    std::fs::write(&path, &text).unwrap();
    (text, path)
}

/// A column of both runs' thermo rows (one per step).
fn column(pair: &Pair, name: &str) -> (Vec<f64>, Vec<f64>) {
    let pick = |t: &[Thermo]| {
        let (cols, r) = rows(t);
        let k = cols.iter().position(|c| c == name).unwrap();
        r.iter().map(|row| row[k]).collect::<Vec<f64>>()
    };
    (pick(&pair.reference.0), pick(&pair.csh.0))
}

/// The first value of a column in the n-th run (0-based) of a log.
fn run_start(blocks: &[Thermo], n: usize, name: &str) -> f64 {
    blocks[n].column(name)[0]
}

/// KinEng at the start of the second run in both codes (lmp, csh-dem), printed.
fn second_run_ke(pair: &Pair) -> (f64, f64) {
    let (l, c) = (
        run_start(&pair.reference.0, 1, "KinEng"),
        run_start(&pair.csh.0, 1, "KinEng"),
    );
    println!(
        "KinEng at the second run's start: lmp {l}, csh-dem {c} ({:.1e})",
        rel(l, c)
    );
    (l, c)
}

/// Funnel, shortened to 65,000 steps: the first run (2000 inserted at step 1; KinEng prints
/// -0 in both, as thermo counts its degrees of freedom at setup) identical; the kinetic
/// energy at the start of the second run within 1e-4 (measured 1.4e-5) and over the whole
/// history within 5 % of its peak (measured 2.0e-2; chaotic from the first cone contact on);
/// both lose spheres through the opened bottom (measured 6 and 6), within 3 or half the larger
/// count of each other; the mass left in the hopper within 1 % (measured 5.9e-4) and its mean
/// height within 5 % (measured 1.7e-2).
#[test]
fn granregion_funnel_drains_through_the_opened_plug_as_in_lmp() {
    let dir = out_dir("example_granregion_funnel");
    let runs = [
        ("run\t\t150000", "run\t\t20000"),
        ("run\t\t100000", "run\t\t25000"),
    ];
    let (_, deck) = shortened("granregion/in.granregion.funnel", &runs, &dir);
    let pair = run_decks("example_granregion_funnel/run", (&deck, "lmp"), &deck);
    let (until, n) = identical_until(&pair);
    println!("thermo identical until step {until} ({n} rows)");
    assert!(until >= 20000.0, "thermo identical only until step {until}");
    let (l0, c0) = second_run_ke(&pair);
    assert!(rel(l0, c0) < 1e-4, "KinEng at the start of the second run");
    let ke = history_error(&pair, "KinEng");
    println!("KinEng history within {ke:.3e} of its peak");
    assert!(ke < 0.05, "kinetic energy history {ke:.3e} of its peak");

    let (la, ca) = column(&pair, "Atoms");
    assert_eq!((la[1], ca[1]), (2000.0, 2000.0), "2000 inserted at step 1");
    let last = |a: &[f64]| *a.last().unwrap();
    let (lost_l, lost_c) = (2000.0 - last(&la), 2000.0 - last(&ca));
    println!("lost through the bottom: lmp {lost_l}, csh-dem {lost_c}");
    assert!(lost_l >= 1.0 && lost_c >= 1.0, "the hopper drains in both");
    assert!((lost_l - lost_c).abs() <= f64::max(3.0, 0.5 * lost_l.max(lost_c)));
    let (l, c) = beds(&pair, 2);
    assert_eq!((l.n, c.n), (last(&la) as usize, last(&ca) as usize));
    assert!(
        rel(l.mass, c.mass) < 0.01,
        "mass left {} vs {}",
        c.mass,
        l.mass
    );
    assert!(rel(l.mean_height, c.mean_height) < 0.05, "mean height");
}

/// The mixer's lmp copy: the intersect's one wall replaced by a wall per member.
fn wall_per_member(deck: &str, dir: &Path) -> PathBuf {
    let law = "hertz/history ${kn} ${kt} ${gamma_n} ${gamma_t} ${coeffFric} 1";
    let walls: String = [("mixwall", "cylreg"), ("blade1", "b1"), ("blade2", "b2")]
        .iter()
        .map(|(id, region)| format!("fix {id} all wall/gran/region {law} region {region}\n"))
        .collect();
    let one = "fix\t\tmixwall all wall/gran/region hertz/history &\n                \
               ${kn} ${kt} ${gamma_n} ${gamma_t} ${coeffFric} 1 region mixer\n";
    let path = dir.join("in.granregion.mixer.lmp");
    std::fs::write(&path, edit(deck, one, &walls, 1)).unwrap();
    path
}

/// Mixer, shortened to 45,000 steps, against lmp with a wall per member: the first run (444
/// inserted at step 1, KinEng -0) and the start of the second identical; the kinetic energy
/// over the second run within 5e-3 of its peak (measured 7.2e-4); the same 444 spheres and
/// mass, their mean height within 1e-3 (measured 2.9e-5). Control: lmp on the unchanged deck
/// differs by more than 1e-4 at the start of the second run (measured 5.9e-4: its blades drag
/// nothing).
#[test]
fn granregion_mixer_blades_drag_the_spheres_as_lmp_with_a_wall_per_blade() {
    let dir = out_dir("example_granregion_mixer");
    let runs = [
        ("run\t\t200000 ", "run\t\t30000 "),
        ("run\t\t200000", "run\t\t15000"),
    ];
    let (text, deck) = shortened("granregion/in.granregion.mixer", &runs, &dir);
    let lmp_deck = wall_per_member(&text, &dir);
    let pair = run_decks("example_granregion_mixer/run", (&lmp_deck, "lmp"), &deck);
    let (until, n) = identical_until(&pair);
    println!("thermo identical until step {until} ({n} rows)");
    assert!(until >= 30000.0, "thermo identical only until step {until}");
    let (l0, c0) = second_run_ke(&pair);
    assert_eq!(l0, c0, "KinEng at the start of the second run");
    let ke = history_error(&pair, "KinEng");
    println!("KinEng history within {ke:.3e} of its peak");
    assert!(ke < 5e-3, "kinetic energy history {ke:.3e} of its peak");
    let (la, ca) = column(&pair, "Atoms");
    assert!(
        la[1..].iter().chain(&ca[1..]).all(|&a| a == 444.0),
        "444 inserted at step 1"
    );
    let (l, c) = beds(&pair, 2);
    assert_eq!(l.n, c.n);
    assert!(rel(l.mass, c.mass) < 1e-12, "mass {} vs {}", c.mass, l.mass);
    assert!(rel(l.mean_height, c.mean_height) < 1e-3, "mean height");

    // Control: lmp on the unchanged deck.
    let control = dir.join("lmp-unchanged");
    std::fs::create_dir_all(&control).unwrap();
    let run = lmp(&deck, &[], &control, 1, "lmp");
    let unchanged = run_start(&read_thermo(&run.log), 1, "KinEng");
    println!("KinEng at step 30000: lmp unchanged {unchanged}, csh-dem {c0}");
    assert!(
        rel(c0, unchanged) > 1e-4,
        "lmp's blade defect no longer shows"
    );
}
