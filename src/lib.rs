//! csh-dem: a discrete element engine for virtual nanoindentation of C-S-H that runs
//! LAMMPS-style decks. See README.md for the tour.
//!
//! Data flows one way: text (`input`) -> commands (`commands`) -> the `Simulation` (`sim`),
//! whose run loop calls fixes (`fix`), the pair style (`pair`, built on `contact`) over the
//! neighbor list (`neighbor`), and writes output (`thermo`, `output`).

// Index loops over parallel per-atom arrays read more plainly than zipped iterators here.
#![allow(clippy::needless_range_loop)]

pub mod analysis;
pub mod atoms;
pub mod berkovich;
pub mod cell_list;
pub mod cli;
pub mod cohesion;
pub mod commands;
pub mod compute;
pub mod contact;
pub mod context;
pub mod domain;
pub mod driver;
pub mod error;
pub mod fix;
pub mod group;
pub mod group_fn;
pub mod input;
pub mod ionic;
pub mod lattice;
pub mod liggghts;
pub mod math;
pub mod mesh;
pub mod neighbor;
pub mod output;
pub mod outputs;
pub mod pack;
pub mod pair;
pub mod parallel;
pub mod plot;
pub mod printf;
pub mod random;
pub mod refs;
pub mod region;
pub mod render;
pub mod restart;
pub mod screen;
pub mod sim;
pub mod state;
pub mod study;
pub mod thermo;
pub mod tools;
pub mod units;
pub mod wall;
pub mod xoshiro;
pub mod xval;

pub use error::{Error, Result};
