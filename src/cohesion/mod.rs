//! Cohesion between C-S-H spheres (report section 2.5.1, 2.5.3; DESIGN.md section 2):
//!
//! - [`hamaker`]: Hamaker's sphere-sphere van der Waals energy and force, exact for unequal
//!   radii, and the report's law held constant below a threshold gap (used by
//!   `pair_style vdw/hamaker`, `src/pair/hamaker.rs`);
//! - [`ionic`]: the ionic-correlation force as a tabulated gap/force curve (Monte Carlo output;
//!   a stand-in curve ships in `data/`);
//! - [`net`]: vdW + ionic, held, cut and optionally scaled to a requested peak attraction;
//! - [`table_file`]: a LAMMPS `pair_style table` file of the net law (`csh-dem cohesion-table`);
//! - [`figure10`]: the report's Figure 10 (with Hertz contact from the threshold gap).
//!
//! Extend: a new cohesion part is a function of (r1, r2, gap) here, added to
//! [`net::NetCohesion::force`]; a pair style that evaluates it per pair goes in `src/pair/`.

pub mod figure10;
pub mod hamaker;
pub mod ionic;
pub mod net;
pub mod table_file;
