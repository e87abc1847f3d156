//! `csh-dem ionic-mc` end to end: a very short sweep through the binary writes a force-gap
//! table that `IonicCurve` parses and `csh-dem cohesion-table --ionic` accepts, the same seed
//! gives the same table, and bad options fail before any work.

mod common;
use common::*;
use csh_dem::cohesion::ionic::IonicCurve;
use std::process::Command;

fn ionic_mc(dir: &std::path::Path, seed: &str) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_csh-dem"))
        .args([
            "ionic-mc",
            "--box",
            "10",
            "--macro-diameter",
            "3",
            "--sigmas",
            "0.1",
            "--gaps",
            "0.4,0.8,1.6",
            "--equilibration",
            "5",
            "--sweeps",
            "20",
            "--blocks",
            "4",
            "--accuracy",
            "1",
            "--no-png",
            "--seed",
            seed,
            "--output-dir",
        ])
        .arg(dir)
        .output()
        .expect("run csh-dem")
}

#[test]
fn short_sweep_table_feeds_cohesion_table() {
    let dir = out_dir("ionic_mc_short");
    let out = ionic_mc(&dir, "5");
    assert!(
        out.status.success(),
        "ionic-mc failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let file = dir.join("ionic-sigma0.1.txt");
    let curve = IonicCurve::read(&file).expect("table parses");
    assert_eq!(curve.gap, vec![0.4, 0.8, 1.6]);
    assert!(curve.force.iter().all(|f| f.is_finite()));
    assert!(dir.join("ionic.tsv").exists() && dir.join("ionic.svg").exists());

    // same seed, same numbers
    let dir2 = out_dir("ionic_mc_short_again");
    assert!(ionic_mc(&dir2, "5").status.success());
    let again = std::fs::read_to_string(dir2.join("ionic-sigma0.1.txt")).unwrap();
    let first = std::fs::read_to_string(&file).unwrap();
    let body = |s: &str| {
        s.lines()
            .filter(|l| !l.starts_with('#'))
            .map(String::from)
            .collect::<Vec<_>>()
    };
    assert_eq!(body(&first), body(&again));

    let table = dir.join("cohesion.table");
    let out = Command::new(env!("CARGO_BIN_EXE_csh-dem"))
        .args(["cohesion-table", "--ionic"])
        .arg(&file)
        .arg("--output")
        .arg(&table)
        .output()
        .expect("run cohesion-table");
    assert!(
        out.status.success(),
        "cohesion-table rejected the MC table: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(std::fs::read_to_string(&table)
        .unwrap()
        .contains("CSH_COHESION"));
}

#[test]
fn bad_options_fail_fast() {
    let dir = out_dir("ionic_mc_bad");
    for bad in [
        vec!["--gaps", "-0.5"],
        vec!["--box", "6"],
        vec!["--ion-diameter", "-1"],
        vec!["--bogus"],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_csh-dem"))
            .arg("ionic-mc")
            .args(&bad)
            .arg("--output-dir")
            .arg(&dir)
            .output()
            .unwrap();
        assert!(!out.status.success(), "{bad:?} accepted");
        assert!(!String::from_utf8_lossy(&out.stderr).is_empty());
    }
}
