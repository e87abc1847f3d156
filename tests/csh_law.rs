//! The C-S-H contact law from a deck (reference/csh_law_friction.in): the report's friction
//! pairs chosen per type pair (pair_coeff I J) and for the indenter wall (fix wall/gran
//! granular), with the 0.45 nm contact gap. Each contact is dragged from sticking into sliding;
//! the dumped forces must show the static/dynamic switch of report 2.5.4 with the right pair of
//! coefficients, and the Hertz force must start at the gap offset (closed form).

mod common;

use common::{csh_dem, deck, out_dir, read_dump, Dump};

const E_STAR: f64 = 57000.0 / (2.0 * (1.0 - 0.25 * 0.25)); // MPa
const R: f64 = 2.5; // nm

/// (normal force, tangential force) on atom `i` from its contact, per frame. `partner`: the
/// other sphere's id, or None for the wall z = 0.
fn forces(dump: &Dump, i: i64, partner: Option<i64>) -> Vec<(f64, f64)> {
    let c = |n: &str| dump.col(n);
    let (x, y, z, fx, fy, fz) = (c("x"), c("y"), c("z"), c("fx"), c("fy"), c("fz"));
    dump.frames
        .iter()
        .map(|fr| {
            let a = &fr.atoms[&i];
            let n = match partner {
                Some(j) => {
                    let b = &fr.atoms[&j];
                    let d = [a[x] - b[x], a[y] - b[y], a[z] - b[z]];
                    let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                    [d[0] / r, d[1] / r, d[2] / r]
                }
                None => [0.0, 0.0, 1.0],
            };
            let f = [a[fx], a[fy], a[fz]];
            let fnorm = f[0] * n[0] + f[1] * n[1] + f[2] * n[2];
            let t = [
                f[0] - fnorm * n[0],
                f[1] - fnorm * n[1],
                f[2] - fnorm * n[2],
            ];
            (fnorm, (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt())
        })
        .collect()
}

#[test]
fn friction_pairs_per_type_pair_and_wall_with_contact_gap() {
    let dir = out_dir("csh_law_friction");
    let run = csh_dem(&deck("csh_law_friction.in"), &[], &dir, "csh-dem");
    let dump = read_dump(&run.file("csh_law_friction.dump"));
    assert!(dump.frames.len() > 900, "{} frames", dump.frames.len());
    let overlap: f64 = 0.45 - 0.3;
    let cases = [
        ("type 1-1", 1, Some(2), R / 2.0, 0.8, 0.7),
        ("type 1-2", 3, Some(4), R / 2.0, 0.3, 0.2),
        ("wall", 5, None, R, 0.3, 0.2),
    ];
    for (name, i, partner, rstar, mu_s, mu_d) in cases {
        let series = forces(&dump, i, partner);
        // Hertz from the gap offset at step 0: 4/3 E* sqrt(R*) (g0 - gap)^1.5
        let hertz = 4.0 / 3.0 * E_STAR * rstar.sqrt() * overlap.powf(1.5);
        let rel0 = (series[0].0 - hertz).abs() / hertz;
        assert!(rel0 < 1e-12, "{name}: Fn {} vs Hertz {hertz}", series[0].0);
        let ratio: Vec<f64> = series.iter().map(|(n, t)| t / n).collect();
        let slide = ratio
            .iter()
            .position(|&q| (q - mu_d).abs() < 1e-9)
            .unwrap_or_else(|| panic!("{name}: never slid at mu_d"));
        let peak = ratio[..slide].iter().cloned().fold(0.0, f64::max);
        let after = ratio[slide..]
            .iter()
            .map(|q| (q - mu_d).abs())
            .fold(0.0, f64::max);
        println!(
            "{name}: Fn(0) rel err {rel0:.2e}; sticking peak Ft/Fn {peak:.6} (mu_s {mu_s}), \
             sliding from frame {slide}, |Ft/Fn - mu_d| <= {after:.2e} (mu_d {mu_d})"
        );
        // sticking went above mu_d and up to mu_s, never beyond: the slide began on the step
        // whose trial force (the last sticking one plus one more increment) passed mu_s Fn
        let step = ratio[slide - 1] - ratio[slide - 2];
        assert!(
            peak > mu_d && peak <= mu_s * (1.0 + 1e-12),
            "{name}: peak {peak}"
        );
        assert!(
            peak + step > mu_s * (1.0 - 1e-9),
            "{name}: slid early, {peak} + {step}"
        );
        // once sliding (constant drag), the force stays at mu_d Fn
        assert!(after < 1e-9, "{name}: {after:e}");
        assert!(
            slide > 50 && slide < ratio.len() - 50,
            "{name}: slide at {slide}"
        );
    }
}
