//! Throughput of the SPH flume on the standard bench case (10 m flume, 0.5 m
//! deep, JONSWAP piston, damping 7–10 m) at dp = 0.02 m: 50 steps after the first 20, on 1 and 2
//! threads; and the validation-numerics case (`meadow bench --preset validation`: mDBC free-slip,
//! coefh 2.0, coefsound 10, ~8,000 particles) likewise. `meadow bench --dp 0.02|0.01` and
//! `meadow bench --preset validation` give the full 2 s figures (particle-steps per second).
use meadow::case::Case;
use meadow::run::{bench_case, simulation_for, validation_bench_case, VALIDATION_BENCH_DP};

fn main() {
    divan::main();
}

#[divan::bench(args = [1, 2], sample_count = 5, sample_size = 1)]
fn bench_case_dp002_50_steps(bencher: divan::Bencher, threads: usize) {
    fifty_steps(bencher, &bench_case(0.02).unwrap(), threads);
}

#[divan::bench(args = [1, 2], sample_count = 5, sample_size = 1)]
fn validation_case_50_steps(bencher: divan::Bencher, threads: usize) {
    fifty_steps(
        bencher,
        &validation_bench_case(VALIDATION_BENCH_DP).unwrap(),
        threads,
    );
}

/// 50 steps of `case` after its first 20, on `threads`.
fn fifty_steps(bencher: divan::Bencher, case: &Case, threads: usize) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    bencher
        .with_inputs(|| {
            pool.install(|| {
                let mut sim = simulation_for(case).unwrap();
                for _ in 0..20 {
                    sim.step().unwrap();
                }
                sim
            })
        })
        .bench_local_values(|mut sim| {
            pool.install(|| {
                for _ in 0..50 {
                    sim.step().unwrap();
                }
            });
            sim
        });
}

#[divan::bench(sample_count = 10)]
fn neighbour_sort_dp002(bencher: divan::Bencher) {
    let case = bench_case(0.02).unwrap();
    let sim = simulation_for(&case).unwrap();
    let (x, z) = (sim.p.x.clone(), sim.p.z.clone());
    let grid = sim.grid;
    bencher.bench_local(|| {
        let (mut k, mut p, mut s) = (Vec::new(), Vec::new(), Vec::new());
        meadow::sph::neighbours::sort_by_cell(&grid, &x, &z, &mut k, &mut p, &mut s);
        p
    });
}
