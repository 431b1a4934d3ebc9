//! Diagnostic: how fast does a linear standing wave lose its energy in a closed tank
//! ([`meadow::sph::standing_wave`])? Prints the modal and kinetic-energy decay rates, the same as
//! a progressive wave's loss in %/m, and Lamb's viscous decay of the artificial viscosity.
//!
//! ```text
//! cargo run --release --example standing_wave -- [key=value ...]
//!   period=1.2 depth=0.5 amp=0.02 hdp=12 periods=10 threads=1 num="viscosity = 0.0" peaks=1
//! ```
//! `peaks=1` also prints every peak of the modal amplitude (time, amplitude over a).
//! `num` is parsed as the case file's `[numerics]` (`;` separates lines); coefsound defaults
//! to 10 (the validation numerics).
use meadow::case::flume::NumericsFile;
use meadow::sph::standing_wave::StandingWave;
use std::collections::HashMap;

fn main() {
    let args: HashMap<String, String> = std::env::args()
        .skip(1)
        .filter_map(|a| {
            a.split_once('=')
                .map(|(k, v)| (k.to_string(), v.to_string()))
        })
        .collect();
    let f = |k: &str, d: f64| args.get(k).map_or(d, |v| v.parse().expect(k));
    let wave = StandingWave {
        period: f("period", 1.2),
        depth: f("depth", 0.5),
        amp: f("amp", 0.02),
        hdp: f("hdp", 12.0),
        periods: f("periods", 10.0),
    };
    let mut text = args
        .get("num")
        .cloned()
        .unwrap_or_default()
        .replace(';', "\n");
    if !text.contains("coefsound") {
        text += "\ncoefsound = 10.0";
    }
    let nf: NumericsFile = toml::from_str(&text).expect("num");
    let num = nf.validate().expect("numerics");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(f("threads", 1.0) as usize)
        .build()
        .unwrap();
    let wall = std::time::Instant::now();
    let d = pool.install(|| wave.run(&num)).expect("run");
    println!(
        "standing wave: T {:.3} s, h {} m, λ {:.4} m ({:.0} dp), kh {:.3}, a {} m, h/dp {}, \
         {} particles, {} steps, {:.1} s wall",
        d.period,
        wave.depth,
        d.length,
        d.length * wave.hdp / wave.depth,
        d.k * wave.depth,
        wave.amp,
        wave.hdp,
        d.particles,
        d.steps,
        wall.elapsed().as_secs_f64()
    );
    println!(
        "modal amplitude / a: first peak {:.4}, last {:.4}",
        d.first_last.0, d.first_last.1
    );
    for (name, g) in [
        ("modal velocity", d.gamma),
        ("kinetic energy", d.gamma_ke),
        ("Lamb 2νk², ν = αhc0/8", d.gamma_viscous),
    ] {
        println!(
            "{name}: γ = {g:.5} 1/s = {:.3} %/m as a progressive wave (c_g {:.3} m/s)",
            d.loss_per_m(g),
            d.cg
        );
    }
    if f("peaks", 0.0) > 0.0 {
        for (t, a) in &d.peaks {
            println!("peak t {t:.3} s  a/a0 {a:.5}");
        }
    }
}
