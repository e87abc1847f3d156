//! A dump written by csh-dem opens in OVITO with the standard particle properties (Particle
//! Identifier, Type, Position, Velocity, Force, Radius, Angular Velocity, Torque) and the same
//! numbers as the text; the lmp dump of the same deck is the control.
//! Needs the Python venv with OVITO that scripts/test.sh creates (CSH_DEM_OVITO_PYTHON).

mod common;
use common::*;
use std::path::Path;
use std::process::Command;

const VARS: &[(&str, &str)] = &[("dump", "out.dump"), ("steps", "100"), ("every", "50")];

/// The same deck writing `out.dump.gz` (compressed as lmp does: tests/ovito_check.py reads the
/// text through gzip too and compares OVITO's values with it).
const VARS_GZ: &[(&str, &str)] = &[("dump", "out.dump.gz"), ("steps", "100"), ("every", "50")];

fn ovito_check(dump: &Path) {
    let out = Command::new(venv_python())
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

#[test]
fn lmp_gz_dump_opens_in_ovito() {
    let dir = out_dir("ovito_lmp_gz");
    let r = lmp(&deck("fcc_walls.in"), VARS_GZ, &dir, 1, "lmp");
    ovito_check(&r.file("out.dump.gz"));
}

#[test]
fn csh_dem_gz_dump_opens_in_ovito_and_holds_the_text_dump() {
    let dir = out_dir("ovito_csh_dem_gz");
    let r = csh_dem(&deck("fcc_walls.in"), VARS_GZ, &dir, "csh-dem");
    ovito_check(&r.file("out.dump.gz"));
    let plain = csh_dem(&deck("fcc_walls.in"), VARS, &dir, "csh-dem-text");
    let mut text = Vec::new();
    std::io::Read::read_to_end(
        &mut flate2::read::MultiGzDecoder::new(std::fs::File::open(r.file("out.dump.gz")).unwrap()),
        &mut text,
    )
    .unwrap();
    assert!(
        text == std::fs::read(plain.file("out.dump")).unwrap(),
        "the .gz does not hold the text dump byte for byte"
    );
}
