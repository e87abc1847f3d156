#![allow(clippy::type_complexity)]
//! fix wall/gran against the reference `lmp` (29 Sep 2021): per-atom forces and torques of
//! spheres pressed onto moving plane walls and into a cylinder, dumped every 20 steps.
//! lmp gets the wall material as E/(1+nu) with an explicit Mindlin kt = 8 G* (REFERENCE-NOTES
//! defect 1); csh-dem gets the plain material with `mindlin NULL`.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

const E: f64 = 57e9;
const NU: f64 = 0.25;

/// (step, id) -> [fx fy fz tqx tqy tqz]
type Frames = BTreeMap<(i64, i64), [f64; 6]>;

fn read_dump(path: &Path) -> Frames {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    let mut out = Frames::new();
    let mut lines = text.lines();
    let mut step = 0;
    while let Some(l) = lines.next() {
        if l.starts_with("ITEM: TIMESTEP") {
            step = lines.next().unwrap().trim().parse().unwrap();
        } else if l.starts_with("ITEM: ATOMS") {
            continue;
        } else if l.starts_with("ITEM:") {
            lines.next();
            if l.contains("BOX") {
                lines.next();
                lines.next();
            }
        } else {
            let v: Vec<f64> = l.split_whitespace().map(|s| s.parse().unwrap()).collect();
            if v.len() == 7 {
                out.insert((step, v[0] as i64), [v[1], v[2], v[3], v[4], v[5], v[6]]);
            }
        }
    }
    out
}

fn run(bin: &str, deck: &Path, dir: &Path, vars: &[(&str, String)]) -> Frames {
    let dump = dir.join(format!(
        "{}.dump",
        Path::new(bin).file_name().unwrap().to_string_lossy()
    ));
    let mut cmd = Command::new(bin);
    cmd.current_dir(dir)
        .arg("-in")
        .arg(deck)
        .args(["-log", "none", "-screen", "none"]);
    cmd.arg("-var").arg("dump").arg(&dump);
    for (k, v) in vars {
        cmd.arg("-var").arg(k).arg(v);
    }
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("cannot run {bin} (is it installed?): {e}"));
    assert!(
        out.status.success(),
        "{bin} failed: {}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    read_dump(&dump)
}

/// Largest |ours - lmp| over all steps and ids, relative to the largest |force| (and separately
/// torque); also the largest force seen.
fn compare(ours: &Frames, lmp: &Frames) -> (f64, f64, f64) {
    assert_eq!(ours.len(), lmp.len(), "frame/atom count differs");
    let (mut fmax, mut tmax, mut df, mut dt) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (key, l) in lmp {
        let o = ours
            .get(key)
            .unwrap_or_else(|| panic!("{key:?} missing in csh-dem dump"));
        for k in 0..3 {
            fmax = fmax.max(l[k].abs());
            tmax = tmax.max(l[k + 3].abs());
            df = df.max((o[k] - l[k]).abs());
            dt = dt.max((o[k + 3] - l[k + 3]).abs());
        }
    }
    // every particle must have touched its wall, or the comparison proves nothing
    let ids: std::collections::BTreeSet<i64> = lmp.keys().map(|k| k.1).collect();
    for id in ids {
        let touched = lmp
            .iter()
            .any(|(k, v)| k.1 == id && v[..3].iter().any(|f| *f != 0.0));
        assert!(touched, "particle {id} never felt a force");
    }
    (df / fmax, dt / tmax.max(1e-300), fmax)
}

fn deck(dir: &Path, walls: &str) -> std::path::PathBuf {
    let text = format!(
        "units si\natom_style sphere\nboundary f f f\natom_modify map array\ncomm_modify vel yes\n\
region box block -2e-8 2e-8 -2e-8 2e-8 0 2e-8\ncreate_box 1 box\n\
create_atoms 1 single 0 0 2.48e-9\ncreate_atoms 1 single 8e-9 0 2.49e-9\n\
create_atoms 1 single -1.76e-8 3e-9 1e-8\ncreate_atoms 1 single 3e-9 1.552e-8 1.2e-8\n\
set atom * diameter 5e-9\nset atom * density 2604\n\
set atom 1 omega 3e7 0 5e7\nset atom 2 vx 5 vz -5\nset atom 3 vx -10 vy 4\n\
set atom 4 vy 2 vz 3\nset atom 4 omega 0 -2e7 1e7\n\
group a id 1 2\ngroup b id 3\ngroup c id 4\nneighbor 1e-9 bin\n\
pair_style granular\npair_coeff * * hertz/material {E} 0.5 {NU} tangential mindlin NULL 0.9 0.5\n\
fix i all nve/sphere\n{walls}\ntimestep 1e-12\n\
dump d all custom 20 ${{dump}} id fx fy fz tqx tqy tqz\n\
dump_modify d format float %20.15g sort id\nrun 1500\n"
    );
    let p = dir.join("in.wall");
    std::fs::write(&p, text).unwrap();
    p
}

fn scratch(name: &str) -> std::path::PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn material_vars() -> (Vec<(&'static str, String)>, Vec<(&'static str, String)>) {
    let gstar = E / (4.0 * (2.0 - NU) * (1.0 + NU));
    let ours = vec![("Ew", format!("{E}")), ("ktw", "NULL".to_string())];
    let lmp = vec![
        ("Ew", format!("{:.17e}", E / (1.0 + NU))),
        ("ktw", format!("{:.17e}", 8.0 * gstar)),
    ];
    (ours, lmp)
}

fn check(name: &str, walls: &str) -> (f64, f64, f64) {
    check_upto(name, walls, i64::MAX)
}

/// As `check`, comparing the frames up to step `last` only.
fn check_upto(name: &str, walls: &str, last: i64) -> (f64, f64, f64) {
    let dir = scratch(name);
    let p = deck(&dir, walls);
    let (ov, lv) = material_vars();
    let mut ours = run(env!("CARGO_BIN_EXE_csh-dem"), &p, &dir, &ov);
    let mut lmp = run("lmp", &p, &dir, &lv);
    ours.retain(|k, _| k.0 <= last);
    lmp.retain(|k, _| k.0 <= last);
    let r = compare(&ours, &lmp);
    eprintln!(
        "{name}: force diff/max {:e}, torque diff/max {:e}, max force {:e}",
        r.0, r.1, r.2
    );
    r
}

#[test]
fn planes_with_wiggle_and_shear_match_lmp() {
    let walls = "fix w1 a wall/gran granular hertz/material ${Ew} 0.5 0.25 damping tsuji \
tangential mindlin ${ktw} 0.9 0.5 rolling sds 2 1e-10 0.1 twisting sds 2e-18 1e-28 1e-10 \
zplane 0 2e-8 wiggle z 2e-11 7e-10\n\
fix w2 b wall/gran hertz/history 4e10 NULL 1e3 NULL 0.5 1 xplane -2e-8 2e-8 shear y 3\n\
fix w3 c wall/gran hooke/history 40 NULL 1e9 NULL 0.5 1 yplane NULL 1.8e-8 wiggle x 1e-10 1e-9";
    let (f, t, fmax) = check("planes", walls);
    assert!(fmax > 1e-9, "the walls exerted no force ({fmax:e})");
    assert!(f < 1e-9 && t < 1e-9, "force {f:e}, torque {t:e}");
}

/// LAMMPS treats the cylinder as concave (Reff = R 2Rc/(2Rc - R)).
#[test]
fn zcylinder_hertz_history_matches_lmp() {
    let walls = "fix w1 a wall/gran granular hertz/material ${Ew} 0.5 0.25 damping tsuji \
tangential mindlin ${ktw} 0.9 0.5 rolling sds 2 1e-10 0.1 zplane 0 2e-8 wiggle z 2e-11 7e-10\n\
fix w2 b wall/gran hertz/history 4e10 NULL 1e3 NULL 0.5 1 zcylinder 2.025e-8\n\
fix w3 c wall/gran hertz/history 4e10 NULL 1e3 NULL 0.5 1 zcylinder 1.832e-8 shear x 2";
    let (f, t, _) = check("zcylinder", walls);
    assert!(f < 1e-9 && t < 1e-9, "force {f:e}, torque {t:e}");
}

#[test]
fn zcylinder_granular_matches_lmp() {
    // radius 1.95e-8: particle 3 starts 34 % into the wall (with 1.832e-8 it starts 81 % in and
    // leaves at 1.3 km/s, faster than lmp's neighbor skin allows: lmp then misses a pair
    // contact at step 543 that csh-dem sees). Particle 3 then slides in the rotating cylinder
    // and the rounding difference (1e-16 at step 1) grows about 10x per 100 steps (measured:
    // 2.6e-10 by step 745, 1.3e-6 by step 1435), so the comparison stops at step 800.
    let walls = "fix w1 all wall/gran granular hertz/material ${Ew} 0.5 0.25 tangential mindlin \
${ktw} 0.9 0.5 zcylinder 1.95e-8 shear x 2\nfix w2 all wall/gran hertz/history 4e10 NULL 1e3 \
NULL 0.5 1 zplane 0 2e-8";
    let (f, t, _) = check_upto("zcylinder_granular", walls, 800);
    assert!(f < 1e-9 && t < 1e-9, "force {f:e}, torque {t:e}");
}
