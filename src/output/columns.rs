//! Per-atom columns of `dump custom` (and the extra arrays of `dump vtk`), named as LAMMPS names them.
//!
//! To add a column: add a variant to [`Attr`], its name to [`ATTR_NAMES`] and to `Attr::from_name`,
//! and its value to `Column::value`. Quantities owned by computes, fixes and variables are not
//! columns of their own: they are [`ColumnRef`]s whose values the simulation hands in.

use crate::atoms::Atoms;
use crate::domain::Domain;
use crate::error::Result;
use crate::input::words::{unknown, Word};

/// A built-in per-atom attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Attr {
    Id,
    Type,
    X(usize),
    /// Unwrapped coordinate (`xu`).
    U(usize),
    /// Scaled coordinate in [0,1) (`xs`).
    S(usize),
    Image(usize),
    V(usize),
    F(usize),
    Omega(usize),
    Torque(usize),
    Radius,
    Diameter,
    Mass,
}

pub const ATTR_NAMES: &[&str] = &[
    "id", "type", "x", "y", "z", "xu", "yu", "zu", "xs", "ys", "zs", "ix", "iy", "iz", "vx", "vy",
    "vz", "fx", "fy", "fz", "omegax", "omegay", "omegaz", "tqx", "tqy", "tqz", "radius",
    "diameter", "mass", "c_ID", "c_ID[i]", "f_ID", "f_ID[i]", "v_name",
];

impl Attr {
    pub fn from_name(s: &str) -> Option<Attr> {
        let axis = |c: char| match c {
            'x' => Some(0),
            'y' => Some(1),
            'z' => Some(2),
            _ => None,
        };
        let last = s.chars().last()?;
        Some(match s {
            "id" => Attr::Id,
            "type" => Attr::Type,
            "x" | "y" | "z" => Attr::X(axis(last)?),
            "xu" | "yu" | "zu" => Attr::U(axis(s.chars().next()?)?),
            "xs" | "ys" | "zs" => Attr::S(axis(s.chars().next()?)?),
            "ix" | "iy" | "iz" => Attr::Image(axis(last)?),
            "vx" | "vy" | "vz" => Attr::V(axis(last)?),
            "fx" | "fy" | "fz" => Attr::F(axis(last)?),
            "omegax" | "omegay" | "omegaz" => Attr::Omega(axis(last)?),
            "tqx" | "tqy" | "tqz" => Attr::Torque(axis(last)?),
            "radius" => Attr::Radius,
            "diameter" => Attr::Diameter,
            "mass" => Attr::Mass,
            _ => return None,
        })
    }
}

/// What a `c_`, `f_` or `v_` column refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RefKind {
    Compute,
    Fix,
    Variable,
    /// A local (per-pair) compute column of `dump local`.
    Local,
}

/// A column whose values come from a compute, a fix or an atom-style variable.
#[derive(Clone, Debug, PartialEq)]
pub struct ColumnRef {
    pub kind: RefKind,
    /// The compute/fix ID or variable name.
    pub name: String,
    /// `c_ID[i]`: the 1-based column of a per-atom array; None for a per-atom vector.
    pub index: Option<usize>,
    /// The word in the deck, for error messages.
    pub word: Word,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Column {
    Attr(Attr),
    Ref(ColumnRef),
}

impl Column {
    /// Parse one column word of `dump custom`.
    pub fn parse(w: &Word) -> Result<Column> {
        let s = w.text.as_str();
        if let Some(a) = Attr::from_name(s) {
            return Ok(Column::Attr(a));
        }
        let (kind, rest) = if let Some(r) = s.strip_prefix("c_") {
            (RefKind::Compute, r)
        } else if let Some(r) = s.strip_prefix("f_") {
            (RefKind::Fix, r)
        } else if let Some(r) = s.strip_prefix("v_") {
            (RefKind::Variable, r)
        } else if s == "mol" {
            return Err(
                w.err("'mol' needs a molecular atom style; atom_style sphere has no molecule IDs")
            );
        } else {
            return Err(unknown(w, "dump custom column", ATTR_NAMES));
        };
        let (name, index) = match rest.split_once('[') {
            Some((n, idx)) => {
                let i = idx
                    .strip_suffix(']')
                    .and_then(|i| i.parse::<usize>().ok())
                    .filter(|&i| i >= 1)
                    .ok_or_else(|| {
                        w.err(format!("bad index in '{s}': expected [i] with i >= 1"))
                    })?;
                if kind == RefKind::Variable {
                    return Err(w.err(format!("'{s}': an atom-style variable has no columns")));
                }
                (n, Some(i))
            }
            None => (rest, None),
        };
        if name.is_empty() {
            return Err(w.err(format!("'{s}': missing ID after the prefix")));
        }
        Ok(Column::Ref(ColumnRef {
            kind,
            name: name.to_string(),
            index,
            word: w.clone(),
        }))
    }

    /// Integer columns use the `int` format (`%d`), all others the `float` one (`%g`).
    pub fn is_int(&self) -> bool {
        matches!(self, Column::Attr(Attr::Id | Attr::Type | Attr::Image(_)))
    }

    /// Value of a built-in attribute of local atom i (integers as exact f64 for sorting).
    #[inline]
    pub fn attr_value(a: Attr, i: usize, domain: &Domain, atoms: &Atoms) -> f64 {
        match a {
            Attr::Id => atoms.tag[i] as f64,
            Attr::Type => atoms.type_[i] as f64,
            Attr::X(d) => atoms.x[i][d],
            // A tilted box unwraps by its edge vectors and scales to lamda coordinates.
            Attr::U(d) if domain.triclinic => domain.unwrap(atoms.x[i], atoms.image[i])[d],
            Attr::S(d) if domain.triclinic => domain.x2lamda(atoms.x[i])[d],
            Attr::U(d) => atoms.x[i][d] + atoms.image[i][d] as f64 * (domain.hi[d] - domain.lo[d]),
            Attr::S(d) => (atoms.x[i][d] - domain.lo[d]) / (domain.hi[d] - domain.lo[d]),
            Attr::Image(d) => atoms.image[i][d] as f64,
            Attr::V(d) => atoms.v[i][d],
            Attr::F(d) => atoms.f[i][d],
            Attr::Omega(d) => atoms.omega[i][d],
            Attr::Torque(d) => atoms.torque[i][d],
            Attr::Radius => atoms.radius[i],
            Attr::Diameter => 2.0 * atoms.radius[i],
            Attr::Mass => atoms.rmass[i],
        }
    }

    /// Integer value of an integer attribute (ids beyond 2^53 stay exact).
    #[inline]
    pub fn attr_int(a: Attr, i: usize, atoms: &Atoms) -> i64 {
        match a {
            Attr::Id => atoms.tag[i],
            Attr::Type => atoms.type_[i] as i64,
            Attr::Image(d) => atoms.image[i][d] as i64,
            _ => 0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Span;

    fn w(s: &str) -> Word {
        Word::new(s, Span::synthetic("test"))
    }

    #[test]
    fn parses_lammps_column_names() {
        assert_eq!(Column::parse(&w("zu")).unwrap(), Column::Attr(Attr::U(2)));
        assert_eq!(
            Column::parse(&w("omegay")).unwrap(),
            Column::Attr(Attr::Omega(1))
        );
        assert_eq!(Column::parse(&w("ys")).unwrap(), Column::Attr(Attr::S(1)));
        match Column::parse(&w("c_stress[3]")).unwrap() {
            Column::Ref(r) => {
                assert_eq!(
                    (r.kind, r.name.as_str(), r.index),
                    (RefKind::Compute, "stress", Some(3))
                )
            }
            c => panic!("{c:?}"),
        }
        match Column::parse(&w("v_e")).unwrap() {
            Column::Ref(r) => assert_eq!((r.kind, r.index), (RefKind::Variable, None)),
            c => panic!("{c:?}"),
        }
    }

    #[test]
    fn rejects_bad_columns_with_the_known_list() {
        let e = Column::parse(&w("vq")).unwrap_err();
        assert!(
            e.msg.contains("known:") && e.msg.contains("omegax"),
            "{}",
            e.msg
        );
        assert!(Column::parse(&w("c_a[0]")).is_err());
        assert!(Column::parse(&w("c_a[x")).is_err());
        assert!(Column::parse(&w("v_a[1]")).is_err());
        assert!(Column::parse(&w("f_")).is_err());
        assert!(Column::parse(&w("mol"))
            .unwrap_err()
            .msg
            .contains("molecular"));
    }
}
