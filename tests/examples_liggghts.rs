//! The LIGGGHTS tutorials of the Debian package liggghts-doc, run unchanged in liggghts and
//! csh-dem, and LIGGGHTS's insertion fixes against liggghts on the tutorials' own settings
//! (reference/liggghts/insert_pack.in). Agreement measured: docs/reference-codes.md, "The
//! reference codes' examples".

mod common;
use common::examples::{
    atom_lines, beds, history_error, identical_until, rel, run_both_liggghts, run_decks, short_deck,
};
use common::{csh_dem, deck, liggghts, out_dir};
use std::collections::BTreeMap;

/// The same seeds insert the same spheres: fix insert/pack with two templates (mass
/// fractions 0.4/0.6), into the cohesion tutorial's cylinder up to particles_in_region with
/// `vel uniform`, and into a block up to a volumefraction_region under shrink-wrapped
/// boundaries (the region volume re-estimated by Monte Carlo before each insertion). Every
/// dumped value (%20.15g) of the first insertion, and of the spheres the second one adds
/// 3000 steps later, is identical to liggghts's; also in the cylinder with `random_distribute
/// uncorrelated` (each batch draws its share of the count from the fix's stream).
#[test]
fn insert_pack_inserts_what_liggghts_inserts() {
    for (case, cyl, dist) in [
        ("cylinder", "1", "exact"),
        ("block", "0", "exact"),
        ("uncorrelated", "1", "uncorrelated"),
    ] {
        let dir = out_dir(&format!("insert_pack_{case}"));
        let (ld, cd) = (dir.join("liggghts"), dir.join("csh"));
        std::fs::create_dir_all(&ld).unwrap();
        std::fs::create_dir_all(&cd).unwrap();
        let vars = [("cyl", cyl), ("dist", dist)];
        liggghts(&deck("liggghts/insert_pack.in"), &vars, &ld, "liggghts");
        csh_dem(&deck("liggghts/insert_pack.in"), &vars, &cd, "csh");
        let (l1, c1) = (
            atom_lines(&ld.join("ins1.dump")),
            atom_lines(&cd.join("ins1.dump")),
        );
        assert!(!l1.is_empty(), "{case}: liggghts inserted nothing");
        assert!(
            l1 == c1,
            "{case}: csh-dem's first insertion differs from liggghts's"
        );
        let first = l1.len() as i64;
        let added = |m: BTreeMap<i64, String>| -> Vec<String> {
            m.into_iter()
                .filter(|(id, _)| *id > first)
                .map(|(_, l)| l)
                .collect()
        };
        let (l2, c2) = (
            added(atom_lines(&ld.join("ins2.dump"))),
            added(atom_lines(&cd.join("ins2.dump"))),
        );
        assert!(
            !l2.is_empty(),
            "{case}: liggghts's second insertion added nothing"
        );
        assert!(
            l2 == c2,
            "{case}: csh-dem's second insertion differs from liggghts's"
        );
        println!(
            "{case}: {first} spheres at step 1 and {} at step 3001, byte-identical",
            l2.len()
        );
    }
}

/// cohesion/in.cohesion (1000 spheres inserted by fix insert/pack in four batches into a
/// cylinder, hertz + history + sjkr cohesion, 60,000 steps): every printed thermo value
/// identical to liggghts's through the insertions (until step 8000), the same insertion
/// counts, the kinetic energy within 1 % of its peak at every step after, and the same
/// particles in the final bed with the mass identical and the mean height within 1 %.
#[test]
fn tutorial_cohesion_runs_as_in_liggghts() {
    tutorial("tut_cohesion", "cohesion/in.cohesion", 8000.0, 0.01, 0.01);
}

/// cohesion/in.noCohesion: the same pour without cohesion (KinEng within 3 % of its peak, the
/// mean height of the still moving one-to-two-layer bed within 5 %).
#[test]
fn tutorial_no_cohesion_runs_as_in_liggghts() {
    // without cohesion the bed keeps moving longer: KinEng 1.9e-2 of its peak, and the thin
    // bed's mean height 2.9e-2 (tolerance 5 %)
    tutorial(
        "tut_no_cohesion",
        "cohesion/in.noCohesion",
        8000.0,
        0.03,
        0.05,
    );
}

/// contactModels/in.newModels: 1800 spheres inserted at once into the whole cylinder
/// (particles_in_region, all_in), falling at 0.5 m/s under gravity, 55,000 steps.
#[test]
fn tutorial_new_models_runs_as_in_liggghts() {
    tutorial(
        "tut_new_models",
        "contactModels/in.newModels",
        0.0,
        0.01,
        0.01,
    );
}

/// Runs a tutorial in both codes and checks: thermo identical to the printed digits until at
/// least `until`, the same insertion counts at every thermo step, KinEng within `ke_tol` of
/// its peak at every step, the same number of particles with the same total mass (1e-12),
/// and the mass-weighted mean height within `height_tol`.
fn tutorial(case: &str, tutorial_deck: &str, until: f64, ke_tol: f64, height_tol: f64) {
    let pair = run_both_liggghts(case, tutorial_deck);
    let (identical, rows) = identical_until(&pair);
    println!("thermo identical until step {identical} ({rows} rows)");
    assert!(
        identical >= until,
        "thermo parts from liggghts's at step {identical}"
    );
    assert!(
        history_error(&pair, "Atoms") == 0.0,
        "insertion counts differ"
    );
    let ke = history_error(&pair, "KinEng");
    println!("KinEng history: worst difference {ke:.2e} of its peak");
    assert!(ke < ke_tol);
    let (l, c) = beds(&pair, 2);
    assert_eq!(l.n, c.n);
    assert!(rel(l.mass, c.mass) < 1e-12, "mass {} vs {}", c.mass, l.mass);
    let dh = rel(l.mean_height, c.mean_height);
    println!("mean height differs by {dh:.2e}");
    assert!(dh < height_tol);
}

/// hysteresis/in.hysteresis: the cohesion tutorial's pour with pair_style gran model
/// hooke/hysteresis (walls plain hooke).
#[test]
fn tutorial_hysteresis_runs_as_in_liggghts() {
    tutorial(
        "tut_hysteresis",
        "hysteresis/in.hysteresis",
        8000.0,
        0.01,
        0.01,
    );
}

/// hysteresis/in.noHysteresis: the same with plain hooke (KinEng within 3 % of its peak).
#[test]
fn tutorial_no_hysteresis_runs_as_in_liggghts() {
    // without cohesion or hysteresis the bed keeps moving longer: KinEng 1.9e-2 of its peak
    tutorial(
        "tut_no_hysteresis",
        "hysteresis/in.noHysteresis",
        8000.0,
        0.03,
        0.01,
    );
}

/// packing/in.packing (338 spheres of two sizes inserted once by insert/pack to a volume
/// fraction of 0.25, then grown by `fix adapt 40 atom diameter v_dgrown` from an atom-style
/// variable of `compute property/atom radius`, then relaxed), its growth run shortened from
/// 50,000 to 8,000 steps and its relaxation from 20,000 to 2,000 (the growth rate per step,
/// `Rgrowrate`, is the deck's): every printed thermo value identical until step 5000, the same
/// spheres with the same radii and masses (the growth is the same at every step: mean radius
/// and volume fraction identical, each radius its template's grown 201 times), and KinEng
/// within 1 % of its peak at every thermo step (measured 1.9e-3). At the growth run's step
/// 5440 a growth step closes a contact whose tangential force differs (LIGGGHTS reuses the
/// spring of an earlier contact: docs/reference-codes.md item 8, and item 14 for the full run).
#[test]
fn tutorial_packing_grows_as_in_liggghts() {
    let dir = out_dir("tut_packing");
    let deck = short_deck(
        &dir,
        "packing/in.packing",
        &[
            ("run\t\t${growts}", "run\t\t8000"),
            ("run\t\t${relaxts}", "run\t\t2000"),
        ],
    );
    let pair = run_decks("tut_packing/run", (&deck, "liggghts"), &deck);
    let (identical, rows) = identical_until(&pair);
    println!("thermo identical until step {identical} ({rows} rows)");
    assert!(identical >= 5000.0, "thermo parts at step {identical}");
    assert!(history_error(&pair, "Atoms") == 0.0);
    let ke = history_error(&pair, "KinEng");
    println!("KinEng history: worst difference {ke:.2e} of its peak");
    assert!(ke < 0.01);
    let (l, c) = beds(&pair, 2);
    assert_eq!((l.n, c.n), (338, 338));
    assert!(rel(l.mass, c.mass) < 1e-12, "mass {} vs {}", c.mass, l.mass);
    let radii = |f: &common::Frame| -> Vec<f64> { f.atoms.values().map(|a| a[2]).collect() };
    let (rl, rc) = (radii(&pair.reference.1), radii(&pair.csh.1));
    let fraction = |r: &[f64]| {
        r.iter()
            .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r * r * r)
            .sum::<f64>()
            / 0.0015
    };
    println!(
        "mean radius {:.6e}, volume fraction {:.6}",
        rl.iter().sum::<f64>() / rl.len() as f64,
        fraction(&rl)
    );
    assert!(rl == rc, "the grown radii differ");
    // 201 changes: at the growth run's setup (step 1) and at its 200 multiples of 40; the
    // deck prints Rgrowrate with 15 digits and the variable reads that text (final.dump
    // prints 6 digits)
    let grown = |r0: f64| r0 * 1.00026291903569_f64.powi(201);
    for r in &rc {
        let off = rel(grown(0.005), *r).min(rel(grown(0.008), *r));
        assert!(
            off < 1e-6,
            "radius {r} is not 0.005 or 0.008 grown 201 times"
        );
    }
}

/// fix insert/rate/region: insert/pack's sampling with a count per insertion from the rate,
/// int(R K dt + u), capped at the total (nparticles 100 with `vel uniform`; mass and massrate
/// with `vel constant`; nparticles INF, not capped; nparticles 100 with `random_distribute
/// uncorrelated`, whose batches draw their share of the count). Every printed thermo row (step, atoms,
/// spheres and mass inserted) and every dumped value (%20.15g) after each of five insertion
/// steps is identical to liggghts's.
#[test]
fn insert_rate_region_inserts_what_liggghts_inserts() {
    for (case, mass, n, dist) in [
        ("n", "0", "100", "exact"),
        ("mass", "1", "100", "exact"),
        ("inf", "0", "INF", "exact"),
        ("uncorrelated", "0", "100", "uncorrelated"),
    ] {
        let dir = out_dir(&format!("insert_rate_region_{case}"));
        let (ld, cd) = (dir.join("liggghts"), dir.join("csh"));
        std::fs::create_dir_all(&ld).unwrap();
        std::fs::create_dir_all(&cd).unwrap();
        let vars = [("mass", mass), ("n", n), ("dist", dist)];
        let d = deck("liggghts/insert_rate_region.in");
        let lr = liggghts(&d, &vars, &ld, "liggghts");
        let cr = csh_dem(&d, &vars, &cd, "csh");
        let rows = |log: &std::path::Path| -> Vec<Vec<f64>> {
            common::read_thermo(log)
                .into_iter()
                .flat_map(|t| t.rows)
                .collect()
        };
        let (lt, ct) = (rows(&lr.log), rows(&cr.log));
        assert!(
            lt.len() > 40,
            "{case}: liggghts printed {} thermo rows",
            lt.len()
        );
        assert_eq!(
            lt, ct,
            "{case}: thermo rows (step atoms f_ins[1] f_ins[2]) differ"
        );
        let mut counts = Vec::new();
        for i in 1..=5 {
            let name = format!("ins{i}.dump");
            let (l, c) = (atom_lines(&ld.join(&name)), atom_lines(&cd.join(&name)));
            assert!(!l.is_empty(), "{case}: liggghts inserted nothing by {name}");
            assert!(l == c, "{case}: {name} differs from liggghts's");
            counts.push(l.len());
        }
        if case == "n" {
            assert_eq!(counts[4], 100, "{case}: nparticles 100 not met exactly");
        }
        if n == "INF" {
            assert!(
                counts[4] > counts[3],
                "{case}: no fifth insertion without a total"
            );
        }
        println!(
            "{case}: spheres after each insertion {counts:?}, byte-identical, thermo identical"
        );
    }
}

/// insert/rate/region's bad or unsupported keywords stop `-check` with the deck's line and
/// the word (no panic, exit 1): a fill target (LIGGGHTS would ignore it), `insert_every once`
/// with a rate, two totals, two rates, no total, an unknown keyword, `nparticles 0`.
#[test]
fn insert_rate_region_refuses_bad_keywords() {
    let dir = out_dir("insert_rate_region_errors");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(deck("liggghts/insert_rate_region.in")).unwrap();
    let line = text
        .lines()
        .position(|l| l.contains("nparticles ${n}"))
        .unwrap()
        + 1;
    for (from, to, word) in [
        (
            "ntry_mc 10000",
            "ntry_mc 10000 particles_in_region 5",
            "particles_in_region",
        ),
        ("insert_every ${every}", "insert_every once", "once"),
        ("nparticles ${n}", "nparticles ${n} mass 1", "mass"),
        (
            "particlerate 2730",
            "particlerate 2730 massrate 0.1",
            "massrate",
        ),
        ("nparticles ${n} ", "", "nparticles or mass"),
        ("ntry_mc 10000", "ntry_mc 10000 bogus 1", "bogus"),
        ("nparticles ${n}", "nparticles 0", "nparticles must be > 0"),
    ] {
        let bad = dir.join("bad.in");
        std::fs::write(&bad, text.replacen(from, to, 1)).unwrap();
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_csh-dem"))
            .args(["-check", "-in"])
            .arg(&bad)
            .current_dir(&dir)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{to}: {err}");
        assert!(
            err.contains(&format!("bad.in:{line}:")) && err.contains(word),
            "{to}: the error names neither line {line} nor '{word}': {err}"
        );
    }
}
