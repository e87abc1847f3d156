//! `csh-dem study` beyond one machine: each run started through a launcher (a recording
//! script standing in for `mpirun -np 4` or `srun -n 4`), and a study written as a Slurm job
//! array, its tasks run here one by one as Slurm would, then collected into the report. The
//! results must equal those of the plain local run. On the fake deck of tests/study.rs.

use std::path::Path;
use std::process::{Command, Output};

fn exe() -> &'static str {
    env!("CARGO_BIN_EXE_csh-dem")
}

/// The fake deck and its specimens, a 6-run grid study on it (out = OUT) and a launcher
/// script that appends its arguments to the file named by its first one and runs the rest.
fn setup() -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    for name in ["study_fake.in", "study_p056.inc", "study_p074.inc"] {
        std::fs::copy(src.join(name), d.path().join(name)).unwrap();
    }
    let study = "deck = \"study_fake.in\"\nout = \"OUT\"\nmode = \"grid\"\n\
                 [vars]\nmu = 0.7\n[[sweep]]\nname = \"E\"\nvar = \"E\"\n\
                 values = [57000, 160000, 2e6]\n[[sweep]]\nname = \"packing\"\nvar = \"data\"\n\
                 values = [\"study_p056.inc\", \"study_p074.inc\"]\nx = [0.56, 0.74]\n";
    std::fs::write(d.path().join("s.toml"), study).unwrap();
    let launcher = "#!/bin/sh\n# a launcher: record the command, then run it\n\
                    log=\"$1\"; shift; [ \"$1\" = -- ] && shift\n\
                    echo \"$*\" >> \"$log\"\nexec \"$@\"\n";
    std::fs::write(d.path().join("rec.sh"), launcher).unwrap();
    d
}

/// The launcher words: a log name with a blank in it, quoted as in a shell.
const LAUNCHER: &str = "sh ./rec.sh 'launched runs.txt' --";

fn study(dir: &Path, args: &[&str]) -> Output {
    Command::new(exe())
        .arg("study")
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// results.csv without the columns that depend on when and where a run ran (wall time).
fn results(dir: &Path, out: &str) -> Vec<Vec<String>> {
    let t = std::fs::read_to_string(dir.join(out).join("results.csv")).unwrap();
    let mut lines = t.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let wall = head.iter().position(|h| *h == "wall_s").unwrap();
    let mut rows: Vec<Vec<String>> = vec![head.iter().map(|s| s.to_string()).collect()];
    for l in lines {
        rows.push(l.split(',').map(String::from).collect());
    }
    for r in &mut rows {
        r.remove(wall);
    }
    rows
}

/// The plain local run's results, in OUT-plain.
fn plain(dir: &Path) -> Vec<Vec<String>> {
    let o = study(dir, &["s.toml", "-q"]);
    assert!(o.status.success(), "{}", text(&o));
    std::fs::rename(dir.join("OUT"), dir.join("OUT-plain")).unwrap();
    results(dir, "OUT-plain")
}

/// A launcher from the study file and one from the command line both start every run, with
/// the run's whole command after their own words, and change no result.
#[test]
fn runs_go_through_the_launcher_and_give_the_plain_results() {
    let d = setup();
    let base = plain(d.path());
    assert_eq!(base.len(), 7, "6 runs and the header");
    let log = d.path().join("launched runs.txt");

    let body = std::fs::read_to_string(d.path().join("s.toml")).unwrap();
    let with_key = format!("launcher = \"{LAUNCHER}\"\n{body}");
    std::fs::write(d.path().join("l.toml"), with_key.replace("OUT", "OUT-key")).unwrap();
    let dry = study(d.path(), &["l.toml", "--dry-run"]);
    assert!(text(&dry).starts_with("launcher: sh ./rec.sh launched runs.txt --\n"));
    let o = study(d.path(), &["l.toml", "-q", "-j", "2"]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(results(d.path(), "OUT-key"), base);
    let lines = std::fs::read_to_string(&log).unwrap();
    assert_eq!(lines.lines().count(), 6, "{lines}");
    let deck = d.path().join("study_fake.in").display().to_string();
    for l in lines.lines() {
        assert!(l.starts_with(&format!("{} -in {deck} -var", exe())), "{l}");
        assert!(
            l.ends_with("/log -screen none") && l.contains("OUT-key/runs/"),
            "{l}"
        );
    }
    let rec = std::fs::read_to_string(
        d.path()
            .join("OUT-key/runs/E=57000_packing=0.56/result.json"),
    )
    .unwrap();
    assert!(
        rec.contains("\"sh\",\n    \"./rec.sh\",\n    \"launched runs.txt\",\n    \"--\",\n"),
        "{rec}"
    );

    std::fs::remove_file(&log).unwrap();
    std::fs::write(d.path().join("c.toml"), body.replace("OUT", "OUT-cli")).unwrap();
    let o = study(d.path(), &["c.toml", "-q", "--launcher", LAUNCHER]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(results(d.path(), "OUT-cli"), base);
    assert_eq!(std::fs::read_to_string(&log).unwrap().lines().count(), 6);
}

/// `--slurm DIR`: one array task per run, each line with its run directory and its whole
/// command (launcher, deck, -var values); the tasks run here as Slurm would run them (bash,
/// SLURM_ARRAY_TASK_ID), `--collect` before they end lists the missing runs, after they end
/// writes the same results as the plain run.
#[test]
fn a_slurm_array_runs_the_study_and_collects_the_plain_results() {
    let d = setup();
    let base = plain(d.path());
    let body = std::fs::read_to_string(d.path().join("s.toml")).unwrap();
    let options = "sbatch = [\"--time=00:10:00\", \"--ntasks=4\"]\n";
    std::fs::write(d.path().join("s.toml"), format!("{options}{body}")).unwrap();
    let o = study(
        d.path(),
        &["s.toml", "--slurm", "cluster", "--launcher", LAUNCHER],
    );
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        text(&o).contains("6 runs as a Slurm job array"),
        "{}",
        text(&o)
    );
    assert!(
        !d.path().join("OUT/runs").exists(),
        "nothing is run locally"
    );
    let script = std::fs::read_to_string(d.path().join("cluster/runs.sbatch")).unwrap();
    assert!(script.contains("\n#SBATCH --array=0-5\n"), "{script}");
    assert!(script.contains("\n#SBATCH --time=00:10:00\n#SBATCH --ntasks=4\n"));
    let tasks: Vec<&str> = script
        .lines()
        .filter(|l| l.trim_start().starts_with(|c: char| c.is_ascii_digit()))
        .collect();
    assert_eq!(tasks.len(), 6, "{script}");
    let deck = d.path().join("study_fake.in").display().to_string();
    for (k, l) in tasks.iter().enumerate() {
        assert!(l.starts_with(&format!("  {k}) run=")), "{l}");
        assert!(
            l.contains("/OUT/runs/E=")
                && l.contains(&format!(
                    "cmd=(sh ./rec.sh 'launched runs.txt' -- {} -in {deck} -var mu 0.7 -var E ",
                    exe()
                )),
            "{l}"
        );
    }
    let report = std::fs::read_to_string(d.path().join("cluster/report.sbatch")).unwrap();
    assert!(report.contains("study ") && report.contains("s.toml --collect --launcher"));
    let submit = std::fs::read_to_string(d.path().join("cluster/submit.sh")).unwrap();
    assert!(submit.contains("sbatch --dependency=afterany:"), "{submit}");

    // Two tasks run: the collect step says which four have not ended, and fails.
    let task = |k: usize| {
        let st = Command::new("bash")
            .arg(d.path().join("cluster/runs.sbatch"))
            .env("SLURM_ARRAY_TASK_ID", k.to_string())
            .env("SLURM_CPUS_PER_TASK", "1")
            .status()
            .unwrap();
        // E = 2e6 makes the fake deck write no unloading branch: it still exits 0
        assert!(st.success(), "task {k}");
    };
    task(0);
    task(1);
    let early = study(d.path(), &["s.toml", "--collect", "--launcher", LAUNCHER]);
    assert!(!early.status.success());
    assert!(
        text(&early).contains("4 of 6 runs have not ended")
            && text(&early).contains("E=160000_packing=0.56"),
        "{}",
        text(&early)
    );
    for k in 2..6 {
        task(k);
    }
    let o = study(
        d.path(),
        &["s.toml", "-q", "--collect", "--launcher", LAUNCHER],
    );
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        text(&o).contains("6 runs (4 run now), 2 failed"),
        "{}",
        text(&o)
    );
    assert_eq!(results(d.path(), "OUT"), base);
    assert!(d.path().join("OUT/report.md").is_file());
    let launched = std::fs::read_to_string(d.path().join("launched runs.txt")).unwrap();
    assert_eq!(launched.lines().count(), 6);
    // Everything finished: nothing left for an array.
    let again = study(d.path(), &["s.toml", "--slurm", "cluster2"]);
    assert!(
        text(&again).contains("every run is finished"),
        "{}",
        text(&again)
    );
    assert!(!d.path().join("cluster2").exists());
}

/// Bad launchers and sbatch options: errors naming the study file or the option, and what is
/// wrong; nothing is run.
#[test]
fn bad_launcher_words_are_errors() {
    let d = setup();
    let body = std::fs::read_to_string(d.path().join("s.toml")).unwrap();
    let bad_key = |name: &str, line: &str| {
        std::fs::write(d.path().join(name), format!("{line}\n{body}")).unwrap();
        let o = study(d.path(), &[name, "-q"]);
        assert!(!o.status.success());
        text(&o)
    };
    let t = bad_key("p.toml", "launcher = \"mpirun -np 4 | tee log\"");
    assert!(
        t.contains("p.toml: key 'launcher': '|' is shell syntax"),
        "{t}"
    );
    let t = bad_key("q.toml", "launcher = \"srun -n 'four\"");
    assert!(
        t.contains("q.toml: key 'launcher': a ' quote is not closed"),
        "{t}"
    );
    let t = bad_key("e.toml", "launcher = \" \"");
    assert!(t.contains("e.toml: key 'launcher': it has no words"), "{t}");
    let t = bad_key("n.toml", "launcher = \"no-such-launcher-csh -n 2\"");
    assert!(
        t.contains("n.toml: launcher 'no-such-launcher-csh -n 2': cannot find its program 'no-such-launcher-csh' (not on PATH)"),
        "{t}"
    );
    assert!(!d.path().join("OUT/runs").exists(), "nothing ran");
    let t = bad_key("b.toml", "sbatch = [\"time=1:00\"]");
    assert!(
        t.contains("b.toml: key 'sbatch': 'time=1:00' is not an sbatch option"),
        "{t}"
    );
    let o = study(d.path(), &["s.toml", "--launcher", "mpirun $NP"]);
    assert!(!o.status.success());
    assert!(
        text(&o).contains("--launcher 'mpirun $NP': '$' is shell syntax"),
        "{}",
        text(&o)
    );
}
