//! The finished study as lines through parameter space: the runs along one sweep with every
//! other sweep at its baseline (and the `across` sweep, usually packing, at a given value).
//! Figures, trends and the sensitivity all read the results through [`Results::line`].

use super::config::{Role, Run, Study};
use super::runner::{Metrics, Record};

pub struct Results<'a> {
    pub study: &'a Study,
    pub plan: &'a [Run],
    pub records: &'a [Record],
}

/// One point of a line: the sweep's x, the run and its record.
#[derive(Clone, Copy)]
pub struct Point<'a> {
    pub x: f64,
    pub run: &'a Run,
    pub rec: &'a Record,
}

impl Point<'_> {
    pub fn metrics(&self) -> Option<&Metrics> {
        self.rec.metrics.as_ref()
    }
}

/// Which quantity of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Quantity {
    Modulus,
    Hardness,
    PeakLoad,
}

impl Quantity {
    pub fn of(self, m: &Metrics) -> f64 {
        match self {
            Quantity::Modulus => m.modulus,
            Quantity::Hardness => m.hardness,
            Quantity::PeakLoad => m.peak_load,
        }
    }
    pub fn symbol(self) -> &'static str {
        match self {
            Quantity::Modulus => "M",
            Quantity::Hardness => "H",
            Quantity::PeakLoad => "P_max",
        }
    }
}

impl<'a> Results<'a> {
    /// The runs along sweep `s`, the `across` sweep at value index `at` (ignored when there is
    /// no across sweep or `s` is it), every other sweep at its reference; sorted by x.
    pub fn line(&self, s: usize, at: Option<usize>) -> Vec<Point<'a>> {
        let st = self.study;
        let mut pts: Vec<Point<'a>> = self
            .plan
            .iter()
            .zip(self.records)
            .filter(|(run, _)| {
                run.index.iter().enumerate().all(|(k, &j)| {
                    if k == s {
                        true
                    } else if Some(k) == st.across {
                        at.is_none_or(|a| a == j)
                    } else {
                        j == st.sweeps[k].reference
                    }
                })
            })
            .map(|(run, rec)| Point {
                x: st.sweeps[s].x[run.index[s]],
                run,
                rec,
            })
            .collect();
        pts.sort_by(|a, b| a.x.total_cmp(&b.x));
        pts
    }

    /// The (x, value) pairs of the analysed runs of a line.
    pub fn values(&self, s: usize, at: Option<usize>, q: Quantity) -> Vec<(f64, f64)> {
        self.line(s, at)
            .iter()
            .filter_map(|p| p.metrics().map(|m| (p.x, q.of(m))))
            .collect()
    }

    /// The value indices of the across sweep to draw separately (one `None` without one).
    pub fn across_values(&self) -> Vec<Option<usize>> {
        match self.study.across {
            Some(a) => (0..self.study.sweeps[a].values.len()).map(Some).collect(),
            None => vec![None],
        }
    }

    /// The across value index whose x is `packing` (within 1e-6), when the across sweep is
    /// the packing. Without an across sweep the study has one line per sweep, at the
    /// baseline packing (the packing sweep's baseline x, or else `sensitivity_packing`):
    /// `Some(None)` if that is `packing`, else `None`.
    pub fn at_packing(&self, packing: f64) -> Option<Option<usize>> {
        let st = self.study;
        match st.across {
            None => {
                let base = st.role(Role::Packing).map_or(st.sensitivity_packing, |p| {
                    st.sweeps[p].x[st.sweeps[p].reference]
                });
                ((base - packing).abs() < 1e-6).then_some(None)
            }
            Some(a) if self.study.sweeps[a].role == Role::Packing => self.study.sweeps[a]
                .x
                .iter()
                .position(|&x| (x - packing).abs() < 1e-6)
                .map(Some),
            Some(_) => None,
        }
    }

    /// A label for an across value: "packing 0.64", or "" without an across sweep.
    pub fn across_label(&self, at: Option<usize>) -> String {
        match (self.study.across, at) {
            (Some(a), Some(j)) => {
                let s = &self.study.sweeps[a];
                format!("{} {}", s.name, crate::analysis::g(s.x[j]))
            }
            _ => String::new(),
        }
    }

    /// The normalized sensitivity of Figure 26 along sweep `s`: the normalized increases
    /// ((x - x0)/x0, (y - y0)/y0) from the reference run (the baseline, Table 1), for every
    /// other analysed run of the line. Empty if the reference run has no result.
    pub fn normalized(&self, s: usize, at: Option<usize>, q: Quantity) -> Vec<(f64, f64)> {
        let r = self.study.sweeps[s].reference;
        let x0 = self.study.sweeps[s].x[r];
        let line = self.line(s, at);
        let Some(y0) = line
            .iter()
            .find(|p| p.run.index[s] == r)
            .and_then(|p| p.metrics())
            .map(|m| q.of(m))
        else {
            return Vec::new();
        };
        line.iter()
            .filter(|p| p.run.index[s] != r)
            .filter_map(|p| p.metrics().map(|m| ((p.x - x0) / x0, (q.of(m) - y0) / y0)))
            .collect()
    }

    /// The sensitivity of a quantity to sweep `s` as one number: the normalized increase of
    /// the quantity over the normalized increase of the parameter, at the analysed run
    /// farthest (in normalized x) from the baseline.
    pub fn sensitivity(&self, s: usize, at: Option<usize>, q: Quantity) -> Option<f64> {
        self.normalized(s, at, q)
            .into_iter()
            .filter(|(dx, _)| *dx != 0.0 && dx.is_finite())
            .max_by(|a, b| a.0.abs().total_cmp(&b.0.abs()))
            .map(|(dx, dy)| dy / dx)
    }
}
