//! The state of LIGGGHTS's fix insert/stream across a step reset and a restart (meshGran's
//! face). reset_timestep (reference/liggghts/insert_stream_reset.in): the schedule and the
//! carried spheres' release steps follow the new step number, as in liggghts; the carried
//! spheres go on along their line, where liggghts 3.8.0 makes them jump ahead
//! (docs/liggghts.md). write_restart/read_restart with two templates
//! (reference/liggghts/insert_stream_restart.in -var two 1): the distribution's stream goes
//! through the file, so the split run inserts what the straight one does.

mod common;
use common::examples::{atom_lines, liggghts_tutorial, rows};
use common::{csh_dem, deck, liggghts, out_dir, parse_thermo, Run};

/// meshGran's insertion face in `dir/meshes`.
fn face(dir: &std::path::Path) {
    let meshes = dir.join("meshes");
    std::fs::create_dir_all(&meshes).unwrap();
    std::fs::copy(
        liggghts_tutorial("meshGran/meshes/insertion_face.stl"),
        meshes.join("insertion_face.stl"),
    )
    .unwrap();
}

/// The run's thermo rows (insertion reports dropped, they would end a block) and the two
/// printed bounds (before the reset, one step after it).
fn outcome(run: &Run) -> (Vec<Vec<f64>>, f64, f64) {
    let log = std::fs::read_to_string(&run.log).unwrap();
    let kept: Vec<&str> = log
        .lines()
        .filter(|l| {
            !["WARNING", "INFO", " - a total", "insertion: proc"]
                .iter()
                .any(|b| l.starts_with(b))
        })
        .collect();
    let (_, r) = rows(&parse_thermo(&kept.join("\n")));
    let printed = |what: &str| -> f64 {
        let line = log
            .lines()
            .find(|l| l.starts_with(what))
            .unwrap_or_else(|| panic!("no '{what}' line"));
        line.rsplit(' ').next().unwrap().parse().unwrap()
    };
    (
        r,
        printed("before reset: zmax"),
        printed("one step later: zmax"),
    )
}

/// The same insertions at the same (shifted) steps as liggghts: 20 until step 1200, 40 from
/// it, 60 from 1600; every thermo value identical until the reset (step 1000's row); one step
/// after the reset the carried spheres' top has moved v_n dt = 5e-5 down (1e-12), where
/// liggghts's jumped by the 200 steps they had been carried (0.01, asserted above 5e-3).
#[test]
fn reset_timestep_shifts_the_stream_schedule() {
    let dir = out_dir("reset_timestep_stream");
    face(&dir);
    let d = deck("liggghts/insert_stream_reset.in");
    let (l, lb, la) = outcome(&liggghts(&d, &[], &dir, "liggghts"));
    let (c, cb, ca) = outcome(&csh_dem(&d, &[], &dir, "csh"));
    assert_eq!(l.len(), c.len(), "the same thermo rows");
    let atoms = |r: &[Vec<f64>]| -> Vec<(f64, f64)> { r.iter().map(|x| (x[0], x[1])).collect() };
    assert_eq!(atoms(&l), atoms(&c), "insertion counts");
    let at = |r: &[Vec<f64>], step: f64| r.iter().find(|x| x[0] == step).unwrap()[1];
    assert_eq!(
        (at(&c, 1150.0), at(&c, 1200.0), at(&c, 1600.0)),
        (20.0, 40.0, 60.0)
    );
    let same: Vec<&Vec<f64>> = l
        .iter()
        .zip(&c)
        .take_while(|(a, b)| a == b)
        .map(|p| p.0)
        .collect();
    let until = same.last().map_or(-1.0, |r| r[0]);
    println!(
        "thermo identical until step {until}; carried top {cb} -> {ca} (liggghts {lb} -> {la})"
    );
    assert!(until >= 1000.0);
    assert_eq!(cb, lb);
    assert!((cb - ca - 5e-5).abs() < 1e-12);
    assert!(
        lb - la > 5e-3,
        "liggghts no longer jumps: update docs/liggghts.md"
    );
}

/// Two templates (0.3/0.7 by mass, radii 5 and 4 mm) through a restart: 600 steps straight,
/// or 300, a restart file and 300 more in a new process (the second insertion, at step 401,
/// picks its templates after the split): the final particles are the same, byte for byte,
/// with both radii among them. With 0.5/0.5 a fresh stream happens to pick what the saved one
/// picks; with 0.3/0.7 the test fails when the distribution's stream is left out of the restart.
#[test]
fn two_templates_insert_the_same_through_a_restart() {
    let dir = out_dir("insert_stream_restart_two");
    face(&dir);
    let d = deck("liggghts/insert_stream_restart.in");
    let final_dump = || std::fs::read_to_string(dir.join("final.dump")).unwrap();
    csh_dem(&d, &[("part", "0"), ("two", "1")], &dir, "straight");
    let straight = final_dump();
    csh_dem(&d, &[("part", "1"), ("two", "1")], &dir, "split");
    csh_dem(&d, &[("part", "2"), ("two", "1")], &dir, "second");
    let lines = atom_lines(&dir.join("final.dump"));
    assert_eq!(lines.len(), 40, "two insertions of 20");
    let radii: std::collections::BTreeSet<&str> = lines
        .values()
        .map(|l| l.split_whitespace().nth(2).unwrap())
        .collect();
    assert_eq!(radii.len(), 2, "both templates inserted: {radii:?}");
    assert!(
        straight == final_dump(),
        "the run through the restart differs"
    );
}
