//! Indenters as fix wall/gran/region walls: closed-form Hertz, the Berkovich apex against a
//! sphere, moving/rotating regions against lmp (29 Sep 2021), and bad input.

mod common;

use common::{csh_dem, deck, lmp, out_dir, read_thermo};
use std::collections::BTreeMap;
use std::path::Path;

const E: f64 = 57000.0;
const NU: f64 = 0.25;

fn thermo_col(log: &Path, name: &str) -> Vec<f64> {
    let blocks = read_thermo(log);
    blocks.last().expect("no thermo block").column(name)
}

/// F = 4/3 E* sqrt(R*) delta^1.5 for a sphere of radius 2.5 and an indenter of radius `rind`.
fn hertz(rind: f64, delta: f64) -> f64 {
    let estar = E / (2.0 * (1.0 - NU * NU));
    let rs = 2.5 * rind / (2.5 + rind);
    4.0 / 3.0 * estar * rs.sqrt() * delta.max(0.0).powf(1.5)
}

#[test]
fn rigid_sphere_into_one_particle_is_closed_form_hertz() {
    let dir = out_dir("indent_sphere_hertz");
    for r in ["5.0", "2.0"] {
        let run = csh_dem(
            &deck("indent_sphere_hertz.in"),
            &[("R", r)],
            &dir,
            &format!("ours_{r}"),
        );
        let dz = thermo_col(&run.log, "v_dz");
        let fz = thermo_col(&run.log, "c_fz");
        let rind: f64 = r.parse().unwrap();
        let mut worst = 0.0f64;
        for (d, f) in dz.iter().zip(&fz).skip(1) {
            let want = hertz(rind, -d);
            worst = worst.max((-f - want).abs() / want);
        }
        eprintln!("R = {r}: worst relative deviation from Hertz {worst:e}");
        assert!(worst < 1e-11, "R = {r}: {worst:e}");
        assert!(fz.iter().any(|&f| f < -1000.0), "no load built up");
    }
}

#[test]
fn sphere_indenter_matches_lmp_with_wall_modulus_workaround() {
    let dir = out_dir("indent_sphere_lmp");
    let ours = csh_dem(&deck("indent_sphere_hertz.in"), &[], &dir, "ours");
    let theirs = lmp(
        &deck("indent_sphere_hertz.in"),
        &[("Ew", &format!("{}", E / (1.0 + NU)))],
        &dir,
        1,
        "lmp",
    );
    let a = thermo_col(&ours.log, "c_fz");
    let b = thermo_col(&theirs.log, "c_fz");
    assert_eq!(a.len(), b.len());
    let fmax = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let worst = a
        .iter()
        .zip(&b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / fmax;
    eprintln!("sphere indenter vs lmp: worst |diff|/max {worst:e}");
    assert!(fmax > 1000.0 && worst < 1e-12, "{worst:e}");
}

/// Below the blend depth the Berkovich apex is the sphere of radius R: the same load.
#[test]
fn berkovich_apex_equals_sphere_of_tip_radius() {
    let dir = out_dir("indent_berkovich_apex");
    let text = std::fs::read_to_string(deck("indent_sphere_hertz.in")).unwrap();
    let line = "region          ind sphere 0 0 ${z0} ${R} side out move NULL NULL v_dz units box";
    assert!(text.contains(line));
    let bdeck = dir.join("in.berkovich");
    std::fs::write(
        &bdeck,
        text.replace(
            line,
            "region          ind berkovich 0 0 2.5 ${R} side out move NULL NULL v_dz units box",
        ),
    )
    .unwrap();
    let sphere = csh_dem(&deck("indent_sphere_hertz.in"), &[], &dir, "sphere");
    let berk = csh_dem(&bdeck, &[], &dir, "berkovich");
    let a = thermo_col(&sphere.log, "c_fz");
    let b = thermo_col(&berk.log, "c_fz");
    let fmax = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let worst = a
        .iter()
        .zip(&b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / fmax;
    eprintln!("berkovich apex vs sphere: worst |diff|/max {worst:e} (max load {fmax})");
    assert!(fmax > 1000.0 && worst < 1e-12, "{worst:e}");
}

/// (step, id) -> fx fy fz tqx tqy tqz
fn read_dump(path: &Path) -> BTreeMap<(i64, i64), [f64; 6]> {
    let d = common::read_dump(path);
    let cols: Vec<usize> = ["fx", "fy", "fz", "tqx", "tqy", "tqz"]
        .iter()
        .map(|c| d.col(c))
        .collect();
    let mut out = BTreeMap::new();
    for fr in &d.frames {
        for (id, row) in &fr.atoms {
            let mut v = [0.0; 6];
            for (j, &c) in cols.iter().enumerate() {
                v[j] = row[c];
            }
            out.insert((fr.step, *id), v);
        }
    }
    out
}

#[test]
fn moving_and_rotating_region_walls_match_lmp() {
    let dir = out_dir("indent_region_walls");
    let gstar = E * 1e6 / (4.0 * (2.0 - NU) * (1.0 + NU));
    let ew = format!("{:.17e}", E * 1e6 / (1.0 + NU));
    let kt = format!("{:.17e}", 8.0 * gstar);
    let d = deck("indent_region_walls.in");
    csh_dem(&d, &[("dump", "ours.dump")], &dir, "ours");
    lmp(
        &d,
        &[("dump", "lmp.dump"), ("Ew", &ew), ("ktw", &kt)],
        &dir,
        1,
        "lmp",
    );
    let a = read_dump(&dir.join("ours.dump"));
    let b = read_dump(&dir.join("lmp.dump"));
    assert_eq!(a.len(), b.len());
    for id in 1..=4 {
        let (mut fm, mut tm, mut df, mut dt) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for (k, l) in b.iter().filter(|(k, _)| k.1 == id) {
            let o = &a[k];
            for j in 0..3 {
                fm = fm.max(l[j].abs());
                tm = tm.max(l[j + 3].abs());
                df = df.max((o[j] - l[j]).abs());
                dt = dt.max((o[j + 3] - l[j + 3]).abs());
            }
        }
        eprintln!(
            "particle {id}: force diff/max {:e} (max {fm:e}), torque diff/max {:e}",
            df / fm,
            dt / tm.max(1e-300)
        );
        assert!(fm > 0.0, "particle {id} never touched its wall");
        assert!(df < 1e-10 * fm && dt <= 1e-10 * tm, "particle {id}");
    }
}

/// Run csh-dem on deck text that must fail; returns its stderr.
fn fails(name: &str, text: &str) -> String {
    let dir = out_dir(name);
    let p = dir.join("in.bad");
    std::fs::write(&p, text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_csh-dem"))
        .current_dir(&dir)
        .args(["-in", "in.bad", "-log", "none"])
        .output()
        .unwrap();
    assert!(!out.status.success(), "{name}: the deck should fail");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

const HEAD: &str = "units nano\natom_style sphere\nboundary f f f\n\
region box block -20 20 -20 20 -20 20 units box\ncreate_box 1 box\n\
create_atoms 1 single 0 0 0 units box\nset atom 1 diameter 5\nset atom 1 density 2.604e-3\n\
pair_style granular\npair_coeff * * hertz/material 57000 0 0.25 tangential linear_history 0 0 0\n\
timestep 0.0005\n";
const LAW: &str = "hertz/history 1000 NULL 0 NULL 0.5 0";

#[test]
fn bad_indenter_input_gives_clear_errors() {
    let cases: [(&str, String, &[&str]); 6] = [
        (
            "unknown_region",
            format!("fix w all wall/gran/region {LAW} region nosuch\n"),
            &["unknown region 'nosuch'"],
        ),
        (
            "missing_region_id",
            format!("fix w all wall/gran/region {LAW} region\n"),
            &["region ID"],
        ),
        (
            "missing_region_keyword",
            format!("region s sphere 0 0 9 5 side out units box\nfix w all wall/gran/region {LAW} s\n"),
            &["region"],
        ),
        (
            "prism_has_no_surface",
            format!(
                "region p prism -5 5 -5 5 3 9 0 0 0 units box\nfix w all wall/gran/region {LAW} region p\n"
            ),
            &["not prism"],
        ),
        (
            "berkovich_bad_radius",
            "region t berkovich 0 0 3 -5 side out units box\n".to_string(),
            &["tip radius must be positive"],
        ),
        (
            "indenter_starts_inside",
            format!(
                "region t berkovich 0 0 -1 5 side out units box\n\
fix w all wall/gran/region {LAW} region t\nrun 1\n"
            ),
            &["start with their centre inside the indenter", "region t"],
        ),
    ];
    for (name, body, wants) in cases {
        let err = fails(name, &format!("{HEAD}{body}"));
        for w in wants {
            assert!(err.contains(w), "{name}: '{w}' not in:\n{err}");
        }
    }
}

/// Flat punch on a 576-sphere fcc block (reference/indent_flat_punch.in), csh-dem against lmp
/// with the wall workaround of REFERENCE-NOTES defect 1. Measured: the loading branch agrees to
/// 1e-14 of the peak load (the same floating-point path); after the turnaround, during the
/// block's rebound, a pair-contact event at step ~2147 in the specimen's interior makes the
/// curves part at the 1e-5 level (7.8e-5 of the peak load at worst). Tolerances: loading 1e-9
/// of the peak (rounding growth, 5 orders of margin), unloading 1e-3 of the peak (a chaotic
/// multi-contact system: REFERENCE-NOTES expects statistical agreement, here it stays 13x
/// inside).
#[test]
fn flat_punch_on_fcc_block_matches_lmp() {
    let dir = out_dir("indent_flat_punch");
    let d = deck("indent_flat_punch.in");
    let gstar = E / (4.0 * (2.0 - NU) * (1.0 + NU));
    let ew = format!("{}", E / (1.0 + NU));
    let kt = format!("{:.15e}", 8.0 * gstar);
    let ours = csh_dem(&d, &[], &dir, "ours");
    let theirs = lmp(&d, &[("Ew", &ew), ("ktw", &kt)], &dir, 1, "lmp");
    let depth = thermo_col(&ours.log, "v_depthnow");
    let a = thermo_col(&ours.log, "v_load");
    let b = thermo_col(&theirs.log, "v_load");
    let na = thermo_col(&ours.log, "c_nc");
    let nb = thermo_col(&theirs.log, "c_nc");
    assert_eq!(a.len(), b.len());
    let pmax = b.iter().fold(0.0f64, |m, v| m.max(*v));
    let turn = depth
        .iter()
        .enumerate()
        .fold(0, |k, (i, d)| if *d > depth[k] { i } else { k });
    let worst =
        |r: std::ops::Range<usize>| r.map(|i| (a[i] - b[i]).abs()).fold(0.0f64, f64::max) / pmax;
    let (load, unload) = (worst(0..turn + 1), worst(turn + 1..a.len()));
    eprintln!(
        "flat punch: peak load {pmax:.1} pN at depth {:.3} nm; loading |diff|/peak {load:e}, \
         unloading {unload:e}",
        depth[turn]
    );
    assert!(pmax > 5e4, "the punch barely loaded the block ({pmax})");
    assert!(load < 1e-9, "loading branch {load:e}");
    assert!(unload < 1e-3, "unloading branch {unload:e}");
    assert_eq!(
        na[..=turn],
        nb[..=turn],
        "contact counts differ while loading"
    );
}

#[test]
fn union_and_intersect_walls_match_lmp() {
    let dir = out_dir("indent_union_intersect");
    let d = deck("indent_union_intersect.in");
    csh_dem(&d, &[("dump", "ours.dump")], &dir, "ours");
    lmp(&d, &[("dump", "lmp.dump")], &dir, 1, "lmp");
    let a = read_dump(&dir.join("ours.dump"));
    let b = read_dump(&dir.join("lmp.dump"));
    assert_eq!(a.len(), b.len());
    for id in [2, 3] {
        let (mut fm, mut df) = (0.0f64, 0.0f64);
        for (k, l) in b.iter().filter(|(k, _)| k.1 == id) {
            for j in 0..6 {
                fm = fm.max(l[j].abs());
                df = df.max((a[k][j] - l[j]).abs());
            }
        }
        eprintln!(
            "union/intersect particle {id}: diff/max {:e} (max {fm:e})",
            df / fm
        );
        assert!(fm > 0.0 && df < 1e-12 * fm, "particle {id}");
    }
}

/// Union of two spheres from outside, touching both at step 0 (setup force, no history):
/// the load is the two Hertz contacts (hertz/history: F = kn delta sqrt(delta R*), R* = r R/(r+R))
/// projected on z. lmp 2021 gives NaN here.
#[test]
fn union_of_spheres_from_outside_is_two_hertz_contacts() {
    let dir = out_dir("indent_union_out");
    let text = std::fs::read_to_string(deck("indent_union_intersect.in")).unwrap();
    let p = dir.join("in.uout");
    std::fs::write(
        &p,
        text.replace(
            "timestep        1e-12",
            "timestep        1e-12\nthermo_style custom step f_w1[1] f_w1[3]\nthermo_modify format float %20.15g\nthermo 1",
        ),
    )
    .unwrap();
    let run = csh_dem(&p, &[("uout", "1"), ("steps", "0")], &dir, "ours");
    let fz = thermo_col(&run.log, "f_w1[3]")[0];
    let fx = thermo_col(&run.log, "f_w1[1]")[0];
    let (r, rs) = (2.5e-9f64, 5e-9f64);
    let dist = (3e-9f64.powi(2) + 6.7e-9f64.powi(2)).sqrt();
    let delta = r + rs - dist;
    let rstar = r * rs / (r + rs);
    let want = 2.0 * 4e10 * delta * (delta * rstar).sqrt() * (6.7e-9 / dist);
    eprintln!("union from outside: load {fz:e}, closed form {want:e}");
    assert!((fz - want).abs() < 1e-12 * want, "{fz} vs {want}");
    assert!(fx.abs() < 1e-12 * want);
}

/// The main job, inputs/in.indent, on a small fcc block written by write_data: the tip
/// approaches, touches (at depth h0 below the mean surface, with a small load), loads to the requested
/// depth with the load building up under the tip, retracts to its start, and the analysis
/// prints M and H. A depth beyond half the specimen is refused before any curve is written.
#[test]
fn main_indentation_deck_runs_on_a_data_file() {
    let dir = out_dir("indent_main");
    let mk = dir.join("in.mkfcc");
    std::fs::write(
        &mk,
        "units nano\natom_style sphere\natom_modify map array\nboundary p p f\n\
region box block 0 $(5*sqrt(2)*5.45) 0 $(5*sqrt(2)*5.45) -5 40 units box\ncreate_box 1 box\n\
lattice fcc $(sqrt(2)*5.45)\nregion spec block 0 5 0 5 0 4 units lattice\n\
create_atoms 1 region spec\nset atom * diameter 5.45\nset atom * density 2.604e-3\n\
write_data fcc.data\n",
    )
    .unwrap();
    csh_dem(&mk, &[], &dir, "mkfcc");
    let deck = common::root().join("inputs").join("in.indent");
    let table = common::root().join("inputs").join("cohesion-0.19nN.table");
    let table = table.to_str().unwrap();
    let run = csh_dem(
        &deck,
        &[
            ("data", "fcc.data"),
            ("cohesion", table),
            ("depth", "1.0"),
            ("settle", "200"),
            ("every", "20"),
        ],
        &dir,
        "main",
    );
    let text = std::fs::read_to_string(dir.join("indent.curve")).unwrap();
    assert!(text.starts_with("# step depth load contacts ke"), "{text}");
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
        .collect();
    // depth 0 is the mean surface under the footprint; the curve starts at the first contact,
    // at depth h0 (fix print writes on multiples of `every`, 20 steps = 0.01 nm of travel)
    let log = std::fs::read_to_string(&run.log).unwrap();
    let h0: f64 = log
        .lines()
        // the echoed deck line holds the literal `${h0}`: take the first line whose word parses
        .find_map(|l| {
            l.split("first contact at depth ")
                .nth(1)?
                .split_whitespace()
                .next()?
                .parse::<f64>()
                .ok()
        })
        .unwrap_or_else(|| panic!("no depth zero line in the log:\n{log}"));
    assert!(
        (0.0..0.01).contains(&(rows[0][1] - h0)) && rows[0][3] >= 1.0,
        "starts at first contact (depth {h0}): {:?}",
        rows[0]
    );
    let dmax = rows.iter().map(|r| r[1]).fold(f64::MIN, f64::max);
    assert!((dmax - 1.0).abs() <= 0.01, "max depth {dmax}");
    let at_max = rows.iter().find(|r| r[1] == dmax).unwrap();
    assert!(at_max[2] > 1000.0, "no load at max depth: {at_max:?}");
    assert!(
        rows.last().unwrap()[1] < 0.0 && rows.last().unwrap()[2] == 0.0,
        "not retracted"
    );
    let line = log
        .lines()
        .find(|l| l.starts_with("main job: M = "))
        .unwrap_or_else(|| panic!("no M and H in the log:\n{log}"));
    let num = |key: &str| -> f64 {
        let rest = &line[line.find(key).unwrap() + key.len()..];
        rest.split_whitespace().next().unwrap().parse().unwrap()
    };
    let (m, h) = (num("M = "), num("H = "));
    eprintln!("{line}");
    assert!(m > 0.0 && h > 0.0 && m > h, "M {m} GPa, H {h} GPa");

    // a depth beyond half the specimen: refused, nothing written
    let bad = dir.join("bad");
    std::fs::create_dir_all(&bad).unwrap();
    std::fs::copy(dir.join("fcc.data"), bad.join("fcc.data")).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_csh-dem"))
        .args(["-in", deck.to_str().unwrap(), "-log", "none"])
        .args(["-var", "data", "fcc.data", "-var", "cohesion", table])
        .args(["-var", "depth", "100", "-var", "settle", "10"])
        .current_dir(&bad)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        !out.status.success() && stdout.contains("at most half"),
        "{stdout}"
    );
    assert!(!bad.join("indent.curve").exists());
}
