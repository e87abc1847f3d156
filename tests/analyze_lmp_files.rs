//! `csh-dem analyze` on curve files written by `lmp` itself (reference/analyze_curve.in):
//! `fix print ... title` and `fix ave/time ... file`. The curve is closed-form, so M and H are
//! known; ave/time's %g output (6 digits) limits that file to ~1e-5.

mod common;

use std::f64::consts::PI;
use std::process::Command;

fn closed_form() -> (f64, f64) {
    let (h_max, p_max, m, h_p) = (25.0f64, 5000.0, 1.5, 18.0);
    let b = p_max / (h_max - h_p).powf(m);
    let s = b * m * (h_max - h_p).powf(m - 1.0);
    let hc = h_max - 0.75 * p_max / s;
    let ac = 23.96 * hc * hc;
    (PI.sqrt() / 2.0 * s / ac.sqrt() * 1e-3, p_max / ac * 1e-3)
}

#[test]
fn analyze_reads_lammps_fix_print_and_ave_time_files() {
    let dir = common::out_dir("analyze_lmp_files");
    common::lmp(&common::deck("analyze_curve.in"), &[], &dir, 1, "lmp");
    let (m, h) = closed_form();
    for (file, tol) in [("curve_print.txt", 1e-9), ("curve_avetime.txt", 2e-5)] {
        let json = format!("{file}.json");
        let o = Command::new(env!("CARGO_BIN_EXE_csh-dem"))
            .current_dir(&dir)
            .args(["analyze", file, "--json", &json])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let j: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join(&json)).unwrap()).unwrap();
        let (jm, jh) = (
            j["modulus"].as_f64().unwrap(),
            j["hardness"].as_f64().unwrap(),
        );
        println!("{file}: M {jm} (closed form {m}), H {jh} (closed form {h})");
        assert!((jm / m - 1.0).abs() < tol, "{file}: M {jm} vs {m}");
        assert!((jh / h - 1.0).abs() < tol, "{file}: H {jh} vs {h}");
        assert_eq!(
            j["depth_column"],
            if file.contains("print") {
                "depth"
            } else {
                "v_depth"
            }
        );
        assert_eq!(j["popins"].as_array().unwrap().len(), 0);
    }
}

/// A curve from lmp whose unloading law has its residual depth above the surface
/// (P = b (h + 3)^1.5): the default fit holds h_p at 0 and warns, the unbounded one
/// (`--hp-bound none`) recovers h_p = -3 nm and the closed-form M.
#[test]
fn analyze_bounds_h_p_on_an_lmp_curve() {
    let dir = common::out_dir("analyze_lmp_files_hp");
    common::lmp(
        &common::deck("analyze_curve.in"),
        &[("hp", "-3")],
        &dir,
        1,
        "lmp",
    );
    let run = |extra: &[&str]| -> serde_json::Value {
        let mut args = vec![
            "analyze",
            "curve_print.txt",
            "--no-plot",
            "--json",
            "r.json",
        ];
        args.extend(extra);
        let o = Command::new(env!("CARGO_BIN_EXE_csh-dem"))
            .current_dir(&dir)
            .args(&args)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_str(&std::fs::read_to_string(dir.join("r.json")).unwrap()).unwrap()
    };
    let b = run(&[]);
    assert_eq!(b["fit"]["h_p"].as_f64(), Some(0.0), "{}", b["fit"]);
    assert_eq!(b["fit"]["at_bound"].as_bool(), Some(true));
    let w = b["warnings"].as_array().unwrap();
    assert!(
        w.iter()
            .any(|w| w.as_str().unwrap().contains("held at its bound 0")),
        "{w:?}"
    );
    let f = run(&["--hp-bound", "none"]);
    let hp = f["fit"]["h_p"].as_f64().unwrap();
    assert!((hp + 3.0).abs() < 1e-6, "unbounded h_p {hp}");
    // Closed form with h_p = -3: b = 5000/28^1.5, S = 1.5 * 5000/28, h_c = 25 - 0.75*28/1.5.
    let s = 1.5 * 5000.0 / 28.0;
    let hc = 25.0 - 0.75 * 5000.0 / s;
    let m = PI.sqrt() / 2.0 * s / (23.96 * hc * hc).sqrt() * 1e-3;
    let fm = f["modulus"].as_f64().unwrap();
    assert!((fm / m - 1.0).abs() < 1e-6, "M {fm} vs {m}");
    println!(
        "h_p = -3 curve: bounded M {} m {}, unbounded M {fm} m {}",
        b["modulus"], b["fit"]["m"], f["fit"]["m"]
    );
}
