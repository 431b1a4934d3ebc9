//! `meadow bench [--dp D] [--json] [--threads N]`: the standard throughput case (a 10 m × 0.5 m
//! second-order JONSWAP flume, the case meadow is compared with DualSPHysics on), run without
//! output files; reports particle-steps per second.
use crate::sph::{bench_case, simulation_for};
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `meadow bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Particle spacing [m] (0.02 or 0.01 are the reference figures).
    #[arg(long, default_value_t = 0.02)]
    pub dp: f64,
    /// Worker threads.
    #[arg(long, default_value_t = 2)]
    pub threads: usize,
    /// Simulated seconds (default 2, the reference case).
    #[arg(long, default_value_t = 2.0)]
    pub duration: f64,
    /// Stop after this many steps (e.g. 3000 for the dp = 0.01 reference figure).
    #[arg(long)]
    pub max_steps: Option<u64>,
    /// Print JSON (`particles, steps, simulated_seconds, wall_seconds, particle_steps_per_second,
    /// threads`).
    #[arg(long)]
    pub json: bool,
}

/// The measured figures.
#[derive(Debug, Clone, serde::Serialize)]
pub struct BenchResult {
    /// Particles.
    pub particles: usize,
    /// Steps.
    pub steps: u64,
    /// Simulated time [s].
    pub simulated_seconds: f64,
    /// Wall time [s].
    pub wall_seconds: f64,
    /// particles × steps / wall.
    pub particle_steps_per_second: f64,
    /// Threads.
    pub threads: usize,
}

/// Run the bench case at `dp` for `duration` simulated seconds (or `max_steps`) on `threads`.
pub fn measure(
    dp: f64,
    threads: usize,
    duration: f64,
    max_steps: Option<u64>,
) -> anyhow::Result<BenchResult> {
    if !(dp.is_finite() && (0.002..=0.05).contains(&dp)) {
        anyhow::bail!("option --dp = {dp}: must lie in [0.002, 0.05] m");
    }
    if threads == 0 {
        anyhow::bail!("option --threads = 0: must be ≥ 1");
    }
    if !(duration.is_finite() && duration > 0.0) {
        anyhow::bail!("option --duration = {duration}: must be > 0");
    }
    let mut case = bench_case(dp).map_err(anyhow::Error::msg)?;
    case.run.duration = duration;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    pool.install(|| {
        let mut sim = simulation_for(&case)?;
        let start = Instant::now();
        while sim.clock.t < duration && max_steps.is_none_or(|m| sim.clock.step < m) {
            sim.step().map_err(crate::sph::RunError::from)?;
        }
        let wall = start.elapsed().as_secs_f64();
        Ok(BenchResult {
            particles: sim.len(),
            steps: sim.clock.step,
            simulated_seconds: sim.clock.t,
            wall_seconds: wall,
            particle_steps_per_second: sim.len() as f64 * sim.clock.step as f64 / wall,
            threads,
        })
    })
}

/// Run `meadow bench`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let r = measure(args.dp, args.threads, args.duration, args.max_steps)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        println!(
            "bench dp = {}: {} particles, {} steps, {:.3} s simulated, {:.2} s wall, {:.3e} particle-steps/s on {} threads",
            args.dp, r.particles, r.steps, r.simulated_seconds, r.wall_seconds, r.particle_steps_per_second, r.threads
        );
    }
    Ok(ExitCode::SUCCESS)
}
