//! inputs/in.relax brings a packed specimen to rest (kinetic energy per sphere below 1e-4 zJ,
//! largest unbalanced force below 1 pN, the deck's stated thresholds) in csh-dem and in lmp,
//! and the relaxed data file keeps every sphere; inputs/in.relax-csh does the same under the full
//! C-S-H law with cohesion.

mod common;
use common::*;
use std::process::Command;

#[test]
fn relax_deck_reaches_rest_in_csh_dem_and_lmp() {
    let dir = out_dir("pack_relax");
    pack(
        &dir,
        &[
            "--ratio",
            "0.64",
            "--box",
            "40",
            "40",
            "25",
            "--seed",
            "2",
            "--out",
            "specimen.data",
            "--no-tables",
        ],
    );
    let deck = root().join("inputs").join("in.relax");
    let n = csh_dem::output::data::read(dir.join("specimen.data").to_str().unwrap())
        .unwrap()
        .natoms;
    for (tag, run) in [
        (
            "csh-dem",
            csh_dem(
                &deck,
                &[("steps", "8000"), ("out", "ours.data")],
                &dir,
                "csh-dem",
            ),
        ),
        (
            "lmp",
            lmp(
                &deck,
                &[("steps", "8000"), ("out", "lmp.data")],
                &dir,
                1,
                "lmp",
            ),
        ),
    ] {
        let log = std::fs::read_to_string(&run.log).unwrap();
        assert!(log.contains("relax: AT REST"), "{tag}: {log}");
        let file = if tag == "lmp" {
            "lmp.data"
        } else {
            "ours.data"
        };
        let relaxed = csh_dem::output::data::read(dir.join(file).to_str().unwrap()).unwrap();
        assert_eq!(relaxed.natoms, n, "{tag}");
    }
}

/// inputs/in.relax-csh: the quick 0.64 specimen comes to rest under the full C-S-H law
/// (cohesion table included) at the deck's thresholds, and keeps its structure: the solid
/// fraction of the 5 nm cores stays that of a 0.64 packing of 5.45 nm envelopes,
/// 0.64 (5/5.45)^3 = 0.494, within 0.01.
#[test]
fn csh_relax_deck_reaches_rest_under_cohesion_and_keeps_the_ratio() {
    let dir = out_dir("pack_relax_csh");
    let inputs = root().join("inputs");
    let data = inputs.join("specimen-quick-0.64.data");
    let table = inputs.join("cohesion-0.19nN.table");
    let run = csh_dem(
        &inputs.join("in.relax-csh"),
        &[
            ("data", data.to_str().unwrap()),
            ("cohesion", table.to_str().unwrap()),
            ("out", "relaxed.data"),
        ],
        &dir,
        "csh-dem",
    );
    let log = std::fs::read_to_string(&run.log).unwrap();
    assert!(log.contains("relax: AT REST"), "{log}");
    let n = csh_dem::output::data::read(data.to_str().unwrap())
        .unwrap()
        .natoms;
    let relaxed = dir.join("relaxed.data");
    assert_eq!(
        csh_dem::output::data::read(relaxed.to_str().unwrap())
            .unwrap()
            .natoms,
        n
    );
    let out = Command::new(env!("CARGO_BIN_EXE_csh-dem"))
        .args(["pack", "--measure", relaxed.to_str().unwrap()])
        .args(["--boundary", "p", "p", "f", "--no-tables"])
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    let ratio: f64 = text
        .lines()
        .find(|l| l.contains("ratio in the interior"))
        .and_then(|l| l.rsplit(": ").next())
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or_else(|| panic!("no interior ratio in: {text}"));
    let expected = 0.64 * (5.0f64 / 5.45).powi(3);
    println!("relaxed interior solid fraction {ratio:.4} (expected {expected:.4})");
    assert!((ratio - expected).abs() < 0.01, "{ratio} vs {expected}");
}
