//! A polydisperse specimen end to end: `csh-dem pack --dist uniform:0.2` and `lognormal:0.1`
//! write a data file, csh-dem reads it (reference/pack_lmp.in, which dumps what was read), and
//! the diameters it holds have the requested distribution (mean, spread, bounds, median), the
//! masses follow the density, and the interior ratio measured from the file is the target.

mod common;
use common::*;
fn interior_ratio(stdout: &str) -> f64 {
    let line = stdout
        .lines()
        .find(|l| l.contains("ratio in the interior"))
        .unwrap_or_else(|| panic!("no ratio in {stdout}"));
    let v = line.rsplit("volumes): ").next().unwrap();
    v.split_whitespace().next().unwrap().parse().unwrap()
}

/// Diameters as csh-dem read them from `data`, with a check of every mass.
fn diameters_read_by_csh_dem(dir: &std::path::Path, data: &str) -> Vec<f64> {
    let dump = format!("{data}.dump");
    csh_dem(
        &deck("pack_lmp.in"),
        &[("data", data), ("out", &dump)],
        dir,
        data,
    );
    let d = read_dump(&dir.join(&dump));
    let f = d.frame(0);
    let (cd, cm) = (d.col("diameter"), d.col("mass"));
    f.atoms
        .values()
        .map(|row| {
            let m = csh_dem::output::data::mass_from_density(row[cd], 2.604e-3);
            assert!((row[cm] - m).abs() < 1e-14 * m, "mass {} vs {m}", row[cm]);
            row[cd]
        })
        .collect()
}

#[test]
fn uniform_and_lognormal_specimens_keep_their_size_distribution_and_ratio() {
    let dir = out_dir("pack_poly");
    for (dist, file) in [("uniform:0.2", "uni.data"), ("lognormal:0.1", "log.data")] {
        let text = pack(
            &dir,
            &[
                "--ratio",
                "0.62",
                "--box",
                "60",
                "60",
                "40",
                "--dist",
                dist,
                "--seed",
                "4",
                "--out",
                file,
                "--no-tables",
            ],
        );
        let phi = interior_ratio(&text);
        // the ratio measured again from the file, by `pack --measure`
        let again = interior_ratio(&pack(
            &dir,
            &[
                "--measure",
                file,
                "--boundary",
                "p",
                "p",
                "f",
                "--no-tables",
            ],
        ));
        println!("{dist}: interior ratio {phi}, from the file {again}");
        assert!((phi - 0.62).abs() < 0.005, "{dist}: {phi}");
        assert!((again - phi).abs() < 1e-12, "{dist}: {again} vs {phi}");

        let d = diameters_read_by_csh_dem(&dir, file);
        let n = d.len() as f64;
        assert!(n > 800.0, "{n}");
        let mean = d.iter().sum::<f64>() / n;
        let sd = (d.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        let below5 = d.iter().filter(|&&v| v < 5.0).count() as f64 / n;
        println!("{dist}: {n} spheres, mean {mean:.4}, sd {sd:.4}, below 5 nm {below5:.3}");
        if dist.starts_with("uniform") {
            // uniform on [4, 6]: mean 5, sd 1/sqrt(3); the cut at the walled faces removes
            // more big spheres than small ones, a bias of a few 1e-3 here
            assert!(d.iter().all(|&v| (4.0..=6.0).contains(&v)));
            let se = (1.0 / 3f64).sqrt() / n.sqrt();
            assert!((mean - 5.0).abs() < 4.0 * se + 0.01, "{mean}");
            assert!((sd / (1.0 / 3f64).sqrt() - 1.0).abs() < 0.06, "{sd}");
        } else {
            // ln d normal(ln 5, 0.1) truncated at 3 sigma: median 5, sd of ln d 0.0986
            assert!(d.iter().all(|&v| (v / 5.0).ln().abs() <= 0.3 + 1e-12));
            let ln: Vec<f64> = d.iter().map(|v| (v / 5.0).ln()).collect();
            let lm = ln.iter().sum::<f64>() / n;
            let lsd = (ln.iter().map(|v| (v - lm).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            assert!(lm.abs() < 4.0 * 0.1 / n.sqrt() + 0.003, "{lm}");
            assert!((lsd / 0.0986 - 1.0).abs() < 0.06, "{lsd}");
        }
        assert!(
            (below5 - 0.5).abs() < 4.0 * 0.5 / n.sqrt() + 0.01,
            "{below5}"
        );
    }
}
