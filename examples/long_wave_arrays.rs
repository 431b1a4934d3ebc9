//! Diagnostic for the generation case's long waves (`validation/generation_jonswap`, full tier):
//! for the first- and second-order runs of a reports folder, the free long-wave variance below
//! 0.333 Hz at each gauge (record minus the bound wave, whole analysis window 22–82 s = one
//! repeat period, DFT bins) and the *incident* free long-wave variance separated over every array
//! of two and three of the gauges at 2, 3, 5 and 7 m, with the target's bound wave and with the
//! local one of the measured short waves subtracted. How much the separated first/second-order
//! energy ratio depends on the array is what this shows (see the case README).
//!
//! `cargo run --release --example long_wave_arrays -- reports/generation_jonswap [22 82]`
//! (the window [s]: one repeat period; the quick tier's is 12 42)
use meadow::io::timeseries::read_csv;
use meadow::validate::long_wave::{incident_variance, local_series, target_series};
use meadow::validate::record::validated_case;
use std::path::Path;
fn main() {
    let root = std::env::args()
        .nth(1)
        .expect("usage: long_wave_arrays DIR [T_START T_END]");
    let arg = |i: usize, d: f64| std::env::args().nth(i).map_or(d, |v| v.parse().unwrap());
    let (t_a, t_b) = (arg(2, 22.0), arg(3, 82.0));
    let combos: Vec<Vec<(&str, f64)>> = vec![
        vec![("g3", 3.0), ("g5", 5.0), ("g7", 7.0)],
        vec![("g2", 2.0), ("g5", 5.0), ("g7", 7.0)],
        vec![("g2", 2.0), ("g3", 3.0), ("g7", 7.0)],
        vec![("g2", 2.0), ("g3", 3.0), ("g5", 5.0)],
        vec![("g2", 2.0), ("g7", 7.0)],
        vec![("g3", 3.0), ("g7", 7.0)],
        vec![("g2", 2.0), ("g5", 5.0)],
        vec![("g3", 3.0), ("g5", 5.0)],
        vec![("g5", 5.0), ("g7", 7.0)],
    ];
    for local in [false, true] {
        let mut out = vec![];
        let mut pw = vec![];
        for run in ["order1", "order2"] {
            let dir = Path::new(&root).join(run);
            let toml = std::fs::read_to_string(dir.join("case.toml")).unwrap();
            let case = validated_case(&toml, &dir, run).unwrap();
            let ts = read_csv(&dir.join("gauges.csv"), None, None).unwrap();
            let idx: Vec<usize> = (0..ts.t.len())
                .filter(|&i| ts.t[i] >= t_a - 1e-9 && ts.t[i] < t_b - 1e-9)
                .collect();
            let t: Vec<f64> = idx.iter().map(|&i| ts.t[i]).collect();
            let resid = |n: &str, x: f64| -> Vec<f64> {
                let ci = ts.names.iter().position(|s| s == n).unwrap();
                let e: Vec<f64> = idx.iter().map(|&i| ts.columns[ci][i]).collect();
                let b = if local {
                    local_series(&case, &e, &t, 1.0 / ts.dt, 0.333).unwrap()
                } else {
                    target_series(&case, x, 0.333, &t).unwrap()
                };
                e.iter().zip(&b).map(|(e, b)| e - b).collect()
            };
            let mut p = vec![];
            for (n, x) in [("g2", 2.0), ("g3", 3.0), ("g5", 5.0), ("g7", 7.0)] {
                let r = resid(n, x);
                // Band variance below 0.333 Hz from the DFT bins of the window (Δf = 1/window).
                let nn = r.len();
                let m = r.iter().sum::<f64>() / nn as f64;
                let span = t_b - t_a;
                let mut v = 0.0;
                let mut k = 1usize;
                while (k as f64) / span < 0.333 {
                    let w = 2.0 * std::f64::consts::PI * k as f64 / span;
                    let (mut c, mut s) = (0.0, 0.0);
                    for (i, &y) in r.iter().enumerate() {
                        c += (y - m) * (w * t[i]).cos();
                        s += (y - m) * (w * t[i]).sin();
                    }
                    v += 2.0 * (c * c + s * s) / (nn * nn) as f64;
                    k += 1;
                }
                p.push(v);
            }
            pw.push(p);
            let mut vals = vec![];
            for c in &combos {
                let res: Vec<Vec<f64>> = c.iter().map(|(n, x)| resid(n, *x)).collect();
                let xs: Vec<f64> = c.iter().map(|p| p.1).collect();
                vals.push(incident_variance(&res, &xs, 0.5, 1.0 / ts.dt, None, 0.333).unwrap());
                if xs.len() == 3 && xs[0] == 3.0 {
                    let refs: Vec<&[f64]> = res.iter().map(|r| r.as_slice()).collect();
                    let sep = meadow::analysis::reflection::separate(
                        &refs,
                        &xs,
                        0.5,
                        ts.dt,
                        None,
                        Some(0.333),
                    )
                    .unwrap();
                    println!(
                        "  {run}: long-wave Kr (reflected/incident free, g3 g5 g7) {:.2}",
                        sep.kr
                    );
                }
            }
            out.push(vals);
        }
        println!("local bound = {local}");
        for (i, n) in ["g2", "g3", "g5", "g7"].iter().enumerate() {
            println!(
                "  point {n}: o1 {:.3e} o2 {:.3e} ratio {:.2}",
                pw[0][i],
                pw[1][i],
                pw[0][i] / pw[1][i]
            );
        }
        for (i, c) in combos.iter().enumerate() {
            let names: Vec<&str> = c.iter().map(|p| p.0).collect();
            println!(
                "  {:?}: o1 {:.3e} o2 {:.3e} ratio {:.2}",
                names,
                out[0][i],
                out[1][i],
                out[0][i] / out[1][i]
            );
        }
    }
}
