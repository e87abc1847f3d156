//! `csh-dem study STUDY.toml`: the parametric study driver; the work is in [`crate::study`].
//! To add an option: add a field to [`Args`] and carry it into [`crate::study::RunOptions`].

use crate::error::{Error, Result};
use crate::study::{self, RunOptions, Status};
use clap::Parser;
use std::path::PathBuf;

/// Run a parametric indentation study described by a TOML file (docs/study.md): every run in
/// its own directory, several at once, finished runs skipped; then results.csv, figures and
/// report.md in the study's output directory.
#[derive(Parser, Debug)]
#[command(name = "csh-dem study")]
pub struct Args {
    /// The study file (TOML).
    pub study: PathBuf,
    /// Indentations run at once [default: the number of cores].
    #[arg(long, short = 'j')]
    pub jobs: Option<usize>,
    /// Run again the runs whose record says they failed.
    #[arg(long)]
    pub retry_failed: bool,
    /// Also write each figure as PNG.
    #[arg(long)]
    pub png: bool,
    /// Print the planned runs and exit.
    #[arg(long)]
    pub dry_run: bool,
    /// No line per run (errors and the summary only).
    #[arg(long, short = 'q')]
    pub quiet: bool,
    /// Start each run through this command prefix, e.g. "mpirun -np 4" (words split as a
    /// shell would; no shell is run); replaces the study file's `launcher`.
    #[arg(long, value_name = "WORDS")]
    pub launcher: Option<String>,
    /// Write a Slurm job array of the runs that are not finished into DIR (runs.sbatch,
    /// report.sbatch, submit.sh) instead of running them.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["dry_run", "collect"])]
    pub slurm: Option<PathBuf>,
    /// Record the runs a Slurm array ran and write the report.
    #[arg(long, conflicts_with = "dry_run")]
    pub collect: bool,
}

pub fn main(args: &[String]) -> Result<()> {
    let Some(a) = crate::tools::parse_args::<Args>("study", args)? else {
        return Ok(());
    };
    if a.jobs == Some(0) {
        return Err(Error::new("csh-dem study: --jobs must be at least 1"));
    }
    let launcher = match &a.launcher {
        Some(l) => Some(
            study::launcher::split(l)
                .map_err(|m| Error::new(format!("csh-dem study: --launcher '{l}': {m}")))?,
        ),
        None => None,
    };
    if a.dry_run {
        let s = study::Study::load(&a.study)?;
        let words = launcher.as_ref().unwrap_or(&s.launcher);
        if !words.is_empty() {
            println!("launcher: {}", words.join(" "));
        }
        for sp in s.packed() {
            let args = sp.pack.as_deref().unwrap_or_default().join(" ");
            println!("specimen {}: csh-dem pack {args}", sp.value);
        }
        for r in s.plan() {
            let vars: Vec<String> = r
                .vars
                .iter()
                .map(|(k, v)| format!("-var {k} {v}"))
                .collect();
            println!("{}: {}", r.id, vars.join(" "));
        }
        return Ok(());
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let jobs = a.jobs.unwrap_or(cores);
    // Share the cores between the runs, unless the user chose the thread count.
    let threads_per_run = match std::env::var_os("RAYON_NUM_THREADS") {
        Some(_) => None,
        None => Some((cores / jobs).max(1)),
    };
    let exe = std::env::current_exe().map_err(|e| {
        Error::new(format!(
            "csh-dem study: cannot find the csh-dem executable: {e}"
        ))
    })?;
    let o = RunOptions {
        jobs,
        retry_failed: a.retry_failed,
        exe,
        verbose: !a.quiet,
        threads_per_run,
        launcher,
    };
    if let Some(dir) = &a.slurm {
        return write_slurm(&a, &o, dir);
    }
    let s = if a.collect {
        study::collect(&a.study, &o, a.png)?
    } else {
        study::run(&a.study, &o, a.png)?
    };
    let failed: Vec<_> = s
        .records
        .iter()
        .filter(|r| r.status != Status::Ok)
        .collect();
    println!(
        "{} runs ({} run now), {} failed; outputs:",
        s.records.len(),
        s.ran,
        failed.len()
    );
    for p in s.outputs.iter().take(3) {
        println!("  {}", p.display());
    }
    if s.outputs.len() > 3 {
        println!("  {} figures", s.outputs.len() - 3);
    }
    for f in failed {
        println!("  failed: {} ({})", f.id, f.error_headline());
    }
    Ok(())
}

/// `--slurm DIR`: the array and report scripts, and how to submit them.
fn write_slurm(a: &Args, o: &RunOptions, dir: &std::path::Path) -> Result<()> {
    let abs = |p: &std::path::Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let mut collect = vec![
        o.exe.display().to_string(),
        "study".into(),
        abs(&a.study).display().to_string(),
        "--collect".into(),
    ];
    if let Some(l) = &a.launcher {
        collect.extend(["--launcher".into(), l.clone()]);
    }
    if a.png {
        collect.push("--png".into());
    }
    let (files, tasks) = study::slurm(&a.study, o, dir, &collect)?;
    if tasks == 0 {
        println!(
            "every run is finished: `csh-dem study {}` writes the report",
            a.study.display()
        );
        return Ok(());
    }
    println!("{tasks} runs as a Slurm job array:");
    for f in &files {
        println!("  {}", f.display());
    }
    println!(
        "submit with `sh {}` (the array, then the report after it)",
        files[2].display()
    );
    Ok(())
}
