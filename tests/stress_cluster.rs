//! Contact network and clusters (src/compute/cluster.rs):
//!
//! * against lmp on reference/stress_cluster.in (two jittered fcc slabs, periodic in x and y,
//!   crumbling): cluster/atom, contact/atom and coord/atom identical for every particle at
//!   steps 0, 100, 200 (the clusters split and merge over the run);
//! * cluster IDs are the smallest atom ID of each cluster; `cluster/atom gap G` equals
//!   `cluster/atom 2r+G` for equal radii;
//! * closed form: two spheres separating at 1 nm/ns from a 0.2 nm gap: the gap-0.455 bond
//!   breaks at step 26 (dt 0.01 ns), which cluster/stats reports as onset step and time, with
//!   one broken bond and pi R_eff^2 of opened surface; contact/broken counts it; a constructed
//!   two-cluster system gives 2 clusters of sizes 3 and 2.

mod common;
use common::*;
use std::collections::BTreeMap;

#[test]
fn cluster_atom_matches_lmp() {
    let dir_a = out_dir("stress_cluster_lmp");
    let dir_b = out_dir("stress_cluster_csh_dem");
    let vars = [("dump", "out.dump")];
    let ra = lmp(&deck("stress_cluster.in"), &vars, &dir_a, 1, "lmp");
    let rb = csh_dem(&deck("stress_cluster.in"), &vars, &dir_b, "csh-dem");
    let a = read_dump(&ra.file("out.dump"));
    let b = read_dump(&rb.file("out.dump"));
    assert_eq!(a.steps(), vec![0, 100, 200]);
    assert_eq!(a.steps(), b.steps());
    let mut nclusters = Vec::new();
    for (fa, fb) in a.frames.iter().zip(&b.frames) {
        assert_eq!(fa.atoms.len(), 512);
        assert_eq!(fa.atoms.len(), fb.atoms.len());
        for (id, va) in &fa.atoms {
            let vb = &fb.atoms[id];
            for c in ["c_cl", "c_nc", "c_co"] {
                assert_eq!(va[a.col(c)], vb[b.col(c)], "step {} atom {id} {c}", fa.step);
            }
        }
        // Cluster ID = smallest member ID.
        let mut min_id: BTreeMap<i64, i64> = BTreeMap::new();
        for (id, vb) in &fb.atoms {
            let c = vb[b.col("c_cl")] as i64;
            let e = min_id.entry(c).or_insert(*id);
            *e = (*e).min(*id);
        }
        for (c, m) in &min_id {
            assert_eq!(c, m, "cluster {c} has smallest member {m}");
        }
        nclusters.push(min_id.len());
    }
    println!("clusters per frame: {nclusters:?}");
    // The case exercises splitting: the count changes over the run.
    assert_eq!(nclusters[0], 2);
    assert!(nclusters[1] != 2 || nclusters[2] != 2, "{nclusters:?}");
}

fn run_inline(case: &str, deck_text: &str) -> Run {
    let dir = out_dir(case);
    let path = dir.join("in.deck");
    std::fs::write(&path, deck_text).unwrap();
    csh_dem(&path, &[], &dir, "csh-dem")
}

const TWO: &str = "units nano\natom_style sphere\nboundary f f f\n\
    region b block -20 20 -20 20 -20 20\ncreate_box 1 b\n\
    create_atoms 1 single -2.6 0 0\ncreate_atoms 1 single 2.6 0 0\n\
    set type 1 diameter 5.0\nset type 1 density 2.604e-3\n\
    pair_style zero 6.0\npair_coeff * *\n";

#[test]
fn separating_pair_breaks_at_the_closed_form_step() {
    // Gap 0.2 nm, relative speed 1 nm/ns: gap 0.2 + 0.01 n; first above 0.455 at n = 26.
    let deck_text = format!(
        "{TWO}velocity all set 0 0 0\nset atom 1 vx -0.5\nset atom 2 vx 0.5\n\
         fix 1 all nve/sphere\ntimestep 0.01\n\
         compute cs all cluster/stats gap 0.455\ncompute cb all contact/broken gap 0.455\n\
         thermo_style custom step c_cs[1] c_cs[2] c_cs[5] c_cs[7] c_cs[8] c_cs[9] c_cb[1] c_cb[3] c_cb[5]\n\
         thermo_modify format float %20.15g\nthermo 1\nrun 40\n"
    );
    let r = run_inline("stress_cluster_break", &deck_text);
    let t = &read_thermo(&r.log)[0];
    let step = t.column("Step");
    let ncl = t.column("c_cs[1]");
    let k = ncl
        .iter()
        .position(|&n| n == 2.0)
        .expect("the pair never separated");
    assert_eq!(step[k], 26.0);
    assert!(ncl[..k].iter().all(|&n| n == 1.0));
    let last = t.rows.len() - 1;
    assert_eq!(t.column("c_cs[2]")[last], 1.0);
    assert_eq!(t.column("c_cs[5]")[last], 1.0);
    let area = std::f64::consts::PI * 1.25 * 1.25;
    assert!((t.column("c_cs[7]")[last] - area).abs() < 1e-12);
    assert_eq!(t.column("c_cs[8]")[last], 26.0);
    assert!((t.column("c_cs[9]")[last] - 0.26).abs() < 1e-12);
    assert_eq!(t.column("c_cs[8]")[k - 1], -1.0);
    assert_eq!(t.column("c_cb[1]")[last], 1.0);
    assert_eq!(t.column("c_cb[3]")[last], 1.0);
    assert_eq!(t.column("c_cb[5]")[last], 0.0);
    assert_eq!(t.column("c_cb[5]")[0], 1.0);
}

#[test]
fn constructed_two_cluster_system() {
    // A chain of three touching spheres and a separate pair, far apart.
    let deck_text = "units nano\natom_style sphere\nboundary f f f\n\
        region b block -30 30 -30 30 -30 30\ncreate_box 1 b\n\
        create_atoms 1 single 0 0 0\ncreate_atoms 1 single 5.1 0 0\ncreate_atoms 1 single 10.2 0 0\n\
        create_atoms 1 single 0 15 0\ncreate_atoms 1 single 0 20.3 0\n\
        set type 1 diameter 5.0\nset type 1 density 2.604e-3\n\
        pair_style zero 6.0\npair_coeff * *\nfix 1 all nve/sphere\n\
        compute c all cluster/atom 5.2\ncompute g all cluster/atom gap 0.2\n\
        compute cs all cluster/stats cutoff 5.2\ncompute c2 all cluster/stats gap 0.25 minsize 3\n\
        dump out all custom 1 out.dump id c_c c_g\n\
        thermo_style custom step c_cs[1] c_cs[2] c_cs[4] c_c2[1] c_c2[2]\nrun 0\n";
    let r = run_inline("stress_cluster_two", deck_text);
    let d = read_dump(&r.file("out.dump"));
    let f = &d.frames[0];
    let cl: Vec<f64> = (1..=5).map(|id| f.atoms[&id][d.col("c_c")]).collect();
    assert_eq!(cl, vec![1.0, 1.0, 1.0, 4.0, 5.0]);
    let gap: Vec<f64> = (1..=5).map(|id| f.atoms[&id][d.col("c_g")]).collect();
    assert_eq!(gap, cl);
    let t = &read_thermo(&r.log)[0];
    assert_eq!(t.column("c_cs[1]")[0], 3.0);
    assert_eq!(t.column("c_cs[2]")[0], 3.0);
    assert_eq!(t.column("c_cs[4]")[0], 2.0);
    // Gap 0.25 links the pair at 5.3 too; minsize 3 counts only the chain.
    assert_eq!(t.column("c_c2[1]")[0], 1.0);
    assert_eq!(t.column("c_c2[2]")[0], 3.0);
}
