//! compute stress/atom and contact/atom (src/compute/stress_atom.rs, src/compute/cluster.rs):
//!
//! * against lmp on reference/stress_atom.in (256 squeezed fcc spheres in granular walls,
//!   40 steps, dumped every 10): every stress column of every particle within 1e-9 of the
//!   frame's largest stress component; contact/atom identical;
//! * the global check: sum over particles of stress/atom = -press * vol, each of the six
//!   components, in csh-dem's own thermo (1e-10 relative);
//! * closed form: one compressed Hooke pair, S_xx = -|d| kn delta / 2 per particle; a
//!   uniaxially compressed periodic simple-cubic column lattice, S_zz = -a kn delta, S_xx = 0.

mod common;
use common::*;

const DECK: &str = "stress_atom.in";
const LMP_WALL: &[(&str, &str)] = &[("Ew", "45600"), ("ktw", "52114.2857142857")];
const STRESS: &[&str] = &[
    "c_s[1]", "c_s[2]", "c_s[3]", "c_s[4]", "c_s[5]", "c_s[6]", "c_sp[1]", "c_sp[3]", "c_sp[4]",
    "c_sk[1]", "c_sk[6]",
];

/// Worst |a - b| over particles and stress columns, relative to the frame's largest |S|.
fn worst_relative(a: &Frame, da: &Dump, b: &Frame, db: &Dump) -> f64 {
    let mut largest: f64 = 0.0;
    for vals in a.atoms.values() {
        for c in &STRESS[..6] {
            largest = largest.max(vals[da.col(c)].abs());
        }
    }
    assert!(largest > 0.0, "no stress in frame {}", a.step);
    let mut worst: f64 = 0.0;
    for (id, va) in &a.atoms {
        let vb = b
            .atoms
            .get(id)
            .unwrap_or_else(|| panic!("atom {id} missing"));
        for c in STRESS {
            worst = worst.max((va[da.col(c)] - vb[db.col(c)]).abs() / largest);
        }
    }
    worst
}

#[test]
fn stress_atom_matches_lmp_and_sums_to_pressure() {
    let dir_a = out_dir("stress_atom_lmp");
    let dir_b = out_dir("stress_atom_csh_dem");
    let mut vars = vec![("dump", "out.dump")];
    vars.extend_from_slice(LMP_WALL);
    let ra = lmp(&deck(DECK), &vars, &dir_a, 1, "lmp");
    let rb = csh_dem(&deck(DECK), &[("dump", "out.dump")], &dir_b, "csh-dem");
    let a = read_dump(&ra.file("out.dump"));
    let b = read_dump(&rb.file("out.dump"));
    assert_eq!(a.steps(), vec![0, 10, 20, 30, 40]);
    assert_eq!(a.steps(), b.steps());
    for (fa, fb) in a.frames.iter().zip(&b.frames) {
        let w = worst_relative(fa, &a, fb, &b);
        println!(
            "step {}: worst stress/atom difference {w:.3e} of the largest component",
            fa.step
        );
        assert!(w < 1e-9, "step {}: stress/atom differs by {w:e}", fa.step);
        for (id, va) in &fa.atoms {
            let vb = &fb.atoms[id];
            assert_eq!(va[a.col("c_nc")], vb[b.col("c_nc")], "contact/atom of {id}");
        }
    }
    // The squeezed packing: up to 12 contacts (jitter opens a few).
    let nmax = a.frames[0]
        .atoms
        .values()
        .map(|v| v[a.col("c_nc")])
        .fold(0.0, f64::max);
    assert!((10.0..=12.0).contains(&nmax), "max contacts {nmax}");
    // The reduced sums in the two codes' thermo agree.
    let t = &read_thermo(&rb.log)[0];
    let tl = &read_thermo(&ra.log)[0];
    for k in 1..=6 {
        let name = format!("c_sr[{k}]");
        let (x, y) = (t.column(&name), tl.column(&name));
        assert_eq!(x.len(), y.len());
        for r in 0..x.len() {
            let scale = t.column("c_sr[1]")[r].abs();
            assert!(
                (x[r] - y[r]).abs() < 1e-9 * scale,
                "{name} row {r}: {} vs lmp {}",
                x[r],
                y[r]
            );
        }
    }
    // Sum of stress/atom = -P V, component by component, in csh-dem's thermo.
    let vol = t.column("v_vol");
    for (k, p) in ["Pxx", "Pyy", "Pzz", "Pxy", "Pxz", "Pyz"]
        .iter()
        .enumerate()
    {
        let sum = t.column(&format!("c_sr[{}]", k + 1));
        let press = t.column(p);
        let pxx = t.column("Pxx");
        for r in 0..sum.len() {
            let err = (sum[r] + press[r] * vol[r]).abs() / (pxx[r] * vol[r]).abs();
            assert!(
                err < 1e-10,
                "{p} row {r}: sum {} vs -PV {}",
                sum[r],
                -press[r] * vol[r]
            );
        }
    }
}

fn run_inline(case: &str, deck_text: &str) -> Dump {
    let dir = out_dir(case);
    let path = dir.join("in.deck");
    std::fs::write(&path, deck_text).unwrap();
    let r = csh_dem(&path, &[], &dir, "csh-dem");
    read_dump(&r.file("out.dump"))
}

#[test]
fn single_compressed_pair_closed_form() {
    // Two 5 nm spheres 4.9 nm apart along x: overlap 0.1, Hooke kn 1000 -> F = 100.
    let d = run_inline(
        "stress_atom_pair",
        "units nano\natom_style sphere\nboundary f f f\nregion b block -10 10 -10 10 -10 10\n\
         create_box 1 b\ncreate_atoms 1 single -2.45 0 0\ncreate_atoms 1 single 2.45 0 0\n\
         set type 1 diameter 5.0\nset type 1 density 2.604e-3\n\
         pair_style granular\npair_coeff * * hooke 1000 0 tangential linear_nohistory 0 0\n\
         compute s all stress/atom NULL\ncompute sp all stress/atom NULL pair\n\
         dump out all custom 1 out.dump id c_s[1] c_s[2] c_s[3] c_s[4] c_sp[1]\n\
         fix 1 all nve/sphere\nrun 0\n",
    );
    let f = &d.frames[0];
    for id in [1, 2] {
        let v = &f.atoms[&id];
        let want = -0.5 * 4.9 * 1000.0 * 0.1;
        assert!(
            (v[d.col("c_s[1]")] - want).abs() < 1e-9 * want.abs(),
            "{v:?}"
        );
        assert!((v[d.col("c_sp[1]")] - want).abs() < 1e-9 * want.abs());
        for c in ["c_s[2]", "c_s[3]", "c_s[4]"] {
            assert!(v[d.col(c)].abs() < 1e-12, "{c} {v:?}");
        }
    }
}

#[test]
fn uniaxially_compressed_lattice_closed_form() {
    // Columns of 5 nm spheres along z, 4.95 nm apart (overlap 0.05), 6 nm apart sideways
    // (no lateral contact), periodic: every particle has two contacts of F = kn * 0.05.
    let d = run_inline(
        "stress_atom_lattice",
        "units nano\natom_style sphere\nboundary p p p\n\
         lattice custom 1.0 a1 6 0 0 a2 0 6 0 a3 0 0 4.95 basis 0 0 0\n\
         region b block 0 4 0 4 0 6\ncreate_box 1 b\ncreate_atoms 1 box\n\
         set type 1 diameter 5.0\nset type 1 density 2.604e-3\n\
         pair_style granular\npair_coeff * * hooke 2000 0 tangential linear_nohistory 0 0\n\
         compute s all stress/atom NULL\ncompute n all contact/atom\n\
         dump out all custom 1 out.dump id c_s[1] c_s[2] c_s[3] c_s[4] c_s[5] c_s[6] c_n\n\
         fix 1 all nve/sphere\nrun 0\n",
    );
    let f = &d.frames[0];
    assert_eq!(f.atoms.len(), 96);
    let want = -4.95 * 2000.0 * 0.05;
    for v in f.atoms.values() {
        assert!(
            (v[d.col("c_s[3]")] - want).abs() < 1e-9 * want.abs(),
            "{v:?}"
        );
        for c in ["c_s[1]", "c_s[2]", "c_s[4]", "c_s[5]", "c_s[6]"] {
            assert!(v[d.col(c)].abs() < 1e-9, "{c} {v:?}");
        }
        assert_eq!(v[d.col("c_n")], 2.0);
    }
}
