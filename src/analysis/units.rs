//! Units of a load-depth curve: the LAMMPS unit style it was written in fixes the length, force
//! and pressure units, and the factor that turns the curve's pressure unit into GPa.
//!
//! To add a style, add a row to [`CurveUnits::NAMES`] and to [`CurveUnits::from_name`].

use serde::Serialize;

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CurveUnits {
    pub style: &'static str,
    pub length: &'static str,
    pub force: &'static str,
    pub pressure: &'static str,
    /// GPa per pressure unit; None for `lj` (reduced units have no GPa).
    pub to_gpa: Option<f64>,
}

impl CurveUnits {
    pub const NAMES: [&'static str; 5] = ["nano", "si", "micro", "cgs", "lj"];

    pub fn from_name(name: &str) -> Option<CurveUnits> {
        let (length, force, pressure, to_gpa) = match name {
            // nm, ag nm/ns^2 = 1 pN, pN/nm^2 = 1 MPa.
            "nano" => ("nm", "pN", "MPa", Some(1e-3)),
            "si" => ("m", "N", "Pa", Some(1e-9)),
            // um, pg um/us^2 = 1 nN, nN/um^2 = 1 kPa.
            "micro" => ("um", "nN", "kPa", Some(1e-6)),
            // cm, dyne, dyne/cm^2 = 0.1 Pa.
            "cgs" => ("cm", "dyne", "dyne/cm^2", Some(1e-10)),
            "lj" => ("sigma", "epsilon/sigma", "epsilon/sigma^3", None),
            _ => return None,
        };
        let style = Self::NAMES.iter().find(|n| **n == name)?;
        Some(CurveUnits {
            style,
            length,
            force,
            pressure,
            to_gpa,
        })
    }

    /// A pressure in curve units as GPa (or unchanged under lj).
    pub fn gpa(&self, p: f64) -> f64 {
        self.to_gpa.map_or(p, |f| p * f)
    }

    /// The unit the reported M and H are in.
    pub fn report_pressure(&self) -> &'static str {
        if self.to_gpa.is_some() {
            "GPa"
        } else {
            self.pressure
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nano_and_si_give_the_same_gpa() {
        // 1 nN on 1 nm^2 is 1 GPa: 1000 pN/nm^2 in nano, 1e-9 N / 1e-18 m^2 in si.
        let nano = CurveUnits::from_name("nano").unwrap();
        let si = CurveUnits::from_name("si").unwrap();
        assert!((nano.gpa(1000.0) - 1.0).abs() < 1e-15);
        assert!((si.gpa(1e-9 / 1e-18) - 1.0).abs() < 1e-12);
        let micro = CurveUnits::from_name("micro").unwrap();
        // 1 nN/um^2 = 1e-9 N / 1e-12 m^2 = 1 kPa = 1e-6 GPa.
        assert_eq!(micro.gpa(1.0), 1e-6);
        assert!(CurveUnits::from_name("real").is_none());
        assert_eq!(CurveUnits::from_name("lj").unwrap().gpa(3.0), 3.0);
    }
}
