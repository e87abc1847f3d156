//! `pair_style hybrid/overlay granular table STYLE N` against lmp: two 5 nm spheres pulled
//! together by the report's net cohesion, written by `csh-dem cohesion-table`, bouncing and
//! rolling on Hertz + Mindlin + SDS contact (reference/table_two_sphere.in). Every dumped column
//! at every step must agree to 1e-9 of its largest magnitude over the series, for the lookup,
//! linear and spline interpolations, and for a table scaled to a 0.38 nN peak.

mod common;
use common::*;
use std::process::Command;

const TOL: f64 = 1e-9;

/// Writes the cohesion table with `csh-dem cohesion-table` into `dir`.
fn make_table(dir: &std::path::Path, extra: &[&str]) -> String {
    let path = dir.join("cohesion.table");
    let out = Command::new(env!("CARGO_BIN_EXE_csh-dem"))
        .arg("cohesion-table")
        .arg("-o")
        .arg(&path)
        .args(["--points", "1200"])
        .args(extra)
        .output()
        .expect("run csh-dem cohesion-table");
    assert!(
        out.status.success(),
        "cohesion-table failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    path.to_str().unwrap().to_string()
}

fn cross_validate(name: &str, style: &str, ntab: &str, extra: &[&str]) {
    cross_validate_units(name, style, ntab, extra, false);
}

/// Runs the deck in both codes (SI: deck scaled to SI, table written in SI) and compares every
/// dumped column and thermo pe; returns the lmp dump.
fn cross_validate_units(name: &str, style: &str, ntab: &str, extra: &[&str], si: bool) -> Dump {
    let tag = format!("table_two_sphere_{name}");
    let lmp_dir = out_dir(&format!("{tag}/lmp"));
    let dem_dir = out_dir(&format!("{tag}/csh-dem"));
    let mut extra = extra.to_vec();
    if si {
        extra.extend_from_slice(&["--units", "si"]);
    }
    let table = make_table(&lmp_dir, &extra);
    let mut vars = vec![
        ("dump", "out.dump"),
        ("table", table.as_str()),
        ("style", style),
        ("ntab", ntab),
    ];
    if si {
        vars.extend_from_slice(SI);
    }
    let file = deck("table_two_sphere.in");
    let l = lmp(&file, &vars, &lmp_dir, 1, "lmp");
    let c = csh_dem(&file, &vars, &dem_dir, "csh-dem");
    let a = read_dump(&l.file("out.dump"));
    let b = read_dump(&c.file("out.dump"));
    assert_eq!(a.steps(), b.steps(), "{tag}: dumped steps differ");
    // The spheres must actually have met: sphere 2 comes within contact distance.
    let x1 = a.series(1, "x");
    let x2 = a.series(2, "x");
    let closest = x1
        .iter()
        .zip(&x2)
        .map(|(p, q)| q - p)
        .fold(f64::INFINITY, f64::min);
    let d = if si { 5e-9 } else { 5.0 };
    assert!(
        closest < d,
        "{tag}: spheres never touched (closest {closest})"
    );
    let w = compare(&a, &b, ALL, Scale::Series, 1e-300);
    assert_within(&format!("{tag} csh-dem vs lmp"), &w, TOL);
    // Thermo pe is the table energy (granular tallies none): same interpolation of e.
    let tl = read_thermo(&l.log);
    let tc = read_thermo(&c.log);
    let (pl, pc) = (tl[0].column("PotEng"), tc[0].column("PotEng"));
    assert_eq!(pl.len(), pc.len(), "{tag}: thermo rows differ");
    let scale = pl.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let zj = if si { 1e-21 } else { 1.0 };
    assert!(
        scale > zj,
        "{tag}: lmp pe {scale} should be the cohesion well (~100 zJ)"
    );
    let worst = pl
        .iter()
        .zip(&pc)
        .map(|(x, y)| (x - y).abs() / scale)
        .fold(0.0, f64::max);
    println!("{tag}: thermo pe worst {worst:.3e} of {scale:.3e}");
    assert!(worst <= TOL, "{tag}: pe differs by {worst:e}");
    a
}

/// The SI table (`cohesion-table --units si`) in the SI-scaled deck: csh-dem equals lmp, and lmp
/// in SI equals lmp in nano units after conversion, so the SI table is the same law.
#[test]
fn si_table_equals_nano_table() {
    let mut si = cross_validate_units("linear_si", "linear", "1500", &[], true);
    let nano = cross_validate_units("linear_nano_for_si", "linear", "1500", &[], false);
    let factor = |c: &str| match c {
        "x" | "y" | "z" | "radius" => 1e9,
        "fx" | "fy" | "fz" => 1e12,
        "omegax" | "omegay" | "omegaz" => 1e-9,
        "tqx" | "tqy" | "tqz" => 1e21,
        _ => 1.0,
    };
    let f: Vec<f64> = si.columns.iter().map(|c| factor(c)).collect();
    for fr in &mut si.frames {
        for row in fr.atoms.values_mut() {
            for (v, k) in row.iter_mut().zip(&f) {
                *v *= k;
            }
        }
    }
    let w = compare(&nano, &si, ALL, Scale::Series, 1e-300);
    // Measured 1.4e-11 (REFERENCE-NOTES: si and nano agree to ~1e-11).
    assert_within("table lmp si vs lmp nano", &w, 1e-9);
}

#[test]
fn linear_table_with_granular_overlay() {
    cross_validate("linear", "linear", "1500", &[]);
}

#[test]
fn spline_table_with_granular_overlay() {
    cross_validate("spline", "spline", "1500", &[]);
}

#[test]
fn lookup_table_with_granular_overlay() {
    cross_validate("lookup", "lookup", "3000", &[]);
}

#[test]
fn matched_rsq_linear_table_used_as_read() {
    // N equal to the file's and RSQ spacing: LAMMPS's "match" path, no spline resampling.
    cross_validate("linear_rsq_matched", "linear", "1200", &["--rsq"]);
}

#[test]
fn linear_table_scaled_to_a_0_38_nn_peak() {
    cross_validate(
        "linear_peak038",
        "linear",
        "1500",
        &["--peak-force", "0.38"],
    );
}

/// A pair closer than the table's inner r stops both codes with an error (no silent clamp).
#[test]
fn pair_inside_the_table_inner_cutoff_is_an_error_in_both_codes() {
    let dir = out_dir("table_two_sphere_inner_error");
    let table = make_table(&dir, &["--rmin", "4.9"]);
    let file = deck("table_two_sphere.in");
    let run = |program: &str| {
        Command::new(program)
            .arg("-in")
            .arg(&file)
            .args([
                "-var", "table", &table, "-var", "x2", "4.85", "-var", "steps", "1",
            ])
            .args(["-var", "dump", "e.dump", "-log", "none"])
            .current_dir(&dir)
            .output()
            .unwrap_or_else(|e| panic!("cannot run {program}: {e}"))
    };
    let c = run(env!("CARGO_BIN_EXE_csh-dem"));
    let text = String::from_utf8_lossy(&c.stderr).to_string() + &String::from_utf8_lossy(&c.stdout);
    assert!(
        !c.status.success(),
        "csh-dem accepted a pair inside the table: {text}"
    );
    assert!(text.contains("outside the table"), "{text}");
    let l = run("lmp");
    let text = String::from_utf8_lossy(&l.stdout).to_string() + &String::from_utf8_lossy(&l.stderr);
    assert!(
        text.contains("Pair distance < table inner cutoff"),
        "lmp: {text}"
    );
}

/// Four spheres collapsing into a cluster (reference/table_cluster.in): six pairs, contacts
/// forming while other pairs are still only cohesive. csh-dem sums per particle in its own
/// order, so agreement is to rounding, not bitwise; the collapse is chaotic, so the deck stops
/// at 1000 steps, before rounding differences grow past 1e-10.
#[test]
fn four_sphere_cluster_collapse() {
    let lmp_dir = out_dir("table_cluster/lmp");
    let dem_dir = out_dir("table_cluster/csh-dem");
    let table = make_table(&lmp_dir, &[]);
    let vars = [("dump", "out.dump"), ("table", table.as_str())];
    let file = deck("table_cluster.in");
    let l = lmp(&file, &vars, &lmp_dir, 1, "lmp");
    let c = csh_dem(&file, &vars, &dem_dir, "csh-dem");
    let a = read_dump(&l.file("out.dump"));
    let b = read_dump(&c.file("out.dump"));
    // Every sphere comes into contact with another during the run.
    for i in 1..=4 {
        let mut nearest = f64::INFINITY;
        for fr in &a.frames {
            let pos = |id: i64| {
                let r = &fr.atoms[&id];
                [r[a.col("x")], r[a.col("y")], r[a.col("z")]]
            };
            for j in (1..=4).filter(|&j| j != i) {
                let (p, q) = (pos(i), pos(j));
                let d =
                    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt();
                nearest = nearest.min(d);
            }
        }
        assert!(
            nearest < 5.0,
            "sphere {i} never touched another (closest {nearest} nm)"
        );
    }
    let w = compare(&a, &b, ALL, Scale::Series, 1e-300);
    assert_within("table_cluster csh-dem vs lmp", &w, TOL);
}
