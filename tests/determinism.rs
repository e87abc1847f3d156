//! Results do not depend on the thread count, bit for bit: the same deck run with
//! RAYON_NUM_THREADS = 1, 2 and 3 writes byte-identical dumps (every bit of x, v, f, omega,
//! torque, via `%.17g`).
//!
//! The deck is reference/fcc_walls.in (2,048 spheres in six granular walls, hertz/material +
//! tsuji + mindlin + rolling sds, chaotic: one different rounding anywhere grows to visible
//! digits within a few hundred steps) with a small skin, so the list is rebuilt many times and
//! the contact histories are carried over rebuilds under every thread count.

mod common;
use common::*;
use std::path::Path;
use std::process::Command;

const STEPS: &str = "400";

/// fcc_walls.in with every dump digit (the reference deck prints 15).
fn full_precision_deck(dir: &Path) -> std::path::PathBuf {
    let text = std::fs::read_to_string(deck("fcc_walls.in")).expect("read fcc_walls.in");
    assert!(
        text.contains("%20.15g"),
        "fcc_walls.in no longer sets its dump format"
    );
    let path = dir.join("determinism.in");
    std::fs::write(&path, text.replace("%20.15g", "%.17g")).expect("write deck");
    path
}

fn run(deck: &Path, dir: &Path, threads: usize) -> (String, u64) {
    let sub = dir.join(format!("threads{threads}"));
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
    let deck = full_precision_deck(&dir);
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
