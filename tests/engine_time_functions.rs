//! Equal-style time functions (ramp, vdisplace, swiggle, cwiggle) against lmp 29Sep2021: the
//! same deck prints the same thermo rows, also for a run with start/stop bounds.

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
