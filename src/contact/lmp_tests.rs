//! Agreement with the reference `lmp` (LAMMPS 29 Sep 2021, Debian). Each test writes a small
//! `units si` deck (two 5 nm spheres, or one sphere and a wall, with prescribed motion), runs lmp,
//! reads the per-step dump (x, v, omega, radius, mass, f, torque at %20.15g), replays the same
//! kinematics through `ContactModel::compute` and compares force and torques.
//! Error measure: max over steps of |ours - lmp| divided by the largest |lmp| of that quantity
//! over the run (pointwise ratios are meaningless at zero crossings). Tests fail if lmp is missing.

use super::*;
use crate::error::Span;
use crate::input::words::{Command, Word};
use std::process::Command as Proc;

pub(super) fn words(line: &str) -> Command {
    let mut it = line
        .split_whitespace()
        .map(|t| Word::new(t, Span::synthetic("test")));
    let name = it.next().unwrap();
    Command {
        name,
        args: it.collect(),
    }
}

/// Parse the model words of a `pair_coeff * * ...` line.
pub(super) fn granular(words_after_ij: &str) -> ContactModel {
    let cmd = words(&format!("pair_coeff {words_after_ij}"));
    ContactModel::parse_granular(&mut cmd.args()).unwrap()
}

#[derive(Clone, Copy, Debug, Default)]
struct Row {
    x: Vec3,
    v: Vec3,
    omega: Vec3,
    radius: f64,
    mass: f64,
    f: Vec3,
    t: Vec3,
}

struct Frame {
    step: i64,
    atoms: Vec<Row>, // by id - 1
}

const HEADER: &str = "units si\natom_style sphere\nboundary f f f\natom_modify map array\n\
region box block -2e-8 2e-8 -2e-8 2e-8 -2e-8 2e-8\ncomm_modify vel yes\n";
const DUMP: &str = "dump d all custom 1 dump.txt id x y z vx vy vz omegax omegay omegaz radius mass fx fy fz tqx tqy tqz\n\
dump_modify d format float %20.15g sort id\n";

fn run_lmp(deck: &str) -> Vec<Frame> {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.deck"), deck).unwrap();
    let out = Proc::new("lmp")
        .args(["-in", "in.deck", "-log", "none"])
        .current_dir(dir.path())
        .output()
        .expect("lmp (LAMMPS 29 Sep 2021) must be installed for the reference tests");
    let log = String::from_utf8_lossy(&out.stdout);
    let err_line = log
        .lines()
        .find(|l| l.contains("ERROR"))
        .unwrap_or("")
        .to_string();
    assert!(
        out.status.success() && err_line.is_empty(),
        "lmp failed: {err_line} {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(dir.path().join("dump.txt")).expect("no dump from lmp");
    let mut frames: Vec<Frame> = Vec::new();
    let mut lines = text.lines();
    while let Some(l) = lines.next() {
        if l.starts_with("ITEM: TIMESTEP") {
            let step = lines.next().unwrap().trim().parse().unwrap();
            lines.next();
            let n: usize = lines.next().unwrap().trim().parse().unwrap();
            for _ in 0..5 {
                lines.next();
            }
            let mut frame = Frame {
                step,
                atoms: vec![Row::default(); n],
            };
            for _ in 0..n {
                let v: Vec<f64> = lines
                    .next()
                    .unwrap()
                    .split_whitespace()
                    .map(|s| s.parse().unwrap())
                    .collect();
                let id = v[0] as usize;
                let p = |k: usize| Vec3::new(v[k], v[k + 1], v[k + 2]);
                frame.atoms[id - 1] = Row {
                    x: p(1),
                    v: p(4),
                    omega: p(7),
                    radius: v[10],
                    mass: v[11],
                    f: p(12),
                    t: p(15),
                };
            }
            if frames.last().map(|f| f.step) != Some(step) {
                frames.push(frame);
            }
        }
    }
    assert!(frames.len() > 10, "too few dump frames");
    frames
}

/// Worst errors (force, torque i, torque j) relative to the run's peak magnitudes.
#[derive(Debug, Default)]
struct Agreement {
    f: (f64, f64),
    ti: (f64, f64),
    tj: (f64, f64),
}

impl Agreement {
    fn add(acc: &mut (f64, f64), ours: Vec3, lmp: Vec3) {
        acc.0 = acc.0.max((ours - lmp).norm());
        acc.1 = acc.1.max(lmp.norm());
    }
    fn rel(acc: (f64, f64)) -> f64 {
        if acc.1 == 0.0 {
            acc.0
        } else {
            acc.0 / acc.1
        }
    }
    fn worst(&self) -> f64 {
        Self::rel(self.f)
            .max(Self::rel(self.ti))
            .max(Self::rel(self.tj))
    }
    fn report(&self, name: &str) -> f64 {
        let w = self.worst();
        eprintln!(
            "{name}: worst rel diff f {:.3e} tq_i {:.3e} tq_j {:.3e} (peaks {:.3e} N, {:.3e} N m, {:.3e} N m)",
            Self::rel(self.f),
            Self::rel(self.ti),
            Self::rel(self.tj),
            self.f.1,
            self.ti.1,
            self.tj.1
        );
        w
    }
}

/// Replay a two-sphere run. `setups`: steps at which lmp ran a setup force computation
/// (step 0 and the start of every later `run`); `setup_omega` gives the kinematics lmp had
/// then (taken from the next frame, since the `set` commands between runs change omega).
fn replay_pair(model: &ContactModel, frames: &[Frame], dt: f64, setups: &[i64]) -> Agreement {
    replay_pair_shrunk(model, frames, dt, setups, 0.0)
}

/// `replay_pair` with every dumped radius reduced by `shrink` (lmp ran inflated spheres).
fn replay_pair_shrunk(
    model: &ContactModel,
    frames: &[Frame],
    dt: f64,
    setups: &[i64],
    shrink: f64,
) -> Agreement {
    let mut hist = vec![0.0; model.history_size().max(1)];
    let mut agg = Agreement::default();
    let contact = |a: &Row, b: &Row, update: bool| Contact {
        dx: a.x - b.x,
        ri: a.radius - shrink,
        rj: b.radius - shrink,
        meff: a.mass * b.mass / (a.mass + b.mass),
        vi: a.v,
        vj: b.v,
        omegai: a.omega,
        omegaj: b.omega,
        dt,
        history_update: update,
    };
    for (k, fr) in frames.iter().enumerate() {
        let (a, b) = (&fr.atoms[0], &fr.atoms[1]);
        if fr.step != 0 && setups.contains(&fr.step) {
            // lmp's setup of the next run: this step again, with the next run's omega, no update
            let nx = &frames[k + 1].atoms;
            let (mut a2, mut b2) = (*a, *b);
            a2.omega = nx[0].omega;
            b2.omega = nx[1].omega;
            // frame k was dumped by the previous run; compare it first
            let out = model.compute(&contact(a, b, true), &mut hist);
            Agreement::add(&mut agg.f, out.f, a.f);
            Agreement::add(&mut agg.ti, out.torque_i, a.t);
            Agreement::add(&mut agg.tj, out.torque_j, b.t);
            model.compute(&contact(&a2, &b2, false), &mut hist);
            continue;
        }
        let out = model.compute(&contact(a, b, fr.step != 0), &mut hist);
        Agreement::add(&mut agg.f, out.f, a.f);
        Agreement::add(&mut agg.ti, out.torque_i, a.t);
        Agreement::add(&mut agg.tj, out.torque_j, b.t);
        // Newton's third law holds in the dump too
        assert!((a.f + b.f).norm() <= 1e-12 * a.f.norm().max(1e-300) + 1e-30);
    }
    agg
}

fn two_spheres(x2: f64, coeff: &str, extra: &str) -> String {
    format!(
        "{HEADER}create_box 1 box\ncreate_atoms 1 single 0 0 0\ncreate_atoms 1 single {x2} 0 0\n\
set atom * diameter 5e-9\nset atom * density 2604\nneighbor 1e-9 bin\nneigh_modify delay 0\n\
pair_style granular\npair_coeff * * {coeff}\ntimestep 1e-12\n{DUMP}{extra}"
    )
}

const MAT: &str = "hertz/material 57e9";

#[test]
fn lmp_hertz_material_head_on_approach() {
    // sphere 2 approaches, overlaps by up to 0.15 nm and leaves: x2 = 5.05 nm - 0.2 nm sin(w t)
    for damping in [
        "0 0.25 damping tsuji",
        "0.5 0.25 damping tsuji",
        "1e9 0.25 damping viscoelastic",
    ] {
        let coeff = format!("{MAT} {damping} tangential mindlin NULL 1.0 0.5");
        let deck = two_spheres(
            5.05e-9,
            &coeff,
            "variable dx equal -2e-10*sin(2*PI*step*dt/1e-9)\n\
variable vx equal -2e-10*2*PI/1e-9*cos(2*PI*step*dt/1e-9)\n\
group two id 2\nfix m two move variable v_dx NULL NULL v_vx NULL NULL\nrun 1000\n",
        );
        let frames = run_lmp(&deck);
        let model = granular(&coeff);
        let w = replay_pair(&model, &frames, 1e-12, &[0]).report(&format!("head-on {damping}"));
        assert!(w < 1e-9, "head-on {damping}: {w:e}");
        // the run really made contact
        assert!(frames.iter().any(|f| f.atoms[0].f.norm() > 1e-9));
    }
}

/// Sphere 2 pressed to 0.1 nm (+-0.02 nm) overlap and dragged sideways +-0.1 nm: sticks, slips,
/// reverses.
fn tangential_deck(coeff: &str) -> String {
    two_spheres(4.9e-9, coeff, TANGENTIAL_MOTION)
}

const TANGENTIAL_MOTION: &str = "variable dx equal 2e-11*sin(2*PI*step*dt/7e-10)\n\
variable vx equal 2e-11*2*PI/7e-10*cos(2*PI*step*dt/7e-10)\n\
variable dy equal 1e-10*sin(2*PI*step*dt/1e-9)\n\
variable vy equal 1e-10*2*PI/1e-9*cos(2*PI*step*dt/1e-9)\n\
group two id 2\nfix m two move variable v_dx v_dy NULL v_vx v_vy NULL\nrun 2000\n";

#[test]
fn lmp_tangential_slip_and_back() {
    for tang in [
        "mindlin NULL 0.9 0.5",
        "mindlin_rescale NULL 0.9 0.5",
        "mindlin/force NULL 0.9 0.5",
        "mindlin_rescale/force NULL 0.9 0.5",
        "linear_history 20 0.9 0.5",
        "linear_nohistory 0.9 0.5",
    ] {
        let coeff = format!("{MAT} 0.5 0.25 damping tsuji tangential {tang}");
        let frames = run_lmp(&tangential_deck(&coeff));
        let model = granular(&coeff);
        let w = replay_pair(&model, &frames, 1e-12, &[0]).report(&format!("tangential {tang}"));
        assert!(w < 1e-9, "tangential {tang}: {w:e}");
    }
}

#[test]
fn lmp_rolling_sds_and_twisting_under_preload() {
    for twist in ["twisting sds 2e-18 1e-28 1e-10", "twisting marshall"] {
        let coeff = format!(
            "{MAT} 0.5 0.25 damping tsuji tangential mindlin NULL 0.9 0.5 rolling sds 2 1e-10 0.1 {twist}"
        );
        let deck = two_spheres(
            4.9e-9,
            &coeff,
            "set atom 2 omega 1e8 0 1e8\nrun 1500\nset atom 2 omega -1e8 0 -1e8\nrun 1500\n",
        );
        let frames = run_lmp(&deck);
        let model = granular(&coeff);
        let w = replay_pair(&model, &frames, 1e-12, &[0, 1500]).report(&format!("rolling/{twist}"));
        assert!(w < 1e-9, "rolling/{twist}: {w:e}");
        assert!(frames.iter().any(|f| f.atoms[0].t.norm() > 1e-20));
    }
}

#[test]
fn lmp_gran_hertz_history_and_hooke_styles() {
    for style in [
        "gran/hertz/history 1e10 NULL 1e12 NULL 0.5 1",
        "gran/hooke/history 20 NULL 1e12 NULL 0.5 1",
        "gran/hooke 20 NULL 1e12 NULL 0.5 1",
    ] {
        let deck = tangential_deck("").replace(
            "pair_style granular\npair_coeff * * \n",
            &format!("pair_style {style}\npair_coeff * *\n"),
        );
        let frames = run_lmp(&deck);
        let cmd = words(&format!("pair_style {style}"));
        let mut args = cmd.args();
        let st = args.str("style").unwrap();
        let model = ContactModel::parse_gran(st, &mut args).unwrap();
        let w = replay_pair(&model, &frames, 1e-12, &[0]).report(style);
        assert!(w < 1e-9, "{style}: {w:e}");
    }
}

/// lmp defect (documented in mod.rs): an unlike type pair without its own pair_coeff becomes
/// `hooke` with kn = sqrt(k_11 k_22). This pins that finding, and checks that our physical
/// `mix` equals lmp given the mixed values explicitly.
#[test]
fn lmp_unlike_types_become_hooke() {
    let c1 = "hertz/material 57e9 0 0.25 tangential mindlin NULL 0 0.5";
    let c2 = "hertz/material 30e9 0 0.3 tangential mindlin NULL 0 0.5";
    let base = format!(
        "{HEADER}create_box 2 box\ncreate_atoms 1 single 0 0 0\ncreate_atoms 2 single 4.9e-9 0 0\n\
set atom * diameter 5e-9\nset atom * density 2604\nneighbor 1e-9 bin\npair_style granular\n\
pair_coeff 1 1 {c1}\npair_coeff 2 2 {c2}\n"
    );
    let deck = format!("{base}timestep 1e-12\n{DUMP}run 0\n");
    let frames = run_lmp_allow_short(&deck);
    let lmp_fx = frames[0].atoms[0].f.x.abs();
    let (m1, m2) = (granular(c1), granular(c2));
    let k = |m: &ContactModel| match &m.law {
        Law::Granular(g) => g.normal.k,
        _ => unreachable!(),
    };
    let hooke = (k(&m1) * k(&m2)).sqrt() * 0.1e-9;
    assert!(
        (lmp_fx - hooke).abs() < 1e-12 * hooke,
        "lmp {lmp_fx:e} vs hooke-mix {hooke:e}"
    );

    // our mix, given to lmp explicitly: nu = 0 makes E* = E/2, kt explicit
    let mixed = ContactModel::mix(&m1, &m2).unwrap();
    let Law::Granular(g) = &mixed.law else {
        unreachable!()
    };
    let e12 = 2.0 * g.normal.k * 0.75;
    let explicit = format!(
        "hertz/material {e12:.17e} 0 0 tangential mindlin {:.17e} 0 0.5",
        g.tangential.kt
    );
    let deck = format!(
        "{base}pair_coeff 1 2 {explicit}\ntimestep 1e-12\n{DUMP}\
variable dy equal 3e-11*sin(2*PI*step*dt/1e-9)\nvariable vy equal 3e-11*2*PI/1e-9*cos(2*PI*step*dt/1e-9)\n\
variable zero equal 0\ngroup two id 2\nfix m two move variable v_zero v_dy NULL v_zero v_vy NULL\nrun 1000\n"
    );
    let frames = run_lmp(&deck);
    let w = replay_pair(&mixed, &frames, 1e-12, &[0]).report("mixed pair (explicit in lmp)");
    assert!(w < 1e-9, "mix: {w:e}");
}

fn run_lmp_allow_short(deck: &str) -> Vec<Frame> {
    // `run 0` gives one frame; reuse the parser by repeating nothing else
    let deck = deck.replace("run 0\n", "run 20\n");
    run_lmp(deck.as_str())
}

/// fix wall/gran granular against a flat zplane wall. lmp gets the workaround numbers
/// (E_w = E/(1+nu), kt = 8 G*); our model gets the true material (E, nu, mindlin NULL).
#[test]
fn wall_hertz_mindlin_matches_lmp_workaround() {
    let (e, nu) = (57e9_f64, 0.25_f64);
    let gstar = e / (4.0 * (2.0 - nu) * (1.0 + nu));
    let rolling = "rolling sds 2 1e-10 0.1 twisting sds 2e-18 1e-28 1e-10";
    let ours = format!(
        "hertz/material {e} 0.5 {nu} damping tsuji tangential mindlin NULL 0.9 0.5 {rolling}"
    );
    let lmpw = format!(
        "hertz/material {:.17e} 0.5 {nu} damping tsuji tangential mindlin {:.17e} 0.9 0.5 {rolling}",
        e / (1.0 + nu),
        8.0 * gstar
    );
    let deck = format!(
        "units si\natom_style sphere\nboundary f f f\natom_modify map array\ncomm_modify vel yes\n\
region box block -2e-8 2e-8 -2e-8 2e-8 0 2e-8\ncreate_box 1 box\ncreate_atoms 1 single 0 0 2.4e-9\n\
set atom * diameter 5e-9\nset atom * density 2604\nset atom 1 omega 3e7 0 5e7\nneighbor 1e-9 bin\n\
pair_style granular\npair_coeff * * {ours}\n\
fix w all wall/gran granular {lmpw} zplane 0 NULL\ntimestep 1e-12\n{DUMP}\
variable dz equal 2e-11*sin(2*PI*step*dt/7e-10)\nvariable vz equal 2e-11*2*PI/7e-10*cos(2*PI*step*dt/7e-10)\n\
variable dy equal 1e-10*sin(2*PI*step*dt/1e-9)\nvariable vy equal 1e-10*2*PI/1e-9*cos(2*PI*step*dt/1e-9)\n\
fix m all move variable NULL v_dy v_dz NULL v_vy v_vz\nrun 1500\n"
    );
    let frames = run_lmp(&deck);
    let model = granular(&ours);
    let mut hist = vec![0.0; model.history_size()];
    let mut agg = Agreement::default();
    for fr in &frames {
        let a = &fr.atoms[0];
        let c = Contact {
            dx: Vec3::new(0.0, 0.0, a.x.z),
            ri: a.radius,
            rj: 0.0,
            meff: a.mass,
            vi: a.v,
            vj: Vec3::ZERO,
            omegai: a.omega,
            omegaj: Vec3::ZERO,
            dt: 1e-12,
            history_update: fr.step != 0,
        };
        let out = model.compute_wall(&c, &mut hist);
        Agreement::add(&mut agg.f, out.f, a.f);
        Agreement::add(&mut agg.ti, out.torque_i, a.t);
    }
    let w = agg.report("wall/gran granular (workaround numbers in lmp)");
    assert!(w < 1e-9, "wall: {w:e}");
    assert!(agg.f.1 > 1e-9);
}

// ---- the C-S-H law extensions (csh_tests.rs has their closed forms)

/// `mindlin/static` and `linear_history/static` with mu_s = mu_d are lmp's mindlin and
/// linear_history (stick, slip, reversal, damping on).
#[test]
fn lmp_static_friction_with_equal_coefficients_is_lammps() {
    for (ours, lmp) in [
        ("mindlin/static NULL 0.9 0.5 0.5", "mindlin NULL 0.9 0.5"),
        (
            "linear_history/static 20 0.9 0.5 0.5",
            "linear_history 20 0.9 0.5",
        ),
    ] {
        let frames = run_lmp(&tangential_deck(&format!(
            "{MAT} 0.5 0.25 damping tsuji tangential {lmp}"
        )));
        let model = granular(&format!("{MAT} 0.5 0.25 damping tsuji tangential {ours}"));
        let w = replay_pair(&model, &frames, 1e-12, &[0]).report(&format!("{ours} vs {lmp}"));
        assert!(w < 1e-9, "{ours}: {w:e}");
    }
}

/// What lmp must be given to reproduce a `contact_gap g0` contact: every sphere inflated by
/// g0/2 at the same mass, and the moduli scaled by s = sqrt(R*/R*') so that the Hertz force,
/// the Mindlin stiffness and the Tsuji damping are unchanged at the same overlap.
struct Inflated {
    /// g0/2
    shrink: f64,
    /// sqrt(R*/R*') for a pair of equal spheres of radius `r`
    s_pair: f64,
    /// sqrt(R/R') against a wall
    s_wall: f64,
    /// R*' and R' (wall)
    reff_pair: f64,
    reff_wall: f64,
    atoms: String,
}

const RADIUS: f64 = 2.5e-9;
const GSTAR: f64 = 57e9 / (4.0 * (2.0 - 0.25) * (1.0 + 0.25));

fn inflated(g0: f64) -> Inflated {
    let r2 = RADIUS + 0.5 * g0;
    Inflated {
        shrink: 0.5 * g0,
        s_pair: (RADIUS / r2).sqrt(),
        s_wall: (RADIUS / r2).sqrt(),
        reff_pair: 0.5 * r2,
        reff_wall: r2,
        atoms: format!(
            "set atom * diameter {:.17e}\nset atom * density {:.17e}",
            2.0 * r2,
            2604.0 * (RADIUS / r2).powi(3)
        ),
    }
}

/// The full law with mu_s = mu_d against lmp: the contact gap (lmp: inflated spheres) along
/// the sliding path, and rolling csh (lmp: sds with k = K_M/R*'^2, gamma = gamma_M/R*'^2,
/// mu = f_R d/R*') at fixed centre distance d under spin reversal.
#[test]
fn lmp_csh_law_equals_inflated_spheres_and_sds() {
    let (k_m, gamma_m, f_r) = (2e-18, 1e-28, 0.02);
    for g0 in [0.0, 0.45e-9] {
        let inf = inflated(g0);
        let base = |coeff: &str, x2: f64, motion: &str| {
            two_spheres(x2, coeff, motion).replace(
                "set atom * diameter 5e-9\nset atom * density 2604",
                &inf.atoms,
            )
        };
        let lmp_mat = format!(
            "hertz/material {:.17e} 0.5 0.25 damping tsuji tangential mindlin {:.17e} 0.9 0.5",
            57e9 * inf.s_pair,
            8.0 * GSTAR * inf.s_pair
        );
        let ours_mat = format!(
            "{MAT} 0.5 0.25 damping tsuji tangential mindlin/static NULL 0.9 0.5 0.5 contact_gap {g0}"
        );
        // sliding path: normal and tangential oscillation
        let frames = run_lmp(&base(&lmp_mat, 4.9e-9 + g0, TANGENTIAL_MOTION));
        let w = replay_pair_shrunk(&granular(&ours_mat), &frames, 1e-12, &[0], inf.shrink)
            .report(&format!("contact_gap {g0}: sliding path"));
        assert!(w < 1e-9, "gap {g0}: {w:e}");

        // rolling at fixed overlap 0.1 nm: spins up to the cap, then reverses
        let d = 4.9e-9 + g0;
        let rr = inf.reff_pair * inf.reff_pair;
        let lmp_coeff = format!(
            "{lmp_mat} rolling sds {:.17e} {:.17e} {:.17e}",
            k_m / rr,
            gamma_m / rr,
            f_r * d / inf.reff_pair
        );
        let ours = format!("{ours_mat} rolling csh {k_m} {gamma_m} {f_r}");
        let spin = "set atom 2 omega 1e8 0 1e8\nrun 1500\nset atom 2 omega -1e8 0 -1e8\nrun 1500\n";
        let frames = run_lmp(&base(&lmp_coeff, d, spin));
        let model = granular(&ours);
        let w = replay_pair_shrunk(&model, &frames, 1e-12, &[0, 1500], inf.shrink)
            .report(&format!("contact_gap {g0}: rolling csh vs sds"));
        assert!(w < 1e-9, "rolling gap {g0}: {w:e}");
        // the rolling torque reached the cap f_R d Fn in the run
        let cap = f_r * d * frames[1000].atoms[0].f.norm();
        let tq = frames[1000].atoms[0].t;
        let roll = (tq - Vec3::new(1.0, 0.0, 0.0) * tq.x).norm();
        assert!(
            roll > 0.5 * cap,
            "rolling torque {roll:e} far below the cap {cap:e}"
        );
    }
}

/// Replay one sphere against a wall z = 0 (lmp's wall sits at `shrink` for inflated spheres).
fn replay_wall(
    model: &ContactModel,
    frames: &[Frame],
    dt: f64,
    setups: &[i64],
    shrink: f64,
) -> Agreement {
    let mut hist = vec![0.0; model.history_size().max(1)];
    let mut agg = Agreement::default();
    let contact = |a: &Row, update: bool| Contact {
        dx: Vec3::new(0.0, 0.0, a.x.z),
        ri: a.radius - shrink,
        rj: 0.0,
        meff: a.mass,
        vi: a.v,
        vj: Vec3::ZERO,
        omegai: a.omega,
        omegaj: Vec3::ZERO,
        dt,
        history_update: update,
    };
    for (k, fr) in frames.iter().enumerate() {
        let a = &fr.atoms[0];
        let out = model.compute_wall(&contact(a, fr.step != 0), &mut hist);
        Agreement::add(&mut agg.f, out.f, a.f);
        Agreement::add(&mut agg.ti, out.torque_i, a.t);
        if fr.step != 0 && setups.contains(&fr.step) {
            let mut a2 = *a;
            a2.omega = frames[k + 1].atoms[0].omega;
            model.compute_wall(&contact(&a2, false), &mut hist);
        }
    }
    agg
}

/// The indenter's law against a wall (friction 0.3/0.2 in the report; here mu_s = mu_d = 0.3
/// so that lmp can check it): fix wall/gran granular with contact_gap, static friction and
/// rolling csh, against lmp's wall with the inflated sphere, the wall moved by g0/2 and the
/// defect-1 workaround (E_w = E/(1+nu), explicit kt = 8 G*). The two-run case uses
/// mass_velocity damping: lmp's fix wall/gran re-applies the Tsuji polynomial at every `run`
/// (see `lmp_wall_tsuji_reapplied_every_run`).
#[test]
fn lmp_wall_csh_law_equals_inflated_sphere() {
    let (nu, g0) = (0.25_f64, 0.45e-9);
    let (k_m, gamma_m, f_r) = (2e-18, 1e-28, 0.02);
    let inf = inflated(g0);
    let z = 2.4e-9 + g0;
    let mat = |coeff: &str, damping: &str| {
        (
            format!(
                "{MAT} {coeff} {nu} damping {damping} tangential mindlin/static NULL 0.9 0.3 0.3 \
                 contact_gap {g0}"
            ),
            format!(
                "hertz/material {:.17e} {coeff} {nu} damping {damping} tangential mindlin {:.17e} 0.9 0.3",
                57e9 / (1.0 + nu) * inf.s_wall,
                8.0 * GSTAR * inf.s_wall
            ),
        )
    };
    let (ours_mat, lmp_mat) = mat("0.5", "tsuji");
    let (ours_mv, lmp_mv) = mat("1.6e11", "mass_velocity");
    let rr = inf.reff_wall * inf.reff_wall;
    let cases = [
        (
            ours_mat.clone(),
            lmp_mat.clone(),
            "set atom 1 omega 3e7 0 5e7\n",
            "variable dz equal 2e-11*sin(2*PI*step*dt/7e-10)\n\
variable vz equal 2e-11*2*PI/7e-10*cos(2*PI*step*dt/7e-10)\n\
variable dy equal 1e-10*sin(2*PI*step*dt/1e-9)\n\
variable vy equal 1e-10*2*PI/1e-9*cos(2*PI*step*dt/1e-9)\n\
fix m all move variable NULL v_dy v_dz NULL v_vy v_vz\nrun 1500\n",
            vec![0],
            "wall sliding path",
        ),
        (
            format!("{ours_mv} rolling csh {k_m} {gamma_m} {f_r}"),
            format!(
                "{lmp_mv} rolling sds {:.17e} {:.17e} {:.17e}",
                k_m / rr,
                gamma_m / rr,
                f_r * 2.0 * z / inf.reff_wall
            ),
            "set atom 1 omega 1e8 0 1e8\n",
            "run 1500\nset atom 1 omega -1e8 0 -1e8\nrun 1500\n",
            vec![0, 1500],
            "wall rolling csh vs sds",
        ),
    ];
    for (ours, lmpw, spin, motion, setups, name) in cases {
        let deck = format!(
            "units si\natom_style sphere\nboundary f f f\natom_modify map array\ncomm_modify vel yes\n\
region box block -2e-8 2e-8 -2e-8 2e-8 0 2e-8\ncreate_box 1 box\ncreate_atoms 1 single 0 0 {z:.17e}\n\
{}\n{spin}neighbor 1e-9 bin\n\
pair_style granular\npair_coeff * * {MAT} 0 {nu} tangential linear_nohistory 0 0\n\
fix w all wall/gran granular {lmpw} zplane {:.17e} NULL\ntimestep 1e-12\n{DUMP}{motion}",
            inf.atoms, inf.shrink
        );
        let frames = run_lmp(&deck);
        let agg = replay_wall(&granular(&ours), &frames, 1e-12, &setups, inf.shrink);
        let w = agg.report(name);
        assert!(w < 1e-9, "{name}: {w:e}");
        assert!(agg.f.1 > 1e-10 && agg.ti.1 > 1e-20, "{name}: no contact");
    }
}

/// lmp defect (29 Sep 2021): fix wall/gran granular converts the Tsuji restitution coefficient
/// into its damping prefactor in init(), which runs at every `run` command, so the second run
/// damps with alpha(alpha(e)) (1.506x alpha(e) for e = 0.5). Pinned with the dumped tangential
/// force of a sphere spinning against a wall at fixed overlap, before and after a second `run`.
#[test]
fn lmp_wall_tsuji_reapplied_every_run() {
    let deck = format!(
        "units si\natom_style sphere\nboundary f f f\natom_modify map array\ncomm_modify vel yes\n\
region box block -2e-8 2e-8 -2e-8 2e-8 0 2e-8\ncreate_box 1 box\ncreate_atoms 1 single 0 0 2.4e-9\n\
set atom * diameter 5e-9\nset atom * density 2604\nset atom 1 omega 1e7 0 0\nneighbor 1e-9 bin\n\
pair_style granular\npair_coeff * * {MAT} 0 0.25 tangential linear_nohistory 0 0\n\
fix w all wall/gran granular hertz/material 57e9 0.5 0.25 damping tsuji tangential linear_history 0 1 0.5 \
zplane 0 NULL\ntimestep 1e-12\n{DUMP}run 20\nrun 20\n"
    );
    let frames = run_lmp(&deck);
    // kt = 0: the tangential force is the damping alone, -xgammat * alpha sqrt(m knfac) vtr
    let f = |step: i64| frames.iter().find(|f| f.step == step).unwrap().atoms[0].f.y;
    let ratio = f(30) / f(10);
    let e = 0.5;
    let expect = tsuji_alpha(tsuji_alpha(e)) / tsuji_alpha(e);
    eprintln!("lmp wall: second-run damping / first-run damping = {ratio:.6} (alpha(alpha(e))/alpha(e) = {expect:.6})");
    assert!((ratio - expect).abs() < 1e-9, "{ratio} vs {expect}");
}
