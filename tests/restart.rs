//! Restart files (docs/restart.md): a run split by write_restart / read_restart across two
//! processes continues bit for bit, at 1 and 2 threads; damaged files are refused with the
//! cause; SIGTERM leaves a readable last restart; SIGKILL during checkpointing never leaves an
//! unreadable one.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

fn csh_dem(deck: &Path, vars: &[(&str, String)], dir: &Path, threads: usize) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_csh-dem"));
    cmd.arg("-in").arg(deck).arg("-log").arg("none");
    for (k, v) in vars {
        cmd.arg("-var").arg(k).arg(v);
    }
    cmd.current_dir(dir)
        .env("RAYON_NUM_THREADS", threads.to_string())
        .output()
        .expect("run csh-dem")
}

fn ok(out: Output, what: &str) -> Output {
    assert!(
        out.status.success(),
        "{what} failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Frames of a dump file as text, by step.
fn frames(path: &Path) -> Vec<(i64, String)> {
    let text = std::fs::read_to_string(path).expect("read dump");
    text.split("ITEM: TIMESTEP\n")
        .skip(1)
        .map(|f| {
            (
                f.lines().next().unwrap().trim().parse().unwrap(),
                f.to_string(),
            )
        })
        .collect()
}

fn last_line(path: &Path) -> String {
    let text = std::fs::read_to_string(path).expect("read ave/time file");
    text.lines().last().unwrap_or("").to_string()
}

/// Worst relative difference over the numeric columns of two frames (for the report).
fn worst_relative(a: &str, b: &str) -> f64 {
    let nums = |s: &str| -> Vec<Vec<f64>> {
        s.split("ITEM: ATOMS")
            .nth(1)
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
            .collect()
    };
    let (a, b) = (nums(a), nums(b));
    let ncol = a[0].len();
    let mut worst: f64 = 0.0;
    for c in 2..ncol - 3 {
        let scale = a.iter().map(|r| r[c].abs()).fold(0.0, f64::max).max(1e-300);
        for (ra, rb) in a.iter().zip(&b) {
            worst = worst.max((ra[c] - rb[c]).abs() / scale);
        }
    }
    worst
}

struct Case {
    deck: &'static str,
    restart: &'static str,
    extra: Vec<(&'static str, String)>,
}

fn table() -> String {
    common::root()
        .join("inputs/cohesion-0.19nN.table")
        .to_string_lossy()
        .into_owned()
}

/// part 1 (run N, write_restart, run M) and part 2 (new process: read_restart, run M) must
/// write the same frames after step N, byte for byte, and the same last ave/time line.
fn continues_bit_for_bit(case: &Case, tag: &str, threads: usize) -> (Vec<(i64, String)>, PathBuf) {
    let dir = common::out_dir(&format!("restart_{tag}_{threads}t"));
    let deck = common::deck(case.deck);
    let (d1, d2) = (dir.join("split"), dir.join("second"));
    std::fs::create_dir_all(&d1).unwrap();
    std::fs::create_dir_all(&d2).unwrap();
    let rfile = d1.join(case.restart).to_string_lossy().into_owned();
    let mut v1 = case.extra.clone();
    v1.push(("part", "1".into()));
    ok(csh_dem(&deck, &v1, &d1, threads), "split run");
    let mut v2 = case.extra.clone();
    v2.push(("part", "2".into()));
    v2.push(("rfile", rfile));
    ok(csh_dem(&deck, &v2, &d2, threads), "restarted run");
    let f1 = frames(&d1.join("final.dump"));
    let f2 = frames(&d2.join("final.dump"));
    let n = f2[0].0;
    assert!(n > 0, "the restarted run starts at step {n}");
    let after: Vec<_> = f1.into_iter().filter(|f| f.0 > n).collect();
    assert_eq!(after.len(), f2.len() - 1, "frames after the restart step");
    for (a, b) in after.iter().zip(&f2[1..]) {
        assert_eq!(a.0, b.0);
        assert!(
            a.1 == b.1,
            "{tag}, {threads} thread(s): step {} differs after the restart (worst relative {:.3e})",
            a.0,
            worst_relative(&a.1, &b.1)
        );
    }
    assert_eq!(
        last_line(&d1.join("avg.txt")),
        last_line(&d2.join("avg.txt"))
    );
    println!(
        "{tag}, {threads} thread(s): {} frames after step {n} identical byte for byte",
        after.len()
    );
    (after, dir)
}

/// The same continuation at 1 and 2 threads, and the same numbers at both.
fn both_thread_counts(case: Case, tag: &str) {
    let (a1, dir) = continues_bit_for_bit(&case, tag, 1);
    let (a2, _) = continues_bit_for_bit(&case, tag, 2);
    assert!(a1 == a2, "{tag}: 1 and 2 threads differ");
    // For the record: an uninterrupted N+M run differs from any split run (the run setup
    // recomputes forces without history update, as LAMMPS does), restart or not.
    let d0 = dir.join("straight");
    std::fs::create_dir_all(&d0).unwrap();
    let mut v0 = case.extra.clone();
    v0.push(("part", "0".into()));
    ok(
        csh_dem(&common::deck(case.deck), &v0, &d0, 1),
        "straight run",
    );
    let f0 = frames(&d0.join("final.dump"));
    let last = a1.last().unwrap();
    let s = f0.iter().find(|f| f.0 == last.0).unwrap();
    println!(
        "{tag}: straight N+M vs split run at step {}: worst relative difference {:.3e} (not a restart effect)",
        last.0,
        worst_relative(&s.1, &last.1)
    );
}

#[test]
fn granular_history_rolling_moving_region_restarts_bit_for_bit() {
    both_thread_counts(
        Case {
            deck: "restart_granular.in",
            restart: "granular.restart",
            extra: vec![],
        },
        "granular",
    );
}

#[test]
fn csh_law_with_table_and_berkovich_restarts_bit_for_bit() {
    both_thread_counts(
        Case {
            deck: "restart_csh.in",
            restart: "csh.restart",
            extra: vec![("table", table())],
        },
        "csh",
    );
}

/// A deck that only reads a restart file (and optionally writes it back).
fn read_only_deck(dir: &Path) -> PathBuf {
    let p = dir.join("in.read");
    std::fs::write(
        &p,
        "read_restart ${f}\nif \"${w} == 1\" then \"write_restart ${g}\"\n",
    )
    .unwrap();
    p
}

fn make_restart(dir: &Path) -> PathBuf {
    let vars = vec![
        ("part", "1".to_string()),
        ("N", "40".to_string()),
        ("M", "0".to_string()),
    ];
    ok(
        csh_dem(&common::deck("restart_granular.in"), &vars, dir, 1),
        "write a restart",
    );
    dir.join("granular.restart")
}

#[test]
fn read_then_write_reproduces_the_file_byte_for_byte() {
    let dir = common::out_dir("restart_roundtrip");
    let f = make_restart(&dir);
    let deck = read_only_deck(&dir);
    let g = dir.join("again.restart");
    let vars = vec![
        ("f", f.to_string_lossy().into_owned()),
        ("w", "1".into()),
        ("g", g.to_string_lossy().into_owned()),
    ];
    ok(csh_dem(&deck, &vars, &dir, 1), "read and write");
    assert!(std::fs::read(&f).unwrap() == std::fs::read(&g).unwrap());
}

fn read_error(dir: &Path, bytes: &[u8], name: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    let deck = read_only_deck(dir);
    let vars = vec![("f", p.to_string_lossy().into_owned()), ("w", "0".into())];
    let out = csh_dem(&deck, &vars, dir, 1);
    assert!(!out.status.success(), "{name} was accepted");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn damaged_restart_files_are_refused_with_the_cause() {
    let dir = common::out_dir("restart_damaged");
    let good = std::fs::read(make_restart(&dir)).unwrap();
    let e = read_error(&dir, &good[..good.len() / 2], "truncated.restart");
    assert!(e.contains("truncated"), "{e}");
    let e = read_error(&dir, &good[..20], "header.restart");
    assert!(e.contains("truncated header"), "{e}");
    let mut flipped = good.clone();
    let k = good.len() - 100;
    flipped[k] ^= 0x10;
    let e = read_error(&dir, &flipped, "flipped.restart");
    assert!(e.contains("checksum mismatch"), "{e}");
    let mut magic = good.clone();
    magic[0] = b'X';
    let e = read_error(&dir, &magic, "magic.restart");
    assert!(e.contains("wrong magic"), "{e}");
    let mut version = good.clone();
    version[8] = 99;
    let e = read_error(&dir, &version, "version.restart");
    assert!(e.contains("format version 99"), "{e}");
    let mut longer = good.clone();
    longer.extend_from_slice(b"junk");
    let e = read_error(&dir, &longer, "longer.restart");
    assert!(e.contains("garbage after the payload"), "{e}");
    let e = read_error(&dir, b"", "empty.restart");
    assert!(e.contains("wrong magic"), "{e}");
}

#[test]
fn a_restarted_deck_without_the_pair_style_is_an_error() {
    let dir = common::out_dir("restart_no_pair");
    let f = make_restart(&dir);
    let deck = dir.join("in.nopair");
    std::fs::write(&deck, "read_restart ${f}\nfix nve all nve/sphere\nrun 5\n").unwrap();
    let out = csh_dem(&deck, &[("f", f.to_string_lossy().into_owned())], &dir, 1);
    assert!(!out.status.success());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("re-specify pair_style"), "{e}");
}

/// Start a long run in `dir`, wait for `ready` to exist, then send `signal`.
fn long_run_then(dir: &Path, vars: &[(&str, &str)], ready: &str, signal: &str) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_csh-dem"));
    cmd.arg("-in")
        .arg(common::deck("restart_granular.in"))
        .arg("-log")
        .arg("none");
    for (k, v) in vars {
        cmd.arg("-var").arg(k).arg(v);
    }
    let child = cmd
        .current_dir(dir)
        .env("RAYON_NUM_THREADS", "1")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn csh-dem");
    let deadline = std::time::Instant::now() + Duration::from_secs(60);
    while !dir.join(ready).exists() {
        assert!(
            std::time::Instant::now() < deadline,
            "{ready} never appeared"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(300));
    let st = Command::new("kill")
        .arg(signal)
        .arg(child.id().to_string())
        .status()
        .expect("kill");
    assert!(st.success());
    child.wait_with_output().expect("wait")
}

fn readable(dir: &Path, f: &Path) -> bool {
    let deck = read_only_deck(dir);
    let vars = vec![("f", f.to_string_lossy().into_owned()), ("w", "0".into())];
    csh_dem(&deck, &vars, dir, 1).status.success()
}

#[test]
fn sigterm_finishes_the_step_writes_a_last_restart_and_fails() {
    let dir = common::out_dir("restart_sigterm");
    let vars = [
        ("part", "0"),
        ("N", "10000000"),
        ("M", "0"),
        ("vtip", "0.5"),
    ];
    // the dump's first frame (step 0) says the run loop has started
    let out = long_run_then(&dir, &vars, "final.dump", "-TERM");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "exit status {:?}", out.status);
    assert!(err.contains("interrupted by SIGTERM"), "{err}");
    let f = dir.join(csh_dem::restart::FINAL_RESTART);
    assert!(err.contains(csh_dem::restart::FINAL_RESTART), "{err}");
    // the last restart continues: read it back and run on
    let d2 = dir.join("continue");
    std::fs::create_dir_all(&d2).unwrap();
    let vars = vec![
        ("part", "2".to_string()),
        ("M", "20".to_string()),
        ("vtip", "0.5".to_string()),
        ("rfile", f.to_string_lossy().into_owned()),
    ];
    let out = ok(
        csh_dem(&common::deck("restart_granular.in"), &vars, &d2, 1),
        "continue",
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("read_restart: 160 atoms at step"), "{text}");
}

#[test]
fn sigkill_during_checkpoints_leaves_only_readable_files() {
    for round in 0..3 {
        let dir = common::out_dir(&format!("restart_sigkill_{round}"));
        let vars = [
            ("part", "0"),
            ("N", "10000000"),
            ("M", "0"),
            ("ck", "1"),
            ("vtip", "0.5"),
        ];
        let out = long_run_then(&dir, &vars, "ck.b", "-KILL");
        assert!(!out.status.success());
        let mut checked = 0;
        for name in ["ck.a", "ck.b"] {
            let f = dir.join(name);
            assert!(readable(&dir, &f), "round {round}: {name} is not readable");
            checked += 1;
        }
        assert_eq!(checked, 2);
    }
}
