//! Results do not depend on the thread count, bit for bit: the same deck run with
//! RAYON_NUM_THREADS = 1, 2 and 3 writes byte-identical dumps (every bit of x, v, f, omega,
//! torque, via `%.17g`).
//!
//! The deck is reference/fcc_walls.in (2,048 spheres in six granular walls, hertz/material +
//! tsuji + mindlin + rolling sds, chaotic: one different rounding anywhere grows to visible
//! digits within a few hundred steps) with a small skin, so the list is rebuilt many times and
//! the contact histories are carried over rebuilds under every thread count. The particles are
//! re-sorted in space every 50 steps (`atom_modify sort 50 0`), so the sort and the history
//! transfer across it are covered too.
//!
//! A second test checks that the spatial sort changes nothing but rounding: the same run sorted
//! every 50 steps and never sorted agree per atom ID to a tolerance set by round-off.

mod common;
use common::*;
use std::path::Path;
use std::process::Command;

const STEPS: &str = "400";

/// fcc_walls.in with every dump digit (the reference deck prints 15) and a spatial sort
/// period (`atom_modify sort SORT 0`, 0: never).
fn full_precision_deck(dir: &Path, sort: u32) -> std::path::PathBuf {
    let text = std::fs::read_to_string(deck("fcc_walls.in")).expect("read fcc_walls.in");
    assert!(
        text.contains("%20.15g"),
        "fcc_walls.in no longer sets its dump format"
    );
    let modify = "atom_modify     map array\n";
    assert!(
        text.contains(modify),
        "fcc_walls.in no longer sets atom_modify map array"
    );
    let path = dir.join(format!("determinism-sort{sort}.in"));
    let text = text.replace("%20.15g", "%.17g").replace(
        modify,
        &format!("atom_modify     map array sort {sort} 0\n"),
    );
    std::fs::write(&path, text).expect("write deck");
    path
}

fn run(deck: &Path, dir: &Path, threads: usize) -> (String, u64) {
    let stem = deck.file_stem().unwrap().to_string_lossy();
    let sub = dir.join(format!("{stem}-threads{threads}"));
    std::fs::create_dir_all(&sub).unwrap();
    let status = Command::new(env!("CARGO_BIN_EXE_csh-dem"))
        .current_dir(&sub)
        .env("RAYON_NUM_THREADS", threads.to_string())
        .arg("-in")
        .arg(deck)
        .args([
            "-log", "run.log", "-var", "steps", STEPS, "-var", "every", "100",
        ])
        .args(["-var", "skin", "0.01", "-var", "dump", "out.dump"])
        .status()
        .expect("run csh-dem");
    assert!(
        status.success(),
        "csh-dem failed with {threads} threads (see {sub:?})"
    );
    let dump = std::fs::read_to_string(sub.join("out.dump")).expect("read dump");
    let log = std::fs::read_to_string(sub.join("run.log")).unwrap();
    let builds = log
        .lines()
        .find_map(|l| {
            let (_, rest) = l.split_once("particle-steps/s, ")?;
            rest.split_whitespace().next()?.parse().ok()
        })
        .unwrap_or(0);
    (dump, builds)
}

#[test]
fn dumps_are_identical_for_1_2_and_3_threads() {
    let dir = out_dir("determinism");
    let deck = full_precision_deck(&dir, 50);
    let (one, builds) = run(&deck, &dir, 1);
    assert!(
        one.matches("ITEM: TIMESTEP").count() == 5,
        "expected 5 frames (steps 0..400 every 100)"
    );
    assert!(
        builds > 10,
        "the small skin should force rebuilds (got {builds})"
    );
    for threads in [2, 3] {
        let (other, b) = run(&deck, &dir, threads);
        assert_eq!(b, builds, "{threads} threads: other number of list builds");
        if other != one {
            let line = one
                .lines()
                .zip(other.lines())
                .position(|(a, b)| a != b)
                .unwrap_or(0);
            panic!(
                "{threads} threads: dump differs from 1 thread, first at line {} ({:?} vs {:?})",
                line + 1,
                one.lines().nth(line),
                other.lines().nth(line)
            );
        }
    }
}

/// Sorting reorders the per-particle sums (another rounding) and swaps the sides of some pairs
/// (their histories are transferred with the pair style's swap signs). Physics unchanged means:
/// the sorted and unsorted runs differ by round-off only, amplified by the chaos of 400 steps.
/// Measured 2026-12-13: worst 1.2e-10 of the largest |value| per frame (torque, step 400);
/// a wrong history sign on swap (e.g. the sds rolling spring negated, as LAMMPS 2021 does)
/// gives ~1e-3.
#[test]
fn spatial_sort_changes_only_rounding() {
    let dir = out_dir("determinism-sort");
    let (sorted, _) = run(&full_precision_deck(&dir, 50), &dir, 2);
    let (plain, _) = run(&full_precision_deck(&dir, 0), &dir, 2);
    assert_ne!(
        sorted, plain,
        "sorting should at least reorder the dump lines"
    );
    let a = parse_dump(&plain).unwrap();
    let b = parse_dump(&sorted).unwrap();
    let worst = compare(&a, &b, ALL, Scale::Frame, 1e-12);
    assert_within("sorted every 50 steps vs never sorted", &worst, 1e-9);
}
