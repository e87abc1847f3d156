//! `pair_style vdw/hamaker CUTOFF` with `pair_coeff I J A h_hold [cutoff]` (csh-dem extension):
//! Hamaker's sphere-sphere van der Waals force from the actual radii of each pair
//! ([`crate::cohesion::hamaker`]), held at its `h_hold` value for smaller gaps and overlaps,
//! zero for gaps beyond the cutoff. A is an energy in deck units (units nano: zJ, so Table 1's
//! 1.6e-20 J is 16); h_hold and the cutoffs are surface gaps in deck lengths.
//! Meant under `hybrid/overlay` with `granular`, which supplies the contact force.

use crate::cohesion::hamaker::HeldHamaker;
use crate::contact::{Contact, ContactForce};
use crate::error::Result;
use crate::input::words::{Args, Word};

#[derive(Clone, Debug)]
pub struct Hamaker {
    /// Global gap cutoff (pair_style argument), the default of pair_coeff.
    pub cutoff: f64,
    laws: super::TypeTable<HeldHamaker>,
}

impl Hamaker {
    /// `pair_style vdw/hamaker CUTOFF` (the words after the style name).
    pub fn from_style(args: &mut Args, ntypes: usize) -> Result<Hamaker> {
        Ok(Hamaker {
            cutoff: args.positive("gap cutoff")?,
            laws: super::TypeTable::new(ntypes),
        })
    }

    /// `pair_coeff I J A h_hold [cutoff]` (the words after I J).
    pub fn coeff(
        &mut self,
        args: &mut Args,
        ir: (usize, usize),
        jr: (usize, usize),
        wi: &Word,
    ) -> Result<()> {
        let a = args.non_negative("Hamaker constant A")?;
        let h_hold = args.positive("h_hold")?;
        let cutoff = if args.is_empty() {
            self.cutoff
        } else {
            args.positive("cutoff")?
        };
        args.done()?;
        let law = HeldHamaker { a, h_hold, cutoff };
        self.laws.set_ranges(ir, jr, law, wi)
    }

    #[inline]
    pub fn get(&self, ti: usize, tj: usize) -> Option<&HeldHamaker> {
        self.laws.get(ti, tj)
    }

    /// Centre distance beyond which types ti, tj with radii ri, rj feel nothing.
    pub fn range(&self, ti: usize, tj: usize, ri: f64, rj: f64) -> f64 {
        self.get(ti, tj).map(|l| ri + rj + l.cutoff).unwrap_or(0.0)
    }

    /// The force on i of one pair.
    #[inline]
    pub fn eval(&self, ti: usize, tj: usize, c: &Contact) -> ContactForce {
        let Some(law) = self.get(ti, tj) else {
            return ContactForce::APART;
        };
        let r = c.dx.norm();
        let gap = r - c.ri - c.rj;
        if gap > law.cutoff || r == 0.0 {
            return ContactForce::APART;
        }
        let f = law.force(c.ri, c.rj, gap);
        ContactForce {
            f: c.dx * (f / r),
            fn_: f,
            overlap: -gap,
            touching: true,
            ..ContactForce::APART
        }
    }
}
