//! Diagnostic: do the elevation and velocity gauges agree with the particles' own mass balance?
//! Runs a bare regular-wave flume like case c's (h = 0.4 m, T = 1.6 s, H = 0.08 m, second-order
//! paddle, h/dp = 12 by default) and at every output time records at x0, in a band |x − x0| < 2 dp:
//! * the SWL gauge's elevation, the particle column's height Σ V_b / W − h (V_b = m/ρ_b, the
//!   particles' evolved volume) and the mass-column gauge (`kind = "column"`: volume at ρ0,
//!   1D-kernel weighted);
//! * the particle flux Σ V_b u_b / W and the depth integral of the Shepard velocity gauge.
//!
//! A progressive wave carries Q₁ = c η₁ at the fundamental (continuity); the particles satisfy
//! mass conservation exactly, so a gauge whose ratio departs from the particles' reads the
//! flowing state with a bias.
//!
//! `cargo run --release --example continuity -- [H_OVER_DP] [DURATION] [WAVE_HEIGHT]` (defaults
//! 12, 16 s, 0.08 m)
use meadow::case::CaseFile;
use meadow::sph::gauges::{column_elevation_with, elevation_with, velocity};
use std::f64::consts::PI;

fn main() {
    let arg = |i: usize, d: f64| std::env::args().nth(i).map_or(d, |v| v.parse().unwrap());
    let (hdp, duration, height) = (arg(1, 12.0), arg(2, 16.0), arg(3, 0.08));
    let (depth, period, x0) = (0.4, 1.6, 3.0);
    let dp = depth / hdp;
    let text = format!(
        r#"
        [flume]
        length = 7.0
        depth = {depth}
        damping = {{ x_start = 4.5 }}
        [particles]
        dp = {dp}
        [numerics]
        coefsound = 10.0
        [wavemaker]
        kind = "regular"
        order = 2
        height = {height}
        period = {period}
        ramp = 3.2
        [[gauges]]
        name = "g"
        x = {x0}
        [output]
        gauge_interval = 0.02
        [run]
        duration = {duration}
        "#
    );
    let case = CaseFile::from_toml(&text)
        .unwrap()
        .validate("continuity")
        .unwrap();
    let mut sim = meadow::run::simulation_for(&case).unwrap();
    let band = 2.0 * dp;
    let levels: Vec<f64> = (0..40).map(|i| (i as f64 + 0.5) * depth / 40.0).collect();
    let (mut ts, mut e_swl, mut e_col, mut e_gauge, mut q_par, mut q_gauge) =
        (vec![], vec![], vec![], vec![], vec![], vec![]);
    let mut next = 0.0;
    while sim.clock.t < duration {
        if sim.clock.t >= next {
            sim.refresh_cells();
            let p = &sim.p;
            let (mut vol, mut flux) = (0.0, 0.0);
            for b in p.nb..p.len() {
                if (p.x[b] - x0).abs() < band {
                    let v = sim.par.mass / p.rho[b];
                    vol += v;
                    flux += v * p.u[b];
                }
            }
            let w = 2.0 * band;
            ts.push(sim.clock.t);
            e_swl.push(elevation_with(&sim.view(), x0, 0.0, depth));
            e_col.push(vol / w - depth);
            e_gauge.push(column_elevation_with(&sim.view(), x0, 0.0, depth));
            q_par.push(flux / w);
            // Shepard velocity integrated from the bed to the SWL (midpoint rule, 40 levels).
            let qg: f64 = levels
                .iter()
                .map(|&z| {
                    let u = velocity(&sim.view(), x0, z).0;
                    if u.is_finite() {
                        u
                    } else {
                        0.0
                    }
                })
                .sum::<f64>()
                * depth
                / 40.0;
            q_gauge.push(qg);
            next += 0.02;
        }
        sim.step().unwrap();
    }
    let omega = 2.0 * PI / period;
    let c = omega / meadow::theory::wavenumber(omega, depth);
    // Fundamental over whole periods from 8 s.
    let i0 = ts.iter().position(|&t| t >= 8.0).unwrap();
    let per = (period / 0.02).round() as usize;
    let n = (ts.len() - i0) / per * per;
    let fund = |v: &[f64]| {
        let m = v[i0..i0 + n].iter().sum::<f64>() / n as f64;
        let (mut a, mut b) = (0.0, 0.0);
        for i in i0..i0 + n {
            a += (v[i] - m) * (omega * ts[i]).cos();
            b += (v[i] - m) * (omega * ts[i]).sin();
        }
        2.0 * (a * a + b * b).sqrt() / n as f64
    };
    let (es, ec, eg, qp, qg) = (
        fund(&e_swl),
        fund(&e_col),
        fund(&e_gauge),
        fund(&q_par),
        fund(&q_gauge),
    );
    let mean = |v: &[f64]| v[i0..i0 + n].iter().sum::<f64>() / n as f64;
    println!(
        "  means: SWL {:+.5} m, column {:+.5} m, column gauge {:+.5} m (SWL − column {:+.3} dp)",
        mean(&e_swl),
        mean(&e_col),
        mean(&e_gauge),
        (mean(&e_swl) - mean(&e_col)) / dp
    );
    println!(
        "h/dp {hdp}, H {height} m, {:.0} s, window {:.1}–{:.1} s at x = {x0} m",
        duration,
        ts[i0],
        ts[i0 + n - 1]
    );
    println!(
        "  eta1: SWL gauge {es:.5} m, particle column {ec:.5} m (SWL/column {:.4}), column gauge {eg:.5} m (column gauge/column {:.4})",
        es / ec,
        eg / ec
    );
    println!(
        "  Q1:   particles {qp:.5} m²/s, Shepard gauge integral {qg:.5} (gauge/particles {:.4})",
        qg / qp
    );
    println!(
        "  Q1/(c eta1), linear c: particles/column {:.4}, gauges {:.4}",
        qp / (c * ec),
        qg / (c * es)
    );
}
