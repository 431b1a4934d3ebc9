//! Diagnostic: how a hydrostatic tank settles with a given wall model and viscosity.
//!
//! The tank of the hydrostatic test in `tests/flume.rs` (0.5 m × 0.5 m of water, dp = 0.025 m).
//! Prints, at 0.5, 1, 1.5, 2.5 and 4 s, the worst and rms relative error of the particles'
//! pressure against ρ0 g (h − z) below one kernel support 2h of the surface and below the top
//! three layers, with where the worst is, and the largest speed.
//!
//! ```text
//! cargo run --release --example hydro_dbg -- [mdbc|dbc] [alpha] [coefh] [no-slip]
//! ```
use meadow::case::flume::{BoundaryModel, Flume, Numerics, Slip};
use meadow::sph::integrator::Simulation;
use meadow::sph::particles::FluidRegion;
use meadow::G;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, d: &str| args.get(i).cloned().unwrap_or_else(|| d.to_string());
    let depth = 0.5;
    let dp = depth / 20.0;
    let f = Flume {
        length: 0.5,
        depth,
        wall_height: 0.7,
        bed: vec![(0.0, 0.0)],
        damping: None,
    };
    let num = Numerics {
        boundary: if arg(0, "mdbc") == "dbc" {
            BoundaryModel::Dbc
        } else {
            BoundaryModel::Mdbc
        },
        slip: if arg(3, "free-slip") == "no-slip" {
            Slip::NoSlip
        } else {
            Slip::FreeSlip
        },
        viscosity: arg(1, "0.001").parse().expect("alpha"),
        coefh: arg(2, "2.0").parse().expect("coefh"),
        ..Numerics::default()
    };
    let layers = num.default_boundary_layers();
    let mut sim = Simulation::new(&f, dp, layers, &num, FluidRegion::BelowSwl, None, 0.0);
    for t_end in [0.5, 1.0, 1.5, 2.5, 4.0] {
        while sim.clock.t < t_end {
            sim.step().unwrap();
        }
        let p = &sim.p;
        let vmax = (p.nb..p.len())
            .map(|i| p.u[i].hypot(p.w[i]))
            .fold(0.0, f64::max);
        let mut line = format!("t {t_end:.1} s: vmax {vmax:.4} m/s");
        for (name, below) in [("2h", 2.0 * sim.par.h), ("3 layers", 3.0 * dp)] {
            let (mut worst, mut at, mut sum, mut n) = (0.0f64, (0.0, 0.0), 0.0, 0usize);
            for i in p.nb..p.len() {
                if p.z[i] < depth - below {
                    let ph = num.rho0 * G * (depth - p.z[i]);
                    let e = (sim.par.eos.pressure(p.rho[i]) - ph) / ph;
                    sum += e * e;
                    n += 1;
                    if e.abs() > worst.abs() {
                        (worst, at) = (e, (p.x[i], p.z[i]));
                    }
                }
            }
            let rms = (sum / n.max(1) as f64).sqrt();
            line += &format!(
                "; below {name}: worst {worst:+.4} at ({:.3}, {:.3}) m, rms {rms:.4}",
                at.0, at.1
            );
        }
        println!("{line}");
    }
}
