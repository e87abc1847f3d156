//! fix adapt atom diameter (src/fix/adapt.rs): the LAMMPS dialect against lmp on two spheres
//! for each keyword, the masses of `scale yes reset yes` against the closed form (lmp 2021
//! rescales them wrongly), a growth into contact that outruns the neighbor skin, and the
//! errors for what is not supported. The LIGGGHTS dialect runs the packing tutorial against
//! liggghts (tests/examples_liggghts.rs).

mod common;
use common::{csh_dem, deck, lmp, out_dir, read_dump};
use std::process::Command;

/// reference/adapt.in in both codes, for each keyword set: the radii and masses at every
/// fifth step of two runs, and after them (reset restores the radii), are byte-identical to
/// lmp's (%20.15g).
#[test]
fn adapt_matches_lmp_for_each_keyword() {
    for (case, kw) in [
        ("plain", ""),
        ("scale", "scale yes"),
        ("mass_no", "mass no"),
        ("reset", "reset yes"),
    ] {
        let dir = out_dir(&format!("fix_adapt_{case}"));
        let (ld, cd) = (dir.join("lmp"), dir.join("csh"));
        std::fs::create_dir_all(&ld).unwrap();
        std::fs::create_dir_all(&cd).unwrap();
        let vars = [("kw", kw)];
        lmp(&deck("adapt.in"), &vars, &ld, 1, "lmp");
        csh_dem(&deck("adapt.in"), &vars, &cd, "csh");
        for file in ["adapt.dump", "final.dump"] {
            let read = |d: &std::path::Path| std::fs::read_to_string(d.join(file)).unwrap();
            let (l, c) = (read(&ld), read(&cd));
            assert!(l.lines().count() > 10, "{case}: lmp wrote no {file}");
            assert!(l == c, "{case}: csh-dem's {file} differs from lmp's");
        }
        println!("'{kw}': adapt.dump and final.dump byte-identical to lmp's");
    }
}

/// `scale yes reset yes`: after the runs the radii are back (0.05, 0.1) and so are the masses
/// of densities 1000 and 2000 (1e-12). lmp 29Sep2021 multiplies the masses by the cube of the
/// last scale instead of the radius ratio on the reset (asserted, so a fixed lmp shows here).
#[test]
fn scale_and_reset_restore_radii_and_masses() {
    let dir = out_dir("fix_adapt_scale_reset");
    let (ld, cd) = (dir.join("lmp"), dir.join("csh"));
    std::fs::create_dir_all(&ld).unwrap();
    std::fs::create_dir_all(&cd).unwrap();
    let vars = [("kw", "scale yes reset yes")];
    lmp(&deck("adapt.in"), &vars, &ld, 1, "lmp");
    csh_dem(&deck("adapt.in"), &vars, &cd, "csh");
    let ball = |r: f64, rho: f64| 4.0 / 3.0 * std::f64::consts::PI * r * r * r * rho;
    let expected = [(1, 0.05, ball(0.05, 1000.0)), (2, 0.1, ball(0.1, 2000.0))];
    let worst = |d: &std::path::Path| {
        let f = read_dump(&d.join("final.dump"));
        let fr = &f.frames[0];
        let (r, m) = (f.col("radius"), f.col("mass"));
        expected
            .iter()
            .map(|&(id, r0, m0)| {
                let a = &fr.atoms[&id];
                assert_eq!(a[r], r0, "atom {id}: radius not reset");
                ((a[m] - m0) / m0).abs()
            })
            .fold(0.0, f64::max)
    };
    let (c, l) = (worst(&cd), worst(&ld));
    println!("masses after the reset: csh-dem {c:.1e}, lmp {l:.1e} off the density's");
    assert!(c < 1e-12);
    assert!(
        l > 0.1,
        "lmp's reset masses are right now ({l:.1e}): update the docs"
    );
}

/// reference/adapt_contact.in: the growth at step 10 overlaps the spheres by 0.01 past a list
/// built without their pair; the list is rebuilt before the forces, so step 10 has
/// |fx| = kn 0.01 = 10 on both, pushing them apart, and steps before have none.
#[test]
fn growth_into_contact_is_seen_at_once() {
    let dir = out_dir("fix_adapt_contact");
    csh_dem(&deck("adapt_contact.in"), &[], &dir, "csh");
    let d = read_dump(&dir.join("contact.dump"));
    for step in 0..10 {
        assert_eq!(d.frame(step).atoms[&1][d.col("fx")], 0.0, "step {step}");
    }
    let f = d.frame(10);
    let (fx, r) = (d.col("fx"), d.col("radius"));
    assert_eq!(f.atoms[&1][r], 0.155);
    let (f1, f2) = (f.atoms[&1][fx], f.atoms[&2][fx]);
    println!("step 10: fx = {f1}, {f2}");
    assert!((f1 + 10.0).abs() < 1e-9 && (f2 - 10.0).abs() < 1e-9);
}

/// What fix adapt refuses, each with the file, line and word: pair/kspace adaptations, atom
/// charge, LIGGGHTS `scale yes` and `mass`, an atom-style variable in a LAMMPS deck, a
/// variable that does not exist.
#[test]
fn unsupported_adaptations_are_errors_naming_the_word() {
    let dir = out_dir("fix_adapt_errors");
    let head = |style: &str| {
        format!(
            "atom_style {style}\nunits si\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\n\
             create_atoms 1 single 0.5 0.5 0.5\nset atom 1 diameter 0.1\n\
             pair_style granular\n\
             pair_coeff * * hooke 1000 0.5 tangential linear_nohistory 0 0.5\n\
             variable e equal 1\nvariable a atom 0.1+0*x\n"
        )
    };
    let cases = [
        (
            "sphere",
            "fix f all adapt 1 pair lj/cut epsilon 1 1 v_e\n",
            "11:19",
            "not supported",
        ),
        (
            "sphere",
            "fix f all adapt 1 kspace v_e\n",
            "11:19",
            "not supported",
        ),
        (
            "sphere",
            "fix f all adapt 1 atom charge v_e\n",
            "11:24",
            "carry no charge",
        ),
        (
            "sphere",
            "fix f all adapt 1 atom diameter 0.2\n",
            "11:33",
            "variable v_name",
        ),
        (
            "sphere",
            "fix f all adapt 1 atom diameter v_e bogus no\n",
            "11:37",
            "unknown fix adapt keyword",
        ),
        (
            "granular",
            "fix f all adapt 1 atom diameter v_e scale yes\n",
            "11:37",
            "LIGGGHTS 3.8.0 does nothing",
        ),
        (
            "granular",
            "fix f all adapt 1 atom diameter v_e mass no\n",
            "11:37",
            "(LIGGGHTS)",
        ),
        (
            "sphere",
            "fix f all adapt 1 atom diameter v_a\nrun 1\n",
            "11:33",
            "equal-style variable only",
        ),
        (
            "sphere",
            "fix f all adapt 1 atom diameter v_zz\nrun 1\n",
            "11:33",
            "does not exist",
        ),
    ];
    for (style, line, at, message) in cases {
        let deck = format!("{}{line}", head(style));
        std::fs::write(dir.join("in.bad"), deck).unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_csh-dem"))
            .args(["-log", "none", "-in", "in.bad"])
            .current_dir(&dir)
            .output()
            .unwrap();
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{line}: accepted");
        assert!(
            e.starts_with(&format!("in.bad:{at}: error:")) && e.contains(message),
            "{line}: {e}"
        );
    }
}
