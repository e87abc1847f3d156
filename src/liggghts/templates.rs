//! What LIGGGHTS inserts: `fix ID group particletemplate/sphere SEED atom_type T density
//! constant RHO radius constant R [volume_limit V]` (one kind of sphere) and `fix ID group
//! particledistribution/discrete SEED N t1 f1 ... tN fN` (a mix of templates by mass fraction).
//! LIGGGHTS 3.8.0 has only constant radii and densities, so templates draw nothing; the
//! distribution draws from its own Park-Miller stream which sphere of a batch gets which
//! template, as LIGGGHTS does (`randomize_list`), and lists a batch large spheres first.

use crate::context::{Step, View};
use crate::error::{Error, Result};
use crate::fix::Fix;
use crate::input::words::{unknown, Args, Word};
use crate::random::RanPark;
use crate::restart::{Decoder, Encoder};
use crate::sim::Simulation;
use std::cell::RefCell;
use std::f64::consts::PI;

/// A LIGGGHTS random seed: it must be a prime above 10000 (LIGGGHTS refuses others).
pub fn seed(args: &mut Args, what: &str) -> Result<i32> {
    let w = args.word(what)?;
    let bad = || {
        w.err(format!(
            "{what} must be a prime number above 10000 (as LIGGGHTS requires), found '{}'",
            w.text
        ))
    };
    let s: i32 = w.text.parse().map_err(|_| bad())?;
    let prime = s > 1 && (2..).take_while(|d| d * d <= s).all(|d| s % d != 0);
    if s <= 10000 || !prime {
        return Err(bad());
    }
    Ok(s)
}

/// One kind of sphere to insert.
#[derive(Clone, Debug)]
pub struct Template {
    pub id: String,
    pub seed: i32,
    pub group: u32,
    pub itype: usize,
    pub radius: f64,
    pub density: f64,
}

impl Template {
    /// Expected volume and mass of one sphere, with LIGGGHTS's operation order (the mass of an
    /// inserted sphere is the same product).
    pub fn volume(&self) -> f64 {
        self.radius * self.radius * self.radius * 4.0 * PI / 3.0
    }
    pub fn mass(&self) -> f64 {
        self.density * self.volume()
    }
}

pub struct ParticleTemplate {
    pub template: Template,
}

impl ParticleTemplate {
    pub fn parse(id: String, group: u32, sim: &Simulation, args: &mut Args) -> Result<Self> {
        sim.state.require_box(&args.command().name)?;
        if sim.state.domain.dimension != 3 {
            return Err(args
                .command()
                .name
                .err("fix particletemplate/sphere is for 3d simulations only"));
        }
        let seed = seed(args, "seed")?;
        let (mut itype, mut radius, mut density, mut volume_limit) = (1, None, None, 1.0e-12);
        const KEYWORDS: &[&str] = &["atom_type", "density", "radius", "volume_limit"];
        while let Some(kw) = args.next_keyword() {
            match kw.as_str() {
                "atom_type" => {
                    let w = args.peek().cloned();
                    itype = args.usize("atom type")?;
                    if itype == 0 || itype > sim.state.atoms.ntypes {
                        return Err(w.unwrap().err(format!(
                            "atom type {itype} does not exist (1..{})",
                            sim.state.atoms.ntypes
                        )));
                    }
                }
                "density" => density = Some(constant(args, "density")?),
                "radius" => radius = Some(constant(args, "radius")?),
                "volume_limit" => volume_limit = args.positive("volume_limit")?,
                _ => return Err(unknown(kw, "fix particletemplate/sphere keyword", KEYWORDS)),
            }
        }
        let density = density.ok_or_else(|| args.missing("density constant RHO"))?;
        let radius = radius.ok_or_else(|| args.missing("radius constant R"))?;
        let template = Template {
            id,
            seed,
            group,
            itype,
            radius,
            density,
        };
        if template.volume() < volume_limit {
            return Err(args.command().name.err(format!(
                "fix particletemplate/sphere: the sphere volume {:e} is below volume_limit {volume_limit:e}",
                template.volume()
            )));
        }
        Ok(ParticleTemplate { template })
    }
}

/// `constant V` (the only random style LIGGGHTS 3.8.0 has), V > 0.
fn constant(args: &mut Args, what: &str) -> Result<f64> {
    args.choice(&format!("{what} style"), &["constant"])?;
    args.positive(what)
}

impl Fix for ParticleTemplate {
    fn id(&self) -> &str {
        &self.template.id
    }
    fn style(&self) -> &str {
        "particletemplate/sphere"
    }
    fn setup(&mut self, _sim: &mut Step) -> Result<()> {
        Ok(())
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

/// The templates of a batch, in insertion order.
pub type Batch = Vec<Template>;

pub struct ParticleDistribution {
    id: String,
    group: u32,
    pub seed: i32,
    pub templates: Vec<Template>,
    /// Number fraction of each template.
    weights: Vec<f64>,
    /// Template indices by decreasing sphere volume (LIGGGHTS's bubble sort, stable).
    order: Vec<usize>,
    /// Shared by every insertion fix that uses this distribution, as in LIGGGHTS.
    random: RefCell<RanPark>,
}

impl ParticleDistribution {
    pub fn parse(id: String, group: u32, sim: &Simulation, args: &mut Args) -> Result<Self> {
        let seed = seed(args, "seed")?;
        let nw = args.peek().cloned();
        let n = args.usize("number of templates")?;
        if n == 0 {
            return Err(nw.unwrap().err("at least one template is needed"));
        }
        let mut templates: Vec<Template> = Vec::with_capacity(n);
        let mut weights = Vec::with_capacity(n);
        for _ in 0..n {
            let tw = args.word("template ID")?;
            let t = template(&sim.view(), tw)?;
            if templates.iter().any(|o| o.id == t.id) {
                return Err(tw.err("the same template cannot be used twice"));
            }
            templates.push(t);
            weights.push(args.non_negative("mass fraction")?);
        }
        args.done()?;
        // mass fractions, normalised, then number fractions (LIGGGHTS's order of operations)
        let sum: f64 = weights.iter().sum();
        if sum <= 0.0 {
            return Err(nw.unwrap().err("the template fractions sum to 0"));
        }
        if (sum - 1.0).abs() > 1.0e-5 {
            sim.screen
                .line("WARNING: particledistribution/discrete: sum of distribution weights != 1, normalizing distribution");
        }
        for (w, t) in weights.iter_mut().zip(&templates) {
            *w = *w / sum / t.mass();
        }
        let sum: f64 = weights.iter().sum();
        weights.iter_mut().for_each(|w| *w /= sum);
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| templates[b].volume().total_cmp(&templates[a].volume()));
        Ok(ParticleDistribution {
            id,
            group,
            seed,
            templates,
            weights,
            order,
            random: RefCell::new(RanPark::new(seed)),
        })
    }

    /// Expected volume and mass of one inserted sphere.
    pub fn volume_expect(&self) -> f64 {
        self.expect(Template::volume)
    }
    pub fn mass_expect(&self) -> f64 {
        self.expect(Template::mass)
    }
    fn expect(&self, of: fn(&Template) -> f64) -> f64 {
        self.templates
            .iter()
            .zip(&self.weights)
            .fold(0.0, |acc, (t, w)| acc + of(t) * w)
    }
    pub fn max_radius(&self) -> f64 {
        self.templates.iter().map(|t| t.radius).fold(0.0, f64::max)
    }

    /// The templates of `n` spheres, large spheres first. `exact`: the counts add up to n
    /// (the remainders go by a draw each); otherwise each template's count is rounded by a
    /// draw (`random_distribute uncorrelated`). The distribution's group joins each sphere's.
    pub fn batch(&self, n: usize, exact: bool) -> Batch {
        let mut random = self.random.borrow_mut();
        let nf = n as f64;
        let mut count: Vec<usize> = Vec::with_capacity(self.weights.len());
        if exact {
            let mut remainder = Vec::with_capacity(self.weights.len());
            for w in &self.weights {
                let c = (nf * w) as usize;
                remainder.push(nf * w - c as f64);
                count.push(c);
            }
            let gap = n - count.iter().sum::<usize>();
            for _ in 0..gap {
                let r = random.uniform() * gap as f64;
                let mut j = 0;
                let mut sum = remainder[0];
                while sum < r && j < remainder.len() - 1 {
                    j += 1;
                    sum += remainder[j];
                }
                count[j] += 1;
            }
        } else {
            for w in &self.weights {
                count.push((nf * w + random.uniform()) as usize);
            }
        }
        let mut out = Vec::with_capacity(count.iter().sum());
        for &k in &self.order {
            let mut t = self.templates[k].clone();
            t.group |= self.group;
            out.extend(std::iter::repeat_n(t, count[k]));
        }
        out
    }
}

fn template(sim: &View, w: &Word) -> Result<Template> {
    let Some(f) = sim.fix(&w.text) else {
        return Err(w.err(format!("no fix with ID '{}'", w.text)));
    };
    f.as_any()
        .downcast_ref::<ParticleTemplate>()
        .map(|t| t.template.clone())
        .ok_or_else(|| w.err(format!("fix '{}' is not a particletemplate/sphere", w.text)))
}

/// The distribution fix `w` names.
pub fn distribution<'a>(
    sim: &'a View<'a>,
    w: &str,
) -> std::result::Result<&'a ParticleDistribution, Error> {
    sim.fix(w)
        .and_then(|f| f.as_any().downcast_ref::<ParticleDistribution>())
        .ok_or_else(|| {
            Error::new(format!(
                "no fix particledistribution/discrete with ID '{w}'"
            ))
        })
}

impl Fix for ParticleDistribution {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "particledistribution/discrete"
    }
    fn setup(&mut self, _sim: &mut Step) -> Result<()> {
        Ok(())
    }
    /// The stream that picks each sphere's template: a run split through a restart draws what
    /// the uninterrupted one draws.
    fn write_restart(&self, _sim: &View, out: &mut Encoder) -> Result<bool> {
        out.i64(self.random.borrow().state() as i64);
        Ok(true)
    }
    fn read_restart(&mut self, _sim: &View, inp: &mut Decoder) -> Result<()> {
        let v = inp.i64()?;
        let seed = i32::try_from(v)
            .ok()
            .filter(|&s| s > 0)
            .ok_or_else(|| inp.error(format!("bad random state {v}")))?;
        self.random.borrow_mut().reset(seed);
        Ok(())
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
