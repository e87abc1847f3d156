//! `fix aveforce ID group fx fy fz [region R]`: replace each force component by the group
//! average plus the given value (NULL leaves a component alone). Values are equal-style only.

use super::value::{parse_xyz, ValueArg};
use super::Fix;
use crate::error::Result;
use crate::input::words::{unknown, Args};
use crate::math::Vec3;
use crate::sim::Simulation;

pub struct AveForce {
    id: String,
    group: u32,
    value: [ValueArg; 3],
    region: Option<usize>,
    before: Vec3,
}

impl AveForce {
    pub fn parse(id: String, group: u32, sim: &Simulation, args: &mut Args) -> Result<Self> {
        let value = parse_xyz(args, true)?;
        let mut region = None;
        while let Some(kw) = args.next_keyword() {
            match kw.text.as_str() {
                "region" => region = Some(sim.region_index(args.word("region ID")?)?),
                _ => return Err(unknown(kw, "fix aveforce keyword", &["region"])),
            }
        }
        Ok(AveForce {
            id,
            group,
            value,
            region,
            before: Vec3::ZERO,
        })
    }
}

impl Fix for AveForce {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "aveforce"
    }
    fn post_force(&mut self, sim: &mut Simulation) -> Result<()> {
        let add = [
            self.value[0].scalar(sim)?,
            self.value[1].scalar(sim)?,
            self.value[2].scalar(sim)?,
        ];
        let selected: Vec<usize> = (0..sim.atoms.len())
            .filter(|&i| sim.atoms.mask[i] & self.group != 0)
            .filter(|&i| {
                self.region
                    .is_none_or(|r| sim.regions[r].contains(sim.atoms.x[i]))
            })
            .collect();
        let mut sum = Vec3::ZERO;
        for &i in &selected {
            sum += sim.atoms.f[i];
        }
        self.before = sum;
        if selected.is_empty() {
            return Ok(());
        }
        let avg = sum / selected.len() as f64;
        for &i in &selected {
            for d in 0..3 {
                if let Some(a) = add[d] {
                    sim.atoms.f[i][d] = avg[d] + a;
                }
            }
        }
        Ok(())
    }
    fn value(&self, index: &[usize]) -> Option<f64> {
        match index {
            [k @ 1..=3] => Some(self.before[k - 1]),
            _ => None,
        }
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
