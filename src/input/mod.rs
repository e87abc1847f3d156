//! The LAMMPS input language: words with spans, variables, expressions, and the script driver.

pub mod boolean;
pub mod expr;
pub mod lexer;
pub mod script;
pub mod text;
pub mod variable;
pub mod words;
