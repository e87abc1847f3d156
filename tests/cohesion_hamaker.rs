//! `pair_style vdw/hamaker` (csh-dem extension) in a deck: the force on two unequal spheres
//! equals Hamaker's closed form (held below h_hold, zero beyond the cutoff), and a bouncing
//! pair under `hybrid/overlay granular vdw/hamaker` follows lmp running a spline table of the
//! same law (reference/table_vdw_hamaker.in), up to the table's interpolation error.

mod common;
use common::*;
use std::process::Command;

/// Hamaker force -dE/dh [pN] for A in zJ, lengths in nm (independent of the crate's code).
fn hamaker_force(a: f64, r1: f64, r2: f64, h: f64) -> f64 {
    let r = r1 + r2 + h;
    let s2 = (r1 + r2) * (r1 + r2);
    let d2 = (r1 - r2) * (r1 - r2);
    -(a / 6.0) * 64.0 * (r1 * r2).powi(3) * r / ((r * r - s2).powi(2) * (r * r - d2).powi(2))
}

/// One `run 0` at centre distance `x2`; returns fx on sphere 1.
fn force_at(dir: &std::path::Path, x2: f64) -> f64 {
    let vars = [
        ("dump", "f.dump".to_string()),
        ("x2", format!("{x2}")),
        ("steps", "0".to_string()),
    ];
    let v: Vec<(&str, &str)> = vars.iter().map(|(k, v)| (*k, v.as_str())).collect();
    let c = csh_dem(&deck("table_vdw_hamaker.in"), &v, dir, "csh-dem");
    let d = read_dump(&c.file("f.dump"));
    let fr = d.frame(0);
    fr.atoms[&1][d.col("fx")]
}

#[test]
fn deck_force_equals_hamaker_closed_form_for_unequal_radii() {
    let dir = out_dir("cohesion_hamaker_closed_form");
    let (r1, r2) = (2.5, 1.5);
    // Gaps 1.0 and 2.5 nm: Hamaker; 0.2 nm: held at 0.45; 3.2 nm: beyond the cutoff.
    for (gap, expect) in [
        (1.0, hamaker_force(16.0, r1, r2, 1.0)),
        (2.5, hamaker_force(16.0, r1, r2, 2.5)),
        (0.2, hamaker_force(16.0, r1, r2, 0.45)),
        (3.2, 0.0),
    ] {
        let fx = force_at(&dir, r1 + r2 + gap);
        // Sphere 1 (at the origin) is pulled towards +x: fx = -F.
        let got = -fx;
        println!("gap {gap}: csh-dem {got:.15e} pN, closed form {expect:.15e} pN");
        assert!(
            (got - expect).abs() <= 1e-12 * expect.abs(),
            "gap {gap}: {got} vs {expect}"
        );
    }
}

#[test]
fn vdw_hamaker_follows_lmp_spline_table_of_the_same_law() {
    let lmp_dir = out_dir("cohesion_hamaker_vs_lmp/lmp");
    let dem_dir = out_dir("cohesion_hamaker_vs_lmp/csh-dem");
    let table = lmp_dir.join("vdw.table");
    let out = Command::new(env!("CARGO_BIN_EXE_csh-dem"))
        .args(["cohesion-table", "--no-ionic", "--diameters", "5", "3"])
        .args(["--points", "6000", "--rmin", "3.5", "-o"])
        .arg(&table)
        .output()
        .expect("run csh-dem cohesion-table");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let cs = "table spline 6000";
    let cc = format!("table {} CSH_COHESION", table.display());
    let file = deck("table_vdw_hamaker.in");
    let l = lmp(
        &file,
        &[("dump", "out.dump"), ("cs", cs), ("cc", &cc)],
        &lmp_dir,
        1,
        "lmp",
    );
    let c = csh_dem(&file, &[("dump", "out.dump")], &dem_dir, "csh-dem");
    let a = read_dump(&l.file("out.dump"));
    let b = read_dump(&c.file("out.dump"));
    let x1 = a.series(1, "x");
    let x2 = a.series(2, "x");
    let closest = x1
        .iter()
        .zip(&x2)
        .map(|(p, q)| q - p)
        .fold(f64::INFINITY, f64::min);
    assert!(closest < 4.0, "spheres never touched (closest {closest})");
    let w = compare(&a, &b, ALL, Scale::Series, 1e-300);
    // The only difference is the spline table's interpolation error: 3e-13 of the force at
    // step 0 (gap 0.8 nm), ~1e-4 after the pair crosses the kink of the held force at 0.45 nm
    // (measured 1.2e-4 in torque). A wrong law (e.g. Derjaguin's, 40 % off at 0.45 nm) is
    // orders of magnitude further away.
    assert_within("vdw/hamaker csh-dem vs lmp spline table", &w, 5e-4);
    let f0 = |d: &Dump| d.frame(0).atoms[&1][d.col("fx")];
    let rel0 = (f0(&a) - f0(&b)).abs() / f0(&a).abs();
    assert!(rel0 < 1e-10, "step-0 force differs by {rel0:e}");
}
