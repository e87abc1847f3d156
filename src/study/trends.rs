//! The trends of the report's sections 3.2-3.6 as checkable statements, each evaluated on the
//! study's results: holds, fails, or cannot be evaluated (with the reason). The tests behind
//! the words are stated in docs/study.md:
//!
//! * "increases": the last value (largest x) exceeds the first and Spearman's rank
//!   correlation of the values with x is at least 0.8;
//! * "rises mostly in the first step": the increase from the first to the second x is larger
//!   than the increase from the second to the last (increments, for K_M on its log scale);
//! * "is steeper over the first step": the slope from the first to the second x is larger than
//!   the slope from the second to the last (for the cohesive force);
//! * "is almost unchanged": |last - first| < 10 % of the first;
//! * "the increase is larger at higher packing": last - first at 0.64 exceeds that at 0.56;
//! * sensitivity rankings compare [`Results::sensitivity`] at `sensitivity_packing`.
//!
//! To add a trend: push a [`Trend`] in [`evaluate`] built from these helpers.

use super::config::Role;
use super::results::{Quantity, Results};
use crate::analysis::g;
use crate::plot::sig3;

#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    Holds,
    Fails,
    NotEvaluated(String),
}

#[derive(Clone, Debug)]
pub struct Trend {
    pub section: &'static str,
    pub statement: String,
    pub verdict: Verdict,
    /// The numbers behind the verdict.
    pub evidence: String,
}

/// The report's packings for which sections 3.2-3.5 state their trends.
const PACKINGS: [f64; 2] = [0.56, 0.64];

fn spearman(v: &[(f64, f64)]) -> f64 {
    let rank = |k: usize| -> Vec<f64> {
        let mut idx: Vec<usize> = (0..v.len()).collect();
        idx.sort_by(|&a, &b| {
            let (x, y) = (v[a], v[b]);
            if k == 0 {
                x.0.total_cmp(&y.0)
            } else {
                x.1.total_cmp(&y.1)
            }
        });
        let mut r = vec![0.0; v.len()];
        for (pos, &i) in idx.iter().enumerate() {
            r[i] = pos as f64;
        }
        r
    };
    let (rx, ry) = (rank(0), rank(1));
    let n = v.len() as f64;
    let d2: f64 = rx.iter().zip(&ry).map(|(a, b)| (a - b).powi(2)).sum();
    1.0 - 6.0 * d2 / (n * (n * n - 1.0))
}

fn list(v: &[(f64, f64)]) -> String {
    v.iter()
        .map(|(x, y)| format!("{} -> {}", g(*x), sig3(*y)))
        .collect::<Vec<_>>()
        .join(", ")
}

type Check = fn(&[(f64, f64)]) -> Result<(bool, String), String>;

fn increases(v: &[(f64, f64)]) -> Result<(bool, String), String> {
    if v.len() < 2 {
        return Err(format!("{} analysed runs on the line, need 2", v.len()));
    }
    let rho = if v.len() > 2 { spearman(v) } else { 1.0 };
    let ok = v[v.len() - 1].1 > v[0].1 && rho >= 0.8;
    Ok((ok, format!("{} (Spearman {:.2})", list(v), rho)))
}

fn first_step_dominates(v: &[(f64, f64)]) -> Result<(bool, String), String> {
    if v.len() < 3 {
        return Err(format!("{} analysed runs on the line, need 3", v.len()));
    }
    let (a, b) = (v[1].1 - v[0].1, v[v.len() - 1].1 - v[1].1);
    Ok((
        a > b,
        format!("{}; first step +{}, rest +{}", list(v), sig3(a), sig3(b)),
    ))
}

fn first_slope_steeper(v: &[(f64, f64)]) -> Result<(bool, String), String> {
    if v.len() < 3 {
        return Err(format!("{} analysed runs on the line, need 3", v.len()));
    }
    let n = v.len() - 1;
    let a = (v[1].1 - v[0].1) / (v[1].0 - v[0].0);
    let b = (v[n].1 - v[1].1) / (v[n].0 - v[1].0);
    Ok((
        a > b,
        format!(
            "{}; slope first step {}, beyond {}",
            list(v),
            sig3(a),
            sig3(b)
        ),
    ))
}

fn unchanged(v: &[(f64, f64)]) -> Result<(bool, String), String> {
    if v.len() < 2 {
        return Err(format!("{} analysed runs on the line, need 2", v.len()));
    }
    let rel = (v[v.len() - 1].1 - v[0].1) / v[0].1;
    Ok((
        rel.abs() < 0.1,
        format!("{}; change {:+.1}%", list(v), 100.0 * rel),
    ))
}

fn param_name(role: Role) -> &'static str {
    match role {
        Role::Packing => "packing ratio",
        Role::RotationalStiffness => "rotational stiffness K_M",
        Role::Cohesion => "normal cohesive force",
        Role::Friction => "sliding friction coefficient",
        Role::ParticleModulus => "particle elastic modulus E",
        Role::Other => "parameter",
    }
}

struct Ctx<'r, 'a> {
    r: &'r Results<'a>,
    out: Vec<Trend>,
}

impl Ctx<'_, '_> {
    fn push(
        &mut self,
        section: &'static str,
        statement: String,
        res: Result<(bool, String), String>,
    ) {
        let (verdict, evidence) = match res {
            Ok((true, e)) => (Verdict::Holds, e),
            Ok((false, e)) => (Verdict::Fails, e),
            Err(e) => (Verdict::NotEvaluated(e.clone()), e),
        };
        self.out.push(Trend {
            section,
            statement,
            verdict,
            evidence,
        });
    }

    /// A statement about quantity `q` along the sweep of `role`, at each report packing.
    fn per_packing(
        &mut self,
        section: &'static str,
        role: Role,
        q: Quantity,
        what: &str,
        check: Check,
        packings: &[f64],
    ) {
        for &p in packings {
            let statement = format!(
                "{} {what} with the {} (packing {p})",
                q.symbol(),
                param_name(role)
            );
            let res = match (self.r.study.role(role), self.r.at_packing(p)) {
                (None, _) => Err(format!("no sweep has role '{}'", role.name())),
                (_, None) => Err(format!("packing {p} is not among the across values")),
                (Some(s), Some(at)) => check(&self.r.values(s, at, q)),
            };
            self.push(section, statement, res);
        }
    }

    /// "The increase of q with the parameter is larger at packing 0.64 than at 0.56."
    fn denser_gains_more(&mut self, section: &'static str, role: Role, q: Quantity) {
        let statement = format!(
            "the increase of {} with the {} is larger at packing 0.64 than at 0.56",
            q.symbol(),
            param_name(role)
        );
        let gain = |p: f64| -> Result<f64, String> {
            let s = self
                .r
                .study
                .role(role)
                .ok_or(format!("no sweep has role '{}'", role.name()))?;
            let at = match self.r.at_packing(p) {
                Some(Some(a)) => Some(a),
                _ => {
                    return Err(format!(
                        "packing {p} is not among the packing sweep's values (across)"
                    ))
                }
            };
            let v = self.r.values(s, at, q);
            match (v.first(), v.last()) {
                (Some(a), Some(b)) if v.len() >= 2 => Ok(b.1 - a.1),
                _ => Err(format!("fewer than 2 analysed runs at packing {p}")),
            }
        };
        let res = gain(0.56).and_then(|a| {
            gain(0.64).map(|b| {
                (
                    b > a,
                    format!("increase {} at 0.56, {} at 0.64", sig3(a), sig3(b)),
                )
            })
        });
        self.push(section, statement, res);
    }

    /// Ranking of the sensitivities of q at the sensitivity packing.
    fn ranking(&mut self, q: Quantity, role: Role, largest: bool) {
        let statement = format!(
            "the {} has the {} normalized sensitivity of {} of all swept parameters (Figure 26)",
            param_name(role),
            if largest { "largest" } else { "smallest" },
            q.symbol()
        );
        let res = self.sensitivities(q).and_then(|all| {
            let mine = all
                .iter()
                .find(|(r, _)| *r == role)
                .map(|x| x.1)
                .ok_or(format!(
                    "no sensitivity for the {} (sweep missing or runs failed)",
                    param_name(role)
                ))?;
            if all.len() < 2 {
                return Err("fewer than 2 parameters with a sensitivity".into());
            }
            let ok = all.iter().filter(|(r, _)| *r != role).all(|(_, v)| {
                if largest {
                    mine > *v
                } else {
                    mine < *v
                }
            });
            Ok((ok, describe(&all)))
        });
        self.push("3.6", statement, res);
    }

    fn sensitivities(&self, q: Quantity) -> Result<Vec<(Role, f64)>, String> {
        let at = match self.r.at_packing(self.r.study.sensitivity_packing) {
            Some(a) => a,
            None => {
                return Err(format!(
                    "packing {} is not among the across values",
                    self.r.study.sensitivity_packing
                ))
            }
        };
        let mut v = Vec::new();
        for (s, sw) in self.r.study.sweeps.iter().enumerate() {
            if sw.role == Role::Other {
                continue;
            }
            let at = if Some(s) == self.r.study.across {
                None
            } else {
                at
            };
            if let Some(e) = self.r.sensitivity(s, at, q) {
                v.push((sw.role, e));
            }
        }
        Ok(v)
    }
}

fn describe(all: &[(Role, f64)]) -> String {
    all.iter()
        .map(|(r, v)| format!("{}: {}", r.name(), sig3(*v)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Every trend statement, evaluated.
pub fn evaluate(r: &Results) -> Vec<Trend> {
    use Quantity::*;
    use Role::*;
    let mut c = Ctx { r, out: Vec::new() };
    let inc: Check = increases;
    let both = &PACKINGS;
    // Section 2.8 / Table 2: the packing itself, at the baseline.
    for q in [PeakLoad, Modulus, Hardness] {
        let statement = format!(
            "{} increases with the packing ratio (baseline parameters)",
            q.symbol()
        );
        let res = match r.study.role(Packing) {
            None => Err("no sweep has role 'packing'".into()),
            Some(s) => increases(&r.values(s, None, q)),
        };
        c.push("2.8", statement, res);
    }
    // 3.2 rotational stiffness.
    c.per_packing("3.2", RotationalStiffness, Modulus, "increases", inc, both);
    c.per_packing("3.2", RotationalStiffness, Hardness, "increases", inc, both);
    c.per_packing(
        "3.2",
        RotationalStiffness,
        Modulus,
        "rises mostly in the first step (1e-4 to 1 nN nm/rad)",
        first_step_dominates,
        both,
    );
    c.per_packing(
        "3.2",
        RotationalStiffness,
        Hardness,
        "rises mostly in the first step (1e-4 to 1 nN nm/rad)",
        first_step_dominates,
        both,
    );
    {
        let statement = "at packing 0.74 the specimen cracks (a load drop) for K_M <= 1 nN nm/rad and not for K_M >= 10".to_string();
        let res = match (r.study.role(RotationalStiffness), r.at_packing(0.74)) {
            (None, _) => Err("no sweep has role 'rotational_stiffness'".into()),
            (_, None) => Err("packing 0.74 is not among the across values".into()),
            (Some(s), Some(at)) => {
                let line = r.line(s, at);
                let drops: Vec<(f64, Option<usize>)> = line
                    .iter()
                    .map(|p| (p.x, p.metrics().map(|m| m.load_drops)))
                    .collect();
                if drops.iter().any(|d| d.1.is_none()) || drops.is_empty() {
                    Err("some runs at 0.74 have no analysis (load drops unknown)".into())
                } else {
                    let ok = drops.iter().all(|&(x, d)| {
                        let d = d.unwrap_or(0);
                        if x <= 1.0 {
                            d > 0
                        } else if x >= 10.0 {
                            d == 0
                        } else {
                            true
                        }
                    });
                    let ev = drops
                        .iter()
                        .map(|(x, d)| format!("{}: {} load drops", g(*x), d.unwrap_or(0)))
                        .collect::<Vec<_>>()
                        .join(", ");
                    Ok((ok, ev))
                }
            }
        };
        c.push("3.2", statement, res);
    }
    // 3.3 normal cohesive force.
    c.per_packing("3.3", Cohesion, Modulus, "increases", inc, both);
    c.per_packing("3.3", Cohesion, Hardness, "increases", inc, both);
    c.per_packing(
        "3.3",
        Cohesion,
        Modulus,
        "is steeper over the first step (0.19 to 0.38 nN)",
        first_slope_steeper,
        both,
    );
    c.per_packing(
        "3.3",
        Cohesion,
        Hardness,
        "is steeper over the first step (0.19 to 0.38 nN)",
        first_slope_steeper,
        both,
    );
    c.denser_gains_more("3.3", Cohesion, Modulus);
    c.denser_gains_more("3.3", Cohesion, Hardness);
    // 3.4 sliding friction.
    c.per_packing("3.4", Friction, Modulus, "increases", inc, both);
    c.per_packing("3.4", Friction, Hardness, "increases", inc, both);
    c.denser_gains_more("3.4", Friction, Modulus);
    c.denser_gains_more("3.4", Friction, Hardness);
    // 3.5 particle modulus.
    c.per_packing(
        "3.5",
        ParticleModulus,
        Modulus,
        "is almost unchanged (within 10%)",
        unchanged,
        &[0.56],
    );
    c.per_packing("3.5", ParticleModulus, Modulus, "increases", inc, &[0.64]);
    c.per_packing(
        "3.5",
        ParticleModulus,
        Hardness,
        "is almost unchanged (within 10%)",
        unchanged,
        both,
    );
    c.per_packing("3.5", ParticleModulus, PeakLoad, "increases", inc, both);
    // 3.6 the summary of Figure 26.
    c.ranking(Modulus, Packing, true);
    c.ranking(Hardness, Packing, true);
    c.ranking(Modulus, RotationalStiffness, false);
    c.ranking(Hardness, RotationalStiffness, false);
    {
        let statement = "the particle elastic modulus affects M more than H (normalized sensitivity of H < that of M)".to_string();
        let res = match (c.sensitivities(Modulus), c.sensitivities(Hardness)) {
            (Ok(m), Ok(h)) => {
                let f = |v: &[(Role, f64)]| {
                    v.iter().find(|x| x.0 == Role::ParticleModulus).map(|x| x.1)
                };
                match (f(&m), f(&h)) {
                    (Some(a), Some(b)) => {
                        Ok((b.abs() < a.abs(), format!("M: {}, H: {}", g(a), g(b))))
                    }
                    _ => Err("no sensitivity for the particle modulus".into()),
                }
            }
            (Err(e), _) | (_, Err(e)) => Err(e),
        };
        c.push("3.6", statement, res);
    }
    c.out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_words_have_their_stated_tests() {
        let up = [(1.0, 1.0), (2.0, 3.0), (3.0, 3.5)];
        assert!(increases(&up).unwrap().0);
        assert!(!increases(&[(1.0, 3.0), (2.0, 1.0), (3.0, 2.0)]).unwrap().0);
        // Ends higher but ranks scrambled: Spearman 0.4 < 0.8.
        assert!(
            !increases(&[(1.0, 1.0), (2.0, 3.0), (3.0, 0.5), (4.0, 4.0)])
                .unwrap()
                .0
        );
        assert!(increases(&up[..1]).is_err());
        assert!(first_step_dominates(&up).unwrap().0);
        assert!(
            !first_step_dominates(&[(1.0, 1.0), (2.0, 1.5), (3.0, 3.0)])
                .unwrap()
                .0
        );
        // Slope 2 then 0.25: steeper first; increments 2 vs 2.5 would say otherwise.
        let v = [(1.0, 0.0), (2.0, 2.0), (12.0, 4.5)];
        assert!(first_slope_steeper(&v).unwrap().0);
        assert!(!first_step_dominates(&v).unwrap().0);
        assert!(unchanged(&[(1.0, 10.0), (2.0, 10.9)]).unwrap().0);
        assert!(!unchanged(&[(1.0, 10.0), (2.0, 11.1)]).unwrap().0);
        assert!((spearman(&[(1.0, 3.0), (2.0, 2.0), (3.0, 1.0)]) + 1.0).abs() < 1e-12);
    }
}
