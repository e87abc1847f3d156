//! Computes: quantities derived from the current state on demand (`c_ID` in thermo, variables
//! and dumps). They hold no state of their own, so every reference sees the present step.
//! To add a compute: implement `Compute` and add its style to `create`.

use crate::error::{Error, Result};
use crate::input::words::{unknown, Args, Word};
use crate::sim::Simulation;

pub mod basic;
pub mod cluster;
pub mod local;
pub mod local_single;
pub mod pair_search;
pub mod reduce;
pub mod stress_atom;
pub mod surface;

pub trait Compute: Send + Sync {
    fn id(&self) -> &str;
    fn style(&self) -> &str;
    fn scalar(&self, _sim: &Simulation) -> Result<f64> {
        Err(Error::new(format!(
            "compute {} ({}) has no global scalar",
            self.id(),
            self.style()
        )))
    }
    /// Element i (1-based) of the global vector.
    fn vector(&self, _sim: &Simulation, _i: usize) -> Result<f64> {
        Err(Error::new(format!(
            "compute {} ({}) has no global vector",
            self.id(),
            self.style()
        )))
    }
    /// Per-atom values: the vector (col None) or column col (1-based) of the array.
    fn per_atom(&self, _sim: &Simulation, _col: Option<usize>) -> Result<Vec<f64>> {
        Err(Error::new(format!(
            "compute {} ({}) has no per-atom values",
            self.id(),
            self.style()
        )))
    }
    /// Local (per-pair) values: the vector (col None) or column col (1-based) of the array.
    fn local(&self, _sim: &Simulation, _col: Option<usize>) -> Result<Vec<f64>> {
        Err(Error::new(format!(
            "compute {} ({}) has no local values",
            self.id(),
            self.style()
        )))
    }
    /// Columns of the local array (0: no local output).
    fn local_columns(&self) -> usize {
        0
    }
    /// True if the scalar is extensive (divided by atoms under thermo_modify norm yes).
    fn extensive(&self) -> bool {
        false
    }
}

pub const STYLES: &[&str] = &[
    "ke",
    "erotate/sphere",
    "temp",
    "temp/sphere",
    "com",
    "reduce",
    "property/atom",
    "pair/local",
    "property/local",
    "stress/atom",
    "contact/atom",
    "coord/atom",
    "cluster/atom",
    "cluster/stats",
    "contact/broken",
    "surface/height",
];

/// `compute ID group style args...`.
pub fn create(
    sim: &Simulation,
    id: &Word,
    group: u32,
    style: &Word,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    let id = id.text.clone();
    Ok(match style.text.as_str() {
        "ke" | "erotate/sphere" | "temp" | "temp/sphere" | "com" => {
            args.done()?;
            Box::new(basic::Basic::new(id, group, &style.text))
        }
        "reduce" => Box::new(reduce::Reduce::parse(id, group, sim, args)?),
        "property/atom" => Box::new(basic::PropertyAtom::parse(id, group, sim, args)?),
        "pair/local" => Box::new(local::PairLocal::parse(id, group, args)?),
        "property/local" => Box::new(local::PropertyLocal::parse(id, group, args)?),
        "stress/atom" => Box::new(stress_atom::StressAtom::parse(id, group, sim, args)?),
        "contact/atom" => Box::new(cluster::ContactAtom::parse(id, group, args)?),
        "coord/atom" => Box::new(cluster::CoordAtom::parse(id, group, args)?),
        "cluster/atom" => Box::new(cluster::ClusterAtom::parse(id, group, args)?),
        "cluster/stats" => Box::new(cluster::ClusterStats::parse(id, group, args)?),
        "contact/broken" => Box::new(cluster::ContactBroken::parse(id, group, args)?),
        "surface/height" => Box::new(surface::SurfaceHeight::parse(id, group, args)?),
        _ => return Err(unknown(style, "compute style", STYLES)),
    })
}
