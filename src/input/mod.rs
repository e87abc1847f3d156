//! The LAMMPS input language: words with spans, variables, expressions, and the script driver.

pub mod words;
