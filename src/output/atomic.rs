//! Crash-safe file writing, the one discipline every output of csh-dem follows.
//!
//! Two kinds of file, two rules:
//! - Growing files (dump frames, thermo/log lines, `fix print`, `fix ave/time`, `print file`):
//!   each record (a whole frame or a whole line, newline included) is formatted into memory
//!   and handed to [`append_record`], one `write_all` on an unbuffered [`File`]. For a regular
//!   file that is one `write(2)`, which SIGKILL cannot cut in half, so a killed run leaves
//!   complete records only (at worst the last one is missing).
//! - Files written once (write_data, per-frame dump files, VTK frames and index, tool outputs
//!   such as pack data files, cohesion tables, STL, plots): [`write_file`] writes a temporary
//!   file beside the target and renames it over the target, so a reader sees the old file or
//!   the new one, never half of one, and a failed write leaves no partial file behind.
//!
//! To add an output: format it into a `String`/`Vec<u8>` and call one of these; never write
//! through `writeln!` on a file (each `write!` piece is its own system call) or a `BufWriter`
//! (it flushes in 8 KiB pieces, mid-record).

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// False on MPI ranks but 0 (crate::parallel): they run the same deck on the same data, and
/// only rank 0 writes, as in lmp.
static WRITES: AtomicBool = AtomicBool::new(true);

/// From now on this process writes no file: growing files open /dev/null, files written once
/// are skipped.
pub fn discard_writes() {
    WRITES.store(false, Ordering::Relaxed);
}

fn writes() -> bool {
    WRITES.load(Ordering::Relaxed)
}

/// Write one whole record to an unbuffered file: one `write_all`, nothing buffered after it.
#[inline]
pub fn append_record(file: &mut File, record: &[u8]) -> std::io::Result<()> {
    file.write_all(record)
}

/// Open a growing output file: truncated, or kept and appended to with `append`.
pub fn open_records(path: &Path, append: bool) -> std::io::Result<File> {
    if !writes() {
        return std::fs::OpenOptions::new().write(true).open("/dev/null");
    }
    std::fs::OpenOptions::new()
        .create(true)
        .write(true)
        .append(append)
        .truncate(!append)
        .open(path)
}

/// The temporary name [`write_file`] uses for `path`: hidden, beside it (same file system, so
/// the rename is atomic), unique per process.
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp{}", std::process::id()))
}

/// Write `bytes` to `path` whole or not at all: a temporary file beside it, then a rename.
/// On error the temporary file is removed and `path` is untouched.
pub fn write_file(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_stream(path, false, |w| w.write_all(bytes))
}

/// [`write_file`] for output too large to hold in memory (a million-sphere data file): `body`
/// writes through a buffer into the temporary file, renamed to `path` once it succeeded.
/// `fsync`: the file reaches the disk before the rename and the rename after it (restart files,
/// which must survive a power cut whole); other outputs can be made again and skip the wait.
pub fn write_stream(
    path: &Path,
    fsync: bool,
    body: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    if !writes() {
        // the other ranks wait for rank 0's file (a deck may read it next)
        crate::parallel::barrier();
        return Ok(());
    }
    let tmp = write_temp(path, fsync, body)?;
    rename_over(&tmp, path)?;
    if fsync {
        // the rename reaches the disk with the directory
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        if let Ok(d) = File::open(dir) {
            let _ = d.sync_all();
        }
    }
    crate::parallel::barrier();
    Ok(())
}

/// The temporary file of `path` written by `body` (synced with `fsync`); removed on an error.
fn write_temp(
    path: &Path,
    fsync: bool,
    body: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<PathBuf> {
    let tmp = temp_path(path);
    let r = File::create(&tmp).and_then(|f| {
        let mut w = std::io::BufWriter::with_capacity(1 << 20, f);
        body(&mut w)?;
        let f = w.into_inner().map_err(|e| e.into_error())?;
        if fsync {
            f.sync_all()?;
        }
        Ok(())
    });
    match r {
        Ok(()) => Ok(tmp),
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(e)
        }
    }
}

/// Rename a temporary file over its target; on failure the temporary is removed.
fn rename_over(tmp: &Path, path: &Path) -> std::io::Result<()> {
    std::fs::rename(tmp, path).inspect_err(|_| {
        let _ = std::fs::remove_file(tmp);
    })
}

/// Write several files all or none: every one to its temporary first, then the renames; on an
/// error (returned with the file it concerns) no temporary is left.
pub fn write_files<'a>(jobs: &[(&'a Path, &[u8])]) -> Result<(), (&'a Path, std::io::Error)> {
    if !writes() {
        return Ok(());
    }
    let mut temps: Vec<PathBuf> = Vec::with_capacity(jobs.len());
    let cleanup = |temps: &[PathBuf]| {
        for t in temps {
            let _ = std::fs::remove_file(t);
        }
    };
    for (path, bytes) in jobs {
        match write_temp(path, false, |w| w.write_all(bytes)) {
            Ok(t) => temps.push(t),
            Err(e) => {
                cleanup(&temps);
                return Err((path, e));
            }
        }
    }
    for (k, (path, _)) in jobs.iter().enumerate() {
        if let Err(e) = rename_over(&temps[k], path) {
            cleanup(&temps[k + 1..]);
            return Err((path, e));
        }
    }
    Ok(())
}

/// [`write_file`] with the error as the crate's: "`what`: cannot write 'path': reason".
pub fn write_file_or(path: &Path, bytes: &[u8], what: &str) -> crate::error::Result<()> {
    write_file(path, bytes).map_err(|e| {
        crate::error::Error::new(format!("{what}: cannot write '{}': {e}", path.display()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn write_file_replaces_whole_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.data");
        write_file(&p, b"old\n").unwrap();
        write_file(&p, b"new text\n").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "new text\n");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }

    #[test]
    fn failed_write_leaves_target_untouched_and_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        // A directory where the file should go: the rename fails.
        let p = dir.path().join("target");
        std::fs::create_dir(&p).unwrap();
        std::fs::write(p.join("keep"), "k").unwrap();
        assert!(write_file(&p, b"x").is_err());
        assert!(p.is_dir() && p.join("keep").exists());
        assert!(!temp_path(&p).exists());
        // A missing directory: the temporary cannot even be created.
        let q = dir.path().join("no/such/dir/f.txt");
        let e = write_file_or(&q, b"x", "write_data").unwrap_err();
        assert!(e.msg.starts_with("write_data: cannot write '"), "{}", e.msg);
    }

    #[test]
    fn fsync_stream_replaces_whole() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("restart.bin");
        write_stream(&p, true, |w| w.write_all(b"old")).unwrap();
        write_stream(&p, true, |w| w.write_all(b"new bytes")).unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"new bytes");
        assert!(!temp_path(&p).exists());
        let q = dir.path().join("no/such/dir/r.bin");
        assert!(write_stream(&q, true, |w| w.write_all(b"x")).is_err());
    }

    #[test]
    fn several_files_all_or_none() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.json");
        let b = dir.path().join("b.csv");
        write_files(&[(&a, b"1"), (&b, b"2")]).unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), b"1");
        assert_eq!(std::fs::read(&b).unwrap(), b"2");
        // the second cannot be written: the first keeps its old text, no temporary is left
        let bad = dir.path().join("no/such/dir/c.csv");
        let (which, _) = write_files(&[(&a, b"new"), (&bad, b"3")]).unwrap_err();
        assert_eq!(which, bad.as_path());
        assert_eq!(std::fs::read(&a).unwrap(), b"1");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 2, "{names:?}");
    }

    #[test]
    fn records_append_or_truncate() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("log");
        let mut f = open_records(&p, false).unwrap();
        append_record(&mut f, b"a 1\n").unwrap();
        append_record(&mut f, b"b 2\n").unwrap();
        drop(f);
        let mut f = open_records(&p, true).unwrap();
        append_record(&mut f, b"c 3\n").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "a 1\nb 2\nc 3\n");
        drop(f);
        open_records(&p, false).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "");
    }
}
