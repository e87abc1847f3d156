//! csh-dem: a discrete element engine for virtual nanoindentation of C-S-H that runs
//! LAMMPS-style decks. See README.md for the tour.
//!
//! Data flows one way: text (`input`) -> commands (`commands`) -> the `Simulation` (`sim`),
//! whose run loop calls fixes (`fix`), the pair style (`pair`, built on `contact`) over the
//! neighbor list (`neighbor`), and writes output (`thermo`, `output`).

pub mod atoms;
pub mod cli;
pub mod commands;
pub mod compute;
pub mod domain;
pub mod driver;
pub mod error;
pub mod fix;
pub mod group;
pub mod group_fn;
pub mod input;
pub mod math;
pub mod neighbor;
pub mod pair;
pub mod refs;
pub mod screen;
pub mod sim;
pub mod thermo;
pub mod units;

pub use error::{Error, Result};
