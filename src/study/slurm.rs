//! A study on a Slurm cluster (`csh-dem study FILE --slurm DIR`, docs/study.md): instead of
//! running the indentations, write `DIR/runs.sbatch`, a job array with one task per run that
//! is not finished (its line holds the run's directory and its whole command, the launcher
//! included, as the local driver would run it), `DIR/report.sbatch` (the collect step) and
//! `DIR/submit.sh` (submits both, the report after every task has ended). Each task leaves
//! `RUNDIR/exit_status` ("CODE START END THREADS"); `csh-dem study FILE --collect` turns those
//! into the records the local driver writes (analysing each curve) and writes the report.

use super::config::{Run, Study};
use super::launcher::quote;
use super::runner::{self, Record};
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// The file a finished array task leaves in its run directory.
const EXIT_STATUS: &str = "exit_status";

fn write(path: &Path, text: &str) -> Result<()> {
    crate::output::atomic::write_file_or(path, text.as_bytes(), "study --slurm")
}

fn shell_path(p: &Path) -> String {
    quote(&p.display().to_string())
}

/// Write the array, report and submit scripts for `todo` (indices into `plan`) into `dir`;
/// `collect` is the command line of the collect step (absolute paths). Returns the files.
pub fn write_scripts(
    study: &Study,
    plan: &[Run],
    todo: &[usize],
    exe: &Path,
    collect: &[String],
    dir: &Path,
) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)
        .map_err(|e| Error::new(format!("cannot create '{}': {e}", dir.display())))?;
    let dir = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
    let options: String = study
        .sbatch
        .iter()
        .map(|o| format!("#SBATCH {o}\n"))
        .collect();
    let mut runs = format!(
        "#!/bin/bash\n\
         # csh-dem study {study_file}: one array task per run (csh-dem study --slurm).\n\
         #SBATCH --job-name=csh-dem-study\n\
         #SBATCH --array=0-{last}\n\
         #SBATCH --output={out}/slurm-%A_%a.out\n\
         {options}\
         export RAYON_NUM_THREADS=${{SLURM_CPUS_PER_TASK:-1}}\n\
         cd {workdir} || exit 1\n\
         case \"$SLURM_ARRAY_TASK_ID\" in\n",
        study_file = study.file.display(),
        last = todo.len() - 1,
        out = dir.display(),
        workdir = shell_path(&study.workdir),
    );
    for (task, &i) in todo.iter().enumerate() {
        let run = &plan[i];
        let words: Vec<String> = runner::command_line(study, run, exe)
            .iter()
            .map(|w| quote(w))
            .collect();
        runs += &format!(
            "  {task}) run={}; cmd=({}) ;;\n",
            shell_path(&runner::run_dir(study, &run.id)),
            words.join(" ")
        );
    }
    runs += "  *) echo \"no run $SLURM_ARRAY_TASK_ID in this array\" >&2; exit 2 ;;\n\
             esac\n\
             mkdir -p \"$run\" || exit 1\n\
             rm -f \"$run/curve.txt\" \"$run/exit_status\"\n\
             start=$(date +%s.%N)\n\
             \"${cmd[@]}\" < /dev/null > \"$run/stdout.txt\" 2> \"$run/stderr.txt\"\n\
             code=$?\n\
             echo \"$code $start $(date +%s.%N) $RAYON_NUM_THREADS\" > \"$run/exit_status.tmp\"\n\
             mv \"$run/exit_status.tmp\" \"$run/exit_status\"\n\
             exit $code\n";
    let quoted: Vec<String> = collect.iter().map(|w| quote(w)).collect();
    let report = format!(
        "#!/bin/bash\n\
         # Collects the array's runs into the study's records and report.\n\
         #SBATCH --job-name=csh-dem-study-report\n\
         #SBATCH --output={out}/slurm-report-%j.out\n\
         {options}\
         exec {}\n",
        quoted.join(" "),
        out = dir.display(),
    );
    let submit = "#!/bin/sh\n\
                  # Submit the array, then the report once every task has ended.\n\
                  set -e\n\
                  cd \"$(dirname \"$0\")\"\n\
                  job=$(sbatch --parsable runs.sbatch)\n\
                  sbatch --dependency=afterany:\"${job%%;*}\" report.sbatch\n";
    let files = [
        (dir.join("runs.sbatch"), runs),
        (dir.join("report.sbatch"), report),
        (dir.join("submit.sh"), submit.to_string()),
    ];
    for (path, text) in &files {
        write(path, text)?;
    }
    // A task's status from an earlier array must not be taken for the new one's.
    for &i in todo {
        let _ = std::fs::remove_file(runner::run_dir(study, &plan[i].id).join(EXIT_STATUS));
    }
    Ok(files.into_iter().map(|(p, _)| p).collect())
}

/// The record of a run an array task ran, from its `exit_status`; None when there is none.
fn collected(study: &Study, run: &Run, exe: &Path) -> Result<Option<Record>> {
    let path = runner::run_dir(study, &run.id).join(EXIT_STATUS);
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(None);
    };
    let bad = || {
        Error::new(format!(
            "{}: not an exit status (CODE START END THREADS): '{}'",
            path.display(),
            text.trim_end()
        ))
    };
    let w: Vec<&str> = text.split_whitespace().collect();
    let [code, start, end, threads] = w[..] else {
        return Err(bad());
    };
    let code: i32 = code.parse().map_err(|_| bad())?;
    let (start, end): (f64, f64) = match (start.parse(), end.parse()) {
        (Ok(s), Ok(e)) => (s, e),
        _ => return Err(bad()),
    };
    let mut rec = runner::new_record(
        run,
        runner::command_line(study, run, exe),
        threads.parse().ok(),
    );
    rec.started = start;
    rec.wall_seconds = end - start;
    // bash reports a run killed by signal N as 128 + N
    runner::conclude(study, run, &mut rec, (code < 128).then_some(code));
    Ok(Some(rec))
}

/// Records of every planned run: from its array task's exit status where there is one (saved
/// as the local driver saves them), else its finished record. An error lists the runs that
/// have neither.
pub fn collect(study: &Study, plan: &[Run], exe: &Path) -> Result<Vec<Record>> {
    let mut records = Vec::new();
    let mut missing = Vec::new();
    for run in plan {
        // a task's status is newer than the run's record (--slurm --retry-failed); once
        // recorded it is removed, so a later local rerun is not overridden by it
        if let Some(rec) = collected(study, run, exe)? {
            runner::save(study, &rec)?;
            let _ = std::fs::remove_file(runner::run_dir(study, &run.id).join(EXIT_STATUS));
            records.push(rec);
        } else if let Some(rec) = runner::finished(study, run) {
            records.push(rec);
        } else {
            missing.push(run.id.as_str());
        }
    }
    if !missing.is_empty() {
        return Err(Error::new(format!(
            "{}: {} of {} runs have not ended (no {EXIT_STATUS} in their run directory): {}; \
             wait for the array job to end (or run them here with `csh-dem study {}`)",
            study.file.display(),
            missing.len(),
            plan.len(),
            missing.join(", "),
            study.file.display()
        )));
    }
    Ok(records)
}
