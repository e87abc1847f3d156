//! Case (c): closed-form checks on the two-sphere decks, run on lmp (which proves the deck and
//! the check) and on csh-dem: the Hertz law, the Coulomb cap, energy conservation of an undamped
//! collision, and the restitution coefficient of a Tsuji-damped one.
//!
//! Material (deck defaults): d 5 nm, E 57 GPa, nu 0.25, so E* = E/(2(1-nu^2)) = 30400 MPa,
//! R* = 1.25 nm; units nano.

mod common;
use common::*;

const E_STAR: f64 = 57000.0 / (2.0 * (1.0 - 0.25 * 0.25));
const R_STAR: f64 = 1.25;
const D: f64 = 5.0;
const MU: f64 = 0.5;

#[derive(Clone, Copy)]
enum Code {
    Lmp,
    CshDem,
}

fn run(code: Code, case: &str, file: &str, extra: &[(&str, &str)]) -> Dump {
    let mut vars = vec![("dump", "out.dump")];
    vars.extend_from_slice(extra);
    let (name, r) = match code {
        Code::Lmp => {
            let dir = out_dir(&format!("closed_form_{case}_lmp"));
            ("lmp", lmp(&deck(file), &vars, &dir, 1, "lmp"))
        }
        Code::CshDem => {
            let dir = out_dir(&format!("closed_form_{case}_csh_dem"));
            ("csh-dem", csh_dem(&deck(file), &vars, &dir, "csh-dem"))
        }
    };
    println!("{case}: {name}");
    read_dump(&r.file("out.dump"))
}

/// Per frame: centre distance, unit normal 1->2, force on sphere 2.
fn contact(d: &Dump, f: &Frame) -> (f64, [f64; 3], [f64; 3]) {
    let get = |id: i64, c: &str| f.atoms[&id][d.col(c)];
    let r: Vec<f64> = ["x", "y", "z"]
        .iter()
        .map(|c| get(2, c) - get(1, c))
        .collect();
    let dist = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
    let n = [r[0] / dist, r[1] / dist, r[2] / dist];
    let force = [get(2, "fx"), get(2, "fy"), get(2, "fz")];
    (dist, n, force)
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Hertz: F_n = 4/3 E* sqrt(R*) delta^1.5 at every step of the wiggle approach and retreat.
fn hertz_law(code: Code) {
    let d = run(code, "hertz", "two_sphere_wiggle.in", &[]);
    let k = 4.0 / 3.0 * E_STAR * R_STAR.sqrt();
    let (mut worst, mut fmax, mut in_contact) = (0.0f64, 0.0f64, 0);
    for f in &d.frames {
        let (dist, n, force) = contact(&d, f);
        let delta = (D - dist).max(0.0);
        let expected = k * delta.powf(1.5);
        if delta > 0.0 {
            in_contact += 1;
        }
        fmax = fmax.max(expected);
        worst = worst.max((dot(force, n) - expected).abs());
    }
    let rel = worst / fmax;
    println!("Hertz law: worst |F - 4/3 E* sqrt(R*) delta^1.5| = {rel:.3e} of max F {fmax:.6} pN over {in_contact} contact steps");
    assert!(in_contact > 100, "too few steps in contact: {in_contact}");
    assert!(rel < 1e-10, "Hertz law violated: {rel:e}");
}

/// Coulomb: |F_t| <= mu F_n always, = mu F_n while slipping; the run must both stick and slip.
fn coulomb_cap(code: Code) {
    let vars = [("x2", "4.95"), ("wx", "0"), ("wy", "0.05")];
    let d = run(code, "coulomb", "two_sphere_wiggle.in", &vars);
    let (mut worst, mut slip, mut stick) = (0.0f64, 0, 0);
    for f in &d.frames[1..] {
        let (_, n, force) = contact(&d, f);
        let fnorm = dot(force, n);
        let ft = [0, 1, 2].map(|k| force[k] - fnorm * n[k]);
        let ratio = dot(ft, ft).sqrt() / (MU * fnorm);
        worst = worst.max(ratio - 1.0);
        if ratio > 1.0 - 1e-9 {
            slip += 1;
        } else if ratio < 0.99 {
            stick += 1;
        }
    }
    println!(
        "Coulomb cap: max |Ft|/(mu Fn) - 1 = {worst:.3e}; {slip} slipping, {stick} sticking steps"
    );
    assert!(
        worst < 1e-9,
        "tangential force above the Coulomb cap by {worst:e}"
    );
    assert!(worst > -1e-9, "never reached the cap");
    assert!(
        slip > 100 && stick > 100,
        "slip {slip} / stick {stick}: the test must see both"
    );
}

const HEAD_ON: [(&str, &str); 4] = [
    ("vy2", "0"),
    ("wz2", "0"),
    ("dtn", "5e-5"),
    ("steps", "1000"),
];

fn relative_vx(d: &Dump, f: &Frame) -> f64 {
    f.atoms[&2][d.col("vx")] - f.atoms[&1][d.col("vx")]
}

/// Undamped head-on collision conserves kinetic energy (velocity Verlet: error O(dt^2);
/// lmp measured 1.3e-7 at dt = 0.05 ps).
fn energy_conservation(code: Code) {
    let d = run(code, "energy", "two_sphere_collide.in", &HEAD_ON);
    let ke = |f: &Frame| -> f64 {
        let c = d.col("vx");
        f.atoms.values().map(|r| r[c] * r[c]).sum()
    };
    let (first, last) = (&d.frames[0], d.frames.last().unwrap());
    let (_, _, force) = contact(&d, last);
    assert_eq!(force, [0.0; 3], "spheres still in contact at the end");
    assert!(relative_vx(&d, last) > 0.0, "spheres did not rebound");
    let err = ke(last) / ke(first) - 1.0;
    println!("energy conservation: KE_after/KE_before - 1 = {err:.3e}");
    assert!(err.abs() < 1e-5, "undamped collision changed KE by {err:e}");
}

/// Restitution of a head-on collision with `damping tsuji` and coefficient 0.5: the 2021 LAMMPS
/// turns it into alpha = poly(0.5) = 0.34074 (Tsuji's fit), and the collision's exact
/// restitution follows from the dimensionless ODE x'' = -x^1.5 - alpha x^0.25 x', x(0)=0,
/// x'(0)=1 (e = -x'(end)), integrated here by RK4: e = 0.61608, not 0.5.
/// lmp at dt = 0.05 ps measured 0.61599 (1.4e-4 off, the discrete end of contact).
fn restitution(code: Code) {
    let mut vars = HEAD_ON.to_vec();
    vars.extend([("damp", "tsuji"), ("eta", "0.5")]);
    let d = run(code, "restitution", "two_sphere_collide.in", &vars);
    let e = -relative_vx(&d, d.frames.last().unwrap()) / relative_vx(&d, &d.frames[0]);
    let exact = tsuji_restitution(tsuji_alpha(0.5));
    let rel = (e - exact).abs() / exact;
    println!("restitution: measured {e:.6}, ODE {exact:.6}, relative difference {rel:.3e}");
    assert!(rel < 1e-3, "restitution {e} vs closed form {exact}");
}

fn tsuji_alpha(e: f64) -> f64 {
    let c = [1.2728, -4.2783, 11.087, -22.348, 27.467, -18.022, 4.8218];
    c.iter().rev().fold(0.0, |acc, k| acc * e + k)
}

/// Restitution of x'' = -x^1.5 - alpha x^0.25 x' from x = 0, x' = 1 (RK4, h = 1e-5).
fn tsuji_restitution(alpha: f64) -> f64 {
    let acc = |x: f64, v: f64| {
        if x > 0.0 {
            -x.powf(1.5) - alpha * x.powf(0.25) * v
        } else {
            0.0
        }
    };
    let (mut x, mut v, h) = (0.0f64, 1.0f64, 1e-5);
    loop {
        let (k1x, k1v) = (v, acc(x, v));
        let (k2x, k2v) = (v + 0.5 * h * k1v, acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v));
        let (k3x, k3v) = (v + 0.5 * h * k2v, acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v));
        let (k4x, k4v) = (v + h * k3v, acc(x + h * k3x, v + h * k3v));
        x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        if x <= 0.0 {
            return -v;
        }
    }
}

#[test]
fn tsuji_ode_is_elastic_without_damping() {
    assert!((tsuji_restitution(0.0) - 1.0).abs() < 1e-6);
    assert!((tsuji_alpha(0.5) - 0.34074).abs() < 1e-5);
}

macro_rules! both_codes {
    ($($law:ident),*) => {
        mod lmp_control { $( #[test] fn $law() { super::$law(super::Code::Lmp); } )* }
        mod csh_dem { $( #[test] fn $law() { super::$law(super::Code::CshDem); } )* }
    };
}

both_codes!(hertz_law, coulomb_cap, energy_conservation, restitution);
