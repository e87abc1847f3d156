//! Equal-style time functions (ramp, vdisplace, swiggle, cwiggle) against lmp 29Sep2021: the
//! same deck prints the same thermo rows, also for a run with start/stop bounds; and `run ...
//! pre no`.

mod common;
use common::*;

fn thermo_rows(log: &std::path::Path) -> Vec<String> {
    let text = std::fs::read_to_string(log).expect("read log");
    let mut rows = Vec::new();
    let mut on = false;
    for line in text.lines() {
        if line.starts_with("Step ") {
            on = true;
            rows.push(line.trim_end().to_string());
        } else if line.starts_with("Loop time") {
            on = false;
        } else if on {
            rows.push(line.trim_end().to_string());
        }
    }
    rows
}

#[test]
fn time_functions_match_lmp() {
    let deck = deck("engine_time_functions.in");
    let l = lmp(&deck, &[], &out_dir("engine_time_functions/lmp"), 1, "lmp");
    let c = csh_dem(
        &deck,
        &[],
        &out_dir("engine_time_functions/csh-dem"),
        "csh-dem",
    );
    let a = thermo_rows(&l.log);
    let b = thermo_rows(&c.log);
    assert_eq!(a.len(), 2 + 5 + 4, "lmp printed the expected rows: {a:#?}");
    assert_eq!(b, a, "time-function thermo rows differ from lmp");
}

/// `run N pre no` skips the re-wrap and the rebuild, as lmp's minimal setup.
#[test]
fn run_pre_no_keeps_the_list_and_positions_as_lmp() {
    let deck = deck("engine_run_pre_no.in");
    let l = lmp(&deck, &[], &out_dir("engine_run_pre_no/lmp"), 1, "lmp");
    let c = csh_dem(&deck, &[], &out_dir("engine_run_pre_no/csh-dem"), "csh-dem");
    let (a, b) = (thermo_rows(&l.log), thermo_rows(&c.log));
    assert!(
        a.iter().any(|r| r.trim() == "20         20.1")
            && a.iter().any(|r| r.trim() == "20          0.1"),
        "lmp printed the unwrapped and the wrapped x: {a:#?}"
    );
    assert_eq!(b, a, "run ... pre no thermo rows differ from lmp");
}
