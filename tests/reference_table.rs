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
    let tag = format!("table_two_sphere_{name}");
    let lmp_dir = out_dir(&format!("{tag}/lmp"));
    let dem_dir = out_dir(&format!("{tag}/csh-dem"));
    let table = make_table(&lmp_dir, extra);
    let vars = [
        ("dump", "out.dump"),
        ("table", table.as_str()),
        ("style", style),
        ("ntab", ntab),
    ];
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
    assert!(
        closest < 5.0,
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
    assert!(
        scale > 1.0,
        "{tag}: lmp pe {scale} should be the cohesion well (~100 zJ)"
    );
    let worst = pl
        .iter()
        .zip(&pc)
        .map(|(x, y)| (x - y).abs() / scale)
        .fold(0.0, f64::max);
    println!("{tag}: thermo pe worst {worst:.3e} of {scale:.3} zJ");
    assert!(worst <= TOL, "{tag}: pe differs by {worst:e}");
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
