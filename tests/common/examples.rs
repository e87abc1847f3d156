//! The reference codes' own example decks, run unchanged from the installed Debian packages
//! (`lammps-examples`, `liggghts-doc`): a wrapper deck `include`s the example verbatim and then
//! writes the final particles, so the end state (count, mass, bed height) can be compared as
//! well as the thermo output. A missing package is an error (scripts/test.sh installs it),
//! never a skip.

use super::{csh_dem, liggghts, lmp, out_dir, parse_dump, parse_thermo, Frame, Run, Thermo};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// An example of the `lammps-examples` package, e.g. `pour/in.pour.2d`.
pub fn lammps_example(rel: &str) -> PathBuf {
    installed("/usr/share/lammps/examples", rel, "lammps-examples")
}

/// A tutorial of the `liggghts-doc` package, e.g. `cohesion/in.cohesion`.
pub fn liggghts_tutorial(rel: &str) -> PathBuf {
    let dir = "/usr/share/doc/liggghts/examples/LIGGGHTS/Tutorials_public";
    installed(dir, rel, "liggghts-doc")
}

fn installed(dir: &str, rel: &str, package: &str) -> PathBuf {
    let p = Path::new(dir).join(rel);
    assert!(
        p.is_file(),
        "{} is missing: install the Debian package {package} (bash scripts/test.sh does)",
        p.display()
    );
    p
}

/// A tutorial with its `run` lines shortened (each edit must match once), written into `dir`
/// with its meshes beside it.
pub fn short_deck(dir: &Path, tutorial: &str, runs: &[(&str, &str)]) -> PathBuf {
    let tut = liggghts_tutorial(tutorial);
    let mut text = std::fs::read_to_string(&tut).unwrap();
    for (from, to) in runs {
        assert_eq!(text.matches(from).count(), 1, "{tutorial}: '{from}'");
        text = text.replace(from, to);
    }
    let deck = dir.join(format!(
        "{}.short",
        tut.file_name().unwrap().to_str().unwrap()
    ));
    std::fs::write(&deck, text).unwrap();
    copy_meshes(&tut, dir);
    deck
}

/// Both codes' run of one example: thermo blocks and final particles of the reference code
/// (lmp or liggghts) and of csh-dem.
pub struct Pair {
    pub reference: (Vec<Thermo>, Frame),
    pub csh: (Vec<Thermo>, Frame),
}

fn final_frame(run: &Run) -> Frame {
    let text = std::fs::read_to_string(run.file("final.dump")).expect("final.dump");
    let d = parse_dump(&text).expect("final.dump parses");
    d.frames.last().expect("a frame").clone()
}

/// Runs the example unchanged in lmp and csh-dem (in tests/out/<case>/{lmp,csh}) and prints
/// both wall times.
pub fn run_both(case: &str, rel: &str) -> Pair {
    run_pair(case, &lammps_example(rel), "lmp")
}

/// Runs the tutorial unchanged in liggghts and csh-dem (in tests/out/<case>/{liggghts,csh},
/// with the `post/` directory the tutorials dump into) and prints both wall times.
pub fn run_both_liggghts(case: &str, rel: &str) -> Pair {
    run_pair(case, &liggghts_tutorial(rel), "liggghts")
}

fn run_pair(case: &str, example: &Path, reference: &str) -> Pair {
    run_decks(case, (example, reference), example)
}

/// Runs `reference_deck` in the reference code (`lmp` or `liggghts`) and `csh_deck` in
/// csh-dem, each through the wrapper, as [`run_both`] does: for a copy of an example with a
/// reference defect worked around on the reference side only.
pub fn run_decks(case: &str, (reference_deck, reference): (&Path, &str), csh_deck: &Path) -> Pair {
    let mut sides = Vec::new();
    for (code, example) in [(reference, reference_deck), ("csh", csh_deck)] {
        let dir = out_dir(&format!("{case}/{code}"));
        std::fs::create_dir_all(dir.join("post")).unwrap();
        copy_meshes(example, &dir);
        let wrap = dir.join("in.wrap");
        std::fs::write(
            &wrap,
            format!(
                "include {}\nwrite_dump all custom final.dump id type radius mass x y z vx vy vz\n",
                example.display()
            ),
        )
        .unwrap();
        let run = match code {
            "lmp" => lmp(&wrap, &[], &dir, 1, "lmp"),
            "liggghts" => liggghts(&wrap, &[], &dir, "liggghts"),
            _ => csh_dem(&wrap, &[], &dir, "csh"),
        };
        // warnings and insertion reports between thermo rows (fix pour's "less insertions",
        // LIGGGHTS's "INFO: Particle insertion ...") would end a block
        let log = std::fs::read_to_string(&run.log).expect("log");
        let between = ["WARNING", "INFO", " - a total", "insertion: proc"];
        let kept: Vec<&str> = log
            .lines()
            .filter(|l| !between.iter().any(|b| l.starts_with(b)))
            .collect();
        sides.push((parse_thermo(&kept.join("\n")), final_frame(&run)));
    }
    let csh = sides.pop().unwrap();
    let reference = sides.pop().unwrap();
    Pair { reference, csh }
}

/// `deck` with `from` (which must occur exactly `n` times in it) replaced by `to`: a run
/// length shortened, or a reference defect worked around on one side.
pub fn edit(deck: &str, from: &str, to: &str, n: usize) -> String {
    assert_eq!(deck.matches(from).count(), n, "deck text '{from}'");
    deck.replace(from, to)
}

/// The STL meshes a deck reads (`meshes/` beside it, as the LIGGGHTS tutorials keep them),
/// copied into the run directory.
fn copy_meshes(deck: &Path, dir: &Path) {
    let from = deck.parent().unwrap().join("meshes");
    let Ok(files) = std::fs::read_dir(&from) else {
        return;
    };
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    for f in files {
        let f = f.unwrap().path();
        std::fs::copy(&f, dir.join("meshes").join(f.file_name().unwrap())).unwrap();
    }
}

/// The thermo rows of all runs of a log, one row per step (a run's first row repeats the
/// previous run's last and is dropped).
pub fn rows(blocks: &[Thermo]) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut out: Vec<Vec<f64>> = Vec::new();
    for b in blocks {
        for r in &b.rows {
            if out.last().is_none_or(|l| l[0] < r[0]) {
                out.push(r.clone());
            }
        }
    }
    (blocks[0].columns.clone(), out)
}

/// The last step up to which every thermo value is the same in both runs (as printed; the
/// wall-clock column `CPU` left out), and the number of rows compared.
pub fn identical_until(pair: &Pair) -> (f64, usize) {
    let (cols, l) = rows(&pair.reference.0);
    let (_, c) = rows(&pair.csh.0);
    assert_eq!(l.len(), c.len(), "both runs print the same thermo steps");
    let cpu = cols.iter().position(|n| n == "CPU");
    let same = |a: &[f64], b: &[f64]| (0..a.len()).all(|k| Some(k) == cpu || a[k] == b[k]);
    let mut last = -1.0;
    for (a, b) in l.iter().zip(&c) {
        if !same(a, b) {
            break;
        }
        last = a[0];
    }
    (last, l.len())
}

/// The largest difference of a thermo column over all steps, as a fraction of the largest
/// magnitude lmp printed in it.
pub fn history_error(pair: &Pair, column: &str) -> f64 {
    let (cols, l) = rows(&pair.reference.0);
    let (_, c) = rows(&pair.csh.0);
    let k = cols
        .iter()
        .position(|n| n == column)
        .expect("thermo column");
    let peak = l.iter().map(|r| r[k].abs()).fold(0.0, f64::max);
    let worst = l
        .iter()
        .zip(&c)
        .map(|(a, b)| (a[k] - b[k]).abs())
        .fold(0.0, f64::max);
    worst / peak
}

/// The poured bed at the end: particle count, total mass, mass-weighted mean height and the
/// height below which 95 % of the particles' tops lie, along `up` (2 = z, 1 = y in 2d).
#[derive(Debug)]
pub struct Bed {
    pub n: usize,
    pub mass: f64,
    pub mean_height: f64,
    pub top: f64,
}

pub fn bed(frame: &Frame, columns: &[String], up: usize) -> Bed {
    let col = |n: &str| columns.iter().position(|c| c == n).unwrap();
    let (m, r, h) = (col("mass"), col("radius"), col(["x", "y", "z"][up]));
    let mut tops: Vec<f64> = frame.atoms.values().map(|a| a[h] + a[r]).collect();
    tops.sort_by(f64::total_cmp);
    let mass: f64 = frame.atoms.values().map(|a| a[m]).sum();
    let moment: f64 = frame.atoms.values().map(|a| a[m] * a[h]).sum();
    Bed {
        n: frame.atoms.len(),
        mass,
        mean_height: moment / mass,
        top: tops[(0.95 * (tops.len() - 1) as f64) as usize],
    }
}

/// The final beds of both runs, printed.
pub fn beds(pair: &Pair, up: usize) -> (Bed, Bed) {
    let cols: Vec<String> = [
        "id", "type", "radius", "mass", "x", "y", "z", "vx", "vy", "vz",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let (l, c) = (
        bed(&pair.reference.1, &cols, up),
        bed(&pair.csh.1, &cols, up),
    );
    println!("final bed: reference {l:?}\n                 csh {c:?}");
    (l, c)
}

pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs()
}

/// The end-state check shared by the pours: thermo identical up to where chaos parts them
/// (printed), the same insertion counts at every thermo step, the same number of particles in
/// the bed and its mass within 1 %. Returns the two beds for further checks.
pub fn same_insertions_and_mass(pair: &Pair, up: usize) -> (Bed, Bed) {
    let (until, n) = identical_until(pair);
    println!("thermo identical until step {until} ({n} rows)");
    assert!(
        history_error(pair, "Atoms") == 0.0,
        "insertion counts differ"
    );
    let (l, c) = beds(pair, up);
    assert_eq!(l.n, c.n);
    assert!(rel(l.mass, c.mass) < 0.01, "mass {} vs {}", c.mass, l.mass);
    (l, c)
}

/// The atom lines of a `dump custom` file by id, trailing blanks dropped (liggghts writes one).
pub fn atom_lines(path: &Path) -> BTreeMap<i64, String> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .skip_while(|l| !l.starts_with("ITEM: ATOMS"))
        .skip(1)
        .map(|l| {
            let id = l.split_whitespace().next().unwrap().parse().unwrap();
            (id, l.trim_end().to_string())
        })
        .collect()
}
