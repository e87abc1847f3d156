//! The pair style's settings in a restart file (format version 3): LAMMPS's pair granular and
//! gran/* (and zero) write their settings and coefficients into the restart file, so a deck may
//! `read_restart` and `run` without re-giving pair_style and pair_coeff. csh-dem stores the
//! words of the pair_style and pair_coeff commands that set the current style up and parses
//! them again on read_restart: the same words give the same parsed style, so the continuation
//! stays exact. Styles whose settings LAMMPS does not store (table, whose data is a file;
//! hybrid and hybrid/overlay, whose sub-style coefficients are re-given; LIGGGHTS gran, whose
//! material is in fix property/global) are stored by name only: a run after read_restart
//! without a pair style then stops and names the style to re-specify.

use super::format::{Decoder, Encoder};
use crate::error::{Error, Result, Span};
use crate::input::words::{Command, Word};
use crate::pair::Pair;

/// Pair styles that store their settings (LAMMPS: `restartinfo = 1` and coefficients written).
pub const STORED: &[&str] = &[
    "granular",
    "gran/hooke",
    "gran/hooke/history",
    "gran/hertz/history",
    "zero",
];

/// The pair style a restart file was written with.
#[derive(Clone, Debug, Default)]
pub struct PairSettings {
    /// Its name ("" without a pair style).
    pub style: String,
    /// The arguments of its pair_style command, then of each pair_coeff, in deck order; empty
    /// for a style that does not store its settings.
    pub commands: Vec<Vec<String>>,
}

/// The words of a command's arguments, as stored.
pub fn words(cmd: &Command) -> Vec<String> {
    cmd.args.iter().map(|w| w.text.clone()).collect()
}

impl PairSettings {
    /// What to store for `pair` set up by `commands` (see `RestartState::pair_commands`).
    pub fn of(pair: Option<&Pair>, commands: &[Vec<String>]) -> PairSettings {
        let style = pair.map(|p| p.style.clone()).unwrap_or_default();
        let commands = if STORED.contains(&style.as_str()) {
            commands.to_vec()
        } else {
            Vec::new()
        };
        PairSettings { style, commands }
    }

    pub fn encode(&self, e: &mut Encoder) {
        e.str(&self.style);
        e.usize(self.commands.len());
        for c in &self.commands {
            e.usize(c.len());
            c.iter().for_each(|w| e.str(w));
        }
    }

    pub fn decode(d: &mut Decoder) -> Result<PairSettings> {
        let style = d.str()?;
        let n = d.count(8)?;
        let mut commands = Vec::with_capacity(n);
        for _ in 0..n {
            let m = d.count(4)?;
            commands.push((0..m).map(|_| d.str()).collect::<Result<Vec<_>>>()?);
        }
        Ok(PairSettings { style, commands })
    }

    /// Whether the file holds the settings (else the deck must re-give the style, if any).
    pub fn stored(&self) -> bool {
        !self.commands.is_empty()
    }

    /// The pair style parsed again from the stored commands, for `ntypes` atom types.
    pub fn build(&self, ntypes: usize) -> Result<Pair> {
        let span = Span::synthetic("restart file (pair settings)");
        let command = |name: &str, args: &[String]| Command {
            name: Word::new(name, span.clone()),
            args: args
                .iter()
                .map(|a| Word::new(a.as_str(), span.clone()))
                .collect(),
        };
        let (style, coeffs) = self
            .commands
            .split_first()
            .ok_or_else(|| Error::new("the restart file holds no pair settings"))?;
        let mut pair = Pair::from_style(&command("pair_style", style), ntypes)?;
        for c in coeffs {
            pair.coeff(&command("pair_coeff", c))?;
        }
        Ok(pair)
    }
}
