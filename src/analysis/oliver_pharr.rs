//! The Oliver-Pharr quantities (report eq 1-5) from a fitted unloading law:
//! S = dP/dh at h_max, h_c = h_max - eps P_max / S (eps = 0.75, the tangent-intercept form of
//! eq 5 fixed in DESIGN.md), A_c from the area function, M = (sqrt(pi)/2) S / sqrt(A_c),
//! H = P_max / A_c. All in the curve's own units; [`crate::analysis::units`] converts.
//!
//! To add an indenter geometry, give its area function coefficients (see [`AreaFunction`]).

use super::fit::PowerLaw;
use serde::Serialize;

/// The Oliver-Pharr area series A(h) = C0 h^2 + C1 h + C2 h^(1/2) + C3 h^(1/4) + ...,
/// term k >= 1 having the exponent 1/2^(k-1).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AreaFunction {
    pub coeffs: Vec<f64>,
}

/// The report's Berkovich coefficient (eq 4).
pub const BERKOVICH_C0: f64 = 23.96;

impl Default for AreaFunction {
    fn default() -> Self {
        AreaFunction {
            coeffs: vec![BERKOVICH_C0],
        }
    }
}

impl AreaFunction {
    /// The exponent of term k.
    #[inline]
    pub fn exponent(k: usize) -> f64 {
        if k == 0 {
            2.0
        } else {
            0.5f64.powi(k as i32 - 1)
        }
    }
    /// Projected contact area at contact depth `hc` (zero for hc <= 0).
    pub fn area(&self, hc: f64) -> f64 {
        if hc <= 0.0 {
            return 0.0;
        }
        self.coeffs
            .iter()
            .enumerate()
            .map(|(k, c)| c * hc.powf(Self::exponent(k)))
            .sum()
    }
}

/// The results of eq 1-5.
#[derive(Clone, Debug, Serialize)]
pub struct OliverPharr {
    pub h_max: f64,
    pub p_max: f64,
    /// Contact stiffness dP/dh at h_max.
    pub s: f64,
    pub h_c: f64,
    pub a_c: f64,
    /// Indentation modulus (curve units of pressure).
    pub m: f64,
    /// Indentation hardness (curve units of pressure).
    pub h: f64,
}

/// Why eq 1-5 give no answer.
#[derive(Debug, PartialEq)]
pub enum OpError {
    NonPositiveStiffness(f64),
    NonPositiveContactDepth(f64),
    NonPositiveArea(f64),
}

impl std::fmt::Display for OpError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OpError::NonPositiveStiffness(s) => {
                write!(f, "the fitted unloading stiffness S = {s} is not positive")
            }
            OpError::NonPositiveContactDepth(hc) => write!(
                f,
                "the contact depth h_c = h_max - eps P_max/S = {hc} is not positive: the unloading is too soft for eq 5"
            ),
            OpError::NonPositiveArea(a) => write!(
                f,
                "the area function gives A_c = {a} at the contact depth: check its coefficients"
            ),
        }
    }
}

/// Eq 1-5 at (h_max, P_max) with the stiffness of `fit`, `eps` the geometry factor (0.75).
pub fn compute(
    h_max: f64,
    p_max: f64,
    fit: &PowerLaw,
    area: &AreaFunction,
    eps: f64,
) -> Result<OliverPharr, OpError> {
    let s = fit.slope(h_max);
    if s.is_nan() || s <= 0.0 {
        return Err(OpError::NonPositiveStiffness(s));
    }
    let h_c = h_max - eps * p_max / s;
    if h_c.is_nan() || h_c <= 0.0 {
        return Err(OpError::NonPositiveContactDepth(h_c));
    }
    let a_c = area.area(h_c);
    if a_c.is_nan() || a_c <= 0.0 {
        return Err(OpError::NonPositiveArea(a_c));
    }
    Ok(OliverPharr {
        h_max,
        p_max,
        s,
        h_c,
        a_c,
        m: modulus(s, a_c),
        h: p_max / a_c,
    })
}

/// Eq 1: M = (sqrt(pi)/2) S / sqrt(A).
pub fn modulus(s: f64, a: f64) -> f64 {
    0.5 * std::f64::consts::PI.sqrt() * s / a.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn area_series_terms() {
        let a = AreaFunction::default();
        assert_eq!(a.area(2.0), 23.96 * 4.0);
        let a = AreaFunction {
            coeffs: vec![24.5, 3.0, 2.0, 1.0],
        };
        let h: f64 = 16.0;
        let want = 24.5 * h * h + 3.0 * h + 2.0 * h.sqrt() + 1.0 * h.powf(0.25);
        assert!((a.area(h) - want).abs() < 1e-12 * want);
        assert_eq!(a.area(0.0), 0.0);
        assert_eq!(a.area(-1.0), 0.0);
    }

    #[test]
    fn closed_form_values() {
        // P = b (h - hp)^m: S = b m (hmax - hp)^(m-1).
        let fit = PowerLaw {
            b: 10.0,
            m: 1.5,
            h_p: 16.0,
            n: 10,
            r2: 1.0,
            rms: 0.0,
            iterations: 0,
            h_p_min: 0.0,
            at_bound: false,
        };
        let (hmax, pmax) = (25.0, 10.0 * 27.0);
        let r = compute(hmax, pmax, &fit, &AreaFunction::default(), 0.75).unwrap();
        assert_eq!(r.s, 10.0 * 1.5 * 3.0);
        // h_c = 25 - 0.75 * 270 / 45 = 20.5
        assert!((r.h_c - 20.5).abs() < 1e-12);
        assert!((r.a_c - 23.96 * 20.5 * 20.5).abs() < 1e-9);
        assert!((r.h - 270.0 / (23.96 * 420.25)).abs() < 1e-15);
        let m = std::f64::consts::PI.sqrt() / 2.0 * 45.0 / (23.96f64 * 420.25).sqrt();
        assert!((r.m - m).abs() < 1e-14);
    }

    #[test]
    fn soft_unloading_has_no_contact_depth() {
        let fit = PowerLaw {
            b: 1.0,
            m: 1.0,
            h_p: 0.0,
            n: 10,
            r2: 1.0,
            rms: 0.0,
            iterations: 0,
            h_p_min: 0.0,
            at_bound: false,
        };
        // S = 1, P_max = 100 at h_max = 10: h_c = 10 - 75 < 0.
        let e = compute(10.0, 100.0, &fit, &AreaFunction::default(), 0.75).unwrap_err();
        assert!(matches!(e, OpError::NonPositiveContactDepth(_)));
    }
}
