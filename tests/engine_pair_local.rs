//! compute pair/local + compute property/local + dump local against lmp 29Sep2021
//! (reference/engine_pair_local.in), for several pair granular laws. Rows are matched by
//! (patom1, patom2) because lmp orders them by bins; every frame must list the same pairs, the
//! non-row lines must be byte-identical, and every value must agree to 1e-12 of the largest
//! magnitude of its column in that frame (step 0 agrees bit for bit; later frames carry the
//! trajectories' rounding, ~1e-14).
//!
//! One tie is allowed: p9 (twisting torque) is reported by single() only when |M| exceeds the
//! cap, and right after the force loop capped a contact |M| equals the cap up to rounding, so
//! "above" or "not above" is decided by the last bit (lmp and csh-dem rescale the twisting
//! history with differently rounded formulas). Such rows show 0 on one side and +-cap on the
//! other; at most 10 % of the rows of a frame may do so (step 0 of the twist_sds case, where every
//! contact was capped by the setup force call, has 3 of 54).

mod common;
use common::*;
use std::collections::BTreeMap;

const TOL: f64 = 1e-12;

struct LocalFrame {
    /// Every line that is not a row, in order.
    head: Vec<String>,
    cols: Vec<String>,
    rows: BTreeMap<(i64, i64), Vec<f64>>,
}

fn read_local(path: &std::path::Path) -> BTreeMap<i64, LocalFrame> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let lines: Vec<&str> = text.lines().collect();
    let mut out = BTreeMap::new();
    let mut k = 0;
    while k < lines.len() {
        assert_eq!(
            lines[k],
            "ITEM: TIMESTEP",
            "{}: line {}",
            path.display(),
            k + 1
        );
        let step: i64 = lines[k + 1].parse().unwrap();
        let n: usize = lines[k + 3].parse().unwrap();
        let head: Vec<String> = lines[k..k + 9].iter().map(|s| s.to_string()).collect();
        let cols: Vec<String> = lines[k + 8]
            .split_whitespace()
            .skip(2)
            .map(String::from)
            .collect();
        let mut rows = BTreeMap::new();
        for l in &lines[k + 9..k + 9 + n] {
            assert!(l.ends_with(' '), "rows end with a space as lmp writes them");
            let v: Vec<f64> = l.split_whitespace().map(|w| w.parse().unwrap()).collect();
            assert_eq!(v.len(), cols.len());
            rows.insert((v[1] as i64, v[2] as i64), v);
        }
        assert_eq!(rows.len(), n, "duplicate pair in a frame");
        out.insert(step, LocalFrame { head, cols, rows });
        k += 9 + n;
    }
    out
}

fn compare_law(tag: &str, law: &str) {
    let deck = deck("engine_pair_local.in");
    let vars = [("law", law)];
    let l = lmp(
        &deck,
        &vars,
        &out_dir(&format!("engine_pair_local/{tag}/lmp")),
        1,
        "lmp",
    );
    let c = csh_dem(
        &deck,
        &vars,
        &out_dir(&format!("engine_pair_local/{tag}/csh-dem")),
        "csh-dem",
    );
    let a = read_local(&l.file("local.dump"));
    let b = read_local(&c.file("local.dump"));
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "{tag}: dumped steps"
    );
    let mut worst = (0.0f64, String::new());
    let mut contacts = 0;
    for (step, fa) in &a {
        let fb = &b[step];
        assert_eq!(fb.head, fa.head, "{tag} step {step}: header lines differ");
        assert_eq!(
            fb.rows.keys().collect::<Vec<_>>(),
            fa.rows.keys().collect::<Vec<_>>(),
            "{tag} step {step}: different pairs"
        );
        contacts += fa.rows.len();
        let p9 = fa.cols.iter().position(|c| c == "c_pl[15]").unwrap();
        let mut ties = 0;
        for c in 0..fa.cols.len() {
            let scale = fa.rows.values().map(|r| r[c].abs()).fold(0.0, f64::max);
            for (key, ra) in &fa.rows {
                let (x, y) = (ra[c], fb.rows[key][c]);
                if c == p9 && (x == 0.0) != (y == 0.0) {
                    ties += 1;
                    continue;
                }
                let d = if scale > 0.0 {
                    (x - y).abs() / scale
                } else {
                    0.0
                };
                if d > worst.0 {
                    worst = (
                        d,
                        format!(
                            "step {step} pair {key:?} {}: lmp {x} csh-dem {y}",
                            fa.cols[c]
                        ),
                    );
                }
            }
        }
        assert!(
            ties * 10 <= fa.rows.len().max(1),
            "{tag} step {step}: {ties} of {} p9 values differ in being reported",
            fa.rows.len()
        );
    }
    println!(
        "{tag}: {contacts} rows, worst {:.3e} ({})",
        worst.0, worst.1
    );
    assert!(contacts > 100, "{tag}: the deck must produce contacts");
    assert!(
        worst.0 <= TOL,
        "{tag}: worst {:.3e} at {}",
        worst.0,
        worst.1
    );
}

#[test]
fn pair_local_hertz_material_tsuji_mindlin_sds_marshall_matches_lmp() {
    compare_law(
        "hertz_material",
        "hertz/material 57000 0.5 0.25 damping tsuji tangential mindlin NULL 1.0 0.5 rolling sds 640 10 0.1 twisting marshall",
    );
}

#[test]
fn pair_local_jkr_viscoelastic_mindlin_rescale_force_matches_lmp() {
    compare_law(
        "jkr",
        "jkr 57000 0.3 0.25 5 damping viscoelastic tangential mindlin_rescale/force NULL 1.0 0.5 twisting marshall",
    );
}

#[test]
fn pair_local_hooke_nohistory_limit_damping_matches_lmp() {
    compare_law(
        "hooke",
        "hooke 20000 0.5 tangential linear_nohistory 1.0 0.5 limit_damping",
    );
}

#[test]
fn pair_local_hertz_mindlin_force_rolling_matches_lmp() {
    compare_law(
        "hertz",
        "hertz 20000 0.5 damping velocity tangential mindlin/force 8000 1.0 0.4 rolling sds 100 2 0.2",
    );
}

#[test]
fn pair_local_linear_history_twisting_sds_over_cap_matches_lmp() {
    compare_law(
        "twist_sds",
        "hertz/material 57000 0.3 0.25 damping mass_velocity tangential linear_history 5000 0.5 0.3 rolling sds 640 10 0.05 twisting sds 100 5 0.0001",
    );
}

#[test]
fn dump_local_files_match_lmp_byte_for_byte() {
    let deck = deck("engine_dump_local.in");
    let l = lmp(&deck, &[], &out_dir("engine_dump_local/lmp"), 1, "lmp");
    let c = csh_dem(&deck, &[], &out_dir("engine_dump_local/csh-dem"), "csh-dem");
    for f in ["l2.dump", "l3_0.dump", "l3_10.dump", "l3_20.dump"] {
        let a = std::fs::read_to_string(l.file(f)).unwrap_or_else(|e| panic!("lmp {f}: {e}"));
        let b = std::fs::read_to_string(c.file(f)).unwrap_or_else(|e| panic!("csh-dem {f}: {e}"));
        assert!(a.lines().count() >= 9, "{f}: lmp wrote no frame");
        assert_eq!(b, a, "{f} differs from lmp");
    }
    let rows = std::fs::read_to_string(l.file("l2.dump")).unwrap();
    assert!(rows.contains("\n1 2 1 "), "the deck must produce contacts");
}
