//! `csh-dem study` end to end through the binary, on the fake deck tests/data/study_fake.in
//! (a synthetic load-depth curve whose M and H are a closed form of the -var values): the
//! plan, parallel runs, skip on restart, a failing run reported, the CSV against the closed
//! form and against `csh-dem analyze`, figures, the Markdown report and its trend verdicts,
//! the errors of bad study files, and runs through a launcher or a Slurm job array.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn exe() -> &'static str {
    env!("CARGO_BIN_EXE_csh-dem")
}

/// A temporary directory holding the fake deck, its specimen includes and the study file.
fn setup() -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    for e in std::fs::read_dir(&src).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        if name.starts_with("study_") {
            std::fs::copy(&p, d.path().join(&name)).unwrap();
        }
    }
    d
}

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

/// M and H (GPa) of the fake deck's curve, closed form: P_max = c 25^1.5, S = 1.5 P_max / 7,
/// h_c = 21.5, A_c = 23.96 h_c^2, M = sqrt(pi)/2 S / sqrt(A_c), H = P_max / A_c (MPa -> GPa).
fn closed_form(phi: f64, kroll: f64, coh: f64, mu: f64, e: f64) -> (f64, f64) {
    let c = 4e4
        * phi.powi(3)
        * (1.0 + 0.1 * (1.0 + kroll / 0.1).ln())
        * (coh / 190.0).sqrt()
        * (mu / 0.7)
        * (e / 57000.0).powf(0.3);
    let pmax = c * 25f64.powf(1.5);
    let s = 1.5 * pmax / 7.0;
    let ac: f64 = 23.96 * 21.5 * 21.5;
    (
        std::f64::consts::PI.sqrt() / 2.0 * s / ac.sqrt() * 1e-3,
        pmax / ac * 1e-3,
    )
}

fn csv_rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let t = std::fs::read_to_string(path).unwrap();
    let mut lines = t.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    // No field of the fake study holds a comma except the error text, which is last.
    let rows = lines
        .map(|l| {
            let mut f: Vec<String> = l.splitn(head.len(), ',').map(String::from).collect();
            f.resize(head.len(), String::new());
            f
        })
        .collect();
    (head, rows)
}

fn col(head: &[String], name: &str) -> usize {
    head.iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

fn mtimes(dir: &Path) -> Vec<(PathBuf, std::time::SystemTime)> {
    let mut v: Vec<_> = std::fs::read_dir(dir.join("OUT/runs"))
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path().join("result.json");
            let m = std::fs::metadata(&p).unwrap().modified().unwrap();
            (p, m)
        })
        .collect();
    v.sort();
    v
}

#[test]
fn study_runs_analyses_reports_and_skips_finished_runs() {
    let d = setup();
    let o = study(d.path(), &["study_fake.toml", "--jobs", "2"]);
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    // 3 packings x (baseline + 2 other values of each of 4 sweeps) = 27 runs, 3 with mu = 9 fail.
    assert!(t.contains("27 runs (27 run now), 3 failed"), "{t}");
    let out = d.path().join("OUT");
    let (head, rows) = csv_rows(&out.join("results.csv"));
    assert_eq!(rows.len(), 27);
    let (st, m, h) = (
        col(&head, "status"),
        col(&head, "M_GPa"),
        col(&head, "H_GPa"),
    );
    let num = |r: &[String], c: &str| r[col(&head, c)].parse::<f64>().unwrap();
    let mut failed = 0;
    for r in &rows {
        if num(r, "var_mu") > 5.0 {
            failed += 1;
            assert_eq!(r[st], "run_failed", "{r:?}");
            assert_eq!(r[col(&head, "exit_code")], "2"); // `quit 2`, as lmp
            assert!(r.last().unwrap().contains("quit with status 2"), "{r:?}");
            continue;
        }
        assert_eq!(r[st], "ok", "{r:?}");
        let (me, he) = closed_form(
            num(r, "packing"),
            num(r, "var_kroll"),
            num(r, "var_cohesion"),
            num(r, "var_mu"),
            num(r, "var_E"),
        );
        let (mm, hm): (f64, f64) = (r[m].parse().unwrap(), r[h].parse().unwrap());
        assert!((mm / me - 1.0).abs() < 1e-9, "M {mm} vs {me} in {r:?}");
        assert!((hm / he - 1.0).abs() < 1e-9, "H {hm} vs {he} in {r:?}");
        assert_eq!(r[col(&head, "csh_dem_version")], env!("CARGO_PKG_VERSION"));
        assert!(num(r, "wall_s") > 0.0);
    }
    assert_eq!(failed, 3);
    // Runs are named by the plotted x (K_M in nN nm/rad), and keep their logs and curves.
    let base = out.join("runs/packing=0.64_K_M=0.0001_cohesion=190_mu=0.7_E=57000");
    assert!(base.join("curve.txt").is_file() && base.join("log").is_file());
    // The driver's analysis agrees with `csh-dem analyze` on the same curve.
    let j = d.path().join("a.json");
    let a = Command::new(exe())
        .args([
            "analyze",
            base.join("curve.txt").to_str().unwrap(),
            "--no-plot",
            "--json",
        ])
        .arg(&j)
        .output()
        .unwrap();
    assert!(a.status.success(), "{}", text(&a));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&j).unwrap()).unwrap();
    let rec: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(base.join("result.json")).unwrap()).unwrap();
    assert_eq!(v["modulus"], rec["metrics"]["modulus"]);
    assert_eq!(v["hardness"], rec["metrics"]["hardness"]);
    assert_eq!(rec["status"], "ok");
    if std::env::var_os("RAYON_NUM_THREADS").is_none() {
        assert!(rec["rayon_threads"].as_u64().unwrap() >= 1, "{rec}");
    }
    // Figures: a load-depth family per sweep and packing, M and H per sweep, Figure 26.
    let figs = out.join("figures");
    for f in [
        "load-depth_packing.svg",
        "load-depth_K_M_packing_0.64.svg",
        "M_K_M.svg",
        "H_cohesion.svg",
        "M_packing.svg",
        "sensitivity.svg",
    ] {
        let s = std::fs::read_to_string(figs.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(s.starts_with("<svg") || s.starts_with("<?xml"), "{f}");
    }
    assert_eq!(std::fs::read_dir(&figs).unwrap().count(), 24);
    // The experimental band of packing 0.64 is drawn on the K_M plot.
    let mk = std::fs::read_to_string(figs.join("M_K_M.svg")).unwrap();
    assert!(
        mk.contains("experiment, packing 0.64"),
        "no band in M_K_M.svg"
    );
    // The report: Table 2 beside the report and the experiment, trend verdicts from the data.
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    // Files are named relative to the study, never by an absolute path.
    assert!(!md.contains(d.path().to_str().unwrap()), "{md}");
    let (m64, h64) = closed_form(0.64, 0.1, 190.0, 0.7, 57000.0);
    let row = format!(
        "| 0.64 | 5 | 18.2 ± 4.2 | {} | 0.086 | 0.44 ± 0.14 | {} |",
        csh_dem::plot::sig3(m64),
        csh_dem::plot::sig3(h64)
    );
    assert!(md.contains(&row), "no row {row} in\n{md}");
    // One specimen per point: no statement gets a yes or no from one run.
    let verdicts: Vec<&str> = md
        .lines()
        .filter(|l| l.starts_with("| 2.8 |") || l.starts_with("| 3."))
        .map(|l| l.split(" | ").nth(2).unwrap())
        .collect();
    assert_eq!(verdicts.len(), 39, "{md}");
    assert!(
        verdicts.iter().all(|v| *v == "inconclusive"),
        "{verdicts:?}"
    );
    assert!(md.contains("## Failed runs") && md.contains("mu=9"), "{md}");

    // A second invocation runs nothing and leaves the records alone.
    let before = mtimes(d.path());
    let csv1 = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let o2 = study(d.path(), &["study_fake.toml"]);
    let t2 = text(&o2);
    assert!(o2.status.success(), "{t2}");
    assert!(t2.contains("27 runs (0 run now), 3 failed"), "{t2}");
    assert_eq!(mtimes(d.path()), before);
    assert_eq!(
        std::fs::read_to_string(out.join("results.csv")).unwrap(),
        csv1
    );
    // --retry-failed reruns only the failed ones.
    let o3 = study(d.path(), &["study_fake.toml", "--retry-failed", "-j", "1"]);
    assert!(
        text(&o3).contains("27 runs (3 run now), 3 failed"),
        "{}",
        text(&o3)
    );
}

const GRID: &str = r#"
deck = "study_fake.in"
out = "G"
mode = "grid"
[vars]
mu = 0.7
work = 10000
[[sweep]]
name = "E"
var = "E"
values = [57000, 160000, 2e6]
[[sweep]]
name = "packing"
var = "data"
values = ["study_p056.inc", "study_p074.inc"]
x = [0.56, 0.74]
"#;

#[test]
fn grid_expands_every_combination_and_runs_in_parallel() {
    let d = setup();
    std::fs::write(d.path().join("grid.toml"), GRID).unwrap();
    let dry = study(d.path(), &["grid.toml", "--dry-run"]);
    let t = text(&dry);
    assert!(dry.status.success(), "{t}");
    let ids: Vec<&str> = t.lines().map(|l| l.split(':').next().unwrap()).collect();
    assert_eq!(
        ids,
        [
            "E=57000_packing=0.56",
            "E=57000_packing=0.74",
            "E=160000_packing=0.56",
            "E=160000_packing=0.74",
            "E=2000000_packing=0.56",
            "E=2000000_packing=0.74",
        ]
    );
    assert!(t.contains("E=160000_packing=0.74: -var mu 0.7 -var work 10000 -var E 160000 -var data study_p074.inc"), "{t}");
    let o = study(d.path(), &["grid.toml", "-j", "3", "-q"]);
    assert!(o.status.success(), "{}", text(&o));
    // E = 2e6: the fake deck writes no unloading branch, so the analysis fails (reported).
    assert!(
        text(&o).contains("6 runs (6 run now), 2 failed"),
        "{}",
        text(&o)
    );
    let (head, rows) = csv_rows(&d.path().join("G/results.csv"));
    let (m, st) = (col(&head, "M_GPa"), col(&head, "status"));
    for r in &rows {
        let phi: f64 = r[col(&head, "packing")].parse().unwrap();
        let e: f64 = r[col(&head, "E")].parse().unwrap();
        if e > 1e6 {
            assert_eq!(r[st], "analysis_failed", "{r:?}");
            assert!(r.last().unwrap().contains("unloading"), "{r:?}");
            // named relative to the output directory, not by an absolute path
            let e = r.last().unwrap();
            assert!(
                !e.contains(d.path().to_str().unwrap()) && e.contains("runs/"),
                "{e}"
            );
            continue;
        }
        let me = closed_form(phi, 0.1, 190.0, 0.7, e).0;
        assert!((r[m].parse::<f64>().unwrap() / me - 1.0).abs() < 1e-9);
    }
    // A record made with other -var values is not finished: changing the baseline reruns.
    let again = study(d.path(), &["grid.toml", "-q"]);
    assert!(
        text(&again).contains("6 runs (0 run now)"),
        "{}",
        text(&again)
    );
    std::fs::write(
        d.path().join("grid.toml"),
        GRID.replace("mu = 0.7", "mu = 0.8"),
    )
    .unwrap();
    let changed = study(d.path(), &["grid.toml", "-q", "--dry-run"]);
    assert!(text(&changed).contains("-var mu 0.8"), "{}", text(&changed));
    // Three jobs: some runs were under way at the same time.
    let spans: Vec<(f64, f64)> = std::fs::read_dir(d.path().join("G/runs"))
        .unwrap()
        .map(|e| {
            let t = std::fs::read_to_string(e.unwrap().path().join("result.json")).unwrap();
            let v: serde_json::Value = serde_json::from_str(&t).unwrap();
            let s = v["started"].as_f64().unwrap();
            (s, s + v["wall_seconds"].as_f64().unwrap())
        })
        .collect();
    let overlap = spans
        .iter()
        .enumerate()
        .any(|(i, a)| spans[i + 1..].iter().any(|b| a.0 < b.1 && b.0 < a.1));
    assert!(overlap, "no two runs overlapped with --jobs 3: {spans:?}");
    let rerun = study(d.path(), &["grid.toml", "-q", "-j", "3"]);
    assert!(
        text(&rerun).contains("6 runs (6 run now), 2 failed"),
        "{}",
        text(&rerun)
    );
}

fn bad(name: &str, body: &str) -> String {
    let d = setup();
    std::fs::write(d.path().join(name), body).unwrap();
    let o = study(d.path(), &[name]);
    assert!(!o.status.success(), "{name} was accepted");
    text(&o)
}

#[test]
fn bad_study_files_name_the_file_and_the_key() {
    let sweep = "[[sweep]]\nname = \"E\"\nvar = \"E\"\nvalues = [57000]\n";
    let vars = "[vars]\nE = 57000\n";
    let t = bad(
        "u.toml",
        &format!("deck = \"study_fake.in\"\njobs = 3\n{vars}{sweep}"),
    );
    assert!(
        t.contains("u.toml") && t.contains("jobs") && t.contains("unknown field"),
        "{t}"
    );
    let t = bad(
        "s.toml",
        &format!("deck = \"study_fake.in\"\n{vars}{sweep}colour = 1\n"),
    );
    assert!(t.contains("s.toml") && t.contains("colour"), "{t}");
    let t = bad("m.toml", &format!("{vars}{sweep}"));
    assert!(t.contains("m.toml: key 'deck': missing"), "{t}");
    let t = bad("n.toml", &format!("deck = \"nowhere.in\"\n{vars}{sweep}"));
    assert!(
        t.contains("n.toml: key 'deck'") && t.contains("nowhere.in"),
        "{t}"
    );
    let t = bad(
        "e.toml",
        &format!(
            "deck = \"study_fake.in\"\n{vars}[[sweep]]\nname = \"E\"\nvar = \"E\"\nvalues = []\n"
        ),
    );
    assert!(
        t.contains("e.toml: key 'sweep[0].values (sweep 'E')': empty"),
        "{t}"
    );
    let t = bad("z.toml", &format!("deck = \"study_fake.in\"\n{vars}"));
    assert!(t.contains("z.toml: key 'sweep'"), "{t}");
    let t = bad(
        "b.toml",
        &format!("deck = \"study_fake.in\"\n[vars]\nE = 1\n{sweep}"),
    );
    assert!(
        t.contains("b.toml") && t.contains("baseline E = 1 is not among the values"),
        "{t}"
    );
    let t = bad(
        "r.toml",
        &format!("deck = \"study_fake.in\"\n{vars}{sweep}role = \"stiffness\"\n"),
    );
    assert!(
        t.contains("unknown role 'stiffness'") && t.contains("rotational_stiffness"),
        "{t}"
    );
    let t = bad("x.toml", "deck = \"study_fake.in\"\n[vars]\nd = \"a\"\n[[sweep]]\nname = \"d\"\nvar = \"d\"\nvalues = [\"a\", \"b\"]\n");
    assert!(
        t.contains("x.toml: key 'sweep[0].x (sweep 'd')': missing"),
        "{t}"
    );
}

#[test]
fn without_across_the_trends_are_those_of_the_baseline_packing() {
    let d = setup();
    let body = r#"
deck = "study_fake.in"
out = "N"
[vars]
data = "study_p064.inc"
kroll = 0.1
[[sweep]]
name = "packing"
var = "data"
role = "packing"
values = ["study_p056.inc", "study_p064.inc", "study_p074.inc"]
x = [0.56, 0.64, 0.74]
[[sweep]]
name = "K_M"
var = "kroll"
role = "rotational_stiffness"
values = [0.1, 1000, 10000]
x = [1e-4, 1, 10]
"#;
    std::fs::write(d.path().join("n.toml"), body).unwrap();
    let o = study(d.path(), &["n.toml", "-q"]);
    assert!(
        text(&o).contains("5 runs (5 run now), 0 failed"),
        "{}",
        text(&o)
    );
    let md = std::fs::read_to_string(d.path().join("N/report.md")).unwrap();
    for want in [
        "| M increases with the rotational stiffness K_M (packing 0.64) | inconclusive |",
        "| M increases with the rotational stiffness K_M (packing 0.56) | not evaluated |",
        "| M increases with the packing ratio (baseline parameters) | inconclusive |",
        "| the rotational stiffness K_M has the smallest normalized sensitivity of M of all swept parameters (Figure 26) | inconclusive |",
    ] {
        assert!(md.contains(want), "no '{want}' in\n{md}");
    }
}

/// The fake study with 2 replicate specimens per packing (listed files; the second has phi 1 %
/// higher, so every closed-form trend has the same sign at both seeds).
fn replicated() -> String {
    let t = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/study_fake.toml"),
    )
    .unwrap();
    t.replace("out = \"OUT\"", "out = \"R\"\nseeds = 2")
        + r#"
[specimens]
"study_p056.inc" = ["study_p056.inc", "study_p056b.inc"]
"study_p064.inc" = ["study_p064.inc", "study_p064b.inc"]
"study_p074.inc" = ["study_p074.inc", "study_p074b.inc"]
"#
}

#[test]
fn replicates_are_paired_summarised_and_judged_from_their_intervals() {
    let d = setup();
    std::fs::write(d.path().join("r.toml"), replicated()).unwrap();
    let o = study(d.path(), &["r.toml", "-j", "2", "-q"]);
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    // 27 points x 2 seeds; mu = 9 fails at both seeds of the 3 packings.
    assert!(t.contains("54 runs (54 run now), 6 failed"), "{t}");
    let out = d.path().join("R");
    // Paired: the same two specimens at every sweep value of a packing.
    let (head, rows) = csv_rows(&out.join("results.csv"));
    let (seeds, data) = (col(&head, "seeds"), col(&head, "var_data"));
    for r in &rows {
        let b = r[data].ends_with("b.inc");
        assert_eq!(r[seeds], if b { "2" } else { "1" }, "{r:?}");
        assert!(r[col(&head, "id")].ends_with(if b { "_seed=2" } else { "_seed=1" }));
    }
    // summary.csv: the mean of the two seeds' M, its standard error and interval.
    let (sh, srows) = csv_rows(&out.join("summary.csv"));
    assert_eq!(srows.len(), 27);
    let base = srows
        .iter()
        .find(|r| r[0] == "packing=0.64_K_M=0.0001_cohesion=190_mu=0.7_E=57000")
        .unwrap();
    let f = |c: &str| base[col(&sh, c)].parse::<f64>().unwrap();
    let (m1, m2) = (
        closed_form(0.64, 0.1, 190.0, 0.7, 57000.0).0,
        closed_form(0.6464, 0.1, 190.0, 0.7, 57000.0).0,
    );
    assert_eq!(base[col(&sh, "n")], "2");
    assert!((f("M_GPa_mean") / ((m1 + m2) / 2.0) - 1.0).abs() < 1e-9);
    assert!((f("M_GPa_se") / ((m2 - m1) / 2.0) - 1.0).abs() < 1e-6);
    assert!(f("M_GPa_lo95") < f("M_GPa_mean") && f("M_GPa_mean") < f("M_GPa_hi95"));
    assert!(f("M_GPa_lo95") >= m1 - 1e-12 && f("M_GPa_hi95") <= m2 + 1e-12);
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        md.contains("2 specimens per point") && md.contains("10000 resamples"),
        "{md}"
    );
    assert!(md.contains("## M and H at every point"), "{md}");
    for (statement, verdict) in [
        ("M increases with the rotational stiffness K_M (packing 0.64)", "holds"),
        ("M rises mostly in the first step (1e-4 to 1 nN nm/rad) with the rotational stiffness K_M (packing 0.56)", "holds"),
        ("H is steeper over the first step (0.19 to 0.38 nN) with the normal cohesive force (packing 0.64)", "holds"),
        ("the increase of M with the sliding friction coefficient is larger at packing 0.64 than at 0.56", "holds"),
        // (E/57000)^0.3: +36 % from 57 to 160 GPa at both seeds, not "almost unchanged".
        ("M is almost unchanged (within 10%) with the particle elastic modulus E (packing 0.56)", "**contradicted**"),
        ("the packing ratio has the largest normalized sensitivity of M of all swept parameters (Figure 26)", "holds"),
        ("the rotational stiffness K_M has the smallest normalized sensitivity of H of all swept parameters (Figure 26)", "holds"),
        // The fake curves have no load drops at either seed.
        ("at packing 0.74 the specimen cracks (a load drop) for K_M <= 1 nN nm/rad and not for K_M >= 10", "**contradicted**"),
    ] {
        let want = format!("| {statement} | {verdict} |");
        assert!(md.contains(&want), "no '{want}' in\n{md}");
    }
    // The ranking's log-log sensitivities are the fake deck's exponents: phi^3, sqrt(cohesion),
    // mu^1, E^0.3 (the friction range ends at 1.4: mu = 9 failed).
    let rank = md
        .lines()
        .find(|l| l.contains("the packing ratio has the largest normalized sensitivity of M"))
        .unwrap();
    for want in [
        "packing: 3 [3, 3]",
        "cohesion: 0.5 [0.5, 0.5]",
        "friction: 1 [1, 1]",
        "modulus: 0.3 [0.3, 0.3]",
    ] {
        assert!(rank.contains(want), "no '{want}' in {rank}");
    }
    // The M figures carry error bars (the standard error).
    let mk = std::fs::read_to_string(out.join("figures/M_K_M.svg")).unwrap();
    assert!(
        mk.contains("mean ± s.e., 2 seeds"),
        "no error-bar legend in M_K_M.svg"
    );
}

#[test]
fn replicate_specimens_are_checked() {
    let r = replicated();
    let t = bad(
        "a.toml",
        &r.replace(
            "\"study_p074.inc\", \"study_p074b.inc\"]",
            "\"a\", \"b\", \"c\"]",
        ),
    );
    assert!(
        t.contains("a.toml: key 'specimens.\"study_p074.inc\"'")
            && t.contains("3 files for seeds = 2"),
        "{t}"
    );
    let t = bad(
        "b.toml",
        &r.replace(
            "[specimens]\n\"study_p056.inc\" = [\"study_p056.inc\", \"study_p056b.inc\"]\n",
            "[specimens]\n",
        ),
    );
    assert!(
        t.contains("b.toml: key 'pack'") && t.contains("'study_p056.inc'"),
        "{t}"
    );
    let t = bad(
        "c.toml",
        &format!("{r}[pack]\n\"x.inc\" = \"--method fcc\"\n"),
    );
    assert!(t.contains("not a value of the specimen variable"), "{t}");
    let t = bad("d.toml", &r.replace("seeds = 2", "seeds = 0"));
    assert!(t.contains("d.toml: key 'seeds'"), "{t}");
}

/// A tiny study of the real deck (inputs/in.indent) on specimens the study packs itself: 2 seeds
/// of a 35 x 35 x 15 nm 0.64 recipe, indented 1.5 nm at two particle moduli (~6 s).
const TINY: &str = r#"
deck = "in.indent"
out = "T"
seeds = 2
specimen_var = "data"
[vars]
data = "tiny-0.64"
cohesion = "cohesion-0.19nN.table"
depth = 1.5
settle = 500
E = 57000
[[sweep]]
name = "E"
var = "E"
role = "modulus"
unit = "GPa"
values = [57000, 160000]
x = [57, 160]
[pack]
"tiny-0.64" = "--method random --box 35 35 15 --boundary p p f --diameter 5.45 --dist mono --seed {seed} --ratio 0.64"
"#;

#[test]
fn a_two_seed_study_packs_its_specimens_once_and_pairs_them() {
    let d = tempfile::tempdir().unwrap();
    let inputs = Path::new(env!("CARGO_MANIFEST_DIR")).join("inputs");
    for f in ["in.indent", "cohesion-0.19nN.table"] {
        std::fs::copy(inputs.join(f), d.path().join(f)).unwrap();
    }
    std::fs::write(d.path().join("t.toml"), TINY).unwrap();
    let o = study(d.path(), &["t.toml", "-j", "2"]);
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    assert!(t.contains("4 runs (4 run now), 0 failed"), "{t}");
    let spec = d.path().join("T/specimens");
    let (s1, s2) = (
        spec.join("tiny-0.64-seed1.data"),
        spec.join("tiny-0.64-seed2.data"),
    );
    let (a, b) = (
        std::fs::read_to_string(&s1).unwrap(),
        std::fs::read_to_string(&s2).unwrap(),
    );
    assert!(
        a.starts_with("csh-dem pack") && a.contains("--seed 1"),
        "{}",
        &a[..200]
    );
    assert_ne!(
        a.lines().nth(12),
        b.lines().nth(12),
        "the two seeds gave the same specimen"
    );
    // Paired: each seed's specimen at both moduli, named relative to the deck's directory.
    let (head, rows) = csv_rows(&d.path().join("T/results.csv"));
    let (data, seeds, m) = (
        col(&head, "var_data"),
        col(&head, "seeds"),
        col(&head, "M_GPa"),
    );
    for r in &rows {
        assert_eq!(
            r[data],
            format!("T/specimens/tiny-0.64-seed{}.data", r[seeds]),
            "{r:?}"
        );
        assert_eq!(r[col(&head, "status")], "ok", "{r:?}");
    }
    // summary.csv: the mean over the two seeds of each modulus.
    let (sh, srows) = csv_rows(&d.path().join("T/summary.csv"));
    for sr in &srows {
        let e = &sr[col(&sh, "E")];
        let ms: Vec<f64> = rows
            .iter()
            .filter(|r| &r[col(&head, "E")] == e)
            .map(|r| r[m].parse().unwrap())
            .collect();
        let mean: f64 = sr[col(&sh, "M_GPa_mean")].parse().unwrap();
        assert_eq!(ms.len(), 2);
        assert!(
            (mean / ((ms[0] + ms[1]) / 2.0) - 1.0).abs() < 1e-12,
            "{sr:?}"
        );
    }
    let md = std::fs::read_to_string(d.path().join("T/report.md")).unwrap();
    assert!(
        !md.contains(d.path().to_str().unwrap()),
        "absolute path in\n{md}"
    );
    let row = md
        .lines()
        .find(|l| l.contains("| M increases with the particle elastic modulus E (packing 0.64) |"))
        .unwrap();
    assert!(
        ["| holds |", "| **contradicted** |", "| inconclusive |"]
            .iter()
            .any(|v| row.contains(v)),
        "{row}"
    );
    // Made once: a second invocation packs and runs nothing.
    let when = std::fs::metadata(&s1).unwrap().modified().unwrap();
    let o2 = study(d.path(), &["t.toml"]);
    let t2 = text(&o2);
    assert!(
        t2.contains("4 runs (0 run now)") && !t2.contains("specimen T/"),
        "{t2}"
    );
    assert_eq!(std::fs::metadata(&s1).unwrap().modified().unwrap(), when);
    // Another recipe makes new specimens and reruns the runs on them.
    std::fs::write(
        d.path().join("t.toml"),
        TINY.replace("--ratio 0.64", "--ratio 0.6"),
    )
    .unwrap();
    let o3 = study(d.path(), &["t.toml"]);
    let t3 = text(&o3);
    assert!(
        t3.contains("4 runs (4 run now)") && t3.contains("--ratio 0.6"),
        "{t3}"
    );
}

// On a cluster: each run started through a launcher (a recording script standing in for
// `mpirun -np 4` or `srun -n 4`), and a study written as a Slurm job array, its tasks run here
// one by one as Slurm would, then collected into the report; the results must equal those of
// the plain local run.

/// The fake deck and its specimens, the 6-run GRID study on it (out = OUT) and a launcher
/// script that appends its arguments to the file named by its first one and runs the rest.
fn cluster_setup() -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    for name in ["study_fake.in", "study_p056.inc", "study_p074.inc"] {
        std::fs::copy(src.join(name), d.path().join(name)).unwrap();
    }
    std::fs::write(d.path().join("s.toml"), GRID.replace("\"G\"", "\"OUT\"")).unwrap();
    let launcher = "#!/bin/sh\n# a launcher: record the command, then run it\n\
                    log=\"$1\"; shift; [ \"$1\" = -- ] && shift\n\
                    echo \"$*\" >> \"$log\"\nexec \"$@\"\n";
    std::fs::write(d.path().join("rec.sh"), launcher).unwrap();
    d
}

/// The launcher words: a log name with a blank in it, quoted as in a shell.
const LAUNCHER: &str = "sh ./rec.sh 'launched runs.txt' --";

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
    let d = cluster_setup();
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
    let d = cluster_setup();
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
                    "cmd=(sh ./rec.sh 'launched runs.txt' -- {} -in {deck} -var mu 0.7 -var work 10000 -var E ",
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
    let d = cluster_setup();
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
