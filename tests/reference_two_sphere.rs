//! Case (a): two spheres, csh-dem against lmp, time series of every dumped column at every step,
//! in nano and in SI units. Agreement required: 1e-9 of the largest magnitude of each vector
//! quantity over the series (positions as displacements from step 0).
//!
//! Each case also checks that the lmp SI run equals the lmp nano run after unit conversion, which
//! proves the deck's unit scaling (and so that the SI comparison tests the same physics).

mod common;
use common::*;

const TOL: f64 = 1e-9;

/// (deck, -var list) of each two-sphere case.
fn case(name: &str) -> (&'static str, Vec<(&'static str, &'static str)>) {
    match name {
        "normal" => ("two_sphere_wiggle.in", vec![]),
        "slide" => (
            "two_sphere_wiggle.in",
            vec![("x2", "4.95"), ("wx", "0"), ("wy", "0.05")],
        ),
        "roll" => ("two_sphere_rotate.in", vec![]),
        "twist" => ("two_sphere_rotate.in", vec![("ax", "1"), ("az", "0")]),
        "collide" => ("two_sphere_collide.in", vec![]),
        "collide_damped" => (
            "two_sphere_collide.in",
            vec![("damp", "tsuji"), ("eta", "0.5")],
        ),
        _ => unreachable!("unknown case {name}"),
    }
}

fn vars<'a>(extra: &[(&'a str, &'a str)], si: bool) -> Vec<(&'a str, &'a str)> {
    let mut v = vec![("dump", "out.dump")];
    v.extend_from_slice(extra);
    if si {
        v.extend_from_slice(SI);
    }
    v
}

fn cross_validate(name: &str, si: bool) {
    let (file, extra) = case(name);
    let tag = format!("two_sphere_{name}_{}", if si { "si" } else { "nano" });
    let vars = vars(&extra, si);
    let lmp_dir = out_dir(&format!("{tag}/lmp"));
    let dem_dir = out_dir(&format!("{tag}/csh-dem"));
    let l = lmp(&deck(file), &vars, &lmp_dir, 1, "lmp");
    let c = csh_dem(&deck(file), &vars, &dem_dir, "csh-dem");
    let a = read_dump(&l.file("out.dump"));
    let b = read_dump(&c.file("out.dump"));
    assert_eq!(a.steps(), b.steps(), "{tag}: dumped steps differ");
    let w = compare(&a, &b, ALL, Scale::Series, 1e-300);
    assert_within(&format!("{tag} csh-dem vs lmp"), &w, TOL);
}

/// Multiplies every dimensioned column of an SI dump back into nano units.
fn si_to_nano(d: &mut Dump) {
    let factor = |c: &str| -> f64 {
        match c {
            "x" | "y" | "z" | "radius" => 1e9,
            "vx" | "vy" | "vz" => 1.0,
            "fx" | "fy" | "fz" => 1e12,
            "omegax" | "omegay" | "omegaz" => 1e-9,
            "tqx" | "tqy" | "tqz" => 1e21,
            _ => 1.0,
        }
    };
    let f: Vec<f64> = d.columns.iter().map(|c| factor(c)).collect();
    for fr in &mut d.frames {
        for row in fr.atoms.values_mut() {
            for (v, k) in row.iter_mut().zip(&f) {
                *v *= k;
            }
        }
    }
}

/// lmp in SI equals lmp in nano units after conversion: the deck scales its numbers correctly.
fn units_control(name: &str) {
    let (file, extra) = case(name);
    let dir = out_dir(&format!("two_sphere_{name}_units_lmp"));
    let nano = lmp(&deck(file), &vars(&extra, false), &dir, 1, "nano");
    let a = read_dump(&nano.file("out.dump"));
    std::fs::rename(nano.file("out.dump"), nano.file("nano.dump")).unwrap();
    let si = lmp(&deck(file), &vars(&extra, true), &dir, 1, "si");
    let mut b = read_dump(&si.file("out.dump"));
    si_to_nano(&mut b);
    let w = compare(&a, &b, ALL, Scale::Series, 1e-300);
    // REFERENCE-NOTES: si and nano agree to ~1e-11; the dump's 15 digits limit this to ~1e-14.
    assert_within(&format!("two_sphere_{name} lmp si vs lmp nano"), &w, 1e-9);
}

macro_rules! two_sphere_case {
    ($name:ident, $case:literal) => {
        mod $name {
            #[test]
            fn nano_csh_dem_vs_lmp() {
                super::cross_validate($case, false);
            }
            #[test]
            fn si_csh_dem_vs_lmp() {
                super::cross_validate($case, true);
            }
            #[test]
            fn lmp_si_equals_lmp_nano() {
                super::units_control($case);
            }
        }
    };
}

two_sphere_case!(normal_hertz_approach, "normal");
two_sphere_case!(tangential_slip_and_back, "slide");
two_sphere_case!(rolling_sds_under_preload, "roll");
two_sphere_case!(twisting_sds_under_preload, "twist");
two_sphere_case!(oblique_collision, "collide");
two_sphere_case!(damped_oblique_collision, "collide_damped");
