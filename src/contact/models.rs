//! The sub-model categories of `pair_style granular`, one enum or struct per category, with the
//! coefficients exactly as LAMMPS 2021 stores them after `pair_coeff` (e.g. the normal stiffness
//! of `hertz/material` is kept as 4/3 E*, the Tsuji coefficient as its damping prefactor).
//!
//! Each category has one source for each job: its words (`Normal::parse`, `DampingKind::parse`,
//! `TangentialWords::parse`, `Rolling::parse`, `Twisting::parse` in `parse.rs`) and its law
//! (`Normal::force`, `Damping::prefactor`, `Tangential::force`, `Rolling::torque`,
//! `Twisting::torque` in `granular.rs`, on the read-only contact kinematics and its own history
//! slice; the tangential and rolling springs are `granular::Spring`). The pair style, every
//! wall and compute pair/local (LAMMPS single(), `granular::Pass::Single`) call that one law.
//!
//! Checklist to add a sub-model to a category (every `match` is exhaustive, so the compiler
//! points at each place):
//! 1. its variant and coefficients here (and its history slots in `HistoryLayout::new` and
//!    `ContactModel::history_swap_sign`, mod.rs, if it keeps history);
//! 2. its words in the category's `parse` and its mixing in `ContactModel::mix` (parse.rs);
//! 3. its law in the category's evaluation (granular.rs) — nothing else: the pair style, the
//!    walls and pair/local get it from there;
//! 4. a test against a closed form or lmp, and a line in docs/contact-law.md.

/// Normal contact law (`hooke`, `hertz`, `hertz/material`, `dmt`, `jkr`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalKind {
    Hooke,
    Hertz,
    HertzMaterial,
    Dmt,
    Jkr,
}

impl NormalKind {
    pub const NAMES: &'static [&'static str] = &["hooke", "hertz", "hertz/material", "dmt", "jkr"];
    pub fn from_name(s: &str) -> Option<NormalKind> {
        Some(match s {
            "hooke" => NormalKind::Hooke,
            "hertz" => NormalKind::Hertz,
            "hertz/material" => NormalKind::HertzMaterial,
            "dmt" => NormalKind::Dmt,
            "jkr" => NormalKind::Jkr,
            _ => return None,
        })
    }
    /// Laws whose coefficients are Young's modulus and Poisson's ratio.
    pub fn is_material(self) -> bool {
        !matches!(self, NormalKind::Hooke | NormalKind::Hertz)
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Normal {
    pub kind: NormalKind,
    /// LAMMPS `normal_coeffs[0]`: kn for hooke/hertz, 4/3 E* for the material laws.
    pub k: f64,
    /// Young's modulus and Poisson's ratio (material laws only; 0 otherwise).
    pub e: f64,
    pub nu: f64,
    /// Surface energy density for dmt/jkr.
    pub coh: f64,
    /// `contact_gap g0` (extension, report Table 1): the normal law acts once the surface gap
    /// is below g0, overlap h = ri + rj + g0 - r. Kept with the normal law because it moves
    /// where that law starts; 0 is LAMMPS.
    pub gap: f64,
}

/// Normal damping (`damping velocity|mass_velocity|viscoelastic|tsuji`; default viscoelastic).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DampingKind {
    Velocity,
    MassVelocity,
    Viscoelastic,
    Tsuji,
}

impl DampingKind {
    pub const NAMES: &'static [&'static str] =
        &["velocity", "mass_velocity", "viscoelastic", "tsuji"];
    pub fn from_name(s: &str) -> Option<DampingKind> {
        Some(match s {
            "velocity" => DampingKind::Velocity,
            "mass_velocity" => DampingKind::MassVelocity,
            "viscoelastic" => DampingKind::Viscoelastic,
            "tsuji" => DampingKind::Tsuji,
            _ => return None,
        })
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Damping {
    pub kind: DampingKind,
    /// LAMMPS `normal_coeffs[1]`: eta_n, or for tsuji the prefactor alpha(e) from Tsuji's polynomial.
    pub coeff: f64,
}

/// Tsuji's polynomial fit alpha(e) for the restitution coefficient e (LAMMPS pair_coeff, 2021).
pub fn tsuji_alpha(e: f64) -> f64 {
    1.2728 - 4.2783 * e + 11.087 * e.powi(2) - 22.348 * e.powi(3) + 27.467 * e.powi(4)
        - 18.022 * e.powi(5)
        + 4.8218 * e.powi(6)
}

/// Tangential law. The `/force` variants store the elastic force in the history, the others
/// the tangential displacement.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TangentialKind {
    LinearNoHistory,
    LinearHistory,
    Mindlin,
    MindlinRescale,
    MindlinForce,
    MindlinRescaleForce,
    /// Extension: `linear_history` with static and dynamic friction (report 2.5.4).
    LinearHistoryStatic,
    /// Extension: `mindlin` with static and dynamic friction (report 2.5.4).
    MindlinStatic,
}

impl TangentialKind {
    pub const NAMES: &'static [&'static str] = &[
        "linear_nohistory",
        "linear_history",
        "mindlin",
        "mindlin_rescale",
        "mindlin/force",
        "mindlin_rescale/force",
        "linear_history/static",
        "mindlin/static",
    ];
    pub fn from_name(s: &str) -> Option<TangentialKind> {
        Some(match s {
            "linear_nohistory" => TangentialKind::LinearNoHistory,
            "linear_history" => TangentialKind::LinearHistory,
            "mindlin" => TangentialKind::Mindlin,
            "mindlin_rescale" => TangentialKind::MindlinRescale,
            "mindlin/force" => TangentialKind::MindlinForce,
            "mindlin_rescale/force" => TangentialKind::MindlinRescaleForce,
            "linear_history/static" => TangentialKind::LinearHistoryStatic,
            "mindlin/static" => TangentialKind::MindlinStatic,
            _ => return None,
        })
    }
    pub fn has_history(self) -> bool {
        self != TangentialKind::LinearNoHistory
    }
    /// Stiffness scales with the contact radius a.
    pub fn is_mindlin(self) -> bool {
        !matches!(
            self,
            TangentialKind::LinearNoHistory
                | TangentialKind::LinearHistory
                | TangentialKind::LinearHistoryStatic
        )
    }
    /// Keeps the previous contact radius in history slot 3 and rescales on unloading.
    pub fn rescales(self) -> bool {
        matches!(
            self,
            TangentialKind::MindlinRescale | TangentialKind::MindlinRescaleForce
        )
    }
    /// Static/dynamic friction with the sliding flag in history slot 3 (extension).
    pub fn static_dynamic(self) -> bool {
        matches!(
            self,
            TangentialKind::LinearHistoryStatic | TangentialKind::MindlinStatic
        )
    }
    /// Doubles of history: none, the spring (3), plus slot 3 for the previous contact radius
    /// (`*_rescale*`) or the sliding flag (`*/static`).
    pub fn history_len(self) -> usize {
        if !self.has_history() {
            0
        } else if self.rescales() || self.static_dynamic() {
            4
        } else {
            3
        }
    }
    /// History holds the elastic force rather than the displacement.
    pub fn stores_force(self) -> bool {
        matches!(
            self,
            TangentialKind::MindlinForce | TangentialKind::MindlinRescaleForce
        )
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tangential {
    pub kind: TangentialKind,
    /// kt (force/length for linear, per unit contact radius for mindlin: kt a is the stiffness).
    /// `NULL` in the deck means 8 G*, stored here already resolved.
    pub kt: f64,
    /// The deck said `NULL`: kt was derived from the material (matters for mixing).
    pub kt_from_material: bool,
    /// x_gamma,t: tangential damping as a fraction of the normal damping prefactor.
    pub xgammat: f64,
    /// Coulomb friction coefficient (the static one, f_s, for the `/static` models).
    pub mu: f64,
    /// Dynamic friction coefficient f_d (`/static` models; equal to `mu` for the others).
    pub mu_d: f64,
}

/// Rolling resistance (`rolling sds k_roll gamma_roll mu_roll`, or the extension
/// `rolling csh K_M gamma_M f_R` of report eq 19-20: a torsion spring M = -K_M theta_r -
/// gamma_M omega_r on the relative rolling angle, capped at f_R d Fn with d the centre distance).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rolling {
    None,
    Sds {
        k: f64,
        gamma: f64,
        mu: f64,
    },
    /// k_m: torque per radian; gamma: torque per (rad/time); f_r: dimensionless.
    Csh {
        k_m: f64,
        gamma: f64,
        f_r: f64,
    },
}

/// Twisting resistance (`twisting marshall` or `twisting sds k gamma mu`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Twisting {
    None,
    Marshall,
    Sds { k: f64, gamma: f64, mu: f64 },
}

/// Mixing of Young's moduli as LAMMPS `mix_stiffnessE`: E* = 1/((1-nu_i^2)/E_i + (1-nu_j^2)/E_j).
#[inline]
pub fn mix_stiffness_e(ei: f64, ej: f64, nui: f64, nuj: f64) -> f64 {
    1.0 / ((1.0 - nui * nui) / ei + (1.0 - nuj * nuj) / ej)
}

/// Mixing of shear moduli as LAMMPS `mix_stiffnessG`: G* = 1/(2(2-nu_i)(1+nu_i)/E_i + same j).
#[inline]
pub fn mix_stiffness_g(ei: f64, ej: f64, nui: f64, nuj: f64) -> f64 {
    1.0 / (2.0 * (2.0 - nui) * (1.0 + nui) / ei + 2.0 * (2.0 - nuj) * (1.0 + nuj) / ej)
}

/// Geometric mean, LAMMPS `mix_geom`.
#[inline]
pub fn mix_geom(a: f64, b: f64) -> f64 {
    (a * b).sqrt()
}
