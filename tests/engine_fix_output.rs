//! fix print and fix ave/time against lmp 29Sep2021 (reference/engine_fix_output.in): every
//! output file byte for byte, and the log's thermo rows (which read the fixes' f_ values) and
//! fix print screen lines as text.

mod common;
use common::*;

const FILES: &[&str] = &[
    "pr.txt", "pr2.txt", "av.txt", "av2.txt", "av3.txt", "v1.txt", "v2.txt", "s1.txt", "s2.txt",
];

/// Thermo rows and fix print lines of a log, in order.
fn output_lines(log: &std::path::Path) -> Vec<String> {
    let text = std::fs::read_to_string(log).expect("read log");
    let mut in_thermo = false;
    let mut out = Vec::new();
    for line in text.lines() {
        if line.starts_with("Step ") {
            in_thermo = true;
            out.push(line.trim_end().to_string());
        } else if line.starts_with("again ") || line.starts_with("V ") {
            out.push(line.to_string());
        } else if in_thermo && line.starts_with(' ') {
            out.push(line.trim_end().to_string());
        } else if line.starts_with("Loop time") {
            in_thermo = false;
        }
    }
    out
}

#[test]
fn fix_print_and_ave_time_files_match_lmp_byte_for_byte() {
    let deck = deck("engine_fix_output.in");
    let l = lmp(&deck, &[], &out_dir("engine_fix_output/lmp"), 1, "lmp");
    let c = csh_dem(&deck, &[], &out_dir("engine_fix_output/csh-dem"), "csh-dem");
    for f in FILES {
        let a = std::fs::read_to_string(l.file(f)).unwrap_or_else(|e| panic!("lmp {f}: {e}"));
        let b = std::fs::read_to_string(c.file(f)).unwrap_or_else(|e| panic!("csh-dem {f}: {e}"));
        assert!(a.lines().count() > 2, "{f}: lmp wrote no data lines");
        assert_eq!(b, a, "{f} differs from lmp");
    }
    let a = output_lines(&l.log);
    let b = output_lines(&c.log);
    assert!(a.iter().filter(|l| l.starts_with("again")).count() == 3);
    assert!(a.iter().filter(|l| l.starts_with("V ")).count() == 5);
    assert_eq!(b, a, "thermo rows / fix print lines differ from lmp");
}
