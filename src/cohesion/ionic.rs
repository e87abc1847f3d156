//! The ionic-correlation force between two C-S-H spheres as a tabulated curve of surface gap
//! (report section 2.5.1.2, Figure 7), read from a two-column text file:
//!
//! ```text
//! # comments and blank lines are ignored
//! # gap [nm]   force [nN] (negative = attraction)
//! 0.45  -0.029
//! 0.55  -0.179
//! ```
//!
//! Between points the force is interpolated linearly; below the first gap it keeps the first
//! value, beyond the last gap it is zero. The Monte Carlo of the ionic issue will write files of
//! this form; until then `data/ionic-report-fig7.txt` (built in as [`REPORT_FIG7`]) stands in.

use crate::error::{Error, Result};

/// The default curve shipped in `data/ionic-report-fig7.txt` (sigma = 0.57 C/m2, Table 1).
pub const REPORT_FIG7: &str = include_str!("../../data/ionic-report-fig7.txt");

/// Gap [nm] -> force [nN] samples, gaps strictly increasing.
#[derive(Clone, Debug, PartialEq)]
pub struct IonicCurve {
    pub gap: Vec<f64>,
    pub force: Vec<f64>,
}

impl IonicCurve {
    /// Parse the two-column text; `what` names the source in errors.
    pub fn parse(text: &str, what: &str) -> Result<IonicCurve> {
        let mut gap = Vec::new();
        let mut force = Vec::new();
        for (k, line) in text.lines().enumerate() {
            let line = line.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let cols: Vec<&str> = line.split_whitespace().collect();
            let num = |s: &str| -> Result<f64> {
                s.parse::<f64>().map_err(|_| {
                    Error::new(format!("{what}:{}: expected a number, found '{s}'", k + 1))
                })
            };
            if cols.len() != 2 {
                return Err(Error::new(format!(
                    "{what}:{}: expected two columns (gap force), found {}",
                    k + 1,
                    cols.len()
                )));
            }
            let (g, f) = (num(cols[0])?, num(cols[1])?);
            if let Some(&last) = gap.last() {
                if g <= last {
                    return Err(Error::new(format!(
                        "{what}:{}: gaps must increase ({g} after {last})",
                        k + 1
                    )));
                }
            }
            gap.push(g);
            force.push(f);
        }
        if gap.len() < 2 {
            return Err(Error::new(format!("{what}: needs at least two points")));
        }
        Ok(IonicCurve { gap, force })
    }

    /// Read a file.
    pub fn read(path: &std::path::Path) -> Result<IonicCurve> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::new(format!("cannot read ionic file {}: {e}", path.display())))?;
        Self::parse(&text, &path.display().to_string())
    }

    /// The built-in report curve.
    pub fn report_fig7() -> IonicCurve {
        Self::parse(REPORT_FIG7, "data/ionic-report-fig7.txt").expect("built-in curve parses")
    }

    /// Force [nN] at `gap` [nm].
    pub fn force(&self, gap: f64) -> f64 {
        let n = self.gap.len();
        if gap <= self.gap[0] {
            return self.force[0];
        }
        if gap > self.gap[n - 1] {
            return 0.0;
        }
        let k = self.gap.partition_point(|&g| g < gap).max(1);
        let (g0, g1) = (self.gap[k - 1], self.gap[k]);
        let t = (gap - g0) / (g1 - g0);
        self.force[k - 1] + t * (self.force[k] - self.force[k - 1])
    }

    /// The largest gap with a sample: the force is zero beyond it.
    pub fn range(&self) -> f64 {
        self.gap[self.gap.len() - 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_linearly_and_clamps() {
        let c = IonicCurve::parse("# x\n0.5 -1\n1.0 -3 # c\n\n2.0 0\n", "t").unwrap();
        assert_eq!(c.force(0.75), -2.0);
        assert_eq!(c.force(0.2), -1.0);
        assert_eq!(c.force(1.0), -3.0);
        assert_eq!(c.force(1.5), -1.5);
        assert_eq!(c.force(2.5), 0.0);
    }

    #[test]
    fn rejects_bad_files() {
        assert!(IonicCurve::parse("0.5 -1\n0.4 -2\n", "t").is_err());
        assert!(IonicCurve::parse("0.5 -1 3\n0.6 -2\n", "t").is_err());
        assert!(IonicCurve::parse("0.5 x\n0.6 -2\n", "t").is_err());
        assert!(IonicCurve::parse("0.5 -1\n", "t").is_err());
    }

    #[test]
    fn builtin_curve_is_attractive_near_half_a_nanometre() {
        let c = IonicCurve::report_fig7();
        assert!(c.force(0.5) < -0.05);
        assert!(c.force(c.range() + 0.1) == 0.0);
    }
}
