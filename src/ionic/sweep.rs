//! A sweep over gaps and surface charge densities: independent state points run in parallel
//! (rayon), each with its own seed derived from the sweep seed and the point index, so results
//! do not depend on the number of threads or the order points finish in.
//!
//! Outputs: one force-gap table per sigma in the two-column format of
//! `cohesion::ionic::IonicCurve` (gap [nm], force [nN], negative = attraction), a detailed
//! table with every term and its error in pN, and a Figure 7 style plot.
//! To add an output, write it from the `&[PointResult]` the sweep returns.

use super::mc::{Model, PointResult, RunSettings, System};
use crate::error::{Error, Result};
use crate::plot::{Figure, Series};
use crate::screen::{Progress, Screen};
use rayon::prelude::*;
use std::fmt::Write;
use std::sync::Mutex;

/// The points of a sweep: every gap for every sigma.
#[derive(Clone, Debug)]
pub struct Sweep {
    pub base: Model,
    pub gaps: Vec<f64>,
    pub sigmas: Vec<f64>,
    pub run: RunSettings,
}

impl Sweep {
    /// The state points in output order (sigma-major), with their seeds.
    pub fn points(&self) -> Vec<(Model, RunSettings)> {
        let mut v = Vec::new();
        for &sigma in &self.sigmas {
            for &gap in &self.gaps {
                let idx = v.len() as u64;
                let run = RunSettings {
                    seed: self
                        .run
                        .seed
                        .wrapping_mul(0x9e3779b97f4a7c15)
                        .wrapping_add(idx),
                    ..self.run.clone()
                };
                v.push((
                    Model {
                        sigma,
                        gap,
                        ..self.base.clone()
                    },
                    run,
                ));
            }
        }
        v
    }

    /// Check every point before any work.
    pub fn validate(&self) -> Result<()> {
        if self.gaps.is_empty() || self.sigmas.is_empty() {
            return Err(Error::new("ionic-mc: need at least one gap and one sigma"));
        }
        if self.gaps.windows(2).any(|w| w[1] <= w[0]) {
            return Err(Error::new("ionic-mc: gaps must be strictly increasing"));
        }
        let r = &self.run;
        if r.production_sweeps < 2 || r.blocks < 2 || r.blocks > r.production_sweeps {
            return Err(Error::new(
                "ionic-mc: need --sweeps >= --blocks >= 2 for block errors",
            ));
        }
        if !(r.dr > 0.0 && r.accuracy_pn > 0.0 && r.delta > 0.0) {
            return Err(Error::new(
                "ionic-mc: --dr, --accuracy and --delta must be positive",
            ));
        }
        for (m, _) in self.points() {
            m.validate()?;
            if m.gap < r.dr {
                return Err(Error::new(format!(
                    "ionic-mc: gap {} nm is below the virtual displacement --dr {} nm",
                    m.gap, r.dr
                )));
            }
        }
        Ok(())
    }

    /// Run all points in parallel; a progress bar with ETA on a terminal.
    pub fn run(&self, screen: &Screen) -> Result<Vec<PointResult>> {
        self.validate()?;
        let points = self.points();
        let per = (self.run.equilibration_sweeps + self.run.production_sweeps) as i64;
        let progress = Mutex::new(Progress::new(screen, per * points.len() as i64));
        let tick = || progress.lock().unwrap().tick(screen);
        let results: Result<Vec<PointResult>> = points
            .par_iter()
            .map(|(m, r)| Ok(System::new(m, r)?.run(r, &tick)))
            .collect();
        progress.lock().unwrap().finish(screen);
        results
    }
}

/// The two-column force-gap table of one sigma (gap [nm], total force [nN]).
pub fn curve_text(results: &[PointResult], sigma: f64, command: &str) -> String {
    let mut s = String::new();
    let pts: Vec<&PointResult> = results.iter().filter(|r| r.model.sigma == sigma).collect();
    if let Some(p) = pts.first() {
        let m = &p.model;
        let _ = writeln!(
            s,
            "# Ionic-correlation mean force between two {} nm macro-ions, sigma = {} C/m2 \
             (charge {} e each), primitive-model Monte Carlo (csh-dem ionic-mc)",
            m.macro_diameter, sigma, p.macro_charge
        );
        let _ = writeln!(
            s,
            "# box {} nm, ions {} nm, {} mM (z={}) / {} mM (z={}), eps_r {}, T {} K; \
             ions (z, N): {:?}",
            m.box_l,
            m.ion_diameter,
            m.c_cation,
            m.z_cation,
            m.c_anion,
            m.z_anion,
            m.eps_r,
            m.temperature,
            p.species
        );
        let _ = writeln!(
            s,
            "# {} samples per gap, errors from block averaging; command: {command}",
            p.samples
        );
    }
    let _ = writeln!(
        s,
        "# gap [nm]   force [nN] (negative = attraction)   # +- error [nN]"
    );
    for p in pts {
        let _ = writeln!(
            s,
            "{:.4} {:.6}   # +- {:.6}",
            p.model.gap,
            p.total.mean * 1e-3,
            p.total.err * 1e-3
        );
    }
    s
}

/// Every term of every point, in pN.
pub fn details_text(results: &[PointResult], command: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# csh-dem ionic-mc: mean force on a macro-ion along the line of centres, pN (positive = repulsion)");
    let _ = writeln!(s, "# command: {command}");
    let _ = writeln!(
        s,
        "# sigma[C/m2] gap[nm] Z[e] N_cation N_anion F_direct F_elec err_elec F_contact err_contact F_total err_total acceptance delta[nm] samples alpha[1/nm] rc[nm] n_max N_k moves_per_s"
    );
    for p in results {
        let _ = writeln!(
            s,
            "{} {:.4} {} {} {} {:.3} {:.3} {:.3} {:.3} {:.3} {:.3} {:.3} {:.3} {:.3} {} {:.5} {:.3} {} {} {:.0}",
            p.model.sigma,
            p.model.gap,
            p.macro_charge,
            p.species[0].1,
            p.species[1].1,
            p.direct,
            p.electrostatic.mean,
            p.electrostatic.err,
            p.contact.mean,
            p.contact.err,
            p.total.mean,
            p.total.err,
            p.acceptance,
            p.delta,
            p.samples,
            p.ewald.alpha,
            p.ewald.rc,
            p.ewald.n_max,
            p.n_k,
            p.moves_per_second
        );
    }
    s
}

/// Figure 7: total mean force [pN] versus gap [nm], one curve per sigma, with +-1 error
/// curves dashed.
pub fn figure(results: &[PointResult], sigmas: &[f64]) -> Figure {
    let mut series = Vec::new();
    for &sigma in sigmas {
        let pts: Vec<&PointResult> = results.iter().filter(|r| r.model.sigma == sigma).collect();
        series.push(Series {
            label: format!("sigma = {sigma} C/m2"),
            points: pts.iter().map(|p| (p.model.gap, p.total.mean)).collect(),
            markers: true,
            ..Default::default()
        });
    }
    Figure {
        title: "Ionic-correlation force between two 5 nm C-S-H spheres (MC, cf. report Fig. 7)"
            .into(),
        xlabel: "gap [nm]".into(),
        ylabel: "mean force [pN] (negative = attraction)".into(),
        series,
        hlines: vec![(0.0, String::new())],
        ..Default::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cohesion::ionic::IonicCurve;

    #[test]
    fn seeds_differ_per_point_and_tables_parse() {
        let sw = Sweep {
            base: Model {
                box_l: 9.0,
                macro_diameter: 3.0,
                c_cation: 50.0,
                c_anion: 100.0,
                ..Model::default()
            },
            gaps: vec![0.5, 1.0],
            sigmas: vec![0.05],
            run: RunSettings {
                equilibration_sweeps: 5,
                production_sweeps: 10,
                blocks: 5,
                accuracy_pn: 0.5,
                ..RunSettings::default()
            },
        };
        let pts = sw.points();
        assert_ne!(pts[0].1.seed, pts[1].1.seed);
        let screen = Screen::new(None, false);
        let a = sw.run(&screen).unwrap();
        let b = sw.run(&screen).unwrap();
        // reproducible for a seed, whatever the scheduling
        assert_eq!(a[1].total, b[1].total);
        let c = IonicCurve::parse(&curve_text(&a, 0.05, "test"), "t").unwrap();
        assert_eq!(c.gap, vec![0.5, 1.0]);
        assert!((c.force[1] - a[1].total.mean * 1e-3).abs() < 1e-6);
        let bad = Sweep {
            gaps: vec![1.0, 0.5],
            ..sw.clone()
        };
        assert!(bad.validate().is_err());
    }
}
