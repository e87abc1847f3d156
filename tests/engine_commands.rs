//! Deck commands against lmp 29Sep2021: velocity (set/ramp/zero linear/zero angular) and
//! displace_atoms (move/ramp/random/rotate) leave the same state (dump byte for byte); run N
//! every M "commands" and consecutive runs print the same thermo rows and lines.

mod common;
use common::*;

#[test]
fn velocity_and_displace_atoms_state_matches_lmp_byte_for_byte() {
    let deck = deck("engine_velocity_displace.in");
    let l = lmp(
        &deck,
        &[],
        &out_dir("engine_velocity_displace/lmp"),
        1,
        "lmp",
    );
    let c = csh_dem(
        &deck,
        &[],
        &out_dir("engine_velocity_displace/csh-dem"),
        "csh-dem",
    );
    let a = std::fs::read_to_string(l.file("state.dump")).unwrap();
    let b = std::fs::read_to_string(c.file("state.dump")).unwrap();
    assert_eq!(a.lines().count(), 9 + 36, "lmp dumped 36 atoms");
    assert_eq!(b, a, "state after velocity/displace_atoms differs from lmp");
}

/// Thermo rows (and headers) and the lines fix print / print wrote, in order.
fn output_lines(log: &std::path::Path) -> Vec<String> {
    let text = std::fs::read_to_string(log).expect("read log");
    let mut out = Vec::new();
    let mut in_thermo = false;
    for line in text.lines() {
        let first = line.split_whitespace().next().unwrap_or("");
        if line.starts_with("Step ") {
            in_thermo = true;
            out.push(line.trim_end().to_string());
        } else if line.starts_with("Loop time") {
            in_thermo = false;
        } else if in_thermo && first.parse::<i64>().is_ok() {
            out.push(line.trim_end().to_string());
        } else if ["P", "chunk", "after"].contains(&first) {
            out.push(line.to_string());
        }
    }
    out
}

#[test]
fn run_every_and_consecutive_runs_match_lmp() {
    let deck = deck("engine_run_every.in");
    let l = lmp(&deck, &[], &out_dir("engine_run_every/lmp"), 1, "lmp");
    let c = csh_dem(&deck, &[], &out_dir("engine_run_every/csh-dem"), "csh-dem");
    let a = output_lines(&l.log);
    let b = output_lines(&c.log);
    assert_eq!(a.iter().filter(|l| l.starts_with("chunk")).count(), 3);
    assert_eq!(a.iter().filter(|l| l.starts_with("Step")).count(), 6);
    assert_eq!(b, a, "run every output differs from lmp");
}
