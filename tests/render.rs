//! `csh-dem render` (src/render, src/tools/render.rs): a constructed two-frame dump rendered
//! through the binary; the PNGs have the size the layout promises and, at the pixels of known
//! particles, the colour map's colour for their value; a particle outside the slab is not
//! drawn; the indenter section is filled above its tip and not below it.

use csh_dem::render::Colormap;
use resvg::tiny_skia::Pixmap;
use std::path::Path;
use std::process::Command;

const DUMP: &str = "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS ff ff ff\n\
    0 10\n-5 5\n0 10\nITEM: ATOMS id x y z radius c_s[3]\n\
    1 2 0.2 2 1.0 -4.0\n2 8 -0.3 8 1.2 6.0\n3 5 4 5 1.5 1.0\n\
    ITEM: TIMESTEP\n200\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS ff ff ff\n\
    0 10\n-5 5\n0 10\nITEM: ATOMS id x y z radius c_s[3]\n\
    1 2 0.2 2 1.0 6.0\n2 8 -0.3 8 1.2 -4.0\n3 5 4 5 1.5 1.0\n";

fn pixel(p: &Pixmap, x: u32, y: u32) -> [u8; 3] {
    let c = p.pixel(x, y).expect("pixel inside the image");
    assert_eq!(c.alpha(), 255);
    [c.red(), c.green(), c.blue()]
}

/// Pixel of in-plane (u, v) for width 500, window 0..10 x 0..10: 280 px plot, 28 px/unit,
/// plot origin (70, 50).
fn at(u: f64, v: f64) -> (u32, u32) {
    ((70.0 + 28.0 * u) as u32, (50.0 + 28.0 * (10.0 - v)) as u32)
}

fn close(a: [u8; 3], b: [u8; 3], tol: i32) -> bool {
    (0..3).all(|k| (a[k] as i32 - b[k] as i32).abs() <= tol)
}

#[test]
fn renders_a_series_with_the_expected_colours() {
    let dir = tempfile::tempdir().unwrap();
    let dump = dir.path().join("snap.dump");
    std::fs::write(&dump, DUMP).unwrap();
    let out = dir.path().join("snap.png");
    let st = Command::new(env!("CARGO_BIN_EXE_csh-dem"))
        .args(["render"])
        .arg(&dump)
        .arg("-o")
        .arg(&out)
        .args(["-c", "c_s[3]", "--width", "500", "--thickness", "2"])
        .args([
            "--range",
            "-4",
            "6",
            "--indenter",
            "2",
            "0",
            "9",
            "--tip-radius",
            "1",
        ])
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    for (step, lo_id_value) in [(100, -4.0), (200, 6.0)] {
        let path = dir.path().join(format!("snap_{step}.png"));
        let png = Pixmap::load_png(Path::new(&path)).expect("a PNG per frame");
        // 500 wide; 50 + 280 + 70 tall.
        assert_eq!((png.width(), png.height()), (500, 400));
        let t = |v: f64| (v + 4.0) / 10.0;
        let (x, y) = at(2.0, 2.0);
        assert_eq!(
            pixel(&png, x, y),
            Colormap::Viridis.rgb(t(lo_id_value)),
            "step {step}"
        );
        let (x, y) = at(8.0, 8.0);
        assert_eq!(
            pixel(&png, x, y),
            Colormap::Viridis.rgb(t(2.0 - lo_id_value)),
            "step {step}"
        );
        // Particle 3 lies 4 units off the plane: not in the 2-thick slab.
        let (x, y) = at(5.0, 5.0);
        assert_eq!(pixel(&png, x, y), [255, 255, 255]);
        // Indenter (tip at z 9, R 1): filled translucent grey above the tip, white below.
        let (x, y) = at(2.0, 9.6);
        let grey = (255.0 + 0.45 * (154.0 - 255.0)) as u8;
        assert!(
            close(pixel(&png, x, y), [grey; 3], 2),
            "{:?}",
            pixel(&png, x, y)
        );
        let (x, y) = at(2.0, 8.7);
        assert_eq!(pixel(&png, x, y), [255, 255, 255]);
    }
}

#[test]
fn missing_column_is_an_error_naming_the_columns() {
    let dir = tempfile::tempdir().unwrap();
    let dump = dir.path().join("snap.dump");
    std::fs::write(&dump, DUMP).unwrap();
    let st = Command::new(env!("CARGO_BIN_EXE_csh-dem"))
        .arg("render")
        .arg(&dump)
        .arg("-o")
        .arg(dir.path().join("x.png"))
        .args(["-c", "c_s[1]"])
        .output()
        .unwrap();
    assert!(!st.status.success());
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(
        err.contains("no column 'c_s[1]'") && err.contains("radius"),
        "{err}"
    );
}
