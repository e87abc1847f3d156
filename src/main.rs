//! The `csh-dem` binary: runs a LAMMPS-style deck with `lmp`'s command-line flags, or one of the
//! tool subcommands.

use csh_dem::cli;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let code = cli::main(&args);
    std::process::exit(code);
}
