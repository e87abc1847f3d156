//! `csh-dem berkovich -o tip.stl [options]`: the blunted Berkovich indenter of
//! `crate::berkovich` (faces at 65.27 degrees from the axis, edges and apex rounded by the tip
//! radius) as an STL surface for LIGGGHTS `fix mesh/surface`. The tip's lowest point is at the
//! origin, the indenter points down (-z) and is open at the top (height above the tip).
//! `--scale` multiplies every coordinate (LIGGGHTS refuses nm-sized meshes in `units si`, so
//! keep nm numbers and scale 1 with nano-scaled si decks: REFERENCE-NOTES defect 3).

use crate::berkovich::{Berkovich, FACE_ANGLE_DEG};
use crate::error::{Error, Result};
use crate::mesh::stl::Mesh;
use clap::Parser;
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(about = "Write the blunted Berkovich indenter as an STL mesh (for LIGGGHTS)")]
pub struct Args {
    /// Output STL file
    #[arg(short, long)]
    pub output: PathBuf,
    /// Tip radius (length units of the mesh before scaling, e.g. nm)
    #[arg(long, default_value_t = 5.0)]
    pub radius: f64,
    /// Height of the indenter above its lowest point
    #[arg(long, default_value_t = 30.0)]
    pub height: f64,
    /// Face angle from the axis [degrees]
    #[arg(long, default_value_t = FACE_ANGLE_DEG)]
    pub angle: f64,
    /// Azimuth of the first face normal [degrees]
    #[arg(long, default_value_t = 0.0)]
    pub azimuth: f64,
    /// Subdivisions across the rounded tip and around each edge
    #[arg(long, default_value_t = 8)]
    pub segments: usize,
    /// Subdivisions along the height (faces and edges)
    #[arg(long, default_value_t = 24)]
    pub rows: usize,
    /// Factor applied to every coordinate (units scale)
    #[arg(long, default_value_t = 1.0)]
    pub scale: f64,
    /// Write binary STL instead of ASCII
    #[arg(long)]
    pub binary: bool,
}

/// Build the mesh the arguments describe (coordinates scaled).
pub fn build(a: &Args) -> Result<Mesh> {
    if !(a.radius >= 0.0 && a.radius.is_finite()) {
        return Err(Error::new("csh-dem berkovich: --radius must be >= 0"));
    }
    if !(a.height > 0.0 && a.height.is_finite()) {
        return Err(Error::new("csh-dem berkovich: --height must be > 0"));
    }
    if !(a.angle > 0.0 && a.angle < 90.0) {
        return Err(Error::new(
            "csh-dem berkovich: --angle must lie between 0 and 90 degrees",
        ));
    }
    if !(a.scale > 0.0 && a.scale.is_finite()) {
        return Err(Error::new("csh-dem berkovich: --scale must be > 0"));
    }
    if a.segments == 0 || a.rows == 0 {
        return Err(Error::new(
            "csh-dem berkovich: --segments and --rows must be >= 1",
        ));
    }
    let g = Berkovich::new(a.radius, a.angle.to_radians(), a.azimuth.to_radians());
    let mut triangles = g.mesh(a.height, a.segments, a.rows);
    for t in triangles.iter_mut() {
        for v in t.iter_mut() {
            *v *= a.scale;
        }
    }
    Ok(Mesh {
        name: format!("berkovich_R{}_angle{}", a.radius, a.angle),
        triangles,
    })
}

pub fn main(args: &[String]) -> Result<()> {
    let Some(a) = super::parse_args::<Args>("berkovich", args)? else {
        return Ok(());
    };
    let mesh = build(&a)?;
    mesh.save(&a.output, a.binary)?;
    let h = 0.8 * a.height * a.scale;
    println!(
        "wrote {} ({} triangles, {}): tip at the origin, height {}; section area at {h} = {:.6} \
         (ideal 24.5 h^2 = {:.6})",
        a.output.display(),
        mesh.triangles.len(),
        if a.binary { "binary" } else { "ASCII" },
        a.height * a.scale,
        mesh.section_area(h),
        24.5 * h * h
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::stl;

    fn args(extra: &[&str], out: &std::path::Path) -> Args {
        let mut v = vec![
            "csh-dem berkovich".to_string(),
            "-o".into(),
            out.display().to_string(),
        ];
        v.extend(extra.iter().map(|s| s.to_string()));
        Args::try_parse_from(v).unwrap()
    }

    #[test]
    fn writes_ascii_and_binary_that_read_back() {
        let dir = tempfile::tempdir().unwrap();
        for (bin, name) in [(false, "a.stl"), (true, "b.stl")] {
            let p = dir.path().join(name);
            let mut extra = vec!["--segments", "4", "--rows", "6"];
            if bin {
                extra.push("--binary");
            }
            let a = args(&extra, &p);
            main(
                &[
                    "-o".into(),
                    p.display().to_string(),
                    "--segments".into(),
                    "4".into(),
                    "--rows".into(),
                    "6".into(),
                ]
                .into_iter()
                .chain(bin.then(|| "--binary".to_string()))
                .collect::<Vec<_>>(),
            )
            .unwrap();
            let m = stl::read_file(&p).unwrap();
            let want = build(&a).unwrap();
            assert_eq!(m.triangles.len(), want.triangles.len());
            let tol = if bin { 1e-5 } else { 1e-10 };
            for (x, y) in m.triangles.iter().zip(&want.triangles) {
                for k in 0..3 {
                    assert!((x[k] - y[k]).norm() < tol);
                }
            }
        }
    }

    /// Away from the tip the blunted indenter's section tends to the ideal 24.5 h^2; the
    /// excess is that of the offset faces, whose sharp apex lies R (1/sin(theta) - 1) below the
    /// tip: 24.5 (h + 0.506)^2 for R = 5, less the rounded corners.
    #[test]
    fn projected_area_tends_to_24_5_h2() {
        let dir = tempfile::tempdir().unwrap();
        let a = args(
            &["--height", "40", "--segments", "16", "--rows", "40"],
            &dir.path().join("x.stl"),
        );
        let m = build(&a).unwrap();
        let theta = FACE_ANGLE_DEG.to_radians();
        let h0 = 5.0 * (1.0 / theta.sin() - 1.0);
        let mut prev = f64::INFINITY;
        for h in [5.0, 10.0, 20.0, 30.0] {
            let area = m.section_area(h);
            let ratio = area / (24.5 * h * h);
            let upper = (h + h0) * (h + h0) / (h * h);
            eprintln!("h {h}: area {area:.4}, /24.5h^2 = {ratio:.5}, offset-face bound {upper:.5}");
            // measured: 1.202 1.101 1.050 1.033 against bounds 1.212 1.104 1.051 1.034
            assert!(ratio < upper && ratio > 1.0, "h {h}: {ratio}");
            assert!(
                (ratio - 1.0).abs() < prev,
                "no convergence to the ideal area"
            );
            prev = (ratio - 1.0).abs();
        }
        assert!(prev < 0.035);
    }

    #[test]
    fn bad_options_are_errors() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.stl");
        for (bad, flag) in [
            ("--radius=-1", "--radius"),
            ("--angle=95", "--angle"),
            ("--scale=0", "--scale"),
            ("--rows=0", "--rows"),
        ] {
            let e = build(&args(&[bad], &p)).unwrap_err().to_string();
            assert!(e.contains(flag), "{e}");
        }
        let e = main(&["--radius".into(), "2".into()])
            .unwrap_err()
            .to_string();
        assert!(e.contains("--output"), "{e}");
    }
}
