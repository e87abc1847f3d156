//! The `csh-dem` binary: runs a LAMMPS-style deck with `lmp`'s command-line flags, or one of the
//! tool subcommands.

use csh_dem::cli;

fn main() {
    // A closed pipe (`csh-dem study --dry-run | head`) ends the process quietly, as it ends lmp
    // and other C programs; Rust ignores SIGPIPE and would panic in the next print.
    // SAFETY: restoring a signal's default disposition before any thread starts.
    unsafe { libc::signal(libc::SIGPIPE, libc::SIG_DFL) };
    let args: Vec<String> = std::env::args().skip(1).collect();
    let code = {
        // MPI only under an MPI launcher; finalised at the end of this block, before the exit
        let _mpi = csh_dem::parallel::init();
        cli::main(&args)
    };
    std::process::exit(code);
}
