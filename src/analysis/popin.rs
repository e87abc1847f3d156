//! Pop-in detection on the loading branch: load drops and depth bursts.
//!
//! * A **load drop** is a descent of the load from a local peak to the following trough that is
//!   at least delta(P_peak) = max(`drop_rel` |P_peak|, `drop_noise` sigma), where sigma is the
//!   load noise of the branch (robust: 1.4826 MAD of the second differences of the load, over
//!   sqrt(6), which is the standard deviation for white noise on a smooth curve). The descent
//!   ends when the load climbs back by delta(P_trough) above the trough (hysteresis, so noise on
//!   a falling stretch does not split one drop into many) or at the end of the branch.
//!   Displacement-controlled indentation shows pop-ins this way.
//! * A **depth burst** is a run of consecutive depth increments each larger than `burst_factor`
//!   times the median of the 10 increments before the run (a sudden acceleration of the depth;
//!   comparing with earlier increments only keeps the steep start of a load-controlled curve,
//!   h ~ sqrt(P), from counting); its size is the depth gained over the run.
//!   Load-controlled curves show pop-ins this way; a displacement-controlled curve sampled at a
//!   fixed interval has none.
//!
//! Each event reports where it starts (depth, load, file line) and its size in load and depth.
//! To add a criterion, add a `PopinKind` and a detector function, and call it in [`detect`].

use serde::Serialize;

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PopinKind {
    LoadDrop,
    DepthBurst,
}

#[derive(Clone, Debug, Serialize)]
pub struct Popin {
    pub kind: PopinKind,
    /// Depth and load where the event starts (the peak of a drop, the start of a burst).
    pub depth: f64,
    pub load: f64,
    /// Where it ends (the trough of a drop, the end of a burst).
    pub end_depth: f64,
    pub end_load: f64,
    /// Size: load lost (drop) and depth gained (burst); the other one is reported too.
    pub load_drop: f64,
    pub depth_jump: f64,
    /// 1-based line in the curve file where it starts.
    pub line: usize,
}

/// Detection thresholds (see the module docs).
#[derive(Clone, Debug, Serialize)]
pub struct PopinOptions {
    pub drop_rel: f64,
    pub drop_noise: f64,
    pub burst_factor: f64,
}

impl Default for PopinOptions {
    fn default() -> Self {
        PopinOptions {
            drop_rel: 0.05,
            drop_noise: 5.0,
            burst_factor: 5.0,
        }
    }
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Load noise sigma of a sampled branch (see the module docs).
pub fn load_noise(p: &[f64]) -> f64 {
    if p.len() < 3 {
        return 0.0;
    }
    let mut d2: Vec<f64> = p.windows(3).map(|w| w[2] - 2.0 * w[1] + w[0]).collect();
    let med = median(&mut d2);
    let mut dev: Vec<f64> = d2.iter().map(|v| (v - med).abs()).collect();
    1.4826 * median(&mut dev) / 6f64.sqrt()
}

/// Both kinds of pop-in on a loading branch (`line` gives each point's file line), in depth order.
pub fn detect(h: &[f64], p: &[f64], line: &[usize], o: &PopinOptions) -> Vec<Popin> {
    let mut out = load_drops(h, p, line, o);
    out.extend(depth_bursts(h, p, line, o.burst_factor));
    out.sort_by(|a, b| a.depth.total_cmp(&b.depth));
    out
}

/// Load drops (zigzag with hysteresis).
pub fn load_drops(h: &[f64], p: &[f64], line: &[usize], o: &PopinOptions) -> Vec<Popin> {
    let n = p.len();
    let mut out = Vec::new();
    if n < 2 {
        return out;
    }
    let sigma = load_noise(p);
    let scale = p.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let floor = 1e-12 * scale.max(f64::MIN_POSITIVE);
    let delta = |pl: f64| (o.drop_rel * pl.abs()).max(o.drop_noise * sigma).max(floor);
    let mut peak = 0;
    let mut trough: Option<usize> = None;
    let event = |pk: usize, tr: usize| Popin {
        kind: PopinKind::LoadDrop,
        depth: h[pk],
        load: p[pk],
        end_depth: h[tr],
        end_load: p[tr],
        load_drop: p[pk] - p[tr],
        depth_jump: h[tr] - h[pk],
        line: line[pk],
    };
    for i in 1..n {
        match trough {
            None => {
                if p[i] > p[peak] {
                    peak = i;
                } else if p[peak] - p[i] >= delta(p[peak]) {
                    trough = Some(i);
                }
            }
            Some(t) => {
                if p[i] < p[t] {
                    trough = Some(i);
                } else if p[i] - p[t] >= delta(p[t]) {
                    out.push(event(peak, t));
                    trough = None;
                    peak = i;
                }
            }
        }
    }
    if let Some(t) = trough {
        out.push(event(peak, t));
    }
    out
}

/// Preceding increments a depth burst is compared with.
const BURST_WINDOW: usize = 10;

/// Depth bursts: runs of increments above `factor` times the median of the
/// [`BURST_WINDOW`] increments before the run (at least 3 of them).
pub fn depth_bursts(h: &[f64], p: &[f64], line: &[usize], factor: f64) -> Vec<Popin> {
    let mut out = Vec::new();
    let inc: Vec<f64> = h.windows(2).map(|w| w[1] - w[0]).collect();
    let mut k = 3;
    while k < inc.len() {
        let mut before = inc[k.saturating_sub(BURST_WINDOW)..k].to_vec();
        let typical = median(&mut before);
        let limit = factor * typical;
        if !(typical > 0.0 && inc[k] > limit) {
            k += 1;
            continue;
        }
        // Increment k goes from point k to k + 1.
        let start = k;
        while k < inc.len() && inc[k] > limit {
            k += 1;
        }
        let end = k;
        out.push(Popin {
            kind: PopinKind::DepthBurst,
            depth: h[start],
            load: p[start],
            end_depth: h[end],
            end_load: p[end],
            load_drop: p[start] - p[end],
            depth_jump: h[end] - h[start],
            line: line[start],
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A quadratic loading curve with deterministic pseudo-noise of amplitude `amp`.
    fn loading(n: usize, amp: f64) -> (Vec<f64>, Vec<f64>, Vec<usize>) {
        let h: Vec<f64> = (0..n).map(|i| 25.0 * i as f64 / (n - 1) as f64).collect();
        let mut state = 12345u64;
        let p = h
            .iter()
            .map(|&h| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let u = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                10.0 * h * h + amp * u
            })
            .collect();
        (h, p, (1..=n).collect())
    }

    #[test]
    fn smooth_and_noisy_curves_have_no_popins() {
        for amp in [0.0, 20.0] {
            let (h, p, l) = loading(501, amp);
            let e = detect(&h, &p, &l, &PopinOptions::default());
            assert!(e.is_empty(), "amp {amp}: {e:?}");
        }
    }

    #[test]
    fn inserted_drops_are_found_with_depth_and_size() {
        let (h, mut p, l) = loading(501, 20.0);
        // A 30 % drop at 17 nm (index 340) recovering along the curve, and a 15 % step at 10 nm.
        for (i, v) in p.iter_mut().enumerate() {
            if i > 340 {
                *v -= 0.30 * 10.0 * 17.0 * 17.0;
            }
            if (201..215).contains(&i) {
                *v -= 0.15 * 1000.0;
            }
        }
        let e = detect(&h, &p, &l, &PopinOptions::default());
        assert_eq!(e.len(), 2, "{e:?}");
        assert_eq!(e[0].kind, PopinKind::LoadDrop);
        assert!((e[0].depth - 10.0).abs() < 0.06, "{:?}", e[0]);
        assert!((e[0].load_drop - 150.0).abs() < 30.0, "{:?}", e[0]);
        assert!((e[1].depth - 17.0).abs() < 0.06, "{:?}", e[1]);
        assert!((e[1].load_drop - 867.0).abs() < 30.0, "{:?}", e[1]);
        assert_eq!(e[1].line, 341);
    }

    #[test]
    fn drop_threshold_is_relative_to_the_local_load() {
        let (h, mut p, l) = loading(501, 0.0);
        // 3 % drop at 20 nm: below the 5 % default, above a 2 % threshold.
        let k = 400;
        let drop = 0.03 * p[k];
        for v in p.iter_mut().skip(k + 1) {
            *v -= drop;
        }
        assert!(detect(&h, &p, &l, &PopinOptions::default()).is_empty());
        let o = PopinOptions {
            drop_rel: 0.02,
            ..Default::default()
        };
        let e = detect(&h, &p, &l, &o);
        assert_eq!(e.len(), 1);
        assert_eq!(e[0].depth, h[k]);
        assert!((e[0].load_drop - (drop - (p[k + 1] + drop - p[k]))).abs() < 1e-9);
    }

    #[test]
    fn depth_burst_found_in_load_controlled_curve() {
        // Load-controlled: P uniform in time, h = sqrt(P/10), with a 2 nm burst at P = 3000.
        let n = 300;
        let p: Vec<f64> = (0..n).map(|i| 6000.0 * i as f64 / (n - 1) as f64).collect();
        let h: Vec<f64> = p
            .iter()
            .map(|&p| (p / 10.0).sqrt() + if p > 3000.0 { 2.0 } else { 0.0 })
            .collect();
        let l: Vec<usize> = (1..=n).collect();
        let e = detect(&h, &p, &l, &PopinOptions::default());
        assert_eq!(e.len(), 1, "{e:?}");
        assert_eq!(e[0].kind, PopinKind::DepthBurst);
        let k = p.iter().position(|&v| v > 3000.0).unwrap() - 1;
        assert_eq!(e[0].depth, h[k]);
        assert!((e[0].depth_jump - 2.0).abs() < 0.1, "{:?}", e[0]);
    }

    #[test]
    fn noise_estimate_matches_white_noise() {
        // Uniform noise on [-a/2, a/2] has sigma a/sqrt(12).
        let (_, p, _) = loading(20001, 12f64.sqrt());
        let s = load_noise(&p);
        assert!((s - 1.0).abs() < 0.1, "sigma {s}");
    }
}
