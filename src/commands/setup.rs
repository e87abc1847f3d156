//! Settings commands: units, dimension, boundary, atom_style, communication and neighbor
//! settings, timestep, run.

use crate::domain::Boundary;
use crate::error::Result;
use crate::input::words::{unknown, Args, Command};
use crate::sim::Simulation;
use crate::units::Units;

fn before_box(sim: &Simulation, cmd: &Command) -> Result<()> {
    if sim.state.domain.defined {
        return Err(cmd.name.err(format!(
            "'{}' must come before the simulation box is defined",
            cmd.name.text
        )));
    }
    Ok(())
}

pub fn units(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    before_box(sim, cmd)?;
    let mut a = cmd.args();
    let w = a.word("style")?;
    let u = Units::from_name(&w.text).ok_or_else(|| unknown(w, "units style", &Units::NAMES))?;
    a.done()?;
    sim.state.units = u;
    sim.state.units_set = true;
    if !sim.state.dt_set {
        sim.state.dt = u.default_dt;
    }
    if !sim.neighbor.skin_set {
        sim.neighbor.skin = u.default_skin;
    }
    Ok(())
}

pub fn dimension(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    before_box(sim, cmd)?;
    let mut a = cmd.args();
    let d = a.choice("N", &["2", "3"])?;
    a.done()?;
    sim.state.domain.dimension = if d.text == "2" { 2 } else { 3 };
    Ok(())
}

pub fn boundary(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    before_box(sim, cmd)?;
    let mut a = cmd.args();
    sim.state.domain.boundary = boundary_words(&mut a)?;
    a.done()
}

/// The three boundary words `x y z` of `boundary` and `change_box ... boundary`.
pub fn boundary_words(a: &mut Args) -> Result<[[Boundary; 2]; 3]> {
    let mut out = [[Boundary::Periodic; 2]; 3];
    for (d, name) in ["x", "y", "z"].iter().enumerate() {
        let w = a.word(&format!("{name} boundary"))?;
        let bad = || {
            w.err(format!(
                "boundary '{}' must be one or two of p f s m",
                w.text
            ))
        };
        let chars: Vec<char> = w.text.chars().collect();
        let pair = match chars.as_slice() {
            [c] => [*c, *c],
            [c1, c2] => [*c1, *c2],
            _ => return Err(bad()),
        };
        match (Boundary::from_char(pair[0]), Boundary::from_char(pair[1])) {
            (Some(lo), Some(hi)) => {
                if (lo == Boundary::Periodic) != (hi == Boundary::Periodic) {
                    return Err(w.err("both sides of a periodic dimension must be p"));
                }
                out[d] = [lo, hi];
            }
            _ => return Err(bad()),
        }
    }
    Ok(out)
}

pub fn atom_style(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    before_box(sim, cmd)?;
    let mut a = cmd.args();
    let w = a.word("style")?;
    match w.text.as_str() {
        // LIGGGHTS calls the same per-atom data `granular`.
        "sphere" | "granular" => {}
        _ => {
            return Err(unknown(
                w,
                "atom style (csh-dem models spheres)",
                &["sphere", "granular"],
            ))
        }
    }
    if let Some(extra) = a.peek() {
        // atom_style sphere takes an optional dynamic-radius flag (0/1).
        if extra.text == "0" || extra.text == "1" {
            a.next_word();
        }
    }
    a.done()?;
    sim.state.atom_style = Some(w.text.clone());
    Ok(())
}

pub fn atom_modify(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    let mut a = cmd.args();
    if a.is_empty() {
        return Err(a.missing("keyword"));
    }
    while let Some(kw) = a.next_keyword() {
        match kw.text.as_str() {
            "map" => {
                a.choice("map style", &["array", "hash", "yes"])?;
            }
            "sort" => {
                // spatial sort period and bin size (0: half the neighbor cutoff), src/neighbor.rs
                sim.neighbor.sort_every = a.usize("Nfreq")? as i64;
                sim.neighbor.sort_binsize = a.non_negative("binsize")?;
            }
            "id" => {
                a.yes_no("id")?;
            }
            _ => return Err(unknown(kw, "atom_modify keyword", &["map", "sort", "id"])),
        }
    }
    Ok(())
}

pub fn newton(_sim: &mut Simulation, cmd: &Command) -> Result<()> {
    // Pairs are always computed once with Newton's third law; the setting is accepted for
    // compatibility and does not change results.
    let mut a = cmd.args();
    a.yes_no("pair")?;
    if !a.is_empty() {
        a.yes_no("bond")?;
    }
    a.done()
}

pub fn comm_modify(_sim: &mut Simulation, cmd: &Command) -> Result<()> {
    // One shared-memory domain: nothing to communicate. Accept the LAMMPS and LIGGGHTS
    // (`communicate single vel yes`) spellings and check their words.
    let mut a = cmd.args();
    while let Some(kw) = a.next_keyword() {
        match kw.text.as_str() {
            "vel" => {
                a.yes_no("vel")?;
            }
            "cutoff" => {
                a.f64("cutoff")?;
            }
            "mode" => {
                a.choice("mode", &["single", "multi", "multi/old"])?;
            }
            // Multi-cutoff communication of a mode multi: its ghost cutoffs per type or
            // collection.
            "cutoff/multi" | "cutoff/multi/old" => {
                a.word("types")?;
                a.f64("cutoff")?;
            }
            "reduce/multi" => {}
            "single" | "multi" if cmd.name.text == "communicate" => {}
            "group" => {
                a.word("group")?;
            }
            _ => {
                return Err(unknown(
                    kw,
                    &format!("{} keyword", cmd.name.text),
                    &[
                        "vel",
                        "cutoff",
                        "mode",
                        "group",
                        "cutoff/multi",
                        "reduce/multi",
                    ],
                ))
            }
        }
    }
    Ok(())
}

pub fn processors(_sim: &mut Simulation, cmd: &Command) -> Result<()> {
    let mut a = cmd.args();
    for d in ["Px", "Py", "Pz"] {
        let w = a.word(d)?;
        if w.text != "*" && w.text.parse::<u32>().is_err() {
            return Err(w.err(format!(
                "expected * or a count for '{d}', found '{}'",
                w.text
            )));
        }
    }
    // Remaining keywords tune the MPI grid LAMMPS would use; one domain here.
    a.rest();
    Ok(())
}

pub fn timestep(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    let mut a = cmd.args();
    let dt = a.positive("dt")?;
    a.done()?;
    // Keep the simulated time continuous across a change of dt.
    sim.state.time_at = sim.state.time();
    sim.state.time_step = sim.state.step;
    sim.state.dt = dt;
    sim.state.dt_set = true;
    Ok(())
}

pub fn neighbor(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    let mut a = cmd.args();
    let skin = a.non_negative("skin")?;
    // The binning strategy only: every style finds the same pairs.
    a.choice("style", &["bin", "nsq", "multi", "multi/old"])?;
    a.done()?;
    sim.neighbor.skin = skin;
    sim.neighbor.skin_set = true;
    sim.list.valid = false;
    Ok(())
}

pub fn neigh_modify(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    let mut a = cmd.args();
    if a.is_empty() {
        return Err(a.missing("keyword"));
    }
    while let Some(kw) = a.next_keyword() {
        match kw.text.as_str() {
            "every" => sim.neighbor.every = a.usize("every")?.max(1) as i64,
            "delay" => sim.neighbor.delay = a.usize("delay")? as i64,
            "check" => sim.neighbor.check = a.yes_no("check")?,
            "once" => {
                a.yes_no("once")?;
            }
            "page" | "one" | "binsize" => {
                a.f64(&kw.text)?;
            }
            "cluster" => {
                a.yes_no("cluster")?;
            }
            // neighbor multi's collections (which types share bins): binning only.
            "collection/interval" => {
                let n = a.usize("N")?;
                let mut last = 0.0;
                for _ in 0..n {
                    let w = a.peek().cloned();
                    let c = a.positive("cutoff")?;
                    if c <= last {
                        return Err(w.unwrap().err("collection/interval cutoffs must increase"));
                    }
                    last = c;
                }
            }
            "collection/type" => {
                let n = a.usize("N")?;
                for _ in 0..n {
                    a.word("types")?;
                }
            }
            _ => {
                return Err(unknown(
                    kw,
                    "neigh_modify keyword",
                    &[
                        "every",
                        "delay",
                        "check",
                        "once",
                        "page",
                        "one",
                        "binsize",
                        "cluster",
                        "collection/interval",
                        "collection/type",
                    ],
                ))
            }
        }
    }
    Ok(())
}

pub fn reset_timestep(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    let mut a = cmd.args();
    let n = a.i64("N")?;
    let mut time = None;
    while let Some(kw) = a.next_keyword() {
        match kw.text.as_str() {
            "time" => time = Some(a.f64("time")?),
            _ => return Err(unknown(kw, "reset_timestep keyword", &["time"])),
        }
    }
    sim.state.time_at = time.unwrap_or_else(|| sim.state.time());
    let old = sim.state.step;
    sim.state.time_step = n;
    sim.state.step = n;
    for f in sim.fixes.iter_mut() {
        f.reset_timestep(n, old);
    }
    Ok(())
}

/// `run N [upto] [start S] [stop T] [pre yes|no] [post yes|no] [every M c1 c2 ... | NULL]`.
///
/// `every M`: the run is done in chunks of M steps (the last may be shorter), each a full
/// LAMMPS run with its own setup (thermo header and first line), and after each chunk the
/// quoted commands run, substituted at that time (`NULL`: none). `pre no` is accepted only
/// without `every` (a single run always sets up), because lmp's reduced setup between chunks
/// keeps a stale virial that we do not imitate. `post` only changes lmp's timing summary.
/// `start`/`stop` set the run bounds that `elaplong` measures from (lmp beginstep/endstep).
pub fn run(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    let mut a = cmd.args();
    let nw = a.peek().cloned();
    let n = a.i64("N")?;
    if n < 0 {
        return Err(nw.unwrap().err("run length must not be negative"));
    }
    let mut upto = false;
    let mut start = None;
    let mut stop = None;
    let mut pre = true;
    use crate::restart::exact::Pre;
    let mut mode = Pre::Default;
    let mut every: Option<(i64, Vec<crate::input::words::Word>)> = None;
    const KEYWORDS: &[&str] = &["upto", "start", "stop", "pre", "post", "every"];
    while let Some(kw) = a.next_keyword() {
        match kw.text.as_str() {
            "upto" => upto = true,
            "pre" => {
                // `exact` is a csh-dem extension (docs/restart.md)
                let w = a.word("pre yes|no|exact")?;
                mode = match w.text.as_str() {
                    "yes" | "on" | "true" => Pre::Yes,
                    "no" | "off" | "false" => Pre::No,
                    "exact" => Pre::Exact,
                    _ => return Err(unknown(w, "run pre value", &["yes", "no", "exact"])),
                };
                pre = mode != Pre::No;
            }
            "post" => {
                a.yes_no("post")?;
            }
            "start" => start = Some((a.i64("start")?, kw)),
            "stop" => stop = Some((a.i64("stop")?, kw)),
            "every" => {
                let mw = a.peek().cloned();
                let m = a.i64("every M")?;
                if m <= 0 {
                    return Err(mw.unwrap().err("run every M must be > 0"));
                }
                let cmds = a.rest();
                if cmds.is_empty() {
                    return Err(a.missing("commands after 'every M' (or NULL)"));
                }
                let cmds = if cmds.len() == 1 && cmds[0].text == "NULL" {
                    Vec::new()
                } else {
                    cmds.to_vec()
                };
                every = Some((m, cmds));
            }
            _ => return Err(unknown(kw, "run keyword", KEYWORDS)),
        }
    }
    sim.state.require_box(&cmd.name)?;
    let first = sim.state.step;
    let last = if upto { n } else { first + n };
    if upto && n < first {
        return Err(nw
            .unwrap()
            .err(format!("run upto {n} is before the current step {first}")));
    }
    // In check mode the step does not advance, so bounds against it cannot be checked.
    if let Some((s, w)) = start.filter(|_| !sim.control.check_only) {
        if s > first {
            return Err(w.err(format!(
                "run start {s} is after the start of the run ({first})"
            )));
        }
    }
    if let Some((t, w)) = stop.filter(|_| !sim.control.check_only) {
        if t < last {
            return Err(w.err(format!(
                "run stop {t} is before the end of the run ({last})"
            )));
        }
    }
    if !pre && every.is_some() {
        return Err(cmd.name.err(
            "run ... pre no every M is not supported: drop 'pre no' (every chunk then sets up as lmp's default pre yes does)",
        ));
    }
    sim.thermo.begin = start.map(|(s, _)| s);
    sim.thermo.end = stop.map(|(s, _)| s);
    // -skiprun, or after `fix halt ... error soft`: lmp ignores the run command.
    if sim.control.check_only || sim.control.skip_runs {
        return Ok(());
    }
    sim.control.run_pre = pre;
    sim.restart.pre = mode;
    let r = match every {
        None => sim.run(last - first, false),
        Some((m, cmds)) => run_every(sim, last, m, &cmds),
    };
    sim.control.run_pre = true;
    sim.restart.pre = Pre::Default;
    sim.thermo.begin = None;
    r
}

/// The chunks of `run N every M cmds...` up to step `last`.
fn run_every(
    sim: &mut Simulation,
    last: i64,
    m: i64,
    cmds: &[crate::input::words::Word],
) -> Result<()> {
    let mut iter = 0;
    while sim.state.step < last || iter == 0 {
        let nleft = last - sim.state.step;
        let chunk = nleft.min(m);
        sim.run(chunk, false)?;
        for c in cmds {
            let exit = crate::input::script::run_str(sim, &c.span.file, &c.text)
                .map_err(|e| e.or_at(&c.span))?;
            if let crate::input::script::Exit::Quit(_) = exit {
                return Err(c.err("quit inside run every commands is not supported"));
            }
        }
        iter += 1;
        if nleft <= chunk || sim.control.halt_now {
            break;
        }
    }
    Ok(())
}
