//! A `csh-dem pack` data file is read identically by csh-dem, `lmp` (atom_style sphere) and
//! `liggghts` (atom_style granular): same atom count, positions to the last bit, diameters and
//! masses. Decks: reference/pack_lmp.in (lmp and csh-dem), reference/pack_liggghts.in.
//! Fails (does not skip) when a reference binary is missing.

mod common;
use common::*;

fn make_specimen(dir: &std::path::Path) {
    pack(
        dir,
        &[
            "--method",
            "random",
            "--ratio",
            "0.62",
            "--box",
            "30",
            "30",
            "20",
            "--boundary",
            "p",
            "p",
            "f",
            "--seed",
            "5",
            "--out",
            "pack.data",
            "--no-tables",
        ],
    );
}

fn check(dump: &std::path::Path, data: &csh_dem::output::data::DataFile, what: &str) {
    let d = read_dump(dump);
    let f = d.frame(0);
    assert_eq!(f.atoms.len(), data.natoms, "{what}: atom count");
    let (cx, cy, cz, cd, cm) = (
        d.col("x"),
        d.col("y"),
        d.col("z"),
        d.col("diameter"),
        d.col("mass"),
    );
    let m = csh_dem::output::data::mass_from_density(5.0, 2.604e-3);
    for a in &data.atoms {
        let row = &f.atoms[&a.tag];
        assert_eq!(
            [row[cx], row[cy], row[cz]],
            [a.x.x, a.x.y, a.x.z],
            "{what}: atom {}",
            a.tag
        );
        assert_eq!(row[cd], 5.0);
        assert!((row[cm] - m).abs() < 1e-15 * m, "{what}: mass {}", row[cm]);
    }
}

#[test]
fn lmp_liggghts_and_csh_dem_read_the_packed_data_file() {
    let dir = out_dir("pack_reference");
    make_specimen(&dir);
    let data = csh_dem::output::data::read(dir.join("pack.data").to_str().unwrap()).unwrap();
    assert!(data.natoms > 100);

    lmp(&deck("pack_lmp.in"), &[("out", "lmp.dump")], &dir, 1, "lmp");
    check(&dir.join("lmp.dump"), &data, "lmp");

    csh_dem(
        &deck("pack_lmp.in"),
        &[("out", "ours.dump")],
        &dir,
        "csh-dem",
    );
    check(&dir.join("ours.dump"), &data, "csh-dem");

    liggghts(
        &deck("pack_liggghts.in"),
        &[("out", "liggghts.dump")],
        &dir,
        "liggghts",
    );
    check(&dir.join("liggghts.dump"), &data, "liggghts");
}
