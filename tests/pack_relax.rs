//! inputs/in.relax brings a packed specimen to rest (kinetic energy per sphere below 1e-4 zJ,
//! largest unbalanced force below 1 pN, the deck's stated thresholds) in csh-dem and in lmp,
//! and the relaxed data file keeps every sphere.

mod common;
use common::*;
use std::process::Command;

#[test]
fn relax_deck_reaches_rest_in_csh_dem_and_lmp() {
    let dir = out_dir("pack_relax");
    let out = Command::new(env!("CARGO_BIN_EXE_csh-dem"))
        .args([
            "pack", "--ratio", "0.64", "--box", "40", "40", "25", "--seed", "2",
        ])
        .args(["--out", "specimen.data", "--no-tables"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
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
