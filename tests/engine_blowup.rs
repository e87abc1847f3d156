//! A blown-up run (an overlap larger than the smaller radius) stops with the step, the two
//! particle IDs and the cause, exit status non-zero.

mod common;
use common::*;

#[test]
fn overlap_beyond_a_radius_stops_the_run() {
    let dir = out_dir("engine_blowup");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_csh-dem"))
        .args(["-log", "none", "-in"])
        .arg(deck("engine_blowup_overlap.in"))
        .current_dir(&dir)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "the run went on: {err}");
    assert!(
        err.contains("particles 1 and 2")
            && err.contains("overlap by more than the smaller radius"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}
