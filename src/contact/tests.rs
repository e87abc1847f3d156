//! Closed-form checks, one per law. Material of the report: d = 5 nm, E = 57 GPa, nu = 0.25.

use super::lmp_tests::{granular, words};
use super::*;

const R: f64 = 2.5e-9;
const E: f64 = 57e9;
const NU: f64 = 0.25;
const MASS: f64 = 1.704_314_014_572_46e-22;

fn estar() -> f64 {
    E / (2.0 * (1.0 - NU * NU))
}
fn gstar() -> f64 {
    E / (4.0 * (2.0 - NU) * (1.0 + NU))
}

/// Two spheres on the x axis with overlap `delta`; sphere i at +x.
fn pair(delta: f64) -> Contact {
    Contact {
        dx: Vec3::new(2.0 * R - delta, 0.0, 0.0),
        ri: R,
        rj: R,
        meff: MASS / 2.0,
        dt: 1e-12,
        history_update: true,
        ..Default::default()
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn hertz_force_closed_form() {
    let m = granular(&format!(
        "hertz/material {E} 0 {NU} tangential mindlin NULL 0 0.5"
    ));
    let rstar = R / 2.0;
    for delta in [1e-12, 1e-11, 1e-10, 3e-10] {
        let out = m.compute(&pair(delta), &mut [0.0; 3]);
        let expect = 4.0 / 3.0 * estar() * rstar.sqrt() * delta.powf(1.5);
        assert!(out.touching);
        // delta = 2R - r loses digits to cancellation at tiny overlaps
        assert!(
            rel(out.f.x, expect) < 1e-15 * 2.0 * R / delta + 1e-13,
            "delta {delta}: {} vs {expect}",
            out.f.x
        );
        assert_eq!(out.f.y, 0.0);
    }
    // apart: no force, history zeroed
    let mut h = [1.0; 3];
    let out = m.compute(&pair(-1e-12), &mut h);
    assert!(!out.touching && out.f == Vec3::ZERO && h == [0.0; 3]);
}

#[test]
fn hertz_wall_uses_particle_radius() {
    let m = granular(&format!(
        "hertz/material {E} 0 {NU} tangential mindlin NULL 0 0.5"
    ));
    let delta = 1e-10;
    let c = Contact {
        dx: Vec3::new(0.0, 0.0, R - delta),
        ri: R,
        rj: 0.0,
        meff: MASS,
        dt: 1e-12,
        ..Default::default()
    };
    let out = m.compute_wall(&c, &mut [0.0; 3]);
    let expect = 4.0 / 3.0 * estar() * R.sqrt() * delta.powf(1.5);
    assert!(rel(out.f.z, expect) < 1e-13);
}

#[test]
fn hooke_force_and_velocity_damping() {
    let m = granular("hooke 1000 1e-9 damping velocity tangential linear_nohistory 0 0");
    let mut c = pair(1e-10);
    c.vi = Vec3::new(-0.5, 0.0, 0.0); // approaching: vn = -0.5
    let out = m.compute(&c, &mut []);
    assert!(rel(out.f.x, 1000.0 * 1e-10 + 1e-9 * 0.5) < 1e-14);
}

#[test]
fn tsuji_coefficient_is_the_polynomial() {
    assert!(rel(tsuji_alpha(0.36665), 0.48177) < 1e-4); // REFERENCE-NOTES mapping
}

#[test]
fn mindlin_stiffness_is_8_gstar_a() {
    let m = granular(&format!(
        "hertz/material {E} 0 {NU} tangential mindlin NULL 0 10"
    ));
    let delta = 1e-10;
    let a = (delta * R / 2.0).sqrt();
    let mut h = [0.0; 3];
    let mut c = pair(delta);
    c.vi = Vec3::new(0.0, 1e-3, 0.0); // slide: history grows by v dt
    let out = m.compute(&c, &mut h);
    let disp = 1e-3 * c.dt;
    assert!(rel(h[1], disp) < 1e-14);
    assert!(
        rel(-out.f.y, 8.0 * gstar() * a * disp) < 1e-12,
        "{} vs {}",
        -out.f.y,
        8.0 * gstar() * a * disp
    );
    // torque on each sphere: lever r - delta/2, direction -n x fs
    let lever = R - delta / 2.0;
    assert!(rel(out.torque_i.z, -lever * out.f.y) < 1e-12);
    assert!(rel(out.torque_j.z, -lever * out.f.y) < 1e-12);
}

#[test]
fn coulomb_cap_during_sliding_and_history_rescale() {
    for tang in [
        "mindlin NULL 0 0.3",
        "linear_history 20 0 0.3",
        "mindlin/force NULL 0 0.3",
    ] {
        let m = granular(&format!("hertz/material {E} 0 {NU} tangential {tang}"));
        let mut h = [0.0; 3];
        let mut c = pair(1e-10);
        c.vi = Vec3::new(0.0, 2.0, 0.0);
        let mut slid = false;
        for _ in 0..500 {
            let out = m.compute(&c, &mut h);
            let cap = 0.3 * out.fn_;
            assert!(
                out.ft <= cap * (1.0 + 1e-14),
                "{tang}: ft {} > {cap}",
                out.ft
            );
            if (out.ft - cap).abs() < 1e-12 * cap {
                slid = true;
                // the spring is rescaled so that it alone gives the cap
                let stored = match &m.law {
                    Law::Granular(g) if g.tangential.kind.stores_force() => h[1].abs(),
                    Law::Granular(g) => {
                        let kt = if g.tangential.kind.is_mindlin() {
                            g.tangential.kt * (1e-10 * R / 2.0_f64).sqrt()
                        } else {
                            g.tangential.kt
                        };
                        kt * h[1].abs()
                    }
                    _ => unreachable!(),
                };
                assert!(rel(stored, cap) < 1e-12, "{tang}");
            }
        }
        assert!(slid, "{tang} never reached the Coulomb cap");
        // reversal: the force leaves the cap at once (elastic unloading)
        c.vi = -c.vi;
        let out = m.compute(&c, &mut h);
        assert!(out.ft < 0.3 * out.fn_ * 0.999, "{tang}");
    }
}

#[test]
fn sds_rolling_stiffness_and_cap() {
    let (k, mu) = (2.0, 0.1);
    let m = granular(&format!(
        "hertz/material {E} 0 {NU} tangential mindlin NULL 0 0 rolling sds {k} 0 {mu}"
    ));
    let mut h = vec![0.0; m.history_size()];
    let mut c = pair(1e-10);
    // counter-rotation about z: pure rolling (vtr = 0 because the rims move together)
    c.omegai = Vec3::new(0.0, 0.0, 1e8);
    c.omegaj = Vec3::new(0.0, 0.0, -1e8);
    let reff = R / 2.0;
    let out = m.compute(&c, &mut h);
    let roll = reff * 2e8 * c.dt; // |vrl| dt
                                  // torque = Reff * |n x fr| = Reff * k * roll
    assert!(rel(out.torque_i.norm(), reff * k * roll) < 1e-12);
    assert!(out.ft == 0.0);
    for _ in 0..5000 {
        let out = m.compute(&c, &mut h);
        assert!(out.torque_i.norm() <= reff * mu * out.fn_ * (1.0 + 1e-13));
    }
    let out = m.compute(&c, &mut h);
    assert!(
        rel(out.torque_i.norm(), reff * mu * out.fn_) < 1e-12,
        "cap not reached"
    );
    // i and j get opposite rolling torques
    assert!((out.torque_i + out.torque_j).norm() < 1e-12 * out.torque_i.norm());
}

#[test]
fn twisting_sds_stiffness_cap_and_marshall() {
    let (k, mu) = (2e-18, 1e-10);
    let m = granular(&format!(
        "hertz/material {E} 0 {NU} tangential mindlin NULL 0 0 twisting sds {k} 0 {mu}"
    ));
    let mut h = vec![0.0; m.history_size()];
    let mut c = pair(1e-10);
    c.omegai = Vec3::new(1e8, 0.0, 0.0); // spin about the normal
    let out = m.compute(&c, &mut h);
    assert!(rel(out.torque_i.x, -k * 1e8 * c.dt) < 1e-12);
    for _ in 0..2000 {
        m.compute(&c, &mut h);
    }
    let out = m.compute(&c, &mut h);
    assert!(rel(out.torque_i.x, -mu * out.fn_) < 1e-12);
    // Marshall: k = 0.5 kt a^2 with kt = 8 G* a
    let mm = granular(&format!(
        "hertz/material {E} 0 {NU} tangential mindlin NULL 0 10 twisting marshall"
    ));
    let mut h = vec![0.0; mm.history_size()];
    let out = mm.compute(&c, &mut h);
    let a = (1e-10 * R / 2.0_f64).sqrt();
    assert!(
        rel(
            out.torque_i.x,
            -0.5 * 8.0 * gstar() * a * a * a * 1e8 * c.dt
        ) < 1e-12
    );
}

/// Velocity Verlet of two spheres colliding head-on, returning (e, energy drift).
fn collide(model: &ContactModel, v0: f64, dt: f64) -> (f64, f64) {
    let (mut x1, mut x2) = (0.0_f64, 2.0 * R + 1e-11);
    let (mut v1, mut v2) = (0.0, -v0);
    let mut h = vec![0.0; model.history_size()];
    let force = |x1: f64, x2: f64, v1: f64, v2: f64, h: &mut [f64]| {
        let c = Contact {
            dx: Vec3::new(x1 - x2, 0.0, 0.0),
            ri: R,
            rj: R,
            meff: MASS / 2.0,
            vi: Vec3::new(v1, 0.0, 0.0),
            vj: Vec3::new(v2, 0.0, 0.0),
            dt,
            history_update: true,
            ..Default::default()
        };
        model.compute(&c, h).f.x
    };
    let mut f = force(x1, x2, v1, v2, &mut h);
    let e0 = 0.5 * MASS * (v1 * v1 + v2 * v2);
    let mut max_drift: f64 = 0.0;
    for _ in 0..200_000 {
        v1 += 0.5 * dt * f / MASS;
        v2 -= 0.5 * dt * f / MASS;
        x1 += dt * v1;
        x2 += dt * v2;
        f = force(x1, x2, v1, v2, &mut h);
        v1 += 0.5 * dt * f / MASS;
        v2 -= 0.5 * dt * f / MASS;
        // elastic energy of Hertz: 8/15 E* sqrt(R*) d^2.5
        let d = (2.0 * R - (x2 - x1)).max(0.0);
        let pe = 8.0 / 15.0 * estar() * (R / 2.0).sqrt() * d.powf(2.5);
        let e = 0.5 * MASS * (v1 * v1 + v2 * v2) + pe;
        max_drift = max_drift.max((e - e0).abs() / e0);
        if x2 - x1 > 2.0 * R + 2e-11 && v2 - v1 > 0.0 {
            break;
        }
    }
    ((v2 - v1) / v0, max_drift)
}

#[test]
fn energy_conservation_undamped_head_on() {
    let m = granular(&format!(
        "hertz/material {E} 0 {NU} tangential mindlin NULL 0 0.5"
    ));
    let (e, drift) = collide(&m, 1.0, 1e-14);
    assert!((e - 1.0).abs() < 1e-6, "restitution {e}");
    assert!(drift < 1e-4, "energy drift {drift}");
}

/// Tsuji damping on Hertz gives a speed-independent restitution e(alpha), with
/// alpha = sqrt(5) beta, beta = -ln e / sqrt(ln^2 e + pi^2) (the LIGGGHTS mapping). Note that
/// the LAMMPS 2021 coefficient is NOT e: its polynomial turns 0.5 into alpha = 0.3407, e = 0.616;
/// e = 0.5 needs the coefficient 0.36665 (REFERENCE-NOTES).
#[test]
fn tsuji_restitution_coefficient() {
    for (coeff, lammps_e) in [(0.36665, 0.5), (0.5, 0.616), (0.8, 0.853)] {
        let alpha = tsuji_alpha(coeff);
        let beta = alpha / 5.0_f64.sqrt();
        let e_closed = (-std::f64::consts::PI * beta / (1.0 - beta * beta).sqrt()).exp();
        let m = granular(&format!(
            "hertz/material {E} {coeff} {NU} damping tsuji tangential mindlin NULL 0 0.5"
        ));
        for v0 in [0.1, 1.0] {
            let (e, _) = collide(&m, v0, 1e-14);
            assert!(
                (e - e_closed).abs() < 1e-3 * e_closed,
                "e {e} vs {e_closed} (coeff {coeff}, v0 {v0})"
            );
            assert!((e - lammps_e).abs() < 1e-3, "coeff {coeff}: e {e}");
        }
    }
}

#[test]
fn mixing_e_star_g_star_and_geometric_means() {
    let m1 = granular("hertz/material 57e9 0.3 0.25 damping tsuji tangential mindlin NULL 0.9 0.5 rolling sds 2 0 0.1");
    let m2 = granular("hertz/material 30e9 0.6 0.3 damping tsuji tangential mindlin NULL 0.4 0.2 rolling sds 8 0 0.4");
    let mix = ContactModel::mix(&m1, &m2).unwrap();
    let Law::Granular(g) = &mix.law else { panic!() };
    let es = 1.0 / ((1.0 - 0.0625) / 57e9 + (1.0 - 0.09) / 30e9);
    let gs = 1.0 / (2.0 * 1.75 * 1.25 / 57e9 + 2.0 * 1.7 * 1.3 / 30e9);
    assert!(rel(g.normal.k, 4.0 / 3.0 * es) < 1e-14);
    assert!(rel(g.tangential.kt, 8.0 * gs) < 1e-14);
    assert!(rel(g.tangential.mu, (0.5_f64 * 0.2).sqrt()) < 1e-14);
    assert!(
        rel(
            g.damping.coeff,
            (tsuji_alpha(0.3) * tsuji_alpha(0.6)).sqrt()
        ) < 1e-14
    );
    assert_eq!(
        g.rolling,
        Rolling::Sds {
            k: 4.0,
            gamma: 0.0,
            mu: 0.2
        }
    );
    // different forms cannot be mixed
    let m3 = granular("hooke 1000 0 tangential linear_history 10 0 0.5");
    assert!(ContactModel::mix(&m1, &m3).is_err());
}

#[test]
fn history_layout_and_sizes() {
    let m = granular(&format!(
        "hertz/material {E} 0 {NU} tangential mindlin_rescale NULL 0 0.5 rolling sds 1 0 0.1 twisting marshall"
    ));
    let Law::Granular(g) = &m.law else { panic!() };
    assert_eq!(
        (
            g.layout.tangential_len,
            g.layout.rolling,
            g.layout.twisting,
            g.layout.size
        ),
        (4, 4, 7, 8)
    );
    assert_eq!(
        granular("hooke 1 0 tangential linear_nohistory 0 0.5").history_size(),
        0
    );
    let jkr = granular(&format!(
        "jkr {E} 0 {NU} 0.05 tangential mindlin NULL 0 0.5"
    ));
    assert_eq!(jkr.history_size(), 4);
    // JKR: contact survives beyond touching once made
    assert!(jkr.interaction_distance(R, R) > 2.0 * R);
}

#[test]
fn jkr_pulloff_hysteresis() {
    let m = granular(&format!(
        "jkr {E} 0 {NU} 0.05 tangential mindlin NULL 0 0.5"
    ));
    let mut h = vec![0.0; m.history_size()];
    let gap = 0.5 * (m.interaction_distance(R, R) - 2.0 * R);
    // approaching from outside: no contact at a small positive gap
    assert!(!m.compute(&pair(-gap), &mut h).touching);
    assert!(m.compute(&pair(1e-11), &mut h).touching);
    // once touching, it holds on (attractive) at the same gap
    let out = m.compute(&pair(-gap), &mut h);
    assert!(out.touching && out.f.x < 0.0);
    assert!(!m.compute(&pair(-3.0 * gap), &mut h).touching);
}

#[test]
fn limit_damping_forbids_attraction() {
    let m = granular(&format!(
        "hertz/material {E} 0.9 {NU} damping tsuji tangential mindlin NULL 0 0.5 limit_damping"
    ));
    let mut c = pair(1e-12);
    c.vi = Vec3::new(5.0, 0.0, 0.0); // separating fast: damping would pull
    assert_eq!(m.compute(&c, &mut [0.0; 3]).f.x, 0.0);
}

#[test]
fn parse_errors_name_the_problem() {
    let err = |s: &str| {
        let cmd = words(&format!("pair_coeff {s}"));
        ContactModel::parse_granular(&mut cmd.args())
            .unwrap_err()
            .msg
    };
    assert!(err("hertz/material 57e9 0 0.25").contains("tangential"));
    assert!(err("hertz 1 0 tangential mindlin NULL 0 0.5").contains("material"));
    assert!(
        err("hertz/material 57e9 0 0.25 tangential foo 1 0 0").contains("known: linear_nohistory")
    );
    assert!(
        err("hertz/material 57e9 0 0.25 tangential mindlin NULL 0 0.5 bogus")
            .contains("known: hooke")
    );
    assert!(err("hertz/material 57e9 0 0.7 tangential mindlin NULL 0 0.5").contains("Poisson"));
    assert!(
        err("jkr 57e9 0 0.25 0.1 tangential mindlin NULL 0 0.5 limit_damping")
            .contains("limit_damping")
    );
    let cmd = words("pair_style gran/hooke 1 NULL 0 NULL 0.5 2");
    let mut a = cmd.args();
    let st = a.str("style").unwrap();
    assert!(ContactModel::parse_gran(st, &mut a)
        .unwrap_err()
        .msg
        .contains("dampflag"));
}

#[test]
fn gran_null_defaults() {
    let cmd = words("pair_style gran/hooke/history 7 NULL 4 NULL 0.5 1 limit_damping");
    let mut a = cmd.args();
    let st = a.str("style").unwrap();
    let m = ContactModel::parse_gran(st, &mut a).unwrap();
    let Law::Classic(c) = &m.law else { panic!() };
    assert_eq!((c.kt, c.gammat, c.limit_damping), (2.0, 2.0, true));
    assert_eq!(m.history_size(), 3);
}

/// The same contact seen from the other side (i <-> j, dx -> -dx) with its history turned by
/// `history_swap_sign` (what a spatial sort does to a pair whose particles change places in
/// the list) gives the mirrored result: -f, and the two torques exchanged. LAMMPS 2021's
/// transfer (every slot negated) breaks the mirror for the sds rolling spring and twisting.
#[test]
fn history_swap_signs_mirror_the_contact() {
    let laws = [
        format!("hertz/material {E} 0.3 {NU} damping tsuji tangential mindlin NULL 1.0 0.5 rolling sds 0.64 0 0.1 twisting marshall"),
        format!("hertz/material {E} 0.3 {NU} damping tsuji tangential mindlin/static NULL 1.0 0.8 0.7 rolling csh 1e-18 0 0.1 contact_gap 4.5e-10"),
        format!("hertz/material {E} 0.3 {NU} tangential mindlin_rescale NULL 1.0 0.5 rolling sds 0.64 0 0.1 twisting sds 1e-18 0 0.1"),
    ];
    for (k, law) in laws.iter().enumerate() {
        let m = granular(law);
        let mut c = pair(1e-10);
        c.dx = Vec3::new(2.0 * R - 1e-10, 0.3e-9, -0.2e-9);
        c.vi = Vec3::new(-0.01, 0.02, 0.005);
        c.vj = Vec3::new(0.003, -0.01, 0.02);
        c.omegai = Vec3::new(1e8, 2e8, -1e8);
        c.omegaj = Vec3::new(-2e7, 5e7, 3e8);
        let mut h = vec![0.0; m.history_size()];
        for _ in 0..5 {
            m.compute(&c, &mut h);
        }
        let swapped = Contact {
            dx: -c.dx,
            vi: c.vj,
            vj: c.vi,
            omegai: c.omegaj,
            omegaj: c.omegai,
            ..c
        };
        let one = m.compute(&c, &mut h.clone());
        let mirror = |signs: &dyn Fn(usize) -> f64| {
            let mut h2: Vec<f64> = h.iter().enumerate().map(|(s, v)| signs(s) * v).collect();
            let o = m.compute(&swapped, &mut h2);
            let scale = one.torque_i.norm().max(one.torque_j.norm());
            ((o.f + one.f).norm() / one.f.norm())
                .max((o.torque_i - one.torque_j).norm() / scale)
                .max((o.torque_j - one.torque_i).norm() / scale)
        };
        let ours = mirror(&|s| m.history_swap_sign(s));
        assert!(ours < 1e-12, "law {k}: mirror broken by {ours:e}");
        if k != 1 {
            let lammps = mirror(&|_| -1.0);
            assert!(
                lammps > 1e-6,
                "law {k}: negating every slot should break the mirror ({lammps:e})"
            );
        }
    }
}
