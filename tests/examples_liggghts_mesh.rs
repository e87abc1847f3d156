//! The LIGGGHTS tutorials of liggghts-doc that need mesh faces, in liggghts and csh-dem:
//! movingMeshGran (spheres packed into a box, then a bucket mesh moved down and rotated through
//! them, every mesh dumped with `dump mesh/stl`), meshGran (spheres streamed through an
//! insertion face by fix insert/stream onto an imported chute) and insert_stream (a free stream
//! of two templates); and fix insert/stream's insertions on the tutorials' faces
//! (reference/liggghts/insert_stream.in) and through a restart. Only the tutorials' `run N`
//! lines are shortened, to keep the target within a minute; the decks are otherwise unchanged
//! and read the tutorials' meshes/.

mod common;
use common::examples::{
    atom_lines, history_error, identical_until, liggghts_tutorial, rel, run_decks,
    same_insertions_and_mass, short_deck,
};
use common::{csh_dem, deck, liggghts, out_dir};
use std::collections::BTreeSet;
use std::path::Path;

/// Every `post/*.stl` of the two runs agrees: the same files, the same lines, every word equal
/// and every number within 1e-12 + 1e-5 of its magnitude (`%g` prints 6 digits). LIGGGHTS's
/// normals and nodes carry round-off (below 1e-15) from how it rotates and normalises them,
/// which the near-zero components print. Returns the byte-identical lines and all lines.
fn same_stl_files(run: &Path, expected: usize) -> (usize, usize) {
    let (l, c) = (run.join("liggghts"), run.join("csh"));
    let names = stl_files(&l);
    assert_eq!(names.len(), expected, "liggghts wrote {names:?}");
    assert_eq!(names, stl_files(&c), "the same dump*.stl files");
    let (mut same, mut all, mut worst) = (0, 0, 0.0_f64);
    for n in &names {
        let a = std::fs::read_to_string(l.join("post").join(n)).unwrap();
        let b = std::fs::read_to_string(c.join("post").join(n)).unwrap();
        assert_eq!(a.lines().count(), b.lines().count(), "post/{n}: line count");
        for (k, (x, y)) in a.lines().zip(b.lines()).enumerate() {
            all += 1;
            if x == y {
                same += 1;
                continue;
            }
            let (wx, wy): (Vec<&str>, Vec<&str>) = (
                x.split_whitespace().collect(),
                y.split_whitespace().collect(),
            );
            assert_eq!(wx.len(), wy.len(), "post/{n} line {}: {x} vs {y}", k + 1);
            for (p, q) in wx.iter().zip(&wy) {
                match (p.parse::<f64>(), q.parse::<f64>()) {
                    (Ok(u), Ok(v)) => {
                        let d = (u - v).abs();
                        worst = worst.max(d);
                        let tol = 1e-12 + 1e-5 * u.abs().max(v.abs());
                        assert!(d <= tol, "post/{n} line {}: {x} vs {y}", k + 1);
                    }
                    _ => assert_eq!(p, q, "post/{n} line {}", k + 1),
                }
            }
        }
    }
    println!(
        "{} STL files: {same} of {all} lines byte-identical, the others within {worst:.1e}",
        names.len()
    );
    (same, all)
}

fn stl_files(dir: &Path) -> BTreeSet<String> {
    std::fs::read_dir(dir.join("post"))
        .unwrap()
        .map(|f| f.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".stl"))
        .collect()
}

/// `dump mesh/stl` writes the same files as liggghts: one per 200 steps (0 to 3200, 17), the
/// bucket through its import transform, its linear motion and its rotation, every number
/// within `%g`'s digits (see [`same_stl_files`]). The bed: the same 767 spheres inserted (of
/// 1500 asked, "less insertions" in both) with the same mass, the kinetic energy within 1e-4
/// of its peak at every thermo step.
#[test]
fn moving_mesh_gran_dumps_the_meshes_liggghts_dumps() {
    let dir = out_dir("example_moving_mesh_gran");
    let deck = short_deck(
        &dir,
        "movingMeshGran/in.movingMeshGran",
        &[
            ("run\t\t8000 upto", "run\t\t2000 upto"),
            ("run\t\t29999 upto", "run\t\t2399 upto"),
            ("run\t\t30000 upto", "run\t\t2400 upto"),
            ("run\t\t15000", "run\t\t400"),
            ("run\t\t\t25000", "run\t\t\t400"),
        ],
    );
    let pair = run_decks("example_moving_mesh_gran/run", (&deck, "liggghts"), &deck);
    let (l, _) = same_insertions_and_mass(&pair, 2);
    assert_eq!(l.n, 767, "liggghts inserted {}", l.n);
    let ke = history_error(&pair, "KinEng");
    println!("KinEng history within {ke:.1e} of its peak");
    assert!(ke < 1e-4, "kinetic energy history {ke:.1e} of its peak");
    same_stl_files(&dir.join("run"), 17);
}

/// meshGran/in.meshGran (spheres streamed by fix insert/stream through a face onto an
/// imported chute, both meshes dumped by dump mesh/stl), its runs shortened to 2001 upto
/// (6 insertions of 20) and 3000 upto: the same insertions and mass, every printed thermo
/// value identical, and the 11 STL files of both meshes agreeing (see [`same_stl_files`]).
#[test]
fn mesh_gran_streams_what_liggghts_streams() {
    let dir = out_dir("example_mesh_gran");
    let deck = short_deck(
        &dir,
        "meshGran/in.meshGran",
        &[
            ("run\t\t\t10000 upto", "run\t\t\t2001 upto"),
            ("run\t\t\t40000 upto", "run\t\t\t3000 upto"),
        ],
    );
    let pair = run_decks("example_mesh_gran/run", (&deck, "liggghts"), &deck);
    let (l, _) = same_insertions_and_mass(&pair, 2);
    assert_eq!(l.n, 120, "liggghts inserted {}", l.n);
    let (until, _) = identical_until(&pair);
    assert_eq!(until, 3000.0, "thermo identical only until step {until}");
    same_stl_files(&dir.join("run"), 11);
}

/// insert_stream/in.insert_stream (300 spheres of two templates every 30,000 steps through a
/// face, falling freely), its 100,000-step run shortened to 31,000 (insertions at steps 1 and
/// 30001): the same insertions and mass, every printed thermo value identical to the end.
/// Measured on the full run: Atoms, KinEng and c_1 identical at every one of its 103 rows
/// (1200 inserted); `vol` of the shrink-wrapped box differs from step 52000 by 1e-6.
#[test]
fn insert_stream_tutorial_streams_what_liggghts_streams() {
    let dir = out_dir("example_insert_stream");
    let deck = short_deck(
        &dir,
        "insert_stream/in.insert_stream",
        &[("run\t\t100000", "run\t\t31000")],
    );
    let pair = run_decks("example_insert_stream/run", (&deck, "liggghts"), &deck);
    let (l, _) = same_insertions_and_mass(&pair, 2);
    assert_eq!(l.n, 600, "liggghts inserted {}", l.n);
    let (until, _) = identical_until(&pair);
    assert_eq!(until, 31001.0, "thermo identical only until step {until}");
}

/// The insertion faces of the tutorials, copied into `dir/meshes`.
fn tutorial_faces(dir: &Path) {
    let meshes = dir.join("meshes");
    std::fs::create_dir_all(&meshes).unwrap();
    for (tut, stl) in [
        ("meshGran", "insertion_face.stl"),
        ("insert_stream", "face.stl"),
    ] {
        let from = liggghts_tutorial(&format!("{tut}/meshes/{stl}"));
        std::fs::copy(from, meshes.join(stl)).unwrap();
    }
}

/// The same seeds insert the same spheres through the same face: fix insert/stream on
/// meshGran's face (20 spheres at step 1 and at step 401) and on insert_stream's (300 spheres
/// of two templates at step 1, also with `random_distribute uncorrelated`: the batch draws
/// the box's share of the count, int(fraction n + u)). Every dumped value (%20.15g) of each insertion, and of the
/// carried spheres one step later, is identical to liggghts's (reference/liggghts/insert_stream.in).
#[test]
fn insert_stream_inserts_what_liggghts_inserts() {
    for (case, gran, dist) in [
        ("gran", "1", "exact"),
        ("stream", "0", "exact"),
        ("uncorrelated", "0", "uncorrelated"),
    ] {
        let dir = out_dir(&format!("insert_stream_{case}"));
        let (ld, cd) = (dir.join("liggghts"), dir.join("csh"));
        for d in [&ld, &cd] {
            tutorial_faces(d);
        }
        let vars = [("gran", gran), ("dist", dist)];
        liggghts(&deck("liggghts/insert_stream.in"), &vars, &ld, "liggghts");
        csh_dem(&deck("liggghts/insert_stream.in"), &vars, &cd, "csh");
        let dumps: &[&str] = if gran == "1" {
            &["ins1.dump", "ins1b.dump", "ins2.dump"]
        } else {
            &["ins1.dump", "ins1b.dump"]
        };
        for name in dumps {
            let (l, c) = (atom_lines(&ld.join(name)), atom_lines(&cd.join(name)));
            assert!(!l.is_empty(), "{case}: liggghts inserted nothing");
            let first = l.iter().find(|(id, line)| c.get(id) != Some(line));
            assert!(
                first.is_none() && l.len() == c.len(),
                "{case} {name}: {} vs {} spheres, first difference {first:?} vs {:?}",
                c.len(),
                l.len(),
                first.and_then(|(id, _)| c.get(id))
            );
            println!("{case} {name}: {} spheres, byte-identical", l.len());
        }
    }
}

/// fix insert/stream's state goes through a restart: run 600 steps straight, or 300, a
/// restart file and 300 more in a new process (with spheres of the first insertion still
/// carried behind the face at the split, the second insertion after it): the final particles
/// are the same, byte for byte (reference/liggghts/insert_stream_restart.in).
#[test]
fn insert_stream_continues_through_a_restart() {
    let dir = out_dir("insert_stream_restart");
    tutorial_faces(&dir);
    let deck = deck("liggghts/insert_stream_restart.in");
    csh_dem(&deck, &[("part", "0")], &dir, "straight");
    let straight = std::fs::read_to_string(dir.join("final.dump")).unwrap();
    csh_dem(&deck, &[("part", "1")], &dir, "split");
    csh_dem(&deck, &[("part", "2")], &dir, "second");
    let second = std::fs::read_to_string(dir.join("final.dump")).unwrap();
    assert_eq!(
        atom_lines(&dir.join("final.dump")).len(),
        40,
        "two insertions of 20"
    );
    assert!(straight == second, "the run through the restart differs");
}

/// The conveyor of `Frame`: particles on the belt (x > -0.1, 0 < z < 0.1: its mean x
/// velocity) and the mass carried off its end (x < -0.1). Columns as [`run_decks`] dumps them.
fn belt(frame: &common::Frame) -> (f64, f64) {
    let (mass, x, z, vx) = (3, 4, 6, 7);
    let on: Vec<&Vec<f64>> = frame
        .atoms
        .values()
        .filter(|a| a[x] > -0.1 && a[z] > 0.0 && a[z] < 0.1)
        .collect();
    let vx = on.iter().map(|a| a[vx]).sum::<f64>() / on.len() as f64;
    let off = frame
        .atoms
        .values()
        .filter(|a| a[x] < -0.1)
        .map(|a| a[mass]);
    (vx, off.sum())
}

/// conveyor/in.conveyor (a belt mesh with `surface_vel -4.5 0 0` under an insert/stream face,
/// inside a box mesh), its 140,000-step run shortened to `run 60000 upto` (6 insertions):
/// the same insertions, and the same total mass to the last bit; the thermo (with the box
/// LIGGGHTS shrink-wraps around the meshes) identical until step 19000 (at step 19,700 a
/// round-off difference of 1e-15 in the kinetic energy turns into 5e-5: chaos); then, within
/// chaos-limited bounds, the physics the belt drives: the kinetic energy history within 15 %
/// of its peak (measured 8.1 %; 11.8 % over the full run), the mass carried off the belt end
/// within 15 % (measured 6.1 %; 0-6 % every 4,000 steps of the full run) and the mean x
/// velocity of the particles on the belt within 20 % (measured 4.5 %; up to 12 %). A belt
/// without surface_vel carries nothing off.
#[test]
fn conveyor_carries_what_liggghts_carries() {
    let dir = out_dir("example_conveyor");
    let deck = short_deck(
        &dir,
        "conveyor/in.conveyor",
        &[("run\t\t\t140000 upto", "run\t\t\t60000 upto")],
    );
    let pair = run_decks("example_conveyor/run", (&deck, "liggghts"), &deck);
    let (l, c) = same_insertions_and_mass(&pair, 2);
    assert_eq!(l.n, 232, "liggghts inserted {}", l.n);
    assert_eq!(l.mass, c.mass, "the inserted mass");
    let (until, _) = identical_until(&pair);
    assert_eq!(until, 19000.0, "thermo identical only until step {until}");
    let ke = history_error(&pair, "KinEng");
    let ((lv, lm), (cv, cm)) = (belt(&pair.reference.1), belt(&pair.csh.1));
    println!(
        "KinEng history within {ke:.3} of its peak; carried off {cm:.4} kg (liggghts {lm:.4}), \
         mean vx on the belt {cv:.4} m/s (liggghts {lv:.4})"
    );
    assert!(ke < 0.15, "kinetic energy history {ke:.3} of its peak");
    assert!(lm > 1.0, "liggghts carried {lm} kg off the belt");
    assert!(rel(lm, cm) < 0.15, "carried off {cm} kg vs {lm}");
    assert!(rel(lv, cv) < 0.2, "mean vx on the belt {cv} vs {lv}");
}

/// A `dump mesh/gran/VTK` file: its lines, and each CELL_DATA field's values by name.
fn mesh_vtk(path: &Path) -> (Vec<String>, Vec<(String, Vec<f64>)>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let lines: Vec<String> = text.lines().map(str::to_string).collect();
    let start = lines
        .iter()
        .position(|l| l.starts_with("FIELD"))
        .expect("FIELD");
    let mut fields: Vec<(String, Vec<f64>)> = Vec::new();
    for l in &lines[start + 1..] {
        let w: Vec<&str> = l.split_whitespace().collect();
        match w[0].parse::<f64>() {
            Ok(_) => {
                let values = w.iter().map(|v| v.parse::<f64>().unwrap());
                fields.last_mut().expect("a field").1.extend(values);
            }
            Err(_) => fields.push((w[0].to_string(), Vec::new())),
        }
    }
    (lines, fields)
}

/// chute_wear/in.chute_wear (spheres streamed onto a chute mesh/surface/stress with `wear
/// finnie`, `dump mesh/gran/VTK 200 post/mesh_*.vtk stress wear cad`), its 100,000-step run
/// shortened to `run 16000 upto` (16 insertions; the first contacts with the chute at step
/// 11,000): the same insertions and mass, the thermo identical; the 80 mesh files are the
/// same files, byte-identical until step 15,800 (the run's last but one, measured; the wear
/// on 30 triangles by then) and, in the last, each field's total (wear, normal and shear
/// stress) within 1e-9 of liggghts's (measured 9.8e-13; %.11g prints 11 digits).
#[test]
fn chute_wear_wears_what_liggghts_wears() {
    let dir = out_dir("example_chute_wear");
    let deck = short_deck(
        &dir,
        "chute_wear/in.chute_wear",
        &[("run    100000 upto", "run    16000 upto")],
    );
    let pair = run_decks("example_chute_wear/run", (&deck, "liggghts"), &deck);
    let (l, _) = same_insertions_and_mass(&pair, 2);
    assert_eq!(l.n, 204, "liggghts inserted {}", l.n);
    let run = dir.join("run");
    let names: BTreeSet<String> = std::fs::read_dir(run.join("liggghts/post"))
        .unwrap()
        .map(|f| f.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.starts_with("mesh_"))
        .collect();
    assert_eq!(names.len(), 80, "liggghts wrote {names:?}");
    let mut steps: Vec<(i64, String)> = names
        .iter()
        .map(|n| (n[5..n.len() - 4].parse().unwrap(), n.clone()))
        .collect();
    steps.sort();
    let (mut identical_until, mut worst) = (0, 0.0_f64);
    let mut worn = 0.0;
    for (step, n) in &steps {
        let (ll, lf) = mesh_vtk(&run.join("liggghts/post").join(n));
        let (cl, cf) = mesh_vtk(&run.join("csh/post").join(n));
        assert_eq!(ll.len(), cl.len(), "{n}: line count");
        let names = |f: &[(String, Vec<f64>)]| f.iter().map(|x| x.0.clone()).collect::<Vec<_>>();
        assert_eq!(names(&lf), names(&cf), "{n}: fields");
        if ll == cl && identical_until == step - 200 {
            identical_until = *step;
        }
        for ((name, a), (_, b)) in lf.iter().zip(&cf) {
            let (ta, tb): (f64, f64) = (a.iter().sum(), b.iter().sum());
            if ta != 0.0 {
                worst = worst.max((ta - tb).abs() / ta.abs());
            }
            if name == "wear" {
                worn = ta;
            }
        }
    }
    println!(
        "mesh VTK files byte-identical until step {identical_until}; totals of wear and \
         stress within {worst:.1e} after; total wear at the end {worn:.6}"
    );
    assert!(worn > 0.0, "the chute wore");
    assert_eq!(
        identical_until, 15800,
        "mesh files identical until {identical_until}"
    );
    assert!(worst < 1e-9, "totals within {worst:.1e}");
}
