//! `fix ID group crack/detect N gap G | cutoff Rc depth v_name [cluster K] [surface S]
//! [measure gross|net] [start D] [area A] [load v_name] [file F] [plot P] [prefix P]`
//! (csh-dem extension): crack detection over an indentation.
//!
//! Every N steps (and at the setup of the first run) the fix links the group's particles whose
//! surface gap is below G (or whose centres are closer than Rc), as `compute cluster/atom`, and
//! compares the bonds with the reference set (the first evaluation). From the difference:
//!
//! - opened surface (gross) = sum over reference bonds broken now of A_b, A_b = pi R_eff^2,
//!   R_eff = r_i r_j/(r_i + r_j) (or the constant `area A`), in length^2;
//! - net opened surface = gross minus the same sum over bonds formed since the reference;
//! - clusters: the number of clusters of at least K particles, the largest and second largest.
//!
//! Crack onset is the first evaluation at depth >= D (`start`, default 0) at which
//! `cluster K`: the number of clusters of >= K particles exceeds its reference value (a piece
//! of at least K particles has come off), or `surface S`: the opened surface (`measure`,
//! default gross) reaches S. At least one criterion is required; with both, the first met wins.
//! The onset depth is the value of the equal-style variable `depth` at that evaluation (its
//! resolution is N steps of indenter travel). The fix prints the onset when it happens and
//! "crack onset at depth X nm" (or "no crack onset up to depth X nm") at the end of every run,
//! and sets the internal variables `P_onset` (depth, -1 if none) and `P_onset_step`
//! (prefix P default `crack`). `file` writes one line per evaluation; `plot` draws opened
//! surface and cluster count vs depth with the onset marked (SVG or PNG by extension) at the
//! end of every run.
//!
//! Global vector f_ID[i] (scalar = [1]): [1] onset depth (-1 before), [2] onset step (-1),
//! [3] depth now, [4] opened surface, [5] net opened surface, [6] clusters of >= K particles
//! (K = 1 without `cluster`), [7] largest cluster, [8] second largest, [9] reference bonds
//! broken, [10] bonds formed since the reference.
//!
//! To extend: a new criterion is a field, a keyword in `parse` and a test in `criterion_met`.

use super::Fix;
use crate::compute::cluster::{
    bond_area, cluster_ids, cluster_sizes, linked_pairs, parse_link, sorted_bonds,
    sorted_difference, Bond, Link,
};
use crate::context::{Step, View};
use crate::error::{Error, Result};
use crate::input::variable::g15;
use crate::input::words::{parse_i64, unknown, Args, Word};
use crate::plot::{Figure, Series};
use crate::sim::Simulation;
use crate::units::UnitStyle;
use std::fs::File;
use std::io::Write;
use std::path::PathBuf;

const KEYWORDS: &[&str] = &[
    "depth", "cluster", "surface", "measure", "start", "area", "load", "file", "plot", "prefix",
];

/// Which opened surface the `surface` criterion reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Measure {
    Gross,
    Net,
}

/// One evaluation.
#[derive(Clone, Copy, Debug, Default)]
struct Row {
    step: i64,
    depth: f64,
    opened: f64,
    net: f64,
    clusters: usize,
    largest: usize,
    second: usize,
    broken: usize,
    formed: usize,
    load: f64,
}

#[derive(Clone, Copy, Debug)]
struct Onset {
    depth: f64,
    step: i64,
    cause: &'static str,
}

pub struct CrackDetect {
    id: String,
    group: u32,
    every: i64,
    link: Link,
    depth: Word,
    cluster: Option<usize>,
    surface: Option<f64>,
    measure: Measure,
    start: f64,
    area: Option<f64>,
    load: Option<Word>,
    file: Option<(File, String)>,
    plot: Option<PathBuf>,
    prefix: String,
    reference: Option<Vec<Bond>>,
    ref_clusters: usize,
    onset: Option<Onset>,
    rows: Vec<Row>,
}

/// `v_name` -> name, or an error at the word.
fn variable_name(w: &Word) -> Result<String> {
    match w.text.strip_prefix("v_") {
        Some(n) if !n.is_empty() => Ok(n.to_string()),
        _ => Err(w.err(format!(
            "fix crack/detect: expected an equal-style variable v_name, found '{}'",
            w.text
        ))),
    }
}

fn length_unit(style: UnitStyle) -> &'static str {
    match style {
        UnitStyle::Nano => "nm",
        UnitStyle::Si => "m",
        UnitStyle::Cgs => "cm",
        UnitStyle::Micro => "um",
        UnitStyle::Lj => "sigma",
    }
}

impl CrackDetect {
    pub fn parse(id: String, group: u32, sim: &mut Simulation, args: &mut Args) -> Result<Self> {
        let nw = args.word("N")?;
        let every = match parse_i64(&nw.text) {
            Some(n) if n > 0 => n,
            _ => {
                return Err(nw.err(format!(
                    "fix crack/detect N must be a positive integer, found '{}'",
                    nw.text
                )))
            }
        };
        let link = parse_link(args, false)?;
        if let Link::Gap(g) | Link::Cutoff(g) = link {
            if !(g.is_finite()) {
                return Err(args.missing("a finite gap or cutoff"));
            }
        }
        let mut depth: Option<Word> = None;
        let (mut cluster, mut surface, mut measure) = (None, None, Measure::Gross);
        let (mut start, mut area, mut load) = (0.0, None, None);
        let (mut file, mut plot, mut prefix) = (None, None, "crack".to_string());
        while let Some(kw) = args.next_keyword() {
            match kw.text.as_str() {
                "depth" => {
                    let w = args.word("depth variable")?;
                    variable_name(w)?;
                    depth = Some(w.clone());
                }
                "cluster" => {
                    let w = args.word("cluster size K")?;
                    match parse_i64(&w.text) {
                        Some(k) if k >= 1 => cluster = Some(k as usize),
                        _ => {
                            return Err(w.err(format!(
                                "fix crack/detect cluster K must be a positive integer, found '{}'",
                                w.text
                            )))
                        }
                    }
                }
                "surface" => surface = Some(args.positive("surface threshold")?),
                "measure" => {
                    measure = match args.choice("measure", &["gross", "net"])?.as_str() {
                        "net" => Measure::Net,
                        _ => Measure::Gross,
                    }
                }
                "start" => start = args.f64("start depth")?,
                "area" => area = Some(args.positive("area")?),
                "load" => {
                    let w = args.word("load variable")?;
                    variable_name(w)?;
                    load = Some(w.clone());
                }
                "file" => {
                    let name = args.word("file name")?;
                    if !sim.control.check_only {
                        let path = std::path::Path::new(&name.text);
                        let f = crate::output::atomic::open_records(path, false).map_err(|e| {
                            name.err(format!("cannot open crack/detect file {}: {e}", name.text))
                        })?;
                        file = Some((f, name.text.clone()));
                    }
                }
                "plot" => plot = Some(PathBuf::from(args.str("plot file")?)),
                "prefix" => prefix = args.str("variable prefix")?.to_string(),
                _ => return Err(unknown(kw, "fix crack/detect keyword", KEYWORDS)),
            }
        }
        let depth = depth.ok_or_else(|| args.missing("depth v_name"))?;
        if cluster.is_none() && surface.is_none() {
            return Err(args.missing("a criterion: cluster K and/or surface S"));
        }
        if let Some((f, name)) = file.as_mut() {
            let head = "# step depth opened_surface net_opened_surface clusters largest second \
                        broken formed load";
            writeln!(f, "{head}").map_err(|e| write_error(name, e))?;
        }
        // Defined from here on, so later commands (and -check) can reference them.
        sim.vars.set_internal(&format!("{prefix}_onset"), -1.0);
        sim.vars.set_internal(&format!("{prefix}_onset_step"), -1.0);
        Ok(CrackDetect {
            id,
            group,
            every,
            link,
            depth,
            cluster,
            surface,
            measure,
            start,
            area,
            load,
            file,
            plot,
            prefix,
            reference: None,
            ref_clusters: 0,
            onset: None,
            rows: Vec::new(),
        })
    }

    fn variable(sim: &View, w: &Word) -> Result<f64> {
        sim.eval_equal_variable(&w.text[2..])
            .map_err(|e| e.or_at(&w.span))
    }

    /// The network now against the reference (set on the first call).
    fn evaluate(&mut self, sim: &View) -> Result<Row> {
        let depth = Self::variable(sim, &self.depth)?;
        let load = match &self.load {
            Some(w) => Self::variable(sim, w)?,
            None => 0.0,
        };
        let pairs = linked_pairs(sim, self.group, self.link);
        let sizes = cluster_sizes(&cluster_ids(sim, self.group, &pairs));
        let k = self.cluster.unwrap_or(1);
        let clusters = sizes.iter().filter(|&&s| s >= k).count();
        let now = sorted_bonds(sim, &pairs);
        let reference = self.reference.get_or_insert_with(|| now.clone());
        let broken = sorted_difference(reference, &now);
        let formed = sorted_difference(&now, reference);
        let sum = |b: &[Bond]| b.iter().map(|&b| bond_area(sim, b, self.area)).sum::<f64>();
        let opened = sum(&broken) + 0.0;
        let net = opened - sum(&formed) + 0.0;
        if self.rows.is_empty() {
            self.ref_clusters = clusters;
        }
        Ok(Row {
            step: sim.state.step,
            depth,
            opened,
            net,
            clusters,
            largest: sizes.first().copied().unwrap_or(0),
            second: sizes.get(1).copied().unwrap_or(0),
            broken: broken.len(),
            formed: formed.len(),
            load,
        })
    }

    /// The criterion a row meets, if any (cluster first: a detached piece is unambiguous).
    fn criterion_met(&self, r: &Row) -> Option<&'static str> {
        if r.depth < self.start {
            return None;
        }
        if self.cluster.is_some() && r.clusters > self.ref_clusters {
            return Some("cluster");
        }
        let s = match self.measure {
            Measure::Gross => r.opened,
            Measure::Net => r.net,
        };
        match self.surface {
            Some(t) if s >= t => Some("surface"),
            _ => None,
        }
    }

    fn record(&mut self, sim: &mut Step) -> Result<()> {
        let r = self.evaluate(&sim.view())?;
        if let Some((f, name)) = self.file.as_mut() {
            writeln!(
                f,
                "{} {} {} {} {} {} {} {} {} {}",
                r.step,
                r.depth,
                r.opened,
                r.net,
                r.clusters,
                r.largest,
                r.second,
                r.broken,
                r.formed,
                r.load
            )
            .and_then(|_| f.flush())
            .map_err(|e| write_error(name, e))?;
        }
        if self.onset.is_none() {
            if let Some(cause) = self.criterion_met(&r) {
                let o = Onset {
                    depth: r.depth,
                    step: r.step,
                    cause,
                };
                self.onset = Some(o);
                sim.vars
                    .set_internal(&format!("{}_onset", self.prefix), o.depth);
                sim.vars
                    .set_internal(&format!("{}_onset_step", self.prefix), o.step as f64);
                sim.screen.line(&format!(
                    "fix {} crack/detect: crack onset at depth {} {} (step {}, criterion {})",
                    self.id,
                    g15(o.depth),
                    length_unit(sim.state.units.style),
                    o.step,
                    self.describe(cause)
                ));
            }
        }
        self.rows.push(r);
        Ok(())
    }

    fn describe(&self, cause: &str) -> String {
        match cause {
            "cluster" => format!(
                "cluster: {} clusters of >= {} particles ({} at the reference)",
                self.ref_clusters + 1,
                self.cluster.unwrap_or(1),
                self.ref_clusters
            ),
            _ => format!(
                "surface: {} opened surface >= {}",
                if self.measure == Measure::Net {
                    "net"
                } else {
                    "gross"
                },
                self.surface.unwrap_or(0.0)
            ),
        }
    }

    /// End of a run: the verdict line, the variables and the plot.
    fn report(&mut self, sim: &mut Step) -> Result<()> {
        let unit = length_unit(sim.state.units.style);
        let line = match self.onset {
            Some(o) => format!(
                "crack onset at depth {} {unit} (step {}, {} criterion)",
                g15(o.depth),
                o.step,
                o.cause
            ),
            None => {
                let deepest = self
                    .rows
                    .iter()
                    .map(|r| r.depth)
                    .fold(f64::NEG_INFINITY, f64::max);
                format!("no crack onset up to depth {} {unit}", g15(deepest))
            }
        };
        sim.screen
            .line(&format!("fix {} crack/detect: {line}", self.id));
        if let Some(path) = &self.plot {
            let fig = self.figure(unit);
            crate::output::atomic::write_file_or(
                path,
                &crate::plot::render_for(&fig, path)?,
                "fix crack/detect",
            )?;
            sim.screen.line(&format!("  written: {}", path.display()));
        }
        Ok(())
    }

    fn figure(&self, unit: &str) -> Figure {
        let pts = |f: &dyn Fn(&Row) -> f64| -> Vec<(f64, f64)> {
            self.rows.iter().map(|r| (r.depth, f(r))).collect()
        };
        let k = self.cluster.unwrap_or(1);
        let mut series = vec![
            Series {
                label: format!("opened surface [{unit}^2]"),
                points: pts(&|r| r.opened),
                ..Default::default()
            },
            Series {
                label: format!("net opened surface [{unit}^2]"),
                points: pts(&|r| r.net),
                dashed: true,
                ..Default::default()
            },
            Series {
                label: format!("clusters of >= {k} particles"),
                points: pts(&|r| r.clusters as f64),
                ..Default::default()
            },
            Series {
                label: "second largest cluster [particles]".into(),
                points: pts(&|r| r.second as f64),
                dashed: true,
                ..Default::default()
            },
        ];
        if self.load.is_some() {
            series.push(Series {
                label: "load [force units]".into(),
                points: pts(&|r| r.load),
                ..Default::default()
            });
        }
        let vlines = self
            .onset
            .map(|o| vec![(o.depth, format!("crack onset {:.3} {unit}", o.depth))])
            .unwrap_or_default();
        let hlines = self
            .surface
            .map(|t| vec![(t, format!("surface threshold {} {unit}^2", g15(t)))])
            .unwrap_or_default();
        Figure {
            title: format!("fix {} crack/detect", self.id),
            hlines,
            xlabel: format!("depth [{unit}]"),
            ylabel: "opened surface, cluster counts (log)".into(),
            series,
            vlines,
            ylog: true,
            ..Default::default()
        }
    }

    fn value_of(&self, i: usize) -> Option<f64> {
        let r = self.rows.last().copied().unwrap_or_default();
        let (od, os) = self
            .onset
            .map(|o| (o.depth, o.step as f64))
            .unwrap_or((-1.0, -1.0));
        Some(match i {
            1 => od,
            2 => os,
            3 => r.depth,
            4 => r.opened,
            5 => r.net,
            6 => r.clusters as f64,
            7 => r.largest as f64,
            8 => r.second as f64,
            9 => r.broken as f64,
            10 => r.formed as f64,
            _ => return None,
        })
    }
}

fn write_error(name: &str, e: std::io::Error) -> Error {
    Error::new(format!("cannot write crack/detect file {name}: {e}"))
}

impl Fix for CrackDetect {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "crack/detect"
    }
    fn init(&mut self, sim: &mut Step) -> Result<()> {
        // Fail before the run, not at its first evaluation.
        Self::variable(&sim.view(), &self.depth)?;
        if let Some(w) = &self.load {
            Self::variable(&sim.view(), w)?;
        }
        Ok(())
    }
    fn setup(&mut self, sim: &mut Step) -> Result<()> {
        // The first run's setup fixes the reference; later setups on a multiple of N evaluate
        // unless the previous run's last step already did.
        let due = self.reference.is_none() || sim.state.step % self.every == 0;
        if due && self.rows.last().map(|r| r.step) != Some(sim.state.step) {
            self.record(sim)?;
        }
        Ok(())
    }
    fn end_of_step(&mut self, sim: &mut Step) -> Result<()> {
        if sim.state.step % self.every == 0 {
            self.record(sim)?;
        }
        if sim.state.step == sim.control.run_last {
            self.report(sim)?;
        }
        Ok(())
    }
    fn value(&self, _sim: &View, index: &[usize]) -> Option<f64> {
        match index {
            [] => self.value_of(1),
            [i] => self.value_of(*i),
            _ => None,
        }
    }
    fn global_freq(&self) -> i64 {
        self.every
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(line: &str) -> Result<CrackDetect> {
        let mut sim = Simulation::new(crate::screen::Screen::new(None, false));
        sim.control.check_only = true;
        let cmd = crate::input::lexer::lex_all("t", line).unwrap().remove(0);
        let mut a = cmd.args();
        CrackDetect::parse("c".into(), 1, &mut sim, &mut a)
    }

    fn row(depth: f64, opened: f64, net: f64, clusters: usize) -> Row {
        Row {
            depth,
            opened,
            net,
            clusters,
            ..Default::default()
        }
    }

    #[test]
    fn options_parse_and_bad_ones_are_errors() {
        let f = parse("x 10 gap 0.45 depth v_h cluster 3 surface 50 measure net start 1").unwrap();
        assert_eq!((f.every, f.cluster, f.surface), (10, Some(3), Some(50.0)));
        assert_eq!(
            (f.measure, f.start, f.link),
            (Measure::Net, 1.0, Link::Gap(0.45))
        );
        let msg = |l: &str| parse(l).err().expect(l).msg;
        assert!(msg("x 0 gap 0.45 depth v_h cluster 2").contains("positive integer"));
        assert!(msg("x 5 gap 0.45 cluster 2").contains("depth"));
        assert!(msg("x 5 gap 0.45 depth h cluster 2").contains("v_name"));
        assert!(msg("x 5 gap 0.45 depth v_h").contains("criterion"));
        assert!(msg("x 5 gap 0.45 depth v_h cluster 0").contains("positive integer"));
        assert!(msg("x 5 gap 0.45 depth v_h surface -1").contains("surface"));
        assert!(msg("x 5 gap 0.45 depth v_h cluster 2 measure up").contains("net"));
        assert!(msg("x 5 near 0.45 depth v_h cluster 2").contains("gap"));
        let m = msg("x 5 gap 0.45 depth v_h cluster 2 bogus 1");
        assert!(m.contains("bogus") && m.contains("surface"), "{m}");
    }

    #[test]
    fn criteria_fire_on_the_first_row_that_meets_them() {
        let mut f = parse("x 10 gap 0.45 depth v_h cluster 2 surface 50 start 1").unwrap();
        f.ref_clusters = 1;
        assert_eq!(f.criterion_met(&row(0.5, 80.0, 80.0, 2)), None); // before `start`
        assert_eq!(f.criterion_met(&row(1.5, 49.0, 10.0, 1)), None);
        assert_eq!(f.criterion_met(&row(1.5, 50.0, 10.0, 1)), Some("surface"));
        assert_eq!(f.criterion_met(&row(1.5, 0.0, 0.0, 2)), Some("cluster"));
        f.measure = Measure::Net;
        assert_eq!(f.criterion_met(&row(1.5, 60.0, 10.0, 1)), None);
        assert_eq!(f.criterion_met(&row(1.5, 60.0, 55.0, 1)), Some("surface"));
    }

    #[test]
    fn values_before_and_after_onset() {
        let sim = crate::sim::Simulation::new(crate::screen::Screen::new(None, false));
        let mut f = parse("x 10 gap 0.45 depth v_h cluster 2").unwrap();
        assert_eq!(f.value(&sim.view(), &[]), Some(-1.0));
        f.rows.push(Row {
            depth: 3.0,
            opened: 4.0,
            second: 7,
            ..Default::default()
        });
        f.onset = Some(Onset {
            depth: 3.0,
            step: 60,
            cause: "cluster",
        });
        assert_eq!(f.value(&sim.view(), &[1]), Some(3.0));
        assert_eq!(f.value(&sim.view(), &[2]), Some(60.0));
        assert_eq!(f.value(&sim.view(), &[4]), Some(4.0));
        assert_eq!(f.value(&sim.view(), &[8]), Some(7.0));
        assert_eq!(f.value(&sim.view(), &[11]), None);
    }
}
