//! Case (b): 2,048 spheres on a squeezed, jittered fcc lattice inside six granular walls
//! (reference/fcc_walls.in): hertz/material + tsuji + mindlin + rolling sds, 1,000 steps.
//!
//! * Step 0: per-atom forces and torques of csh-dem and lmp agree to 1e-10 of the largest force
//!   (torque) of the frame.
//! * Trajectory: the packing is chaotic, so two correct codes drift apart from round-off. The
//!   test measures that drift on every run: lmp on 1 rank vs lmp on 2 ranks (same physics, other
//!   summation order). Measured here: ~3e-12 at step 100, ~5e-10 at step 1000 (en 0.9), worst
//!   column over x (as displacement), v, f, omega, torque, normalised per frame. csh-dem must
//!   stay within CHAOS_MARGIN x that envelope (floor 1e-10): its summation order is just another
//!   order, so its drift is of the same kind; a physics error (e.g. the lmp wall defect, 1e-1)
//!   is many orders larger, which `lmp_wall_defect_is_detected` proves.
//!
//! The lmp runs get the wall workaround of REFERENCE-NOTES.md defect 1 (Ew = E/(1+nu), explicit
//! kt = 8 G*); csh-dem gets the physical deck defaults.

mod common;
use common::*;

const DECK: &str = "fcc_walls.in";
/// Wall parameters that make the Debian lmp wall/gran exact: E/(1+nu), 8 G* (E 57000, nu 0.25).
const LMP_WALL: &[(&str, &str)] = &[("Ew", "45600"), ("ktw", "52114.2857142857")];
const CHAOS_MARGIN: f64 = 100.0;
const STEP0_TOL: f64 = 1e-10;
const FORCES: &[&str] = &["fx", "fy", "fz", "tqx", "tqy", "tqz"];

fn with<'a>(base: &[(&'a str, &'a str)], extra: &[(&'a str, &'a str)]) -> Vec<(&'a str, &'a str)> {
    let mut v = vec![("dump", "out.dump")];
    v.extend_from_slice(base);
    v.extend_from_slice(extra);
    v
}

fn lmp_run(case: &str, np: usize, extra: &[(&str, &str)]) -> Dump {
    let dir = out_dir(&format!("fcc_walls_{case}"));
    let r = lmp(&deck(DECK), &with(LMP_WALL, extra), &dir, np, "lmp");
    read_dump(&r.file("out.dump"))
}

fn csh_dem_run(case: &str, extra: &[(&str, &str)]) -> Dump {
    let dir = out_dir(&format!("fcc_walls_{case}"));
    let r = csh_dem(&deck(DECK), &with(&[], extra), &dir, "csh-dem");
    read_dump(&r.file("out.dump"))
}

#[test]
fn step0_forces_and_torques_csh_dem_vs_lmp() {
    let zero = [("steps", "0")];
    let a = lmp_run("step0_lmp", 1, &zero);
    let b = csh_dem_run("step0_csh_dem", &zero);
    assert_eq!(a.frames[0].atoms.len(), 2048);
    let w = compare(&a, &b, FORCES, Scale::Frame, 1e-300);
    assert_within(
        "fcc_walls step 0 csh-dem vs lmp (of largest |f|, |tq|)",
        &w,
        STEP0_TOL,
    );
}

/// The chaos envelope: lmp 1 rank vs 2 ranks, per dumped step.
fn chaos_envelope(tag: &str) -> (Dump, Vec<(i64, Worst)>) {
    let one = lmp_run(&format!("{tag}_lmp_np1"), 1, &[]);
    let two = lmp_run(&format!("{tag}_lmp_np2"), 2, &[]);
    let env = compare_by_frame(&one, &two, ALL, 1e-300);
    for (s, w) in &env {
        println!("chaos lmp np1 vs np2 step {s:5}: {w}");
    }
    (one, env)
}

#[test]
fn trajectory_csh_dem_vs_lmp_within_chaos_envelope() {
    let (reference, env) = chaos_envelope("traj");
    let got = csh_dem_run("traj_csh_dem", &[]);
    let diff = compare_by_frame(&reference, &got, ALL, 1e-300);
    let mut failures = Vec::new();
    for ((s, chaos), (_, w)) in env.iter().zip(&diff) {
        let tol = (CHAOS_MARGIN * chaos.rel).max(STEP0_TOL);
        println!(
            "csh-dem vs lmp step {s:5}: {:.3e} (tolerance {tol:.3e}) {w}",
            w.rel
        );
        if w.rel > tol {
            failures.push(format!("step {s}: {w} > {tol:.3e}"));
        }
    }
    assert!(
        failures.is_empty(),
        "trajectory outside the chaos envelope:\n{}",
        failures.join("\n")
    );
}

/// The envelope is small and the comparison sensitive: lmp without the wall workaround (the
/// physical deck as csh-dem reads it) must fail the step-0 test by orders of magnitude.
#[test]
fn lmp_wall_defect_is_detected() {
    let zero = [("steps", "0")];
    let fixed = lmp_run("defect_fixed", 1, &zero);
    let dir = out_dir("fcc_walls_defect_raw");
    let raw = lmp(&deck(DECK), &with(&[], &zero), &dir, 1, "lmp");
    let raw = read_dump(&raw.file("out.dump"));
    let w = compare(&fixed, &raw, FORCES, Scale::Frame, 1e-300);
    let rel = report("fcc_walls step 0 lmp physical wall vs lmp workaround", &w);
    assert!(
        rel > 1e3 * STEP0_TOL,
        "the wall workaround changed nothing: {}",
        w[0]
    );
}

/// The chaos envelope itself stays small over 1,000 steps: the tolerance is meaningful.
#[test]
fn lmp_chaos_envelope_is_small() {
    let (_, env) = chaos_envelope("chaos");
    let (s, last) = env.last().unwrap();
    assert_eq!(*s, 1000);
    assert!(last.rel < 1e-6, "lmp np1 vs np2 drift {} at step {s}", last);
}
