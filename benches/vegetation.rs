//! Cost of the vegetation drag term (`sph::vegetation::VegetationDrag::apply`) per step, on a 2D
//! flume-like particle set: 30 m × 0.4 m at dp = 0.005 m (480 000 fluid particles), with a 5 m
//! patch of 0.15 m canopy (≈ 6 % of the particles inside), with the patch far away (every
//! particle pays only the x-range test), and with no vegetation. Divide by the particle count
//! for ns/particle and compare with the solver's cost per particle-step.
//!
//! The issue-5 cost figure itself (`step_*`): one full solver step (`Simulation::step`) of a 6 m ×
//! 0.4 m still-water flume at dp = 0.01 m (≈ 24 000 fluid particles), without vegetation and with
//! a 2 m patch of 0.24 m canopy (≈ 20 % of the fluid inside). The ratio of the two is the
//! relative cost of the term (the aim: at most 2 %).
use meadow::case::flume::Flume;
use meadow::case::flume::Numerics;
use meadow::case::vegetation::PatchFile;
use meadow::sph::integrator::Simulation;
use meadow::sph::particles::FluidRegion;
use meadow::sph::vegetation::VegetationDrag;

fn main() {
    divan::main();
}

fn particles() -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let dp = 0.005;
    let (nx, nz) = (6000, 80);
    let mut x = Vec::with_capacity(nx * nz);
    let mut z = Vec::with_capacity(nx * nz);
    // Cell-ordered like the solver's storage: columns of particles.
    for i in 0..nx {
        for j in 0..nz {
            x.push((i as f64 + 0.5) * dp);
            z.push((j as f64 + 0.5) * dp);
        }
    }
    let u: Vec<f64> = (0..x.len())
        .map(|i| 0.3 * (i as f64 * 0.01).sin())
        .collect();
    let w: Vec<f64> = (0..x.len())
        .map(|i| 0.1 * (i as f64 * 0.013).cos())
        .collect();
    (x, z, u, w)
}

fn drag(x_start: f64) -> VegetationDrag {
    let toml = format!(
        "x_start = {x_start}\nx_end = {}\nheight = 0.15\nn = 500.0\nb = 0.01\ncd = 1.95\n",
        x_start + 5.0
    );
    let f: PatchFile = toml::from_str(&toml).unwrap();
    let flume = Flume {
        length: 100.0,
        depth: 0.4,
        wall_height: 0.6,
        bed: vec![(0.0, 0.0)],
        damping: None,
    };
    VegetationDrag::new(&[f.validate(0, &flume, None).unwrap()], |_| 0.0)
}

fn run(bencher: divan::Bencher, d: VegetationDrag) {
    let (x, z, u0, w0) = particles();
    let (mut u, mut w) = (u0, w0);
    bencher.bench_local(|| {
        d.apply(divan::black_box(&x), &z, &mut u, &mut w, 1e-4);
    });
}

/// A 5 m patch in the middle of the flume.
#[divan::bench]
fn patch_in_flume(bencher: divan::Bencher) {
    run(bencher, drag(12.0));
}

/// The patch beyond the particles: the x-range test only.
#[divan::bench]
fn patch_outside_particles(bencher: divan::Bencher) {
    run(bencher, drag(60.0));
}

/// No vegetation.
#[divan::bench]
fn no_vegetation(bencher: divan::Bencher) {
    run(bencher, VegetationDrag::new(&[], |_| 0.0));
}

fn flume_sim(with_patch: bool) -> Simulation {
    let flume = Flume {
        length: 6.0,
        depth: 0.4,
        wall_height: 0.6,
        bed: vec![(0.0, 0.0)],
        damping: None,
    };
    let num = Numerics::default();
    let mut sim = Simulation::new(&flume, 0.01, 3, &num, FluidRegion::BelowSwl, None, 0.0);
    if with_patch {
        let f: PatchFile = toml::from_str(
            "x_start = 2.0\nx_end = 4.0\nheight = 0.24\nn = 1000.0\nb = 0.01\ncd = 1.0\n",
        )
        .unwrap();
        sim.vegetation = Some(VegetationDrag::new(
            &[f.validate(0, &flume, None).unwrap()],
            |_| 0.0,
        ));
    }
    // Let the start-up transient pass so both runs step the same settled state.
    for _ in 0..20 {
        sim.step().unwrap();
    }
    sim
}

/// One solver step without vegetation.
#[divan::bench(sample_count = 20)]
fn step_without_vegetation(bencher: divan::Bencher) {
    let mut sim = flume_sim(false);
    bencher.bench_local(|| sim.step().unwrap());
}

/// One solver step with a 2 m patch.
#[divan::bench(sample_count = 20)]
fn step_with_patch(bencher: divan::Bencher) {
    let mut sim = flume_sim(true);
    bencher.bench_local(|| sim.step().unwrap());
}
