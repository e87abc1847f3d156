//! Restart files (docs/restart.md): a run split by write_restart / read_restart across two
//! processes, or by `run N pre exact` in one, is the uninterrupted run bit for bit, at 1 and 2
//! threads; `pre yes` and a model change in between give lmp's setup; damaged files are
//! refused with the cause; SIGTERM leaves a readable last restart; SIGKILL during
//! checkpointing never leaves an unreadable one.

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
    /// Deck variables of every part.
    extra: Vec<(&'static str, String)>,
}

fn table() -> String {
    common::root()
        .join("inputs/cohesion-0.19nN.table")
        .to_string_lossy()
        .into_owned()
}

/// The line an exact setup that could not happen prints.
const FALLBACK: &str = "not an exact continuation";

/// The granular deck with a small skin (a list rebuild every few steps) and a dump every 10
/// steps; its fcc block sits on the periodic x and y faces, so particles cross them all along.
fn granular() -> Case {
    Case {
        deck: "restart_granular.in",
        restart: "granular.restart",
        extra: vec![("skin", "0.05".into()), ("every", "10".into())],
    }
}

/// The C-S-H deck (hybrid/overlay granular + table, contact_gap, rolling csh, Berkovich
/// indenter moving down) with a spatial sort every 200 steps: the one at step 200 falls in the
/// second half.
fn csh() -> Case {
    Case {
        deck: "restart_csh.in",
        restart: "csh.restart",
        extra: vec![
            ("table", table()),
            ("skin", "0.1".into()),
            ("every", "10".into()),
            ("sort", "200".into()),
        ],
    }
}

/// One part of a case in `dir` (created), with `vars` on top of the case's.
fn part(case: &Case, dir: &Path, threads: usize, vars: &[(&'static str, String)]) -> String {
    std::fs::create_dir_all(dir).unwrap();
    let mut v = case.extra.clone();
    v.extend_from_slice(vars);
    let out = ok(csh_dem(&common::deck(case.deck), &v, dir, threads), "run");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The three runs of a case: straight (`run 2N`), split (`run N; write_restart; run N` with
/// the second run's `pre` = `pre1`) and second (new process: read_restart of split's file,
/// `run N` with `pre2` 0: no keyword, 1: yes, 2: exact; `tweak` as in the deck).
struct Runs {
    straight: PathBuf,
    split: PathBuf,
    second: PathBuf,
    straight_log: String,
    split_log: String,
    second_log: String,
}

fn three_runs(case: &Case, tag: &str, threads: usize, pre1: &str, pre2: &str, tweak: &str) -> Runs {
    let dir = common::out_dir(&format!("restart_{tag}_{threads}t"));
    let (straight, split, second) = (dir.join("straight"), dir.join("split"), dir.join("second"));
    let straight_log = part(case, &straight, threads, &[("part", "0".into())]);
    let split_log = part(
        case,
        &split,
        threads,
        &[("part", "1".into()), ("pre1", pre1.into())],
    );
    let rfile = split.join(case.restart).to_string_lossy().into_owned();
    let second_log = part(
        case,
        &second,
        threads,
        &[
            ("part", "2".into()),
            ("rfile", rfile),
            ("pre2", pre2.into()),
            ("tweak", tweak.into()),
        ],
    );
    Runs {
        straight,
        split,
        second,
        straight_log,
        split_log,
        second_log,
    }
}

/// `b`'s frames are `a`'s frames of the same steps, byte for byte (how many compared).
fn same_frames(a: &Path, b: &Path, what: &str) -> usize {
    same_frames_after(a, b, what, i64::MIN)
}

/// `same_frames` for the steps after `after`.
fn same_frames_after(a: &Path, b: &Path, what: &str, after: i64) -> usize {
    let fa = frames(&a.join("final.dump"));
    let mut fb = frames(&b.join("final.dump"));
    fb.retain(|f| f.0 > after);
    assert!(!fb.is_empty(), "{what}: no frames");
    for (step, text) in &fb {
        let other = fa
            .iter()
            .find(|f| f.0 == *step)
            .unwrap_or_else(|| panic!("{what}: no frame at step {step}"));
        assert!(
            other.1 == *text,
            "{what}: step {step} differs (worst relative {:.3e})",
            worst_relative(&other.1, text)
        );
    }
    fb.len()
}

/// Neighbor list builds in each run of a log ("N neighbor list builds" is cumulative).
fn builds(log: &str) -> Vec<u64> {
    log.lines()
        .filter_map(|l| l.strip_suffix(" neighbor list builds"))
        .map(|l| l.rsplit(' ').next().unwrap().parse().unwrap())
        .collect()
}

/// Image flags (last three columns) of a frame, by atom ID.
fn images(frame: &str) -> Vec<(String, String)> {
    frame
        .split("ITEM: ATOMS")
        .nth(1)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (w[0].to_string(), w[w.len() - 3..].join(" "))
        })
        .collect()
}

/// The `pe` and `press` columns (the last two of the decks' thermo_style) of the thermo lines
/// at `step`.
fn pe_press(log: &str, step: i64) -> Vec<String> {
    log.lines()
        .filter(|l| l.split_whitespace().next() == Some(&step.to_string()))
        .map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            w[w.len() - 2..].join(" ")
        })
        .collect()
}

/// Uninterrupted 2N steps = N + `run N pre exact` in one process = N + write_restart + new
/// process read_restart + N, byte for byte in every frame (`%.17g` id x v omega f torque
/// image), at 1 and 2 threads, and the same frames at both.
fn continues_exactly(case: Case, tag: &str) -> Runs {
    let mut by_threads = Vec::new();
    for threads in [1, 2] {
        let r = three_runs(&case, tag, threads, "exact", "0", "0");
        assert!(!r.split_log.contains(FALLBACK), "{}", r.split_log);
        assert!(!r.second_log.contains(FALLBACK), "{}", r.second_log);
        let n1 = same_frames(
            &r.straight,
            &r.split,
            &format!("{tag} pre exact, {threads}t"),
        );
        let n2 = same_frames(
            &r.straight,
            &r.second,
            &format!("{tag} restarted, {threads}t"),
        );
        let first = frames(&r.second.join("final.dump"))[0].0;
        assert_eq!(first, 150, "the second half starts at the restart step");
        // the setup line prints the last step's pe and press (the stored virial)
        let p0 = pe_press(&r.straight_log, 150);
        assert_eq!(p0.len(), 1, "{}", r.straight_log);
        assert_eq!(pe_press(&r.split_log, 150), [p0[0].clone(), p0[0].clone()]);
        assert_eq!(pe_press(&r.second_log, 150), p0);
        for d in [&r.split, &r.second] {
            assert_eq!(
                last_line(&r.straight.join("avg.txt")),
                last_line(&d.join("avg.txt"))
            );
        }
        println!(
            "{tag}, {threads} thread(s): {n1} frames of the same-process split and {n2} of the \
             restarted half identical to the uninterrupted run, byte for byte"
        );
        by_threads.push((std::fs::read(r.straight.join("final.dump")).unwrap(), r));
    }
    assert!(
        by_threads[0].0 == by_threads[1].0,
        "{tag}: 1 and 2 threads differ"
    );
    by_threads.pop().unwrap().1
}

#[test]
fn granular_split_through_a_restart_is_the_uninterrupted_run() {
    let r = continues_exactly(granular(), "granular");
    // several list rebuilds in each half (split: cumulative counts after each run)
    let b = builds(&r.split_log);
    assert_eq!(b.len(), 2, "{}", r.split_log);
    assert!(
        b[0] >= 10 && b[1] - b[0] >= 10,
        "list builds per half: {b:?}"
    );
    // particles cross the periodic faces in the second half
    let f = frames(&r.straight.join("final.dump"));
    let crossings = f
        .windows(2)
        .filter(|w| w[0].0 >= 150)
        .map(|w| {
            let (a, b) = (images(&w[0].1), images(&w[1].1));
            a.iter().zip(&b).filter(|(x, y)| x.1 != y.1).count()
        })
        .sum::<usize>();
    assert!(
        crossings >= 5,
        "{crossings} periodic crossings in the second half"
    );
    println!("granular: list builds {b:?}, {crossings} periodic crossings after the split");
}

#[test]
fn csh_law_split_through_a_restart_across_a_sort_is_the_uninterrupted_run() {
    let r = continues_exactly(csh(), "csh");
    let b = builds(&r.split_log);
    assert!(b[0] >= 3 && b[1] - b[0] >= 3, "list builds per half: {b:?}");
    // the sort at step 200 (first build on or after it) reorders the particles
    let order = frames(&r.straight.join("order.dump"));
    let ids = |f: &str| f.split("ITEM: ATOMS id").nth(1).unwrap().to_string();
    let changed: Vec<i64> = order
        .windows(2)
        .filter(|w| ids(&w[0].1) != ids(&w[1].1))
        .map(|w| w[1].0)
        .collect();
    assert!(
        changed.iter().any(|&s| s > 150),
        "no reorder after the split: {changed:?}"
    );
    println!("csh: list builds {b:?}, particle order changed at steps {changed:?}");
}

#[test]
fn pre_yes_is_the_lammps_setup_in_one_process_and_after_a_restart() {
    // `pre yes` recomputes the setup forces (v(t), histories not advanced), as lmp: the split
    // run leaves the uninterrupted one, the same way with and without the restart
    let r = three_runs(&granular(), "granular_pre_yes", 1, "yes", "1", "0");
    assert!(!r.second_log.contains(FALLBACK), "{}", r.second_log);
    // (the setup frame at the restart step shows the recomputed forces; the first run's last
    // frame, the step's)
    same_frames_after(&r.split, &r.second, "pre yes, split vs restarted", 150);
    let s = frames(&r.straight.join("final.dump"));
    let p = frames(&r.split.join("final.dump"));
    let (a, b) = (&s.last().unwrap().1, &p.last().unwrap().1);
    assert!(a != b, "pre yes continued exactly");
    println!(
        "pre yes: straight vs split at step 300: worst relative difference {:.3e}",
        worst_relative(a, b)
    );
}

#[test]
fn a_model_change_after_read_restart_falls_back_to_the_normal_setup() {
    // neigh_modify every 2 before the second half: one line says so, and the run is the one
    // an explicit `pre yes` gives
    let case = granular();
    let r = three_runs(&case, "granular_tweak", 1, "exact", "0", "1");
    assert!(
        r.second_log.contains(
            "run: normal setup (forces recomputed), not an exact continuation: the neighbor \
             settings differ from those the last step left"
        ),
        "{}",
        r.second_log
    );
    let normal = r.second.with_file_name("normal");
    part(
        &case,
        &normal,
        1,
        &[
            ("part", "2".into()),
            (
                "rfile",
                r.split.join(case.restart).to_string_lossy().into_owned(),
            ),
            ("pre2", "1".into()),
            ("tweak", "1".into()),
        ],
    );
    same_frames(&normal, &r.second, "fallback vs pre yes");
    assert!(
        std::fs::read(normal.join("final.dump")).unwrap()
            != std::fs::read(r.straight.join("final.dump")).unwrap()
    );
    // re-giving timestep and neigh_modify with the values they have changes nothing
    let r = three_runs(&case, "granular_same_values", 1, "exact", "0", "2");
    assert!(!r.second_log.contains(FALLBACK), "{}", r.second_log);
    same_frames(&r.straight, &r.second, "same values re-given");
}

#[test]
fn pre_exact_after_a_change_says_why_it_sets_up_normally() {
    let dir = common::out_dir("restart_pre_exact_changes");
    // the file of restart_granular.in (six fixes); this deck re-creates one
    let f = make_restart(&dir);
    let deck = dir.join("in.changes");
    std::fs::write(
        &deck,
        "read_restart ${f}\npair_style granular\npair_coeff * * hertz/material 57000 0.5 0.25 \
         damping tsuji tangential mindlin NULL 1.0 0.5 rolling sds 2000 0 0.1\n\
         fix nve all nve/sphere\nrun 5 pre exact\nrun 5 pre exact\nvelocity all scale 100\n\
         run 5 pre exact\nfix drag all viscous 0.01\nrun 5 pre exact\nrun 5 pre exact\n",
    )
    .unwrap();
    let out = ok(
        csh_dem(&deck, &[("f", f.to_string_lossy().into_owned())], &dir, 1),
        "pre exact deck",
    );
    let log = String::from_utf8_lossy(&out.stdout);
    let why: Vec<&str> = log
        .lines()
        .filter_map(|l| l.split(FALLBACK).nth(1))
        .collect();
    assert_eq!(
        why,
        [
            ": the fixes [nve nve/sphere] differ from those of the last step [shake move, \
             nve nve/sphere, drag viscous, floor wall/gran, tip wall/gran/region, avg ave/time] \
             (fix, unfix)",
            ": the velocities differ from those the last step left (changed by velocity, set?)",
            ": the fixes [nve nve/sphere, drag viscous] differ from those of the last step [nve \
             nve/sphere] (fix, unfix)",
        ],
        "{log}"
    );
}

/// The same restart file in format version 1: without the `step` and `pair_style` sections.
fn as_version_1(bytes: &[u8]) -> Vec<u8> {
    let u32_at = |b: &[u8], k: usize| u32::from_le_bytes(b[k..k + 4].try_into().unwrap()) as usize;
    let u64_at = |b: &[u8], k: usize| u64::from_le_bytes(b[k..k + 8].try_into().unwrap()) as usize;
    // magic, version, units; then payload length and checksum
    let head = 12 + 4 + u32_at(bytes, 12);
    let payload = &bytes[head + 16..];
    let mut kept = Vec::new();
    let mut k = 0;
    while k < payload.len() {
        let n = u32_at(payload, k);
        let name = &payload[k + 4..k + 4 + n];
        let end = k + 4 + n + 8 + u64_at(payload, k + 4 + n);
        if name != b"step" && name != b"pair_style" {
            kept.extend_from_slice(&payload[k..end]);
        }
        k = end;
    }
    assert!(kept.len() < payload.len(), "no step section found");
    let mut out = bytes[..head].to_vec();
    out[8..12].copy_from_slice(&1u32.to_le_bytes());
    out.extend_from_slice(&(kept.len() as u64).to_le_bytes());
    out.extend_from_slice(&csh_dem::restart::format::fnv1a64(&kept).to_le_bytes());
    out.extend_from_slice(&kept);
    out
}

#[test]
fn a_version_1_file_is_read_and_continues_with_the_normal_setup() {
    let case = granular();
    let r = three_runs(&case, "granular_v1", 1, "exact", "1", "0");
    let v1 = r.split.join("v1.restart");
    std::fs::write(
        &v1,
        as_version_1(&std::fs::read(r.split.join(case.restart)).unwrap()),
    )
    .unwrap();
    let d = r.second.with_file_name("from_v1");
    let log = part(
        &case,
        &d,
        1,
        &[
            ("part", "2".into()),
            ("rfile", v1.to_string_lossy().into_owned()),
        ],
    );
    assert!(
        log.contains(&format!("{FALLBACK}: the restart file holds no step state")),
        "{log}"
    );
    // the same as `pre yes` from the version 2 file
    same_frames(&r.second, &d, "version 1 vs pre yes");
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

/// Pair granular's settings are in the restart file (as LAMMPS writes them): the second half
/// without pair_style and pair_coeff is still the uninterrupted run, byte for byte.
#[test]
fn granular_restarted_without_re_giving_the_pair_style_is_the_uninterrupted_run() {
    let mut case = granular();
    case.extra.push(("pair", "0".into()));
    continues_exactly(case, "granular_pair_restored");
}

/// hybrid/overlay (a table sub-style: its data is a file) stores no settings, as in LAMMPS:
/// a run after read_restart without the pair style stops and names it.
#[test]
fn a_restart_of_a_pair_style_without_stored_settings_needs_the_pair_style() {
    let dir = common::out_dir("restart_no_pair");
    let case = csh();
    let mut vars = case.extra.clone();
    vars.extend([
        ("part", "1".to_string()),
        ("N", "20".to_string()),
        ("M", "0".to_string()),
    ]);
    ok(
        csh_dem(&common::deck(case.deck), &vars, &dir, 1),
        "write a restart",
    );
    let f = dir.join(case.restart);
    let deck = dir.join("in.nopair");
    std::fs::write(&deck, "read_restart ${f}\nfix nve all nve/sphere\nrun 5\n").unwrap();
    let out = csh_dem(&deck, &[("f", f.to_string_lossy().into_owned())], &dir, 1);
    assert!(!out.status.success());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("pair style hybrid/overlay, which does not store its settings")
            && e.contains("re-specify pair_style"),
        "{e}"
    );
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
    // the last restart was written at the end of a step: the run continues exactly
    assert!(!text.contains(FALLBACK), "{text}");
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

#[test]
fn run_pre_takes_yes_no_or_exact() {
    let dir = common::out_dir("restart_pre_value");
    let deck = dir.join("in.pre");
    std::fs::write(&deck, "run 1 pre maybe\n").unwrap();
    let out = csh_dem(&deck, &[], &dir, 1);
    assert!(!out.status.success());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("unknown run pre value 'maybe' (known: yes, no, exact)"),
        "{e}"
    );
}
