//! csh-dem: a discrete element engine for virtual nanoindentation of C-S-H that runs
//! LAMMPS-style decks. See README.md for the tour and DESIGN notes in docs/.

pub mod atoms;
pub mod domain;
pub mod error;
pub mod input;
pub mod math;
pub mod units;

pub use error::{Error, Result};
