//! The study file (TOML, docs/study.md): parsed with serde (unknown keys are errors), checked,
//! and expanded into the list of runs ([`Study::plan`]). Every error names the file and the key.
//!
//! To add a key: add a field to `Raw` (or `RawSweep`, `RawAnalysis`, `RawExperiment`), carry
//! it into [`Study`] in [`Study::parse`], and document it in docs/study.md.

use crate::analysis::{AreaFunction, Column, CurveUnits, Options, PmaxSource};
use crate::error::{Error, Result};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    deck: Option<String>,
    out: Option<String>,
    workdir: Option<String>,
    mode: Option<String>,
    across: Option<String>,
    curve_var: Option<String>,
    #[serde(default)]
    vars: BTreeMap<String, toml::Value>,
    #[serde(default)]
    sweep: Vec<RawSweep>,
    analysis: Option<RawAnalysis>,
    experiment: Option<Vec<RawExperiment>>,
    sensitivity_packing: Option<f64>,
    seeds: Option<usize>,
    specimen_var: Option<String>,
    pack: Option<BTreeMap<String, String>>,
    specimens: Option<BTreeMap<String, Vec<String>>>,
    launcher: Option<String>,
    sbatch: Option<Vec<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    name: String,
    var: String,
    values: Vec<toml::Value>,
    x: Option<Vec<f64>>,
    unit: Option<String>,
    log: Option<bool>,
    role: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAnalysis {
    units: Option<String>,
    depth: Option<String>,
    load: Option<String>,
    fit_range: Option<[f64; 2]>,
    area: Option<Vec<f64>>,
    epsilon: Option<f64>,
    pmax: Option<String>,
    depth_scale: Option<f64>,
    load_scale: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawExperiment {
    packing: f64,
    modulus: toml::Value,
    hardness: toml::Value,
    source: Option<String>,
}

/// How the sweeps combine.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mode {
    /// One parameter at a time around the baseline (repeated for every value of `across`).
    OneAtATime,
    /// Every combination of every sweep.
    Grid,
}

/// What a swept parameter is in the report's study: ties it to the trends of sections 3.2-3.6.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    Packing,
    RotationalStiffness,
    Cohesion,
    Friction,
    ParticleModulus,
    Other,
}

impl Role {
    pub const NAMES: [&'static str; 6] = [
        "packing",
        "rotational_stiffness",
        "cohesion",
        "friction",
        "modulus",
        "other",
    ];
    pub fn name(self) -> &'static str {
        match self {
            Role::Packing => "packing",
            Role::RotationalStiffness => "rotational_stiffness",
            Role::Cohesion => "cohesion",
            Role::Friction => "friction",
            Role::ParticleModulus => "modulus",
            Role::Other => "other",
        }
    }
    fn from_name(s: &str) -> Option<Role> {
        let r = [
            Role::Packing,
            Role::RotationalStiffness,
            Role::Cohesion,
            Role::Friction,
            Role::ParticleModulus,
            Role::Other,
        ];
        Role::NAMES.iter().position(|n| *n == s).map(|i| r[i])
    }
}

/// One swept parameter.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// Label used in run names, CSV columns and figures (e.g. "K_M").
    pub name: String,
    /// The deck variable it sets (`-var VAR value`).
    pub var: String,
    /// The values as passed on the command line.
    pub values: Vec<String>,
    /// The numbers plotted on the x axis (the values, unless `x` is given: e.g. report units).
    pub x: Vec<f64>,
    pub unit: String,
    pub log: bool,
    pub role: Role,
    /// Index of the baseline value (the `[vars]` value), or 0 when the baseline is not swept.
    pub reference: usize,
}

/// An experimental range of M and H (GPa) at one packing: (low, high); low == high for an
/// approximate value ("~8.7").
#[derive(Clone, Debug)]
pub struct Experiment {
    pub packing: f64,
    pub modulus: (f64, f64),
    pub hardness: (f64, f64),
    pub source: String,
}

/// Constantinides and Ulm 2007 as the report's Table 2 quotes them.
pub fn default_experiments() -> Vec<Experiment> {
    let src = "Constantinides and Ulm 2007 (report Table 2)".to_string();
    vec![
        Experiment {
            packing: 0.56,
            modulus: (8.7, 8.7),
            hardness: (0.19, 0.19),
            source: src.clone(),
        },
        Experiment {
            packing: 0.64,
            modulus: (18.2 - 4.2, 18.2 + 4.2),
            hardness: (0.44 - 0.14, 0.44 + 0.14),
            source: src,
        },
    ]
}

/// A checked study.
#[derive(Clone, Debug)]
pub struct Study {
    /// The study file.
    pub file: PathBuf,
    /// The deck, absolute.
    pub deck: PathBuf,
    /// The deck as the study file names it (relative to the study file), for the report.
    pub deck_name: String,
    /// Where run directories, the CSV, figures and the report go.
    pub out: PathBuf,
    /// The working directory of each run (relative paths in the deck resolve from here).
    pub workdir: PathBuf,
    pub mode: Mode,
    /// Index into `sweeps` of the sweep the one-at-a-time sweeps are repeated across.
    pub across: Option<usize>,
    pub curve_var: String,
    /// The baseline `-var` values (Table 1), in name order.
    pub vars: Vec<(String, String)>,
    pub sweeps: Vec<Sweep>,
    pub analysis: Options,
    pub experiments: Vec<Experiment>,
    /// The packing at which the normalized sensitivity (Figure 26) is computed.
    pub sensitivity_packing: f64,
    /// Replicate specimens per point (`seeds`, 1 without replicates).
    pub seeds: usize,
    /// The replicate specimens, when `seeds` > 1 or `[pack]`/`[specimens]` is given.
    pub replicates: Option<Replicates>,
    /// The command prefix each run is started through (`launcher`; empty: none).
    pub launcher: Vec<String>,
    /// `#SBATCH` options of the Slurm array (`sbatch`), each as written.
    pub sbatch: Vec<String>,
}

/// One replicate specimen of a value of the specimen variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Specimen {
    /// The label of the replicate in run names: the pack seed, or the file's 1-based position.
    pub seed: u64,
    /// The `-var` value the deck gets (relative to `workdir` for a packed specimen).
    pub value: String,
    /// `csh-dem pack` arguments (the seed filled in, without `--out`) when the study makes it.
    pub pack: Option<Vec<String>>,
    /// Where the study writes a packed specimen.
    pub path: PathBuf,
}

/// The replicates: for each value of the specimen variable, `seeds` specimens, or one when the
/// packing does not depend on the seed (a pack command without `{seed}`, or one listed file).
#[derive(Clone, Debug)]
pub struct Replicates {
    pub var: String,
    pub specimens: BTreeMap<String, Vec<Specimen>>,
}

/// One planned run: a value index per sweep, the replicates (seeds, 0-based) it stands for,
/// and the full `-var` list (without the curve).
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub id: String,
    pub index: Vec<usize>,
    /// Several when the specimen is the same for those seeds (a seed-independent packing).
    pub replicates: Vec<usize>,
    pub vars: Vec<(String, String)>,
}

fn value_text(v: &toml::Value) -> Option<String> {
    match v {
        toml::Value::String(s) => Some(s.clone()),
        toml::Value::Integer(i) => Some(i.to_string()),
        toml::Value::Float(f) => Some(format!("{f}")),
        _ => None,
    }
}

fn value_number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Integer(i) => Some(*i as f64),
        toml::Value::Float(f) => Some(*f),
        _ => None,
    }
}

fn range(v: &toml::Value) -> Option<(f64, f64)> {
    if let Some(x) = value_number(v) {
        return Some((x, x));
    }
    let a = v.as_array()?;
    match a.as_slice() {
        [lo, hi] => Some((value_number(lo)?, value_number(hi)?)),
        _ => None,
    }
}

/// A run-name fragment: letters, digits and `.+-` kept, everything else `_`.
fn sanitize(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || ".+-".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

impl Study {
    /// Read and check a study file.
    pub fn load(path: &Path) -> Result<Study> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::new(format!("cannot read study file '{}': {e}", path.display())))?;
        Study::parse(path, &text)
    }

    /// Parse and check the text of a study file (`path` names it in errors and anchors relative paths).
    pub fn parse(path: &Path, text: &str) -> Result<Study> {
        let f = path.display().to_string();
        let err = |key: &str, msg: String| Error::new(format!("{f}: key '{key}': {msg}"));
        let raw: Raw = toml::from_str(text)
            .map_err(|e| Error::new(format!("{f}: {}", e.to_string().trim_end())))?;
        let dir = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let dir = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
        let deck_s = raw.deck.ok_or_else(|| {
            err(
                "deck",
                "missing: the study needs the deck to run (deck = \"in.indent\")".into(),
            )
        })?;
        let deck = dir.join(&deck_s);
        if !deck.is_file() {
            return Err(err(
                "deck",
                format!("the deck '{}' does not exist", deck.display()),
            ));
        }
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "study".into());
        let out = dir.join(raw.out.unwrap_or(format!("{stem}-results")));
        let workdir = match raw.workdir {
            Some(w) => dir.join(w),
            None => deck.parent().map(Path::to_path_buf).unwrap_or(dir.clone()),
        };
        if !workdir.is_dir() {
            return Err(err(
                "workdir",
                format!("'{}' is not a directory", workdir.display()),
            ));
        }
        let mode = match raw.mode.as_deref() {
            None | Some("one-at-a-time") => Mode::OneAtATime,
            Some("grid") => Mode::Grid,
            Some(m) => {
                return Err(err(
                    "mode",
                    format!("unknown mode '{m}' (known: one-at-a-time, grid)"),
                ))
            }
        };
        let mut vars = Vec::new();
        for (k, v) in &raw.vars {
            let t = value_text(v)
                .ok_or_else(|| err(&format!("vars.{k}"), "must be a number or a string".into()))?;
            vars.push((k.clone(), t));
        }
        let curve_var = raw.curve_var.unwrap_or_else(|| "curve".into());
        if raw.vars.contains_key(&curve_var) {
            return Err(err(
                &format!("vars.{curve_var}"),
                format!("'{curve_var}' is the curve variable: the driver sets it for each run"),
            ));
        }
        if raw.sweep.is_empty() {
            return Err(err(
                "sweep",
                "no [[sweep]] tables: a study needs at least one swept parameter".into(),
            ));
        }
        let mut sweeps: Vec<Sweep> = Vec::new();
        for (i, s) in raw.sweep.iter().enumerate() {
            let key = |k: &str| format!("sweep[{i}].{k} (sweep '{}')", s.name);
            if s.values.is_empty() {
                return Err(err(&key("values"), "empty: give at least one value".into()));
            }
            if sweeps.iter().any(|o| o.name == s.name) {
                return Err(err(&key("name"), "used twice".into()));
            }
            if sweeps.iter().any(|o| o.var == s.var) {
                return Err(err(&key("var"), format!("'{}' is swept twice", s.var)));
            }
            if s.var == curve_var {
                return Err(err(
                    &key("var"),
                    "the curve variable cannot be swept".into(),
                ));
            }
            let mut values = Vec::new();
            for v in &s.values {
                values.push(value_text(v).ok_or_else(|| {
                    err(
                        &key("values"),
                        "each value must be a number or a string".into(),
                    )
                })?);
            }
            let x = match &s.x {
                Some(x) if x.len() != values.len() => {
                    return Err(err(
                        &key("x"),
                        format!("{} numbers for {} values", x.len(), values.len()),
                    ))
                }
                Some(x) => x.clone(),
                None => s.values.iter().map(value_number).collect::<Option<Vec<f64>>>().ok_or_else(
                    || err(&key("x"), "missing: the values are not all numbers, so give the x of each for the plots".into()),
                )?,
            };
            let log = s.log.unwrap_or(false);
            if log && x.iter().any(|&v| v <= 0.0) {
                return Err(err(&key("log"), "a logarithmic axis needs x > 0".into()));
            }
            let role = match &s.role {
                None => Role::Other,
                Some(r) => Role::from_name(r).ok_or_else(|| {
                    err(
                        &key("role"),
                        format!("unknown role '{r}' (known: {})", Role::NAMES.join(", ")),
                    )
                })?,
            };
            if role != Role::Other && sweeps.iter().any(|o| o.role == role) {
                return Err(err(
                    &key("role"),
                    format!("two sweeps have role '{}'", role.name()),
                ));
            }
            let base = raw.vars.get(&s.var).and_then(value_text);
            let reference = match (&base, mode) {
                (None, Mode::OneAtATime) => {
                    return Err(err(
                        &key("var"),
                        format!("'{}' has no baseline in [vars]: a one-at-a-time study varies each parameter around its baseline", s.var),
                    ))
                }
                (None, Mode::Grid) => 0,
                (Some(b), _) => match values.iter().position(|v| v == b) {
                    Some(p) => p,
                    None if mode == Mode::Grid => 0,
                    None => {
                        return Err(err(
                            &key("values"),
                            format!("the baseline {} = {b} is not among the values: one-at-a-time sweeps pass through the baseline", s.var),
                        ))
                    }
                },
            };
            sweeps.push(Sweep {
                name: s.name.clone(),
                var: s.var.clone(),
                values,
                x,
                unit: s.unit.clone().unwrap_or_default(),
                log,
                role,
                reference,
            });
        }
        let across = match &raw.across {
            None => None,
            Some(a) => Some(sweeps.iter().position(|s| &s.name == a).ok_or_else(|| {
                err(
                    "across",
                    format!(
                        "no sweep named '{a}' (sweeps: {})",
                        sweeps
                            .iter()
                            .map(|s| s.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                )
            })?),
        };
        let analysis = analysis_options(raw.analysis, &|k, m| err(&format!("analysis.{k}"), m))?;
        let experiments = match raw.experiment {
            None => default_experiments(),
            Some(list) => {
                let mut v = Vec::new();
                for (i, e) in list.iter().enumerate() {
                    let bad = |k: &str| {
                        err(
                            &format!("experiment[{i}].{k}"),
                            "must be a number (approximate value) or [low, high] in GPa".into(),
                        )
                    };
                    v.push(Experiment {
                        packing: e.packing,
                        modulus: range(&e.modulus).ok_or_else(|| bad("modulus"))?,
                        hardness: range(&e.hardness).ok_or_else(|| bad("hardness"))?,
                        source: e.source.clone().unwrap_or_default(),
                    });
                }
                v
            }
        };
        let seeds = raw.seeds.unwrap_or(1);
        if seeds == 0 {
            return Err(err("seeds", "must be at least 1".into()));
        }
        let specimen_var = raw.specimen_var.clone().or_else(|| {
            sweeps
                .iter()
                .find(|s| s.role == Role::Packing)
                .map(|s| s.var.clone())
        });
        let replicates = if seeds > 1 || raw.pack.is_some() || raw.specimens.is_some() {
            let var = specimen_var.ok_or_else(|| {
                err(
                    "specimen_var",
                    "missing: name the deck variable that receives the specimen (no sweep has role 'packing')".into(),
                )
            })?;
            let values: Vec<String> = match sweeps.iter().find(|s| s.var == var) {
                Some(s) => s.values.clone(),
                None => vars
                    .iter()
                    .find(|(k, _)| *k == var)
                    .map(|(_, v)| vec![v.clone()])
                    .ok_or_else(|| {
                        err(
                            "specimen_var",
                            format!("'{var}' is neither swept nor in [vars]"),
                        )
                    })?,
            };
            let specimens = replicate_specimens(
                &values,
                seeds,
                raw.pack.unwrap_or_default(),
                raw.specimens.unwrap_or_default(),
                &out.join("specimens"),
                &workdir,
                &err,
            )?;
            Some(Replicates { var, specimens })
        } else {
            None
        };
        let launcher = match &raw.launcher {
            None => Vec::new(),
            Some(l) => super::launcher::split(l).map_err(|m| err("launcher", m))?,
        };
        let sbatch = raw.sbatch.unwrap_or_default();
        if let Some(o) = sbatch
            .iter()
            .find(|o| !o.starts_with('-') || o.contains('\n'))
        {
            return Err(err(
                "sbatch",
                format!("'{o}' is not an sbatch option: each is one option as on the sbatch command line (\"--time=02:00:00\")"),
            ));
        }
        Ok(Study {
            file: path.to_path_buf(),
            deck,
            deck_name: deck_s,
            out,
            workdir,
            mode,
            across,
            curve_var,
            vars,
            sweeps,
            analysis,
            experiments,
            sensitivity_packing: raw.sensitivity_packing.unwrap_or(0.64),
            seeds,
            replicates,
            launcher,
            sbatch,
        })
    }

    /// The sweep with a role, if any.
    pub fn role(&self, r: Role) -> Option<usize> {
        self.sweeps.iter().position(|s| s.role == r)
    }

    /// The runs, in order: one-at-a-time (each across value: the baseline, then each sweep's
    /// other values) or the full grid. Duplicates are dropped.
    pub fn plan(&self) -> Vec<Run> {
        let base: Vec<usize> = self.sweeps.iter().map(|s| s.reference).collect();
        let mut idx: Vec<Vec<usize>> = Vec::new();
        let mut push = |v: Vec<usize>| {
            if !idx.contains(&v) {
                idx.push(v);
            }
        };
        match self.mode {
            Mode::OneAtATime => {
                let outer: Vec<usize> = match self.across {
                    Some(a) => (0..self.sweeps[a].values.len()).collect(),
                    None => vec![0],
                };
                for o in outer {
                    let mut b = base.clone();
                    if let Some(a) = self.across {
                        b[a] = o;
                    }
                    push(b.clone());
                    for (s, sw) in self.sweeps.iter().enumerate() {
                        if Some(s) == self.across {
                            continue;
                        }
                        for j in 0..sw.values.len() {
                            let mut v = b.clone();
                            v[s] = j;
                            push(v);
                        }
                    }
                }
            }
            Mode::Grid => {
                let mut cur = vec![0; self.sweeps.len()];
                'grid: loop {
                    push(cur.clone());
                    for k in (0..cur.len()).rev() {
                        cur[k] += 1;
                        if cur[k] < self.sweeps[k].values.len() {
                            continue 'grid;
                        }
                        cur[k] = 0;
                    }
                    break;
                }
            }
        }
        let mut runs: Vec<Run> = Vec::new();
        for i in idx {
            let base = self.run(i);
            let Some(rep) = &self.replicates else {
                runs.push(base);
                continue;
            };
            let value = base
                .vars
                .iter()
                .find(|(k, _)| *k == rep.var)
                .map(|kv| kv.1.clone());
            let specs = value.and_then(|v| rep.specimens.get(&v));
            for r in 0..self.seeds {
                let mut run = base.clone();
                run.replicates = vec![r];
                if let Some(specs) = specs {
                    let sp = &specs[r.min(specs.len() - 1)];
                    if let Some(kv) = run.vars.iter_mut().find(|(k, _)| *k == rep.var) {
                        kv.1 = sp.value.clone();
                    }
                    if specs.len() > 1 {
                        run.id = format!("{}_seed={}", base.id, sp.seed);
                    }
                }
                // The same -var values at another seed: one run stands for both.
                match runs
                    .iter_mut()
                    .find(|o| o.index == run.index && o.vars == run.vars)
                {
                    Some(o) => o.replicates.push(r),
                    None => runs.push(run),
                }
            }
        }
        runs
    }

    /// The specimens the study makes itself (`[pack]`), each once.
    pub fn packed(&self) -> Vec<&Specimen> {
        let mut v: Vec<&Specimen> = Vec::new();
        for s in self
            .replicates
            .iter()
            .flat_map(|r| r.specimens.values().flatten())
        {
            if s.pack.is_some() && !v.iter().any(|o| o.path == s.path) {
                v.push(s);
            }
        }
        v
    }

    fn run(&self, index: Vec<usize>) -> Run {
        let mut vars = self.vars.clone();
        let mut id = Vec::new();
        for (s, &j) in self.sweeps.iter().zip(&index) {
            let v = s.values[j].clone();
            // Named by the plotted x (report units), the value itself when that is the x.
            let label = if v.parse::<f64>() == Ok(s.x[j]) {
                v.clone()
            } else {
                format!("{}", s.x[j])
            };
            id.push(format!("{}={}", sanitize(&s.name), sanitize(&label)));
            match vars.iter_mut().find(|(k, _)| *k == s.var) {
                Some(kv) => kv.1 = v,
                None => vars.push((s.var.clone(), v)),
            }
        }
        Run {
            id: id.join("_"),
            index,
            replicates: vec![0],
            vars,
        }
    }
}

/// `to` relative to the directory `from` (both absolute), as a `-var` value for a deck run there.
fn relative(from: &Path, to: &Path) -> String {
    let (f, t): (Vec<_>, Vec<_>) = (from.components().collect(), to.components().collect());
    let common = f.iter().zip(&t).take_while(|(a, b)| a == b).count();
    let mut p = PathBuf::new();
    for _ in common..f.len() {
        p.push("..");
    }
    for c in &t[common..] {
        p.push(c);
    }
    p.display().to_string()
}

/// The replicate specimens of every value of the specimen variable, from `[pack]` (the pack
/// arguments, `{seed}` replaced by 1..=seeds) or `[specimens]` (files, `seeds` of them or one).
fn replicate_specimens(
    values: &[String],
    seeds: usize,
    pack: BTreeMap<String, String>,
    files: BTreeMap<String, Vec<String>>,
    dir: &Path,
    workdir: &Path,
    err: &dyn Fn(&str, String) -> Error,
) -> Result<BTreeMap<String, Vec<Specimen>>> {
    for k in pack.keys().chain(files.keys()) {
        if !values.contains(k) {
            return Err(err(
                &format!("pack/specimens.\"{k}\""),
                format!(
                    "not a value of the specimen variable (values: {})",
                    values.join(", ")
                ),
            ));
        }
    }
    let mut out = BTreeMap::new();
    for v in values {
        let specs = match (pack.get(v), files.get(v)) {
            (Some(_), Some(_)) => {
                return Err(err(
                    &format!("specimens.\"{v}\""),
                    "given both in [pack] and [specimens]: choose one".into(),
                ))
            }
            (Some(cmd), None) => {
                let key = format!("pack.\"{v}\"");
                let words: Vec<&str> = cmd.split_whitespace().collect();
                if words.iter().any(|w| *w == "--out" || w.starts_with("--out=")) {
                    return Err(err(&key, "no --out: the study names the specimen files".into()));
                }
                let stem = sanitize(v.trim_end_matches(".data"));
                let per_seed = cmd.contains("{seed}");
                let n = if per_seed { seeds as u64 } else { 1 };
                (1..=n)
                    .map(|k| {
                        let path = if per_seed {
                            dir.join(format!("{stem}-seed{k}.data"))
                        } else {
                            dir.join(format!("{stem}.data"))
                        };
                        Specimen {
                            seed: k,
                            value: relative(workdir, &path),
                            pack: Some(words.iter().map(|w| w.replace("{seed}", &k.to_string())).collect()),
                            path,
                        }
                    })
                    .collect()
            }
            (None, Some(list)) => {
                if list.len() != seeds && list.len() != 1 {
                    return Err(err(
                        &format!("specimens.\"{v}\""),
                        format!("{} files for seeds = {seeds}: give {seeds} (or one for a packing that does not depend on the seed)", list.len()),
                    ));
                }
                list.iter()
                    .enumerate()
                    .map(|(i, f)| Specimen {
                        seed: i as u64 + 1,
                        value: f.clone(),
                        pack: None,
                        path: workdir.join(f),
                    })
                    .collect()
            }
            (None, None) if seeds > 1 => {
                return Err(err(
                    "pack",
                    format!("no [pack] command or [specimens] files for '{v}': seeds = {seeds} needs {seeds} specimens of it"),
                ))
            }
            (None, None) => continue,
        };
        out.insert(v.clone(), specs);
    }
    Ok(out)
}

fn analysis_options(
    raw: Option<RawAnalysis>,
    err: &dyn Fn(&str, String) -> Error,
) -> Result<Options> {
    let mut o = Options::default();
    let Some(a) = raw else { return Ok(o) };
    if let Some(u) = a.units {
        o.units = CurveUnits::from_name(&u).ok_or_else(|| {
            err(
                "units",
                format!(
                    "unknown units '{u}' (known: {})",
                    CurveUnits::NAMES.join(", ")
                ),
            )
        })?;
    }
    if let Some(d) = a.depth {
        o.depth = Column::parse(&d);
    }
    if let Some(l) = a.load {
        o.load = Column::parse(&l);
    }
    if let Some([lo, hi]) = a.fit_range {
        if !((0.0..1.0).contains(&lo) && hi > lo && hi <= 1.0) {
            return Err(err(
                "fit_range",
                format!("needs 0 <= low < high <= 1, not [{lo}, {hi}]"),
            ));
        }
        o.fit_range = (lo, hi);
    }
    if let Some(c) = a.area {
        o.area = AreaFunction { coeffs: c };
    }
    if let Some(e) = a.epsilon {
        o.epsilon = e;
    }
    if let Some(p) = a.pmax {
        o.p_max = PmaxSource::from_name(&p).ok_or_else(|| {
            err(
                "pmax",
                format!("unknown '{p}' (known: {})", PmaxSource::NAMES.join(", ")),
            )
        })?;
    }
    o.depth_scale = a.depth_scale.unwrap_or(1.0);
    o.load_scale = a.load_scale.unwrap_or(1.0);
    Ok(o)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study(body: &str) -> Result<Study> {
        let d = std::env::temp_dir().join(format!("csh-study-cfg-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(d.join("deck.in"), "").unwrap();
        Study::parse(&d.join("s.toml"), &format!("deck = \"deck.in\"\n{body}"))
    }

    const OAT: &str = r#"
across = "p"
[vars]
p = "a.data"
k = 1
e = 57
[[sweep]]
name = "p"
var = "p"
role = "packing"
values = ["a.data", "b.data"]
x = [0.56, 0.64]
[[sweep]]
name = "k"
var = "k"
values = [1, 10, 100]
[[sweep]]
name = "e"
var = "e"
values = [57, 160]
"#;

    #[test]
    fn one_at_a_time_repeats_the_sweeps_at_every_across_value() {
        let s = study(OAT).unwrap();
        let plan = s.plan();
        // 2 packings x (baseline + 2 other k + 1 other e).
        assert_eq!(plan.len(), 8);
        assert_eq!(plan[0].id, "p=0.56_k=1_e=57");
        assert_eq!(
            plan[0].vars,
            [
                ("e".into(), "57".into()),
                ("k".into(), "1".into()),
                ("p".into(), "a.data".into())
            ]
        );
        assert_eq!(plan[4].index, vec![1, 0, 0]);
        assert!(plan.iter().all(|r| r.index[1] == 0 || r.index[2] == 0));
        assert_eq!(s.role(Role::Packing), Some(0));
    }

    #[test]
    fn grid_is_every_combination() {
        let s = study(&OAT.replace("across = \"p\"", "mode = \"grid\"")).unwrap();
        let plan = s.plan();
        assert_eq!(plan.len(), 2 * 3 * 2);
        let mut ids: Vec<_> = plan.iter().map(|r| r.id.clone()).collect();
        ids.dedup();
        assert_eq!(ids.len(), 12);
        assert_eq!(plan[11].index, vec![1, 2, 1]);
    }

    #[test]
    fn checks_name_the_key() {
        let e = study(&OAT.replace("across = \"p\"", "across = \"q\""))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("key 'across'") && e.contains("sweeps: p, k, e"),
            "{e}"
        );
        let e = study(&OAT.replace("values = [57, 160]", "values = [60, 160]"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("sweep[2].values") && e.contains("baseline e = 57"),
            "{e}"
        );
        let e = study(&OAT.replace("x = [0.56, 0.64]", "x = [0.56]"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("sweep[0].x") && e.contains("1 numbers for 2 values"),
            "{e}"
        );
        let e = study(&OAT.replace("k = 1\n", "k = 1\ncurve = 2\n"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("vars.curve"), "{e}");
        let e = study(&format!("{OAT}[analysis]\nfit_range = [0.5, 0.2]\n"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("analysis.fit_range"), "{e}");
        let e = study(&format!(
            "{OAT}[[experiment]]\npacking = 0.64\nmodulus = [1, 2, 3]\nhardness = 1\n"
        ))
        .unwrap_err()
        .to_string();
        assert!(e.contains("experiment[0].modulus"), "{e}");
    }

    #[test]
    fn experiments_default_to_table_2() {
        let s = study(OAT).unwrap();
        assert_eq!(s.experiments.len(), 2);
        let e = &s.experiments[1];
        assert!((e.modulus.0 - 14.0).abs() < 1e-12 && (e.modulus.1 - 22.4).abs() < 1e-12);
        assert!((e.hardness.0 - 0.30).abs() < 1e-12 && (e.hardness.1 - 0.58).abs() < 1e-12);
        let s = study(&format!(
            "{OAT}[[experiment]]\npacking = 0.74\nmodulus = [25.1, 33.1]\nhardness = 0.8\n"
        ))
        .unwrap();
        assert_eq!(s.experiments.len(), 1);
        assert_eq!(s.experiments[0].hardness, (0.8, 0.8));
    }
}
