//! `meadow bench [--preset standard|validation] [--dp D] [--json] [--threads N]`: a throughput
//! case run without output files; reports particle-steps per second. `standard` (the default) is
//! the 10 m × 0.5 m second-order JONSWAP flume with DualSPHysics' numerics, the case meadow is
//! compared with DualSPHysics on; `validation` is ~8,000 particles of regular waves with the
//! numerics `validation/regular_generation` runs (mDBC free-slip walls, coefh 2.0, coefsound 10).
use crate::case::flume::{PairPrecision, ViscosityForm};
use crate::case::Case;
use crate::run::{bench_case, simulation_for, validation_bench_case, VALIDATION_BENCH_DP};
use crate::sph::integrator::StageTimes;
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `meadow bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Which case: `standard` (DualSPHysics' numerics) or `validation` (the case defaults with
    /// coefsound 10).
    #[arg(long, value_enum, default_value_t = Preset::Standard)]
    pub preset: Preset,
    /// Particle spacing \[m\] (standard: 0.02 by default, 0.02 or 0.01 are the reference figures;
    /// validation: 0.4/12 m by default, h/dp 12).
    #[arg(long)]
    pub dp: Option<f64>,
    /// Worker threads.
    #[arg(long, default_value_t = 2)]
    pub threads: usize,
    /// Simulated seconds (default 2, the reference case).
    #[arg(long, default_value_t = 2.0)]
    pub duration: f64,
    /// Stop after this many steps (e.g. 3000 for the dp = 0.01 reference figure).
    #[arg(long)]
    pub max_steps: Option<u64>,
    /// Print JSON (`preset, dp, particles, steps, simulated_seconds, wall_seconds, particle_steps_per_second,
    /// threads, precision, viscosity_form`).
    #[arg(long)]
    pub json: bool,
    /// Also time each stage of the step (sort, wall states, pressures, fluid forces, updates, …)
    /// and print where the wall time went, as DualSPHysics' `-svtimers` does; with `--json` as
    /// `stages` (seconds per stage). The timers read the clock around each stage and change no
    /// result.
    #[arg(long)]
    pub stages: bool,
    /// The pair terms' number type (`[numerics] pair_precision`): `f32` (the case files'
    /// default; eight neighbours per AVX2 register, as DualSPHysics computes) or `f64` (four).
    #[arg(long, value_enum, default_value_t = Precision::F32)]
    pub precision: Precision,
    /// The artificial viscosity's form (`[numerics] viscosity_form`): `monaghan` (the case
    /// files' default) or `reconstructed` (`crate::sph::terms::viscosity`).
    #[arg(long, value_enum, default_value_t = ViscosityForm::Monaghan)]
    pub viscosity_form: ViscosityForm,
}

/// `--precision`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Precision {
    /// `f64` pair terms.
    F64,
    /// `f32` pair terms.
    F32,
}

/// The benchmark cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Preset {
    /// 10 m × 0.5 m JONSWAP flume, DBC walls, coefh 1.0, coefsound 20 (DualSPHysics' numerics).
    Standard,
    /// 14 m × 0.4 m regular-wave flume, mDBC free slip, coefh 2.0, with
    /// coefsound 10.
    Validation,
}

impl Preset {
    /// The option value naming the case.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Standard => "standard",
            Preset::Validation => "validation",
        }
    }

    /// The default spacing \[m\].
    pub fn default_dp(self) -> f64 {
        match self {
            Preset::Standard => 0.02,
            Preset::Validation => VALIDATION_BENCH_DP,
        }
    }

    /// The case at spacing `dp`.
    pub fn case(self, dp: f64) -> Result<Case, String> {
        match self {
            Preset::Standard => bench_case(dp),
            Preset::Validation => validation_bench_case(dp),
        }
    }
}

/// The measured figures.
#[derive(Debug, Clone, serde::Serialize)]
pub struct BenchResult {
    /// The case.
    pub preset: Preset,
    /// Spacing \[m\].
    pub dp: f64,
    /// Particles.
    pub particles: usize,
    /// Steps.
    pub steps: u64,
    /// Simulated time \[s\].
    pub simulated_seconds: f64,
    /// Wall time \[s\].
    pub wall_seconds: f64,
    /// particles × steps / wall.
    pub particle_steps_per_second: f64,
    /// Threads.
    pub threads: usize,
    /// The pair terms' number type.
    pub precision: Precision,
    /// The artificial viscosity's form.
    pub viscosity_form: ViscosityForm,
    /// Wall seconds per stage (with `--stages`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stages: Option<StageTimes>,
}

/// Run the `preset` case at `dp` for `duration` simulated seconds (or `max_steps`) on
/// `threads` (`stages`: with the stage timers on), with the pair terms in `precision` and the
/// artificial viscosity in `form`.
#[allow(clippy::too_many_arguments)]
pub fn measure(
    preset: Preset,
    dp: f64,
    threads: usize,
    duration: f64,
    max_steps: Option<u64>,
    stages: bool,
    precision: Precision,
    form: ViscosityForm,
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
    let mut case = preset.case(dp).map_err(anyhow::Error::msg)?;
    case.run.duration = duration;
    case.numerics.pair_precision = match precision {
        Precision::F64 => PairPrecision::F64,
        Precision::F32 => PairPrecision::F32,
    };
    case.numerics.viscosity_form = form;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    pool.install(|| {
        let mut sim = simulation_for(&case)?;
        sim.time_stages(stages);
        let start = Instant::now();
        while sim.clock.t < duration && max_steps.is_none_or(|m| sim.clock.step < m) {
            sim.step().map_err(crate::run::RunError::from)?;
        }
        let wall = start.elapsed().as_secs_f64();
        Ok(BenchResult {
            preset,
            dp,
            particles: sim.len(),
            steps: sim.clock.step,
            simulated_seconds: sim.clock.t,
            wall_seconds: wall,
            particle_steps_per_second: sim.len() as f64 * sim.clock.step as f64 / wall,
            threads,
            precision,
            viscosity_form: form,
            stages: sim.stage_times(),
        })
    })
}

/// Run `meadow bench`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let dp = args.dp.unwrap_or(args.preset.default_dp());
    let r = measure(
        args.preset,
        dp,
        args.threads,
        args.duration,
        args.max_steps,
        args.stages,
        args.precision,
        args.viscosity_form,
    )?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        println!(
            "bench {} dp = {} ({:?} pair terms, {:?} viscosity): {} particles, {} steps, {:.3} s simulated, {:.2} s wall, {:.3e} particle-steps/s on {} threads",
            r.preset.name(), dp, r.precision, r.viscosity_form, r.particles, r.steps, r.simulated_seconds, r.wall_seconds, r.particle_steps_per_second, r.threads
        );
        if let Some(st) = &r.stages {
            print!("{}", stage_table(st, r.wall_seconds, r.steps));
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The stage times as a table: seconds, share of the wall time, microseconds per step; the
/// remainder (gauges none here: the loop, the clock reads) as `other`.
pub fn stage_table(st: &StageTimes, wall: f64, steps: u64) -> String {
    let per_step = |t: f64| 1e6 * t / steps.max(1) as f64;
    let mut out = format!(
        "{:<14} {:>9} {:>7} {:>10}\n",
        "stage", "wall [s]", "share", "µs/step"
    );
    let mut row = |name: &str, t: f64| {
        out += &format!(
            "{name:<14} {t:>9.3} {:>6.1}% {:>10.1}\n",
            100.0 * t / wall,
            per_step(t)
        );
    };
    for (name, t) in st.named() {
        row(name, t);
    }
    row("other", (wall - st.total()).max(0.0));
    out
}
