//! A dump written by csh-dem opens in OVITO with the standard particle properties (Particle
//! Identifier, Type, Position, Velocity, Force, Radius, Angular Velocity, Torque) and the same
//! numbers as the text; the lmp dump of the same deck is the control.
//! Needs the Python venv with OVITO that scripts/test.sh creates (CSH_DEM_OVITO_PYTHON).

mod common;
use common::*;
use std::path::{Path, PathBuf};
use std::process::Command;

const VARS: &[(&str, &str)] = &[("dump", "out.dump"), ("steps", "100"), ("every", "50")];

fn python() -> PathBuf {
    let p = std::env::var_os("CSH_DEM_OVITO_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target/venv/bin/python"));
    assert!(
        p.is_file(),
        "no Python with OVITO at {}: run `bash scripts/test.sh` (it creates the venv)",
        p.display()
    );
    p
}

fn ovito_check(dump: &Path) {
    let out = Command::new(python())
        .arg(root().join("tests/ovito_check.py"))
        .arg(dump)
        .args(["--atoms", "2048", "--frames", "3"])
        .output()
        .expect("run ovito_check.py");
    println!("{}", String::from_utf8_lossy(&out.stdout));
    assert!(
        out.status.success(),
        "OVITO check failed for {}:\n{}{}",
        dump.display(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn lmp_dump_opens_in_ovito() {
    let dir = out_dir("ovito_lmp");
    let r = lmp(&deck("fcc_walls.in"), VARS, &dir, 1, "lmp");
    ovito_check(&r.file("out.dump"));
}

#[test]
fn csh_dem_dump_opens_in_ovito() {
    let dir = out_dir("ovito_csh_dem");
    let r = csh_dem(&deck("fcc_walls.in"), VARS, &dir, "csh-dem");
    ovito_check(&r.file("out.dump"));
}
