//! VTK frames opened by VTK itself (tests/vtk_check.py in the test venv): the same run dumped as
//! ASCII (`dump vtk`, the default below 10,000 points) and as binary appended, zlib-compressed
//! data (`dump custom/vtk`, LIGGGHTS's spelling, with `dump_modify binary yes`); every array of
//! every frame must load and the two must hold the same numbers bit for bit.

mod common;

use std::process::Command;

const DECK: &str = "
units           nano
atom_style      sphere
atom_modify     map array
boundary        f f f
newton          off
comm_modify     vel yes
region          box block -5 25 -5 25 -5 25 units box
create_box      1 box
lattice         fcc 7.0
region          lat block -0.1 2.9 -0.1 2.9 -0.1 2.9 units lattice
create_atoms    1 region lat
set             type 1 diameter 5.0
set             type 1 density 2.604e-3
velocity        all set 0.1 0.05 0
pair_style      granular
pair_coeff      * * hertz/material 57000 0.5 0.25 tangential linear_history 1.0 0.0 0.5
timestep        5e-4
fix             nve all nve/sphere
variable        r2 atom x*x+y*y
dump            a all vtk 10 ascii/f.*.vtp v_r2 mass
dump            b all custom/vtk 10 binary/f.*.vtp v_r2 mass
dump_modify     b binary yes
run             30
";

#[test]
fn binary_and_ascii_vtk_frames_open_in_vtk_with_the_same_numbers() {
    let dir = common::out_dir("vtk_files");
    for sub in ["ascii", "binary"] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
    }
    let deck = dir.join("in.vtk");
    std::fs::write(&deck, DECK).unwrap();
    let run = common::csh_dem(&deck, &[], &dir, "csh-dem");
    let bin = std::fs::read_to_string(run.file("binary/f.30.vtp")).unwrap();
    assert!(
        bin.contains("compressor=\"vtkZLibDataCompressor\"")
            && bin.contains("<AppendedData encoding=\"base64\">")
    );
    let ascii = std::fs::read_to_string(run.file("ascii/f.30.vtp")).unwrap();
    assert!(ascii.contains("format=\"ascii\"") && !ascii.contains("AppendedData"));
    let out = Command::new(common::venv_python())
        .arg(common::root().join("tests/vtk_check.py"))
        .arg(run.file("ascii/f.pvd"))
        .arg(run.file("binary/f.pvd"))
        .args(["--points", "108", "--frames", "4"])
        .args([
            "--arrays",
            "id,type,radius,velocity,force,omega,torque,v_r2,mass",
        ])
        .output()
        .expect("run vtk_check.py");
    println!("{}", String::from_utf8_lossy(&out.stdout));
    assert!(
        out.status.success(),
        "VTK check failed:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}
