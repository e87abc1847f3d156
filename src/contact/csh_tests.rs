//! Closed-form checks of the C-S-H contact law extensions (report 2.5.2-2.5.5): the contact gap
//! offset, static/dynamic friction with its sliding state machine, and the capped rolling
//! torsion spring. Material of the report in SI: d = 5 nm, E = 57 GPa, nu = 0.25, g0 = 0.45 nm.

use super::lmp_tests::{granular, words};
use super::*;

const R: f64 = 2.5e-9;
const E: f64 = 57e9;
const NU: f64 = 0.25;
const G0: f64 = 0.45e-9;
const MASS: f64 = 1.704_314_014_572_46e-22;

fn estar() -> f64 {
    E / (2.0 * (1.0 - NU * NU))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Two spheres on the x axis, surface gap `gap` (centre distance 2R + gap); sphere i at +x.
fn at_gap(gap: f64) -> Contact {
    Contact {
        dx: Vec3::new(2.0 * R + gap, 0.0, 0.0),
        ri: R,
        rj: R,
        meff: MASS / 2.0,
        dt: 1e-12,
        history_update: true,
        ..Default::default()
    }
}

fn hertz(model: &str) -> ContactModel {
    granular(&format!("hertz/material {E} 0 {NU} {model}"))
}

#[test]
fn hertz_with_contact_gap_closed_form() {
    let m = hertz(&format!(
        "tangential mindlin/static NULL 0 0.8 0.7 contact_gap {G0}"
    ));
    let rstar = R / 2.0;
    let mut h = vec![0.0; m.history_size()];
    for gap in [0.44e-9, 0.3e-9, 0.1e-9, 0.0, -0.05e-9] {
        let out = m.compute(&at_gap(gap), &mut h);
        let overlap = G0 - gap;
        let expect = 4.0 / 3.0 * estar() * rstar.sqrt() * overlap.powf(1.5);
        assert!(out.touching, "gap {gap}");
        assert!((out.overlap - overlap).abs() < 1e-15 * 3.0 * R);
        assert!(
            rel(out.f.x, expect) < 1e-15 * 2.0 * R / overlap + 1e-13,
            "gap {gap}: {} vs {expect}",
            out.f.x
        );
    }
    // beyond g0: apart, history cleared
    h.iter_mut().for_each(|x| *x = 1.0);
    let out = m.compute(&at_gap(0.46e-9), &mut h);
    assert!(!out.touching && out.f == Vec3::ZERO && h.iter().all(|&x| x == 0.0));
    // the neighbor cutoff and the wall reach include the gap
    assert_eq!(m.interaction_distance(R, R), 2.0 * R + G0);
    assert_eq!(m.neighbor_cutoff(R, R), 2.0 * R + G0);
    assert_eq!(m.interaction_distance(R, 0.0), R + G0);
    // wall: R* = R, overlap = R + g0 - distance
    for gap in [0.4e-9, 0.1e-9] {
        let c = Contact {
            dx: Vec3::new(0.0, 0.0, R + gap),
            ri: R,
            rj: 0.0,
            meff: MASS,
            dt: 1e-12,
            history_update: true,
            ..Default::default()
        };
        let out = m.compute_wall(&c, &mut h);
        let expect = 4.0 / 3.0 * estar() * R.sqrt() * (G0 - gap).powf(1.5);
        assert!(rel(out.f.z, expect) < 1e-12, "wall gap {gap}");
    }
    let c = Contact {
        dx: Vec3::new(0.0, 0.0, R + 0.46e-9),
        ri: R,
        meff: MASS,
        ..Default::default()
    };
    assert!(!m.compute_wall(&c, &mut h).touching);
}

/// With a gap, the contact point sits half the gap beyond each surface: the contact-point
/// velocity uses R + g0/2 and the torque lever R + g0/2 - h/2.
#[test]
fn contact_gap_moves_the_contact_point() {
    let kt = 20.0;
    let m = hertz(&format!(
        "tangential linear_history {kt} 0 10 contact_gap {G0}"
    ));
    let mut h = vec![0.0; m.history_size()];
    let gap = 0.2e-9;
    let overlap = G0 - gap;
    let mut c = at_gap(gap);
    let w = 1e8;
    c.omegai = Vec3::new(0.0, 0.0, w);
    let out = m.compute(&c, &mut h);
    // vtr = -(w (R + g0/2) z) x n = -w (R + g0/2) y
    let slip = -w * (R + 0.5 * G0) * c.dt;
    assert!(rel(h[1], slip) < 1e-14, "{} vs {slip}", h[1]);
    assert!(rel(out.f.y, -kt * slip) < 1e-14);
    let lever = R + 0.5 * G0 - 0.5 * overlap;
    assert!(rel(out.torque_i.z, -lever * out.f.y) < 1e-13);
    assert!(rel(out.torque_j.z, -lever * out.f.y) < 1e-13);
    // a wall: lever R + g0/2
    let mut hw = vec![0.0; m.history_size()];
    let cw = Contact {
        dx: Vec3::new(0.0, 0.0, R + gap),
        ri: R,
        meff: MASS,
        vi: Vec3::new(1.0, 0.0, 0.0),
        dt: 1e-12,
        history_update: true,
        ..Default::default()
    };
    let out = m.compute_wall(&cw, &mut hw);
    assert!(rel(out.f.x, -kt * 1e-12) < 1e-14);
    assert!(rel(out.torque_i.y, -(R + 0.5 * G0) * out.f.x) < 1e-14);
}

/// Report 2.5.4, no damping, fixed overlap (so Fn and K are constant, for the Mindlin K = 8 G* a
/// too): a prescribed tangential displacement of 0.13 Fn/K per step forward, then back, then
/// still, then forward again.
/// mu_s = 0.8, mu_d = 0.7; the expected trace (force on i along y, in units of Fn) is worked
/// out by hand from the rules: stick while the trial force |F| <= 0.8 (or <= 0.7 once sliding),
/// slide at 0.7.
#[test]
fn static_dynamic_switch_force_trace() {
    let (kn, delta) = (1000.0, 1e-10_f64);
    let rstar: f64 = R / 2.0;
    let gstar = E / (4.0 * (2.0 - NU) * (1.0 + NU));
    let models = [
        (
            format!("hooke {kn} 0 damping velocity tangential linear_history/static 1 0 0.8 0.7"),
            kn * delta,
            1.0,
        ),
        (
            format!("hertz/material {E} 0 {NU} tangential mindlin/static NULL 0 0.8 0.7"),
            4.0 / 3.0 * estar() * rstar.sqrt() * delta.powf(1.5),
            8.0 * gstar * (rstar * delta).sqrt(),
        ),
    ];
    for (words, fnorm, kt) in models {
        static_dynamic_trace(&granular(&words), delta, fnorm, kt);
    }
}

fn static_dynamic_trace(m: &ContactModel, delta: f64, fnorm: f64, kt: f64) {
    let mut h = vec![0.0; m.history_size()];
    assert_eq!(h.len(), 4);
    let du = 0.13 * fnorm / kt;
    let mut c = at_gap(-delta);
    c.dt = 1.0;
    let (fwd, back, still) = (du, -du, 0.0);
    #[rustfmt::skip]
    let trace: &[(f64, f64, bool)] = &[
        // (velocity, expected fy/Fn, sliding after the step)
        (fwd, -0.13, false), (fwd, -0.26, false), (fwd, -0.39, false), (fwd, -0.52, false),
        (fwd, -0.65, false), (fwd, -0.78, false),
        (fwd, -0.70, true),  // trial -0.91 beyond mu_s: slides, at mu_d
        (fwd, -0.70, true),  // trial -0.83 above mu_d: keeps sliding
        (back, -0.57, false), // trial -0.57 below mu_d: sticks again
        (back, -0.44, false), (back, -0.31, false), (back, -0.18, false), (back, -0.05, false),
        (back, 0.08, false), (back, 0.21, false), (back, 0.34, false), (back, 0.47, false),
        (back, 0.60, false),
        (back, 0.73, false), // above mu_d but sticking: only mu_s starts a slide
        (back, 0.70, true),  // trial 0.86: slides
        (still, 0.70, true),
        (fwd, 0.57, false),
    ];
    for (k, &(v, expect, sliding)) in trace.iter().enumerate() {
        c.vi = Vec3::new(0.0, v, 0.0);
        let out = m.compute(&c, &mut h);
        assert!(
            (out.f.y / fnorm - expect).abs() < 1e-11,
            "{m:?} step {k}: fy/Fn {} expected {expect}",
            out.f.y / fnorm
        );
        assert!(rel(out.f.x, fnorm) < 1e-12);
        if v != 0.0 {
            assert_eq!(h[3] != 0.0, sliding, "step {k}: sliding flag");
        }
    }
    // separation resets the state
    m.compute(&at_gap(1e-10), &mut h);
    assert_eq!(h, vec![0.0; 4]);
}

/// With mu_s = mu_d the `/static` models are LAMMPS's linear_history / mindlin, bit for bit,
/// along a path that sticks, slides and reverses, with damping on.
#[test]
fn static_with_equal_coefficients_is_lammps_exactly() {
    for (ext, lmp) in [
        ("mindlin/static NULL 0.5 0.3 0.3", "mindlin NULL 0.5 0.3"),
        (
            "linear_history/static 20 0.5 0.3 0.3",
            "linear_history 20 0.5 0.3",
        ),
    ] {
        let a = granular(&format!(
            "hertz/material {E} 0.4 {NU} damping tsuji tangential {ext}"
        ));
        let b = granular(&format!(
            "hertz/material {E} 0.4 {NU} damping tsuji tangential {lmp}"
        ));
        let (mut ha, mut hb) = (vec![0.0; 4], vec![0.0; 3]);
        let mut slid = 0;
        for k in 0..3000 {
            let t = k as f64 * 1e-12;
            let mut c = at_gap(-1e-10 - 2e-11 * (t / 3e-10).sin());
            c.dx.y = 1e-11 * (t / 5e-10).cos();
            c.vi = Vec3::new(
                -2e-11 / 3e-10 * (t / 3e-10).cos(),
                3.0 * (t / 2e-10).cos(),
                0.3,
            );
            c.omegaj = Vec3::new(1e7, -2e8 * (t / 4e-10).sin(), 1e8);
            let (fa, fb) = (a.compute(&c, &mut ha), b.compute(&c, &mut hb));
            assert_eq!(fa.f, fb.f, "{ext} step {k}");
            assert_eq!((fa.torque_i, fa.torque_j), (fb.torque_i, fb.torque_j));
            assert_eq!(&ha[..3], &hb[..]);
            slid += (ha[3] != 0.0) as usize;
        }
        assert!(
            slid > 100 && slid < 2900,
            "{ext}: path must stick and slide ({slid})"
        );
    }
}

/// Report eq 19-20: M = K_M theta_r before the cap, |M| = f_R d Fn at the cap (d = centre
/// distance), elastic unloading on reversal, opposite torques on i and j, no force.
#[test]
fn rolling_csh_spring_and_cap() {
    let (k_m, f_r) = (1e-18, 0.02);
    let m = hertz(&format!(
        "tangential mindlin NULL 0 0.5 rolling csh {k_m} 0 {f_r} contact_gap {G0}"
    ));
    let plain = hertz(&format!("tangential mindlin NULL 0 0.5 contact_gap {G0}"));
    let mut h = vec![0.0; m.history_size()];
    let gap = 0.35e-9;
    let mut c = at_gap(gap);
    // counter-rotation about z: the rims move together, vtr = 0, pure rolling at 2w
    let w = 1e8;
    c.omegai = Vec3::new(0.0, 0.0, w);
    c.omegaj = Vec3::new(0.0, 0.0, -w);
    let fnorm = plain.compute(&c, &mut [0.0; 3]).f.x;
    let mmax = f_r * (2.0 * R + gap) * fnorm;
    let mut capped_at = None;
    for k in 1..=2000 {
        let out = m.compute(&c, &mut h);
        assert_eq!(out.f, Vec3::new(fnorm, 0.0, 0.0));
        assert_eq!(out.torque_i, -out.torque_j);
        let spring = k_m * 2.0 * w * c.dt * k as f64;
        if spring < mmax {
            assert!(rel(-out.torque_i.z, spring) < 1e-12, "step {k}");
        } else {
            assert!(rel(-out.torque_i.z, mmax) < 1e-13, "step {k} capped");
            capped_at.get_or_insert(k);
        }
    }
    assert!(capped_at.is_some());
    // reversal: unloads by K_M dtheta from the cap
    c.omegai = -c.omegai;
    c.omegaj = -c.omegaj;
    let out = m.compute(&c, &mut h);
    assert!(rel(-out.torque_i.z, mmax - k_m * 2.0 * w * c.dt) < 1e-12);
    // the setup pass (no history update) does not turn the spring
    let mut c0 = c;
    c0.history_update = false;
    let before = h.clone();
    m.compute(&c0, &mut h);
    assert_eq!(h, before);
}

/// Damping of the rolling spring, and the wall: d = twice the distance to the wall (the
/// particle's mirror image).
#[test]
fn rolling_csh_damping_and_wall_cap() {
    let (k_m, gamma, f_r) = (1e-17, 1e-27, 0.05);
    let m = hertz(&format!(
        "tangential linear_history 0 0 0.5 rolling csh {k_m} {gamma} {f_r}"
    ));
    let mut h = vec![0.0; m.history_size()];
    let z = R - 1e-10;
    let w = 1e8;
    let c = Contact {
        dx: Vec3::new(0.0, 0.0, z),
        ri: R,
        meff: MASS,
        omegai: Vec3::new(w, 0.0, 0.0),
        dt: 1e-12,
        history_update: true,
        ..Default::default()
    };
    let out = m.compute_wall(&c, &mut h);
    let fnorm = out.f.z;
    assert!(rel(fnorm, 4.0 / 3.0 * estar() * R.sqrt() * 1e-15) < 1e-9);
    assert!(rel(-out.torque_i.x, k_m * w * c.dt + gamma * w) < 1e-12);
    for _ in 0..5000 {
        m.compute_wall(&c, &mut h);
    }
    let out = m.compute_wall(&c, &mut h);
    assert!(rel(-out.torque_i.x, f_r * 2.0 * z * fnorm) < 1e-12);
    assert_eq!(out.ft, 0.0);
}

/// The documented mapping onto LAMMPS sds at fixed overlap: k_roll = K_M/R*^2,
/// gamma_roll = gamma_M/R*^2, mu_roll = f_R d/R* give the same torques.
#[test]
fn rolling_csh_maps_onto_sds_at_fixed_overlap() {
    let (k_m, gamma, f_r) = (2e-18, 3e-28, 0.03);
    let delta = 1e-10;
    let rstar = R / 2.0;
    let d = 2.0 * R - delta;
    let csh = hertz(&format!(
        "tangential mindlin NULL 0.3 0.5 rolling csh {k_m} {gamma} {f_r}"
    ));
    let sds = hertz(&format!(
        "tangential mindlin NULL 0.3 0.5 rolling sds {} {} {}",
        k_m / (rstar * rstar),
        gamma / (rstar * rstar),
        f_r * d / rstar
    ));
    let (mut ha, mut hb) = (vec![0.0; 6], vec![0.0; 6]);
    let mut c = at_gap(-delta);
    let mut worst: f64 = 0.0;
    let mut peak: f64 = 0.0;
    for k in 0..4000 {
        let t = k as f64 * 1e-12;
        c.omegai = Vec3::new(3e7, 1e8 * (t / 6e-10).sin(), 2e8 * (t / 9e-10).cos());
        let (a, b) = (csh.compute(&c, &mut ha), sds.compute(&c, &mut hb));
        worst = worst.max((a.torque_i - b.torque_i).norm());
        peak = peak.max(b.torque_i.norm());
    }
    assert!(worst < 1e-12 * peak, "csh vs sds: {:e}", worst / peak);
}

#[test]
fn csh_law_parsing_layout_and_mixing() {
    let a = hertz(&format!(
        "tangential mindlin/static NULL 0 0.8 0.7 rolling csh 1e-18 0 0.1 contact_gap {G0}"
    ));
    let Law::Granular(g) = &a.law else { panic!() };
    assert_eq!(
        (g.layout.tangential_len, g.layout.rolling, g.layout.size),
        (4, 4, 7)
    );
    assert_eq!(
        (g.tangential.mu, g.tangential.mu_d, g.normal.gap),
        (0.8, 0.7, G0)
    );
    // a plain model keeps mu_d = mu and no gap
    let p = hertz("tangential mindlin NULL 0 0.5");
    let Law::Granular(gp) = &p.law else { panic!() };
    assert_eq!((gp.tangential.mu_d, gp.normal.gap), (0.5, 0.0));
    // mixing: each surface carries half the gap; geometric means otherwise
    let b = hertz("tangential mindlin/static NULL 0 0.2 0.05 rolling csh 4e-18 0 0.4");
    let Law::Granular(gm) = &ContactModel::mix(&a, &b).unwrap().law else {
        panic!()
    };
    assert_eq!(gm.normal.gap, 0.5 * G0);
    assert!(rel(gm.tangential.mu_d, (0.7_f64 * 0.05).sqrt()) < 1e-15);
    let Rolling::Csh { k_m, gamma, f_r } = gm.rolling else {
        panic!("{:?}", gm.rolling)
    };
    assert!(rel(k_m, 2e-18) < 1e-15 && gamma == 0.0 && rel(f_r, 0.2) < 1e-15);
    assert!(ContactModel::mix(&a, &p).is_err());

    let err = |s: &str| {
        let cmd = words(&format!("pair_coeff hertz/material {E} 0 {NU} {s}"));
        ContactModel::parse_granular(&mut cmd.args())
            .unwrap_err()
            .msg
    };
    assert!(err("tangential mindlin/static NULL 0 0.7 0.8").contains("exceeds the static"));
    assert!(err("tangential mindlin/static NULL 0 0.7").contains("dynamic friction"));
    assert!(err("tangential linear_history/static NULL 0 0.8 0.7").contains("NULL"));
    assert!(err("tangential mindlin NULL 0 0.5 contact_gap -1").contains("g0"));
    assert!(err("tangential mindlin NULL 0 0.5 rolling csh 0 0 0.1").contains("K_M"));
    assert!(err("tangential mindlin NULL 0 0.5 rolling bogus").contains("csh"));
    assert!(err("tangential bogus 1 0 0").contains("mindlin/static"));
}
