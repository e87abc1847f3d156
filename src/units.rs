//! LAMMPS unit systems: the constants and defaults that differ between them.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnitStyle {
    Lj,
    Si,
    Cgs,
    Micro,
    Nano,
}

#[derive(Clone, Copy, Debug)]
pub struct Units {
    pub style: UnitStyle,
    /// Boltzmann constant in energy/temperature units.
    pub boltz: f64,
    /// Conversion of mass*velocity^2 to energy (1 in all granular unit systems).
    pub mvv2e: f64,
    /// Conversion of pressure*volume to energy units (for thermo `press`).
    pub nktv2p: f64,
    pub default_dt: f64,
    pub default_skin: f64,
    /// Lattice spacing scale: LAMMPS `lattice` with `units lattice` needs it; 1 outside lj.
    pub name: &'static str,
}

impl Units {
    pub const NAMES: [&'static str; 5] = ["lj", "si", "cgs", "micro", "nano"];

    pub fn from_name(name: &str) -> Option<Units> {
        let (style, boltz, dt, skin, name) = match name {
            "lj" => (UnitStyle::Lj, 1.0, 0.005, 0.3, "lj"),
            "si" => (UnitStyle::Si, 1.3806504e-23, 1.0e-8, 0.001, "si"),
            "cgs" => (UnitStyle::Cgs, 1.3806504e-16, 1.0e-8, 0.1, "cgs"),
            "micro" => (UnitStyle::Micro, 1.3806504e-8, 2.0, 0.1, "micro"),
            "nano" => (UnitStyle::Nano, 0.013806504, 0.00045, 0.1, "nano"),
            _ => return None,
        };
        Some(Units {
            style,
            boltz,
            mvv2e: 1.0,
            nktv2p: 1.0,
            default_dt: dt,
            default_skin: skin,
            name,
        })
    }
}

impl Default for Units {
    fn default() -> Self {
        Units::from_name("lj").unwrap()
    }
}
