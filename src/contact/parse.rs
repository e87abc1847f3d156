//! Parsing of `pair_coeff I J <granular model words>` and `pair_style gran/* ...`, and mixing of
//! unlike types. Keyword loops mirror the LAMMPS manual pages pair_granular and pair_gran.
//! Extensions (csh-dem only, docs/contact-law.md): the `contact_gap g0` category, the tangential
//! models `linear_history/static` and `mindlin/static` (`... xgammat mu_s mu_d`), and
//! `rolling csh K_M gamma_M f_R`.

use super::models::*;
use super::{ClassicLaw, ClassicStyle, ContactModel, GranularLaw, Law};
use crate::error::{Error, Result};
use crate::input::words::{unknown, Args, Word};

const KEYWORDS: &[&str] = &[
    "hooke",
    "hertz",
    "hertz/material",
    "dmt",
    "jkr",
    "damping",
    "tangential",
    "rolling",
    "twisting",
    "cutoff",
    "limit_damping",
    "contact_gap",
];

/// Poisson's ratio must give positive E* and G*.
fn poisson(args: &mut Args, what: &str) -> Result<f64> {
    let w = args.peek().cloned();
    let nu = args.f64(what)?;
    if !(-1.0 < nu && nu <= 0.5) {
        return Err(w
            .unwrap()
            .err(format!("'{what}' must be in (-1, 0.5], got {nu}")));
    }
    Ok(nu)
}

impl Normal {
    /// The coefficients after a normal model's name, with the raw damping coefficient (its
    /// meaning depends on the `damping` model, which may come later in the line).
    fn parse(kind: NormalKind, args: &mut Args) -> Result<(Normal, f64)> {
        let (k, e, nu, damp, coh);
        if kind.is_material() {
            e = args.positive("E")?;
            damp = args.non_negative("damping")?;
            nu = poisson(args, "Poisson's ratio")?;
            coh = if matches!(kind, NormalKind::Dmt | NormalKind::Jkr) {
                args.non_negative("cohesion")?
            } else {
                0.0
            };
            k = 4.0 / 3.0 * mix_stiffness_e(e, e, nu, nu);
        } else {
            k = args.non_negative("kn")?;
            damp = args.non_negative("damping")?;
            (e, nu, coh) = (0.0, 0.0, 0.0);
        }
        let normal = Normal {
            kind,
            k,
            e,
            nu,
            coh,
            gap: 0.0,
        };
        Ok((normal, damp))
    }
}

impl DampingKind {
    /// The word after `damping`.
    fn parse(args: &mut Args) -> Result<DampingKind> {
        let w = args.word("damping model")?;
        DampingKind::from_name(w.as_str())
            .ok_or_else(|| unknown(w, "damping model", DampingKind::NAMES))
    }
}

/// The words after `tangential`, before `kt NULL` is resolved from the normal model.
struct TangentialWords {
    kind: TangentialKind,
    /// None: `NULL` (8 G* of the normal model's material).
    kt: Option<f64>,
    kt_word: Option<Word>,
    xgammat: f64,
    mu: f64,
    mu_d: f64,
}

impl TangentialWords {
    fn parse(args: &mut Args) -> Result<TangentialWords> {
        let w = args.word("tangential model")?;
        let kind = TangentialKind::from_name(w.as_str())
            .ok_or_else(|| unknown(w, "tangential model", TangentialKind::NAMES))?;
        let mut kt_word = None;
        let kt = if kind.has_history() {
            let kw = args.word("kt")?;
            kt_word = Some(kw.clone());
            if kw.as_str() == "NULL" {
                if !kind.is_mindlin() {
                    return Err(kw.err("kt NULL is allowed only for the mindlin models"));
                }
                None
            } else {
                let v = crate::input::words::parse_f64(kw.as_str()).ok_or_else(|| {
                    kw.err(format!("expected a number for 'kt', found '{}'", kw.text))
                })?;
                if v < 0.0 {
                    return Err(kw.err(format!("'kt' must not be negative, got {v}")));
                }
                Some(v)
            }
        } else {
            Some(0.0)
        };
        let xgammat = args.non_negative("xgammat")?;
        let (mu, mu_d);
        if kind.static_dynamic() {
            mu = args.non_negative("static friction coefficient")?;
            let w = args.peek().cloned();
            mu_d = args.non_negative("dynamic friction coefficient")?;
            if mu_d > mu {
                return Err(w.unwrap().err(format!(
                    "dynamic friction coefficient {mu_d} exceeds the static one {mu}"
                )));
            }
        } else {
            mu = args.non_negative("friction coefficient")?;
            mu_d = mu;
        }
        Ok(TangentialWords {
            kind,
            kt,
            kt_word,
            xgammat,
            mu,
            mu_d,
        })
    }

    /// The model, with `kt NULL` = 8 G* of the normal model's material.
    fn resolve(self, normal: &Normal) -> Result<Tangential> {
        let kt = match self.kt {
            Some(v) => v,
            None if normal.kind.is_material() => {
                8.0 * mix_stiffness_g(normal.e, normal.e, normal.nu, normal.nu)
            }
            None => {
                return Err(self.kt_word.unwrap().err(
                    "kt NULL for a Mindlin model requires a normal model with material \
                     properties (hertz/material, dmt, jkr)",
                ))
            }
        };
        Ok(Tangential {
            kind: self.kind,
            kt,
            kt_from_material: self.kt.is_none(),
            xgammat: self.xgammat,
            mu: self.mu,
            mu_d: self.mu_d,
        })
    }
}

impl Rolling {
    /// The words after `rolling`.
    fn parse(args: &mut Args) -> Result<Rolling> {
        let w = args.choice("rolling model", &["none", "sds", "csh"])?;
        Ok(match w.as_str() {
            "none" => Rolling::None,
            "csh" => Rolling::Csh {
                k_m: args.positive("K_M")?,
                gamma: args.non_negative("gamma_M")?,
                f_r: args.non_negative("f_R")?,
            },
            _ => Rolling::Sds {
                k: args.non_negative("k_roll")?,
                gamma: args.non_negative("gamma_roll")?,
                mu: args.non_negative("mu_roll")?,
            },
        })
    }
}

impl Twisting {
    /// The words after `twisting`.
    fn parse(args: &mut Args) -> Result<Twisting> {
        let w = args.choice("twisting model", &["none", "marshall", "sds"])?;
        Ok(match w.as_str() {
            "none" => Twisting::None,
            "marshall" => Twisting::Marshall,
            _ => Twisting::Sds {
                k: args.non_negative("k_twist")?,
                gamma: args.non_negative("gamma_twist")?,
                mu: args.non_negative("mu_twist")?,
            },
        })
    }
}

impl ContactModel {
    /// Parse the words after `pair_coeff I J` for pair_style granular (also the words after
    /// `fix ID group wall/gran granular`, up to the wall style: stops before `xplane` etc.).
    pub fn parse_granular(args: &mut Args) -> Result<ContactModel> {
        let mut normal: Option<(Normal, f64)> = None; // with its raw damping coefficient
        let mut normal_word = None;
        let mut damping = DampingKind::Viscoelastic;
        let mut tangential: Option<TangentialWords> = None;
        let mut rolling = Rolling::None;
        let mut twisting = Twisting::None;
        let mut cutoff = None;
        let mut limit_damping = false;
        let mut gap = 0.0;

        while let Some(w) = args.peek() {
            if matches!(
                w.as_str(),
                "xplane" | "yplane" | "zplane" | "zcylinder" | "region"
            ) {
                break;
            }
            let kw = args.next_keyword().unwrap();
            match kw.as_str() {
                name @ ("hooke" | "hertz" | "hertz/material" | "dmt" | "jkr") => {
                    let kind = NormalKind::from_name(name).unwrap();
                    normal = Some(Normal::parse(kind, args)?);
                    normal_word = Some(kw);
                }
                "damping" => damping = DampingKind::parse(args)?,
                "tangential" => tangential = Some(TangentialWords::parse(args)?),
                "rolling" => rolling = Rolling::parse(args)?,
                "twisting" => twisting = Twisting::parse(args)?,
                "cutoff" => cutoff = Some(args.positive("cutoff")?),
                "limit_damping" => limit_damping = true,
                "contact_gap" => gap = args.non_negative("g0")?,
                _ => return Err(unknown(kw, "granular keyword", KEYWORDS)),
            }
        }

        let Some((mut normal, raw_damp)) = normal else {
            return Err(args.missing("normal model (hooke, hertz, hertz/material, dmt, jkr)"));
        };
        normal.gap = gap;
        let Some(tangential) = tangential else {
            return Err(args.missing("tangential model (tangential ...)"));
        };
        let nw = normal_word.unwrap();
        let tangential = tangential.resolve(&normal)?;
        if limit_damping && matches!(normal.kind, NormalKind::Jkr | NormalKind::Dmt) {
            return Err(nw.err("limit_damping cannot be used with the jkr or dmt models"));
        }
        let coeff = match damping {
            DampingKind::Tsuji => tsuji_alpha(raw_damp),
            _ => raw_damp,
        };
        let law = GranularLaw::new(
            normal,
            Damping {
                kind: damping,
                coeff,
            },
            tangential,
            rolling,
            twisting,
            limit_damping,
        );
        Ok(ContactModel {
            law: Law::Granular(law),
            cutoff,
        })
    }

    /// Build from `pair_style gran/hooke|gran/hooke/history|gran/hertz/history kn kt gamman
    /// gammat xmu dampflag [limit_damping]` (also fix wall/gran with those styles). `args` is
    /// positioned at kn. kt NULL = 2/7 kn, gammat NULL = gamman/2, dampflag 0 = no gammat.
    pub fn parse_gran(style: &str, args: &mut Args) -> Result<ContactModel> {
        let style = match style {
            "gran/hooke" | "hooke" => ClassicStyle::Hooke,
            "gran/hooke/history" | "hooke/history" => ClassicStyle::HookeHistory,
            "gran/hertz/history" | "hertz/history" => ClassicStyle::HertzHistory,
            other => {
                return Err(Error::new(format!(
                    "unknown granular style '{other}' (known: gran/hooke, gran/hooke/history, gran/hertz/history)"
                )))
            }
        };
        let kn = args.non_negative("kn")?;
        let kt = match args.peek().map(|w| w.as_str()) {
            Some("NULL") => {
                args.next_word();
                kn * 2.0 / 7.0
            }
            _ => args.non_negative("kt")?,
        };
        let gamman = args.non_negative("gamma_n")?;
        let gammat = match args.peek().map(|w| w.as_str()) {
            Some("NULL") => {
                args.next_word();
                0.5 * gamman
            }
            _ => args.non_negative("gamma_t")?,
        };
        let xmu_w = args.peek().cloned();
        let xmu = args.non_negative("xmu")?;
        if xmu > 10000.0 {
            return Err(xmu_w.unwrap().err("'xmu' must not exceed 10000"));
        }
        let df = args.word("dampflag")?;
        let gammat = match df.as_str() {
            "0" => 0.0,
            "1" => gammat,
            _ => return Err(df.err(format!("dampflag must be 0 or 1, found '{}'", df.text))),
        };
        let mut limit_damping = false;
        if let Some(w) = args.peek() {
            if w.as_str() == "limit_damping" {
                args.next_word();
                limit_damping = true;
            }
        }
        // kn, kt are in force/area for Hertz; LAMMPS divides by nktv2p, which is 1 in every
        // unit system a granular deck can use (si, cgs, micro, nano, lj).
        Ok(ContactModel {
            law: Law::Classic(ClassicLaw {
                style,
                kn,
                kt,
                gamman,
                gammat,
                xmu,
                limit_damping,
            }),
            cutoff: None,
        })
    }

    /// Mix the models of types I,I and J,J for the unlike pair I,J (no explicit pair_coeff):
    /// same sub-models required; E* from both materials (4/3 mix_stiffnessE), kt = 8 G* from
    /// both materials when both said NULL, geometric means of every other coefficient.
    /// (The Debian lmp gets this wrong; see the module docs.)
    pub fn mix(a: &ContactModel, b: &ContactModel) -> Result<ContactModel> {
        let (ga, gb) = match (&a.law, &b.law) {
            (Law::Granular(ga), Law::Granular(gb)) => (ga, gb),
            (Law::Classic(ca), Law::Classic(cb)) if ca == cb => return Ok(a.clone()),
            _ => return Err(Error::new("cannot mix different granular pair styles")),
        };
        let same = ga.normal.kind == gb.normal.kind
            && ga.damping.kind == gb.damping.kind
            && ga.tangential.kind == gb.tangential.kind
            && std::mem::discriminant(&ga.rolling) == std::mem::discriminant(&gb.rolling)
            && std::mem::discriminant(&ga.twisting) == std::mem::discriminant(&gb.twisting);
        if !same {
            return Err(Error::new(
                "granular pair style functional forms are different, cannot mix coefficients; \
                 set this type pair explicitly with pair_coeff",
            ));
        }
        let (na, nb) = (&ga.normal, &gb.normal);
        let k = if na.kind.is_material() {
            4.0 / 3.0 * mix_stiffness_e(na.e, nb.e, na.nu, nb.nu)
        } else {
            mix_geom(na.k, nb.k)
        };
        let normal = Normal {
            kind: na.kind,
            k,
            // effective values: only used for display; the law reads k
            e: mix_geom(na.e, nb.e),
            nu: 0.5 * (na.nu + nb.nu),
            coh: mix_geom(na.coh, nb.coh),
            // each surface carries half the gap
            gap: 0.5 * (na.gap + nb.gap),
        };
        let (ta, tb) = (&ga.tangential, &gb.tangential);
        let kt = if ta.kt_from_material && tb.kt_from_material {
            8.0 * mix_stiffness_g(na.e, nb.e, na.nu, nb.nu)
        } else {
            mix_geom(ta.kt, tb.kt)
        };
        let tangential = Tangential {
            kind: ta.kind,
            kt,
            kt_from_material: ta.kt_from_material && tb.kt_from_material,
            xgammat: mix_geom(ta.xgammat, tb.xgammat),
            mu: mix_geom(ta.mu, tb.mu),
            mu_d: mix_geom(ta.mu_d, tb.mu_d),
        };
        let rolling = match (ga.rolling, gb.rolling) {
            (
                Rolling::Sds {
                    k: k1,
                    gamma: g1,
                    mu: m1,
                },
                Rolling::Sds {
                    k: k2,
                    gamma: g2,
                    mu: m2,
                },
            ) => Rolling::Sds {
                k: mix_geom(k1, k2),
                gamma: mix_geom(g1, g2),
                mu: mix_geom(m1, m2),
            },
            (
                Rolling::Csh {
                    k_m: k1,
                    gamma: g1,
                    f_r: f1,
                },
                Rolling::Csh {
                    k_m: k2,
                    gamma: g2,
                    f_r: f2,
                },
            ) => Rolling::Csh {
                k_m: mix_geom(k1, k2),
                gamma: mix_geom(g1, g2),
                f_r: mix_geom(f1, f2),
            },
            _ => Rolling::None,
        };
        let twisting = match (ga.twisting, gb.twisting) {
            (
                Twisting::Sds {
                    k: k1,
                    gamma: g1,
                    mu: m1,
                },
                Twisting::Sds {
                    k: k2,
                    gamma: g2,
                    mu: m2,
                },
            ) => Twisting::Sds {
                k: mix_geom(k1, k2),
                gamma: mix_geom(g1, g2),
                mu: mix_geom(m1, m2),
            },
            (t, _) => t,
        };
        let damping = Damping {
            kind: ga.damping.kind,
            coeff: mix_geom(ga.damping.coeff, gb.damping.coeff),
        };
        let law = GranularLaw::new(
            normal,
            damping,
            tangential,
            rolling,
            twisting,
            ga.limit_damping && gb.limit_damping,
        );
        let cutoff = match (a.cutoff, b.cutoff) {
            (Some(x), Some(y)) => Some(x.max(y)),
            (x, y) => x.or(y),
        };
        Ok(ContactModel {
            law: Law::Granular(law),
            cutoff,
        })
    }
}
