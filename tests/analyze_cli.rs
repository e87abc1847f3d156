//! `csh-dem analyze` and the deck command `analyze`, run as the binary: Oliver-Pharr on a
//! synthetic curve with known M and H, the output files, and bad curves (clear error naming the
//! file and line, non-zero exit, no output left behind).

use std::f64::consts::PI;
use std::path::Path;
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_csh-dem"))
}

/// A LAMMPS fix print-style curve: Hertz-like loading 40 h^1.5 to 25 nm, then the exact
/// unloading law b (h - 18)^1.5 meeting it at h_max, down to zero load and a little beyond.
/// Returns the text and the closed-form M and H in GPa (units nano).
fn synthetic() -> (String, f64, f64) {
    let (h_max, k, m, h_p) = (25.0f64, 40.0, 1.5, 18.0);
    let p_max = k * h_max.powf(1.5);
    let b = p_max / (h_max - h_p).powf(m);
    let mut t =
        String::from("# Fix print output for fix out\n# step v_depth v_load v_contacts v_ke\n");
    let n = 250;
    for i in 0..=2 * n {
        let (h, p) = if i <= n {
            let h = h_max * i as f64 / n as f64;
            (h, k * h.powf(1.5))
        } else {
            let h = h_max * (2 * n - i) as f64 / n as f64;
            (h, if h > h_p { b * (h - h_p).powf(m) } else { 0.0 })
        };
        t += &format!("{} {h:.12} {p:.12} 12 0.25\n", 100 * i);
    }
    let s = b * m * (h_max - h_p).powf(m - 1.0);
    let hc = h_max - 0.75 * p_max / s;
    let ac = 23.96 * hc * hc;
    (t, PI.sqrt() / 2.0 * s / ac.sqrt() * 1e-3, p_max / ac * 1e-3)
}

fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn analyze_recovers_known_m_and_h_and_writes_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let (t, m, h) = synthetic();
    std::fs::write(dir.path().join("curve.txt"), t).unwrap();
    let o = bin()
        .current_dir(dir.path())
        .args(["analyze", "curve.txt", "--json", "r.json", "--csv", "r.csv"])
        .output()
        .unwrap();
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}\n{err}");
    assert!(
        out.contains("M = ") && out.contains("GPa") && out.contains("R^2 = 1.000000"),
        "{out}"
    );
    assert_eq!(
        files(dir.path()),
        ["curve.svg", "curve.txt", "r.csv", "r.json"]
    );
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("r.json")).unwrap()).unwrap();
    let (jm, jh) = (
        j["modulus"].as_f64().unwrap(),
        j["hardness"].as_f64().unwrap(),
    );
    assert!((jm / m - 1.0).abs() < 1e-7, "M {jm} vs {m}");
    assert!((jh / h - 1.0).abs() < 1e-7, "H {jh} vs {h}");
    let svg = std::fs::read_to_string(dir.path().join("curve.svg")).unwrap();
    assert!(svg.contains("</svg>") && svg.contains("unloading") && svg.contains("h_c = "));
    let csv = std::fs::read_to_string(dir.path().join("r.csv")).unwrap();
    assert!(csv.starts_with("file,units,h_max,P_max,S,h_c,A_c,M,H,"));
}

#[test]
fn plot_named_png_is_a_png() {
    let dir = tempfile::tempdir().unwrap();
    let (t, _, _) = synthetic();
    std::fs::write(dir.path().join("curve.txt"), t).unwrap();
    let o = bin()
        .current_dir(dir.path())
        .args(["analyze", "curve.txt", "--plot", "c.png"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{:?}", text(&o));
    let png = std::fs::read(dir.path().join("c.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(files(dir.path()), ["c.png", "curve.txt"]);
}

/// A bad curve: the tool fails with `want` in its message and leaves only the curve file.
fn rejects(name: &str, curve: &str, want: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join(name), curve).unwrap();
    let o = bin()
        .current_dir(dir.path())
        .args(["analyze", name, "--json", "r.json", "--csv", "r.csv"])
        .output()
        .unwrap();
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}\n{err}");
    for w in want {
        assert!(err.contains(w), "missing '{w}' in:\n{err}");
    }
    assert_eq!(files(dir.path()), [name], "outputs left behind");
}

#[test]
fn curve_without_unloading_branch_is_rejected() {
    let (t, _, _) = synthetic();
    let loading: String = t.lines().take(253).map(|l| format!("{l}\n")).collect();
    rejects(
        "up.txt",
        &loading,
        &["up.txt: error:", "no unloading branch", "line 253"],
    );
}

#[test]
fn too_few_points_are_rejected() {
    rejects(
        "few.txt",
        "# depth load\n1 1\n2 4\n",
        &["few.txt: error:", "2 points"],
    );
    rejects(
        "fit.txt",
        "# depth load\n0 0\n1 1\n2 4\n3 9\n2.9 8\n2.8 7\n",
        &["fit.txt: error:", "3 points in the fit range", "lines 5-7"],
    );
}

#[test]
fn missing_column_is_rejected() {
    rejects(
        "cols.txt",
        "# step v_depth v_force\n0 0 0\n1 1 1\n",
        &[
            "cols.txt:2:1: error:",
            "no column name contains 'load'",
            "v_force",
        ],
    );
}

#[test]
fn non_numeric_value_is_rejected() {
    let (t, _, _) = synthetic();
    let bad = t.replacen("100 0.1", "100 0.1x", 1);
    assert_ne!(bad, t);
    rejects(
        "nan.txt",
        &bad,
        &[
            "nan.txt:4:5: error:",
            "expected a finite number for the depth",
        ],
    );
}

#[test]
fn missing_file_and_bad_options_are_rejected() {
    let o = bin()
        .args(["analyze", "/nonexistent/c.txt"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o)
        .1
        .contains("/nonexistent/c.txt: error: cannot read"));
    let o = bin()
        .args(["analyze", "c.txt", "--units", "metal"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).1.contains("unknown --units 'metal'"));
}

#[test]
fn deck_command_prints_and_sets_variables() {
    let dir = tempfile::tempdir().unwrap();
    let (t, m, h) = synthetic();
    std::fs::write(dir.path().join("curve.txt"), t).unwrap();
    std::fs::write(
        dir.path().join("in.an"),
        "units nano\nanalyze curve.txt plot fig.svg range 0.3 1.0\nprint \"result M=${analyze_M} H=${analyze_H} popins=${analyze_popins}\"\n",
    )
    .unwrap();
    let o = bin()
        .current_dir(dir.path())
        .args(["-in", "in.an", "-log", "log.an"])
        .output()
        .unwrap();
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}\n{err}");
    let log = std::fs::read_to_string(dir.path().join("log.an")).unwrap();
    assert!(log.contains("Oliver-Pharr analysis of curve.txt"), "{log}");
    let line = out.lines().find(|l| l.starts_with("result ")).unwrap();
    let num = |key: &str| -> f64 {
        let s = line.split(key).nth(1).unwrap();
        s.split_whitespace().next().unwrap().parse().unwrap()
    };
    assert!((num("M=") / m - 1.0).abs() < 1e-7, "{line} vs {m}");
    assert!((num("H=") / h - 1.0).abs() < 1e-7, "{line} vs {h}");
    assert_eq!(num("popins="), 0.0);
    assert!(dir.path().join("fig.svg").exists());
}

#[test]
fn deck_command_errors_and_check_mode() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("up.txt"), "# depth load\n0 0\n1 1\n2 4\n").unwrap();
    std::fs::write(dir.path().join("in.bad"), "units nano\nanalyze up.txt\n").unwrap();
    let o = bin()
        .current_dir(dir.path())
        .args(["-in", "in.bad", "-log", "none"])
        .output()
        .unwrap();
    let (out, err) = text(&o);
    assert_ne!(o.status.code(), Some(0), "{out}");
    assert!(
        format!("{out}{err}").contains("analyze: the curve has no unloading branch"),
        "{out}\n{err}"
    );
    assert!(!dir.path().join("up.svg").exists());
    std::fs::write(
        dir.path().join("in.kw"),
        "units nano\nanalyze up.txt fit 0.5\n",
    )
    .unwrap();
    let o = bin()
        .current_dir(dir.path())
        .args(["-in", "in.kw", "-log", "none"])
        .output()
        .unwrap();
    let all = format!("{}{}", text(&o).0, text(&o).1);
    assert!(all.contains("in.kw:2:16") && all.contains("range"), "{all}");
    // -check validates without reading the (not yet written) curve.
    std::fs::write(
        dir.path().join("in.chk"),
        "units nano\nanalyze later.txt\nprint \"M ${analyze_M}\"\n",
    )
    .unwrap();
    let o = bin()
        .current_dir(dir.path())
        .args(["-in", "in.chk", "-log", "none", "-check"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{:?}", text(&o));
}

#[test]
fn the_plot_reads_at_a_glance_nn_three_digits_and_the_fit_range() {
    let dir = tempfile::tempdir().unwrap();
    let (t, m, h) = synthetic();
    std::fs::write(dir.path().join("curve.txt"), t).unwrap();
    let o = bin()
        .current_dir(dir.path())
        .args(["analyze", "curve.txt", "--fit-range", "0.5", "1.0"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{:?}", text(&o));
    let svg = std::fs::read_to_string(dir.path().join("curve.svg")).unwrap();
    // P_max = 5000 pN: the axis is in nN, its ticks under four digits
    assert!(svg.contains("indentation load P (nN)"), "{svg}");
    // %.3g for values in [1e-3, 1e3): three significant digits, trailing zeros dropped
    let sig3 = |v: f64| {
        let e = v.abs().log10().floor() as i32;
        let s = format!("{:.*}", (2 - e).max(0) as usize, v);
        match s.contains('.') {
            true => s.trim_end_matches('0').trim_end_matches('.').to_string(),
            false => s,
        }
    };
    let title = format!("M = {} GPa, H = {} GPa", sig3(m), sig3(h));
    assert!(svg.contains(&title), "{title} not in the title");
    assert!(
        svg.contains("fit 0.5-1 P_max: m = 1.5, h_p = 18 nm"),
        "{svg}"
    );
}
