//! lmp's launcher flags (-sf omp, -pk omp N, -nb, -skiprun) and `fix halt`, against lmp on the
//! same deck (reference/halt.in) and against the deck's closed form.

mod common;

use std::path::Path;
use std::process::{Command, Output};

/// `program flags... -in deck -log none` in `dir`; its stdout (stderr on failure in the panic).
fn run(program: &Path, flags: &[&str], deck: &Path, dir: &Path) -> Output {
    let out = Command::new(program)
        .args(flags)
        .arg("-in")
        .arg(deck)
        .args(["-log", "none"])
        .env("OMP_NUM_THREADS", "1")
        .current_dir(dir)
        .output()
        .expect("start the program");
    assert!(
        out.status.success(),
        "{} {flags:?} failed:\n{}\n{}",
        program.display(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn csh_dem() -> &'static Path {
    Path::new(env!("CARGO_BIN_EXE_csh-dem"))
}

/// The deck's `print ... step N` lines and the halt message, the lines both codes must share.
fn halt_lines(out: &Output) -> Vec<String> {
    String::from_utf8_lossy(&out.stdout)
        .lines()
        // lmp's run setup lines ("  Current step  : 0") are indented
        .filter(|l| l.contains(" step ") && !l.starts_with(' ') && !l.starts_with("Loop time"))
        .map(|l| match l.find(" (src/") {
            Some(k) => l[..k].to_string(), // lmp's source location
            None => l.to_string(),
        })
        .collect()
}

#[test]
fn fix_halt_ends_runs_as_lmp_does() {
    let dir = common::out_dir("launcher_halt");
    let deck = common::deck("halt.in");
    let mut ours = halt_lines(&run(csh_dem(), &[], &deck, &dir));
    let mut lmp = halt_lines(&run(&common::require("lmp"), &[], &deck, &dir));
    // the value is x[1] printed in shortest form: 2.1 to rounding (the sums of 110 steps of 0.01)
    for lines in [&mut ours, &mut lmp] {
        let (head, value) = lines[0].rsplit_once(' ').unwrap();
        let x: f64 = value.parse().unwrap();
        assert!((x - 2.1).abs() < 1e-12, "{}", lines[0]);
        lines[0] = head.to_string();
    }
    // closed form: x = 1 + 0.01 step passes 2.05 after step 105; checks every 10 steps
    let expect = [
        "Fix halt condition for fix-id stop met on step 110 with value",
        "halted at step 110",
        "continued to step 115",
        "soft halt at step 120",
        "after the skipped run, step 120",
    ];
    assert_eq!(ours, expect, "csh-dem");
    assert_eq!(lmp, expect, "lmp");
}

#[test]
fn skiprun_makes_every_run_do_nothing_as_lmp() {
    let dir = common::out_dir("launcher_skiprun");
    let deck = common::deck("halt.in");
    for flag in ["-skiprun", "-sr"] {
        let ours = run(csh_dem(), &[flag], &deck, &dir);
        let lmp = run(&common::require("lmp"), &[flag], &deck, &dir);
        let steps = |o: &Output| -> Vec<String> {
            halt_lines(o)
                .into_iter()
                .filter(|l| !l.starts_with("Fix"))
                .collect()
        };
        let expect = [
            "halted at step 0",
            "continued to step 0",
            "soft halt at step 0",
            "after the skipped run, step 0",
        ];
        assert_eq!(steps(&ours), expect, "csh-dem {flag}");
        assert_eq!(steps(&lmp), expect, "lmp {flag}");
        let text = String::from_utf8_lossy(&ours.stdout);
        assert!(
            !text.contains("Loop time"),
            "a run ran under {flag}:\n{text}"
        );
    }
}

#[test]
fn pk_omp_sets_the_thread_count() {
    let dir = common::out_dir("launcher_threads");
    let deck = common::deck("halt.in");
    for (flags, n) in [
        (&["-sf", "omp", "-pk", "omp", "1"][..], 1),
        (&["-pk", "omp", "2", "neigh", "no", "-nb"][..], 2),
        (
            &["-suffix", "omp", "-package", "omp", "3", "-nonbuf"][..],
            3,
        ),
    ] {
        let out = run(csh_dem(), flags, &deck, &dir);
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(
            text.contains(&format!("using {n} thread(s)"))
                && text.contains(&format!("on {n} threads for 110 steps")),
            "{flags:?}:\n{text}"
        );
    }
    // -pk omp 0 takes OMP_NUM_THREADS, as lmp's package omp 0 (run() sets it to 1)
    let out = run(csh_dem(), &["-pk", "omp", "0"], &deck, &dir);
    assert!(String::from_utf8_lossy(&out.stdout).contains("on 1 threads for 110 steps"));
}

#[test]
fn lmp_flags_csh_dem_has_not_are_refused_with_a_reason() {
    for (flags, says) in [
        (&["-sf", "gpu"][..], "-sf gpu: csh-dem has no gpu styles"),
        (
            &["-pk", "gpu", "1"][..],
            "-pk gpu: csh-dem has only the omp package",
        ),
        (
            &["-pk", "omp", "x"][..],
            "-pk omp takes a thread count >= 0, not 'x'",
        ),
        (
            &["-pk", "omp", "2", "neigh", "maybe"][..],
            "neigh takes yes or no",
        ),
        (
            &["-k", "on", "t", "4"][..],
            "lmp's '-k' is not in csh-dem: no Kokkos",
        ),
        (&["-partition", "2x1"][..], "no MPI partitions"),
        (
            &["-r2data", "a", "b"][..],
            "convert in a deck with read_restart",
        ),
    ] {
        let out = Command::new(csh_dem()).args(flags).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{flags:?} was accepted");
        assert!(
            err.contains(says) && !err.contains("panicked"),
            "{flags:?}: {err}"
        );
    }
}
