//! Running the planned indentations: each in its own directory `OUT/runs/ID/`, as
//! `[LAUNCHER...] csh-dem -in DECK -var NAME VALUE ... -var curve RUNDIR/curve.txt -log RUNDIR/log
//! -screen none` (the current executable), several at once, then the Oliver-Pharr analysis of the curve the
//! deck wrote. The run's record goes to `RUNDIR/result.json`, written atomically: a run whose
//! record exists with the same `-var` values is finished and is not run again.
//!
//! To record another per-run quantity: add a field to [`Metrics`] (filled in `metrics`) or to
//! [`Record`]; old records without it still load if the field has `#[serde(default)]`.

use super::config::{Run, Study};
use crate::analysis::{self, Analysis, PopinKind};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::{Instant, SystemTime, UNIX_EPOCH};

/// What happened to a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The deck ran and its curve was analysed.
    Ok,
    /// The deck exited with an error (or could not be started).
    RunFailed,
    /// The deck ran but its curve could not be analysed (e.g. no unloading branch).
    AnalysisFailed,
}

/// The numbers of the analysis a study uses (the full analysis is kept beside them).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Metrics {
    /// M and H in GPa (the analysis's pressure unit).
    pub modulus: f64,
    pub hardness: f64,
    pub popins: usize,
    pub load_drops: usize,
    pub h_max: f64,
    pub p_max: f64,
    pub stiffness: f64,
    pub h_c: f64,
    pub a_c: f64,
    pub peak_load: f64,
    pub r2: f64,
}

/// Everything recorded about one run (`RUNDIR/result.json`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Record {
    pub id: String,
    /// The `-var` values given to the deck (without the curve variable).
    pub vars: Vec<(String, String)>,
    pub status: Status,
    pub exit_code: Option<i32>,
    pub wall_seconds: f64,
    /// Start time, seconds since 1970.
    pub started: f64,
    pub csh_dem_version: String,
    pub command: Vec<String>,
    /// RAYON_NUM_THREADS given to the run (None: inherited).
    #[serde(default)]
    pub rayon_threads: Option<usize>,
    pub error: Option<String>,
    pub metrics: Option<Metrics>,
    /// The full analysis (`Analysis::json`), when there is one.
    pub analysis: Option<serde_json::Value>,
}

impl Record {
    /// The first line of the run's error ("" when it has none): what one-line summaries show.
    pub fn error_headline(&self) -> &str {
        self.error
            .as_deref()
            .unwrap_or("")
            .lines()
            .next()
            .unwrap_or("")
    }
}

/// How to run a study.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Indentations at once.
    pub jobs: usize,
    /// Run again the runs whose record says they failed.
    pub retry_failed: bool,
    /// The executable that runs decks (the current one for `csh-dem study`).
    pub exe: PathBuf,
    /// Print a line per finished run.
    pub verbose: bool,
    /// RAYON_NUM_THREADS for each run (None: inherit), so `jobs` runs share the cores
    /// instead of each starting a thread per core.
    pub threads_per_run: Option<usize>,
    /// The launcher words given on the command line, in place of the study file's.
    pub launcher: Option<Vec<String>>,
}

/// The directory of a run.
pub fn run_dir(study: &Study, id: &str) -> PathBuf {
    study.out.join("runs").join(id)
}

/// The curve file of a run.
pub fn curve_path(study: &Study, id: &str) -> PathBuf {
    run_dir(study, id).join("curve.txt")
}

fn metrics(a: &Analysis) -> Metrics {
    let op = &a.oliver_pharr;
    Metrics {
        modulus: a.modulus,
        hardness: a.hardness,
        popins: a.popins.len(),
        load_drops: a
            .popins
            .iter()
            .filter(|p| p.kind == PopinKind::LoadDrop)
            .count(),
        h_max: op.h_max,
        p_max: op.p_max,
        stiffness: op.s,
        h_c: op.h_c,
        a_c: op.a_c,
        peak_load: a.peak_load,
        r2: a.fit.r2,
    }
}

/// The finished record of a run, if it exists and was made with the same `-var` values.
pub fn finished(study: &Study, run: &Run) -> Option<Record> {
    let text = std::fs::read_to_string(run_dir(study, &run.id).join("result.json")).ok()?;
    let r: Record = serde_json::from_str(&text).ok()?;
    (r.vars == run.vars).then_some(r)
}

fn now() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs_f64())
        .unwrap_or(0.0)
}

/// The last few lines of a file (the deck's error is at the end of its stderr).
fn tail(path: &Path, n: usize) -> String {
    let t = std::fs::read_to_string(path).unwrap_or_default();
    let lines: Vec<&str> = t.lines().filter(|l| !l.trim().is_empty()).collect();
    lines[lines.len().saturating_sub(n)..].join("\n")
}

/// The command line of a run: the study's launcher words (if any), the executable, the deck,
/// its `-var` values with the curve file, and its log.
pub fn command_line(study: &Study, run: &Run, exe: &Path) -> Vec<String> {
    let dir = run_dir(study, &run.id);
    let curve = curve_path(study, &run.id);
    let mut cmd = study.launcher.clone();
    cmd.extend([
        exe.display().to_string(),
        "-in".into(),
        study.deck.display().to_string(),
    ]);
    for (k, v) in run.vars.iter().chain(std::iter::once(&(
        study.curve_var.clone(),
        curve.display().to_string(),
    ))) {
        cmd.extend(["-var".into(), k.clone(), v.clone()]);
    }
    cmd.extend([
        "-log".into(),
        dir.join("log").display().to_string(),
        "-screen".into(),
        "none".into(),
    ]);
    cmd
}

/// The record of a run about to start (or started elsewhere) with `command`.
pub(super) fn new_record(run: &Run, command: Vec<String>, threads: Option<usize>) -> Record {
    Record {
        id: run.id.clone(),
        vars: run.vars.clone(),
        status: Status::RunFailed,
        exit_code: None,
        wall_seconds: 0.0,
        started: now(),
        csh_dem_version: env!("CARGO_PKG_VERSION").to_string(),
        command,
        rayon_threads: threads,
        error: None,
        metrics: None,
        analysis: None,
    }
}

/// Complete the record of a run that ended with exit status `code` (None: killed by a
/// signal): the error with the last lines of its stderr, or the analysis of its curve.
pub(super) fn conclude(study: &Study, run: &Run, rec: &mut Record, code: Option<i32>) {
    rec.exit_code = code;
    if code != Some(0) {
        let msg = tail(&run_dir(study, &run.id).join("stderr.txt"), 5);
        rec.error = Some(format!(
            "the deck failed ({}){}{}",
            code.map_or("killed by a signal".into(), |c| format!("exit status {c}")),
            if msg.is_empty() { "" } else { ": " },
            msg
        ));
        return;
    }
    match analysis::analyze_file(&curve_path(study, &run.id), &study.analysis) {
        Ok(a) => {
            rec.status = Status::Ok;
            rec.metrics = Some(metrics(&a));
            rec.analysis = serde_json::from_str(&a.json()).ok();
        }
        Err(e) => {
            rec.status = Status::AnalysisFailed;
            rec.error = Some(format!("analysis of the curve: {e}"));
        }
    }
}

/// Run one indentation and analyse its curve; never fails (failures are in the record).
pub fn execute(study: &Study, run: &Run, exe: &Path, threads: Option<usize>) -> Record {
    let dir = run_dir(study, &run.id);
    let command = command_line(study, run, exe);
    let mut rec = new_record(run, command.clone(), threads);
    let t0 = Instant::now();
    let spawned = std::fs::create_dir_all(&dir).and_then(|_| {
        // A curve left by an interrupted run must not be taken for this run's.
        let _ = std::fs::remove_file(curve_path(study, &run.id));
        let out = std::fs::File::create(dir.join("stdout.txt"))?;
        let err = std::fs::File::create(dir.join("stderr.txt"))?;
        let mut cmd = Command::new(&command[0]);
        if let Some(n) = threads {
            cmd.env("RAYON_NUM_THREADS", n.to_string());
        }
        cmd.args(&command[1..])
            .current_dir(&study.workdir)
            .stdin(Stdio::null())
            .stdout(out)
            .stderr(err)
            .status()
    });
    rec.wall_seconds = t0.elapsed().as_secs_f64();
    match spawned {
        Err(e) => rec.error = Some(format!("cannot run '{}': {e}", command[0])),
        Ok(st) => conclude(study, run, &mut rec, st.code()),
    }
    rec
}

pub(super) fn save(study: &Study, rec: &Record) -> Result<()> {
    let dir = run_dir(study, &rec.id);
    std::fs::create_dir_all(&dir)
        .map_err(|e| Error::new(format!("cannot create '{}': {e}", dir.display())))?;
    let text = serde_json::to_string_pretty(rec)
        .map_err(|e| Error::new(format!("run {}: cannot encode the record: {e}", rec.id)))?;
    crate::output::atomic::write_file_or(
        &dir.join("result.json"),
        (text + "\n").as_bytes(),
        "study",
    )
}

/// A progress line with ETA on stderr when it is a terminal.
struct Progress {
    total: usize,
    done: usize,
    start: Instant,
    active: bool,
}

impl Progress {
    fn draw(&self, running: usize) {
        if !self.active {
            return;
        }
        let frac = self.done as f64 / self.total.max(1) as f64;
        let el = self.start.elapsed().as_secs_f64();
        let eta = if self.done > 0 {
            crate::screen::hms(el * (self.total - self.done) as f64 / self.done as f64)
        } else {
            "?".into()
        };
        let w = 30;
        let filled = ((frac * w as f64) as usize).min(w);
        eprint!(
            "\r[{}{}] {}/{} runs, {running} running, elapsed {}, ETA {eta}   ",
            "#".repeat(filled),
            " ".repeat(w - filled),
            self.done,
            self.total,
            crate::screen::hms(el)
        );
    }
    fn clear(&self) {
        if self.active {
            eprint!("\r{}\r", " ".repeat(90));
        }
    }
}

/// Run every planned run that is not finished (`jobs` at once) and return all records in plan
/// order, finished ones read back from disk.
pub fn run_all(study: &Study, plan: &[Run], o: &RunOptions) -> Result<Vec<Record>> {
    if !study.launcher.is_empty() {
        super::launcher::check_program(&study.launcher).map_err(|m| {
            Error::new(format!(
                "{}: launcher '{}': {m}",
                study.file.display(),
                study.launcher.join(" ")
            ))
        })?;
    }
    let mut records: Vec<Option<Record>> = plan
        .iter()
        .map(|r| finished(study, r).filter(|rec| !(o.retry_failed && rec.status != Status::Ok)))
        .collect();
    let todo: Vec<usize> = (0..plan.len()).filter(|&i| records[i].is_none()).collect();
    let skipped = plan.len() - todo.len();
    if o.verbose {
        println!(
            "study {}: {} runs, {skipped} already finished, {} to run with {} jobs",
            study.file.display(),
            plan.len(),
            todo.len(),
            o.jobs.min(todo.len().max(1))
        );
    }
    let mut prog = Progress {
        total: todo.len(),
        done: 0,
        start: Instant::now(),
        active: o.verbose && std::io::stderr().is_terminal() && !todo.is_empty(),
    };
    let next = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel::<(usize, Record)>();
    let mut save_err = None;
    std::thread::scope(|sc| {
        for _ in 0..o.jobs.max(1).min(todo.len()) {
            let tx = tx.clone();
            let (next, todo) = (&next, &todo);
            sc.spawn(move || loop {
                let k = next.fetch_add(1, Ordering::SeqCst);
                let Some(&i) = todo.get(k) else { break };
                let rec = execute(study, &plan[i], &o.exe, o.threads_per_run);
                if tx.send((i, rec)).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        prog.draw(o.jobs.min(todo.len()));
        for (i, rec) in rx {
            prog.done += 1;
            if let Err(e) = save(study, &rec) {
                save_err.get_or_insert(e);
            }
            if o.verbose {
                prog.clear();
                let what = match (&rec.status, &rec.metrics) {
                    (Status::Ok, Some(m)) => format!(
                        "M = {} GPa, H = {} GPa, {} pop-ins",
                        crate::plot::sig3(m.modulus),
                        crate::plot::sig3(m.hardness),
                        m.popins
                    ),
                    _ => format!("FAILED: {}", rec.error_headline()),
                };
                println!(
                    "[{}/{}] {} ({:.1} s): {what}",
                    prog.done, prog.total, rec.id, rec.wall_seconds
                );
                let running = (prog.total - prog.done).min(o.jobs);
                prog.draw(running);
            }
            records[i] = Some(rec);
        }
    });
    prog.clear();
    if let Some(e) = save_err {
        return Err(e);
    }
    Ok(records.into_iter().flatten().collect())
}
