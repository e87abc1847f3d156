//! LIGGGHTS triangle-mesh walls against `liggghts` (LIGGGHTS-PUBLIC 3.8.0): fix
//! mesh/surface/stress, fix move/mesh and fix wall/gran ... mesh, the same deck in
//! `reference/liggghts/mesh_*.in` run unchanged by both programs (stdout captured: LIGGGHTS
//! crashes with `-screen none` once a mesh is loaded, REFERENCE-NOTES defect 5).
//!
//! - mesh_plate: three spheres pressed and sheared by a moving flat two-triangle mesh (across
//!   the coplanar seam, past an outer edge), linear, wiggle and linear/variable motion: every
//!   dumped column at every 10th step to 1e-9 of its series maximum, and the mesh force and
//!   torque f_ID[1..6] to 1e-9 of the largest force/torque magnitude, f_ID[7..9] (the
//!   reference point, moving with the mesh) to 1e-9.
//! - mesh_pyramid: spheres under the apex (corner), a ridge (edge) and a face of a turning,
//!   descending square pyramid (binary STL, two movers): the same tolerances.
//! - mesh_berkovich: the Berkovich STL of `csh-dem berkovich` (1357 triangles) pressed into
//!   a 484-sphere fcc block: the load f_ID[3] to 1e-9 of the peak while the contacts are the
//!   first ones (elastic loading, step <= 340, 1.7 nm travel), then within 1 % RMS and 3 %
//!   worst of the peak (measured: 2.0e-4 RMS, 4.7e-4 worst; elastic part 1.2e-13). The curves part at step 358 when a
//!   particle pair that had separated at step 329 touches again: LIGGGHTS keeps the stale
//!   tangential spring of a separated pair while it stays in the neighbour list
//!   (surfacesClose runs only with contact_distance_factor > 1), csh-dem's pair style does
//!   not; from there the block's chaotic dynamics take over (REFERENCE-NOTES).
//! - mesh_berkovich_reverse: the same indentation reversed between two runs by `unfix` and a
//!   new fix move/mesh with the opposite velocity.

mod common;
use common::*;
use std::path::{Path, PathBuf};

const TOL: f64 = 1e-9;

fn lig_deck(name: &str) -> PathBuf {
    root().join("reference").join("liggghts").join(name)
}

fn path_str(p: &Path) -> String {
    p.to_str().expect("utf-8 path").to_string()
}

/// Runs `file` in both codes with `vars`; returns (liggghts, csh-dem) runs.
fn run_both(tag: &str, file: &str, vars: &[(&str, &str)]) -> (Run, Run) {
    let lig_dir = out_dir(&format!("mesh_{tag}/liggghts"));
    let dem_dir = out_dir(&format!("mesh_{tag}/csh-dem"));
    let l = liggghts(&lig_deck(file), vars, &lig_dir, "liggghts");
    let c = csh_dem(&lig_deck(file), vars, &dem_dir, "csh-dem");
    (l, c)
}

/// Worst difference of thermo columns `cols` (csh-dem names; LIGGGHTS drops the `f_`),
/// scaled by the largest magnitude over the series and over all of `cols` together.
fn thermo_worst(l: &Run, c: &Run, cols: &[&str]) -> f64 {
    let ta = &read_thermo(&l.log)[0];
    let tb = &read_thermo(&c.log)[0];
    let bare = |c: &str| c.strip_prefix("f_").unwrap_or(c).to_string();
    let a: Vec<Vec<f64>> = cols.iter().map(|c| ta.column(&bare(c))).collect();
    let b: Vec<Vec<f64>> = cols.iter().map(|c| tb.column(c)).collect();
    let scale = a
        .iter()
        .flatten()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(1e-300);
    let mut worst: f64 = 0.0;
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.len(), y.len(), "thermo rows differ");
        for (p, q) in x.iter().zip(y) {
            worst = worst.max((p - q).abs() / scale);
        }
    }
    worst
}

fn three_sphere_case(
    tag: &str,
    file: &str,
    data: &str,
    stl: &str,
    mesh: &str,
    extra: &[(&str, &str)],
) {
    let data = path_str(&lig_deck(data));
    let stl = path_str(&lig_deck(stl));
    let mut vars = vec![
        ("dump", "out.dump"),
        ("data", data.as_str()),
        ("stl", stl.as_str()),
    ];
    vars.extend_from_slice(extra);
    let (l, c) = run_both(tag, file, &vars);
    let a = read_dump(&l.file("out.dump"));
    let b = read_dump(&c.file("out.dump"));
    assert_eq!(a.steps(), b.steps(), "{tag}: dumped steps differ");
    assert!(a.steps().len() > 100, "{tag}: too few frames");
    let w = compare(&a, &b, ALL, Scale::Series, 1e-300);
    assert_within(&format!("{tag} csh-dem vs liggghts"), &w, TOL);
    let f = |i: usize| format!("f_{mesh}[{i}]");
    let force: Vec<String> = (1..=3).map(f).collect();
    let torque: Vec<String> = (4..=6).map(f).collect();
    let point: Vec<String> = (7..=9).map(f).collect();
    let ta = &read_thermo(&l.log)[0];
    let fz = ta.column(&format!("{mesh}[3]"));
    assert!(
        fz.iter().fold(0.0f64, |m, v| m.max(v.abs())) > 100.0,
        "{tag}: the mesh carried no load"
    );
    for (what, cols) in [("force", &force), ("torque", &torque), ("point", &point)] {
        let cols: Vec<&str> = cols.iter().map(|s| s.as_str()).collect();
        let worst = thermo_worst(&l, &c, &cols);
        println!("{tag} mesh {what} f_{mesh}: worst {worst:.3e}");
        assert!(worst <= TOL, "{tag}: mesh {what} differs by {worst:e}");
    }
}

#[test]
fn mesh_plate_linear_press_and_shear_across_the_seam_and_an_edge() {
    three_sphere_case(
        "plate_linear",
        "mesh_plate.in",
        "mesh_plate.data",
        "mesh_plate.stl",
        "plate",
        &[],
    );
}

#[test]
fn mesh_plate_wiggle_loads_unloads_and_reloads() {
    three_sphere_case(
        "plate_wiggle",
        "mesh_plate.in",
        "mesh_plate.data",
        "mesh_plate.stl",
        "plate",
        &[("motion", "wiggle amplitude 0.6 0.2 -0.35 period 0.7")],
    );
}

#[test]
fn mesh_plate_linear_variable() {
    three_sphere_case(
        "plate_linvar",
        "mesh_plate.in",
        "mesh_plate.data",
        "mesh_plate.stl",
        "plate",
        &[("motion", "linear/variable v_vx v_vy v_vz")],
    );
}

#[test]
fn mesh_pyramid_corner_edge_and_face_contacts_of_a_turning_mesh() {
    three_sphere_case(
        "pyramid",
        "mesh_pyramid.in",
        "mesh_pyramid.data",
        "mesh_pyramid.stl",
        "tip",
        &[],
    );
}

/// The Berkovich STL of `csh-dem berkovich --height 6` in `dir`, as a deck word.
fn berkovich_stl(dir: &Path) -> String {
    path_str(&common::berkovich_stl(dir))
}

#[test]
fn mesh_berkovich_indentation_load_depth() {
    let stl = berkovich_stl(&out_dir("mesh_berkovich"));
    let (l, c) = run_both("berkovich", "mesh_berkovich.in", &[("stl", stl.as_str())]);
    let ta = &read_thermo(&l.log)[0];
    let tb = &read_thermo(&c.log)[0];
    let (steps, a, b) = (
        ta.column("Step"),
        ta.column("tip[3]"),
        tb.column("f_tip[3]"),
    );
    assert_eq!(a.len(), b.len(), "thermo rows differ");
    assert_eq!(
        ta.column("Atoms").last(),
        Some(&484.0),
        "liggghts lost atoms"
    );
    let peak = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(peak > 3000.0, "no indentation load: peak {peak}");
    let (mut elastic, mut worst, mut sum2, mut n) = (0.0f64, 0.0f64, 0.0, 0);
    for ((s, p), q) in steps.iter().zip(&a).zip(&b) {
        let d = (p - q).abs() / peak;
        if *s <= 340.0 {
            elastic = elastic.max(d);
        }
        if *p != 0.0 || *q != 0.0 {
            worst = worst.max(d);
            sum2 += d * d;
            n += 1;
        }
    }
    let rms = (sum2 / n as f64).sqrt();
    println!(
        "berkovich load-depth vs liggghts: elastic part worst {elastic:.3e}, whole curve RMS {rms:.3e}, worst {worst:.3e} (of peak {peak:.1})"
    );
    assert!(n > 20, "too few loaded rows");
    assert!(elastic <= TOL, "elastic loading differs by {elastic:e}");
    assert!(rms <= 1e-2, "load-depth RMS difference {rms:e}");
    assert!(worst <= 3e-2, "load-depth worst difference {worst:e}");
}

/// Worst and RMS differences of one column of a reversed indentation, relative to a scale.
#[derive(Debug)]
struct Branches {
    /// Rows of the loading run.
    loading: f64,
    /// Rows of the unloading run while the indenter still carries load.
    unloading: f64,
    unloading_rms: f64,
    /// Rows of the unloading run once the indenter has left the block.
    free: f64,
}

impl Branches {
    /// Each difference within its tolerance.
    fn within(&self, what: &str, loading: f64, unloading: f64, rms: f64, free: f64) {
        for (branch, v, tol) in [
            ("loading", self.loading, loading),
            ("unloading", self.unloading, unloading),
            ("unloading RMS", self.unloading_rms, rms),
            ("after the indenter left", self.free, free),
        ] {
            assert!(
                v <= tol,
                "{what}: {branch} differs by {v:e} (tolerance {tol:e})"
            );
        }
    }
}

/// A reversed Berkovich indentation (`load` steps down, unfix, a new move/mesh up for `unload`
/// steps; `redefine` 1: the fix is redefined with the same ID instead) in both codes: per column (KE, rotational KE, lateral and normal load; the loads
/// relative to the peak normal load, the energies to their own maxima), every thermo row of
/// both runs, the second run's setup row included.
fn reverse_case(
    tag: &str,
    load: &str,
    unload: &str,
    redefine: &str,
) -> Vec<(&'static str, Branches)> {
    let stl = berkovich_stl(&out_dir(&format!("mesh_{tag}")));
    let vars = [
        ("stl", stl.as_str()),
        ("load", load),
        ("unload", unload),
        ("redefine", redefine),
    ];
    let (l, c) = run_both(tag, "mesh_berkovich_reverse.in", &vars);
    let (ta, tb) = (read_thermo(&l.log), read_thermo(&c.log));
    assert_eq!(
        (ta.len(), tb.len()),
        (2, 2),
        "{tag}: two thermo blocks each"
    );
    let total = load.parse::<f64>().unwrap() + unload.parse::<f64>().unwrap();
    assert_eq!(
        ta[1].column("Step").last(),
        Some(&total),
        "{tag}: liggghts stopped early"
    );
    assert_eq!(
        ta[1].column("Atoms").last(),
        Some(&484.0),
        "{tag}: liggghts lost atoms"
    );
    let col =
        |t: &[Thermo], name: &str| -> Vec<Vec<f64>> { t.iter().map(|b| b.column(name)).collect() };
    let fz = col(&ta, "tip[3]");
    let peak = fz.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(peak > 1000.0, "{tag}: no indentation load (peak {peak})");
    let mut out = Vec::new();
    for (lig, dem, load_scale) in [
        ("KinEng", "KinEng", false),
        ("rke", "c_rke", false),
        ("tip[1]", "f_tip[1]", true),
        ("tip[3]", "f_tip[3]", true),
    ] {
        let (a, b) = (col(&ta, lig), col(&tb, dem));
        let scale = if load_scale {
            peak
        } else {
            a.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()))
        };
        let mut br = Branches {
            loading: 0.0,
            unloading: 0.0,
            unloading_rms: 0.0,
            free: 0.0,
        };
        let (mut sum2, mut n) = (0.0, 0);
        for k in 0..2 {
            assert_eq!(a[k].len(), b[k].len(), "{tag}: thermo rows differ");
            for (r, (p, q)) in a[k].iter().zip(&b[k]).enumerate() {
                let d = (p - q).abs() / scale;
                let loaded = fz[k][r] != 0.0;
                match (k, loaded) {
                    (0, _) => br.loading = br.loading.max(d),
                    (_, true) => {
                        br.unloading = br.unloading.max(d);
                        sum2 += d * d;
                        n += 1;
                    }
                    _ => br.free = br.free.max(d),
                }
            }
        }
        assert!(n >= 3, "{tag}: the indenter left at once");
        br.unloading_rms = (sum2 / n as f64).sqrt();
        println!("{tag} {dem} (of {scale:.4e}): {br:?}");
        out.push((dem, br));
    }
    out
}

/// Reversing the indenter with `unfix` and a new fix move/mesh while every contact is still
/// the first one (340 steps down, 340 up). While the indenter carries load, both branches
/// agree with liggghts to 1e-9 (measured: 7e-12 or better), the second run's setup row
/// included. Once it has left, the freed block rings; pairs that separated and touch again
/// differ between the codes (LIGGGHTS keeps the stale tangential spring of a separated pair
/// while it stays in the neighbour list, REFERENCE-NOTES) and the difference grows
/// chaotically: KE within 1e-2 of its maximum (measured 2.6e-4, rotational 2.4e-3).
/// Before the fix the new mover added its velocity to the old node velocities every step
/// (the mesh never learnt it had a first mover again): KE jumped by 1e4 at the switch.
/// Redefining the fix with the same ID (no unfix) is the same in liggghts, and in csh-dem.
#[test]
fn mesh_berkovich_reversed_by_a_new_move_mesh_while_elastic() {
    for redefine in ["0", "1"] {
        let tag = format!("berkovich_reverse_elastic_{redefine}");
        for (col, b) in reverse_case(&tag, "340", "340", redefine) {
            b.within(&format!("{tag} {col}"), TOL, TOL, TOL, 1e-2);
        }
    }
}

/// The reversal after 600 steps down (1.5 nm of travel), past step
/// 358 where the codes part on loading (mesh_berkovich_indentation_load_depth), then 600 up:
/// the unloading branch within the loading test's tolerances, RMS 1 % and worst 3 % of the
/// peak load (measured: 1.1e-4 and 2.2e-4); KE and rotational KE within 1e-2 of their maxima
/// (measured 3e-4 and 1.8e-3), during unloading and after the indenter left.
#[test]
fn mesh_berkovich_reversed_from_full_depth() {
    for (col, b) in reverse_case("berkovich_reverse", "600", "600", "0") {
        let worst = if col.starts_with("f_") { 3e-2 } else { 1e-2 };
        b.within(col, worst, worst, 1e-2, 1e-2);
    }
}
