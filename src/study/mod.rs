//! The parametric study driver (`csh-dem study STUDY.toml`, docs/study.md): a TOML file names
//! an indentation deck, the baseline `-var` values (the report's Table 1) and the swept
//! parameters; the driver runs every indentation of the plan in its own directory, several at
//! once, skips the finished ones, analyses each load-depth curve (Oliver-Pharr, pop-ins), and
//! writes a CSV, figures (report Figures 13-26) and a Markdown report with Table 2 and the
//! trends of sections 3.2-3.6.
//!
//! The deck contract: the deck reads its parameters from `-var` values and writes its
//! load-depth curve to the file named by `-var curve PATH` (a name the study can change with
//! `curve_var`), in a layout [`crate::analysis`] reads.
//!
//! The pieces: [`config`] (the TOML, its checks and the run plan), [`runner`] (running and
//! recording), [`specimens`] (the replicates a study packs itself), [`stats`] (mean, standard
//! error, bootstrap intervals, the verdict rule), [`results`] (lines through parameter space, the normalized sensitivity),
//! [`trends`] (the report's statements, evaluated), [`report`] (CSV, figures, Markdown).
//! To add an output, write it in [`report`]; to add a trend, in [`trends`].

pub mod config;
pub mod launcher;
pub mod report;
pub mod results;
pub mod runner;
pub mod slurm;
pub mod specimens;
pub mod stats;
pub mod trends;

pub use config::{Mode, Role, Run, Study, Sweep};
pub use runner::{Metrics, Record, RunOptions, Status};

use crate::error::Result;
use std::path::{Path, PathBuf};

/// What a finished study produced.
pub struct Summary {
    pub records: Vec<Record>,
    /// How many runs were run now (the others were finished before).
    pub ran: usize,
    pub outputs: Vec<PathBuf>,
}

/// Load the study file, with the launcher of `o` (if any) in place of the file's.
fn load(path: &Path, o: &RunOptions) -> Result<Study> {
    let mut study = Study::load(path)?;
    if let Some(l) = &o.launcher {
        study.launcher = l.clone();
    }
    Ok(study)
}

fn is_done(study: &Study, run: &Run, o: &RunOptions) -> bool {
    runner::finished(study, run).is_some_and(|x| !(o.retry_failed && x.status != Status::Ok))
}

/// The CSV, figures and report of a study's records.
fn report(
    study: &Study,
    plan: &[Run],
    records: Vec<Record>,
    ran: usize,
    png: bool,
) -> Result<Summary> {
    let res = results::Results {
        study,
        plan,
        records: &records,
    };
    let outputs = report::write_all(&res, png)?;
    Ok(Summary {
        ran,
        records,
        outputs,
    })
}

/// Load the study file, run what is not finished, and write the outputs.
pub fn run(path: &Path, o: &RunOptions, png: bool) -> Result<Summary> {
    let study = load(path, o)?;
    let plan = study.plan();
    specimens::make(&study, &plan, &o.exe, o.verbose)?;
    let before = plan.iter().filter(|r| is_done(&study, r, o)).count();
    let records = runner::run_all(&study, &plan, o)?;
    report(&study, &plan, records, plan.len() - before, png)
}

/// Make the study's specimens here and write the Slurm scripts of the runs that are not
/// finished into `dir` (see [`slurm`]); `collect` is the collect step's command line. Returns
/// the scripts (none when every run is finished) and the number of array tasks.
pub fn slurm(
    path: &Path,
    o: &RunOptions,
    dir: &Path,
    collect: &[String],
) -> Result<(Vec<PathBuf>, usize)> {
    let study = load(path, o)?;
    let plan = study.plan();
    specimens::make(&study, &plan, &o.exe, o.verbose)?;
    let todo: Vec<usize> = (0..plan.len())
        .filter(|&i| !is_done(&study, &plan[i], o))
        .collect();
    if todo.is_empty() {
        return Ok((Vec::new(), 0));
    }
    let files = slurm::write_scripts(&study, &plan, &todo, &o.exe, collect, dir)?;
    Ok((files, todo.len()))
}

/// Collect the runs an array ran (see [`slurm::collect`]) and write the outputs.
pub fn collect(path: &Path, o: &RunOptions, png: bool) -> Result<Summary> {
    let study = load(path, o)?;
    let plan = study.plan();
    let before = plan
        .iter()
        .filter(|r| runner::finished(&study, r).is_some())
        .count();
    let records = slurm::collect(&study, &plan, &o.exe)?;
    report(&study, &plan, records, plan.len() - before, png)
}
