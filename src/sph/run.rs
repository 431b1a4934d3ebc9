//! [`run_case`]: a case end to end — build the flume, step to the duration, write `gauges.csv`
//! (flushed as it goes), VTU/PVD and PNG snapshots, checkpoints, and `summary.json`.
//!
//! **Gauge sampling.** Output times are `k · output.gauge_interval`, independent of dt. The time
//! step is not altered to hit them (so the step count is that of the free-running scheme, as in
//! the benchmark): a gauge row at `t_k` is the linear interpolation in time between the gauge
//! values at the two step boundaries `t_n ≤ t_k ≤ t_{n+1}`, each evaluated on the sorted state of
//! that step boundary.
use super::gauges;
use super::integrator::{Blowup, Simulation};
use super::particles::FluidRegion;
use super::vegetation::VegetationDrag;
use crate::case::{Case, CaseFile};
use crate::io::checkpoint::{self, Checkpoint, CheckpointError, Driver};
use crate::wavemaker::Paddle;
use serde::{Deserialize, Serialize};
use std::io::{Seek, Write};
use std::path::Path;
use std::time::Instant;

/// How to run a case.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOptions {
    /// Worker threads of the rayon pool (≥ 1).
    pub threads: usize,
    /// Show a progress bar (only if stderr is a terminal).
    pub progress: bool,
    /// Write a checkpoint every this many simulated seconds.
    pub checkpoint_every: Option<f64>,
    /// No progress bar and no messages.
    pub quiet: bool,
    /// Continue from `out_dir/checkpoint.bin` instead of starting afresh.
    pub resume: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            threads: 2,
            progress: true,
            checkpoint_every: None,
            quiet: false,
            resume: false,
        }
    }
}

/// What `summary.json` holds.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct RunSummary {
    /// Case name.
    pub case: String,
    /// All particles (boundary + fluid).
    pub particles: usize,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Boundary particles.
    pub boundary_particles: usize,
    /// Steps (of this session, if resumed).
    pub steps: u64,
    /// Simulated time reached \[s\].
    pub simulated_seconds: f64,
    /// Wall-clock time of this session \[s\].
    pub wall_seconds: f64,
    /// particles × steps / wall seconds.
    pub particle_steps_per_second: f64,
    /// Threads used.
    pub threads: usize,
    /// Relative change of the fluid mass (particle masses are constant: 0 unless particles are
    /// lost).
    pub mass_error: f64,
    /// Lowest fluid density seen at a step end [kg/m³].
    pub rho_min: f64,
    /// Highest fluid density seen at a step end [kg/m³].
    pub rho_max: f64,
    /// dp \[m\], h \[m\], c0 [m/s].
    pub dp: f64,
    /// Smoothing length \[m\].
    pub h: f64,
    /// Sound speed [m/s].
    pub c0: f64,
    /// The vegetation hook's report, per patch.
    pub vegetation: Vec<super::vegetation::PatchReport>,
}

/// Why a run stopped.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The simulation became invalid.
    #[error(
        "run stopped at t = {t:.6} s: particle {particle} at (x = {x:.4}, z = {z:.4}) m: {cause}"
    )]
    Unstable {
        /// Time \[s\].
        t: f64,
        /// Particle (original index).
        particle: u32,
        /// x \[m\].
        x: f64,
        /// z \[m\].
        z: f64,
        /// Cause.
        cause: String,
    },
    /// The piston signal could not be built.
    #[error("wavemaker: {0}")]
    Paddle(String),
    /// Files.
    #[error("{context}: {source}")]
    Io {
        /// What was being written.
        context: String,
        /// Error.
        source: std::io::Error,
    },
    /// Checkpoint.
    #[error(transparent)]
    Checkpoint(#[from] CheckpointError),
    /// Anything else (bad options, thread pool, figures).
    #[error("{0}")]
    Other(String),
}

impl From<Blowup> for RunError {
    fn from(b: Blowup) -> Self {
        RunError::Unstable {
            t: b.t,
            particle: b.particle,
            x: b.x,
            z: b.z,
            cause: b.cause,
        }
    }
}

fn io_err(context: impl Into<String>) -> impl FnOnce(std::io::Error) -> RunError {
    let context = context.into();
    move |source| RunError::Io { context, source }
}

/// The built-in case text of the standard throughput case (10 m × 0.5 m, damping 7–10 m) with `dp` substituted.
pub const BENCH_CASE: &str = r#"
name = "bench"
[flume]
length = 10.0
depth = 0.5
damping = { x_start = 7.0, x_end = 10.0 }
[particles]
dp = DP
[numerics]
boundary = "dbc"
coefh = 1.0
coefsound = 20.0
cfl = 0.2
viscosity = 0.01
diffusion = "fourtakas"
delta = 0.1
shifting = 0.0
diffusion_surface = 0.0
[wavemaker]
kind = "irregular"
order = 2
spectrum = "jonswap"
hs = 0.05
tp = 1.5
gamma = 3.3
f_min = 0.33
f_max = 2.0
components = 100
seed = 1
ramp = 1.5
[[gauges]]
name = "g2"
x = 2.0
[[gauges]]
name = "g4"
x = 4.0
[output]
gauge_interval = 0.02
[run]
duration = 2.0
"#;

/// The standard throughput case at spacing `dp` (10 m flume, 0.5 m depth, JONSWAP Hs 0.05 m,
/// Tp 1.5 s, damping 7–10 m, 2 s).
pub fn bench_case(dp: f64) -> Result<Case, String> {
    let text = BENCH_CASE.replace("DP", &format!("{dp:?}"));
    let file = CaseFile::from_toml(&text).map_err(|e| e.to_string())?;
    file.validate("bench").map_err(|e| e.to_string())
}

/// The validation-numerics throughput case (`meadow bench --preset validation`): what the
/// validation runs cost per particle-step. The numerics of `validation/regular_generation`
/// (mDBC walls with free slip, coefh 2.0, Fourtakas diffusion, coefsound 10); second-order
/// regular waves H 0.06 m, T 2 s in 0.4 m of water at h/dp 12 (regular_generation's first run)
/// on a 14 m flume with damping from 10 m: about 8,000 particles. `DP` is replaced by the
/// spacing.
pub const VALIDATION_BENCH_CASE: &str = r#"
name = "bench_validation"
[flume]
length = 14.0
depth = 0.4
damping = { x_start = 10.0 }
[particles]
dp = DP
[numerics]
coefsound = 10.0
boundary = "mdbc"
slip = "free-slip"
coefh = 2.0
[wavemaker]
kind = "regular"
order = 2
height = 0.06
period = 2.0
ramp = 1.0
[[gauges]]
name = "c2"
x = 2.0
[[gauges]]
name = "c4"
x = 4.0
[output]
gauge_interval = 0.02
[run]
duration = 2.0
"#;

/// The spacing of [`VALIDATION_BENCH_CASE`] (h/dp = 12) \[m\].
pub const VALIDATION_BENCH_DP: f64 = 0.4 / 12.0;

/// The validation-numerics throughput case at spacing `dp` ([`VALIDATION_BENCH_CASE`]).
pub fn validation_bench_case(dp: f64) -> Result<Case, String> {
    let text = VALIDATION_BENCH_CASE.replace("DP", &format!("{dp:?}"));
    let file = CaseFile::from_toml(&text).map_err(|e| e.to_string())?;
    file.validate("bench_validation").map_err(|e| e.to_string())
}

/// Build the simulation of a case (particles, piston signal, vegetation hook).
pub fn simulation_for(case: &Case) -> Result<Simulation, RunError> {
    let depth = case.flume.local_depth(0.0);
    let paddle = Paddle::new(&case.wavemaker, depth, case.run.duration)
        .map_err(|e| RunError::Paddle(e.to_string()))?;
    // Largest backward excursion of the piston over the run (sampled every 5 ms).
    let n = (case.run.duration / 0.005).ceil() as usize + 1;
    let back = (0..n)
        .map(|i| -paddle.position(i as f64 * 0.005))
        .fold(0.0, f64::max);
    // Active absorption: the probe position (default clear of the piston's kernel) and the
    // target there, checked before the layout (which leaves room for the correction stroke).
    let absorption = match &case.wavemaker.absorption {
        None => None,
        Some(a) => {
            let h = case.numerics.coefh * std::f64::consts::SQRT_2 * case.particles.dp;
            let min_x = 2.0 * h + paddle.max_stroke().0;
            let x = a.gauge_x.unwrap_or(min_x + 2.0 * case.particles.dp);
            if a.gauge_x.is_some() && (x < min_x || x >= case.flume.length) {
                return Err(RunError::Paddle(format!(
                    "wavemaker.absorption.gauge_x = {x} m: must be at least {min_x:.4} m (the kernel support 2h plus the largest stroke max|X|, so that the probe does not see the piston) and inside the flume (< {} m)",
                    case.flume.length
                )));
            }
            Some((a.clone(), x, paddle.target(x)))
        }
    };
    let back = back
        + absorption
            .as_ref()
            .map_or(0.0, |(a, _, _)| a.max_correction);
    let mut sim = Simulation::new(
        &case.flume,
        case.particles.dp,
        case.particles.boundary_layers,
        &case.numerics,
        FluidRegion::BelowSwl,
        Some(paddle),
        back,
    );
    if let Some((a, x, target)) = absorption {
        sim.absorber = Some(crate::sph::integrator::Absorber {
            gauge_x: x,
            bed_z: case.flume.bed_z(x),
            depth: case.flume.depth,
            gain: (crate::G / case.flume.local_depth(0.0)).sqrt(),
            start: a.start,
            engage: a.engage,
            drift_time: a.drift_time,
            mean_time: a.mean_time,
            max_correction: a.max_correction,
            target,
            second_order: case.wavemaker.order == 2,
            state: Default::default(),
        });
    }
    if !case.vegetation.is_empty() {
        let flume = case.flume.clone();
        sim.vegetation = Some(
            VegetationDrag::new(&case.vegetation, move |x| flume.bed_z(x)).with_particle_size(
                if case.numerics.canopy_cells {
                    case.particles.dp
                } else {
                    0.0
                },
            ),
        );
    }
    Ok(sim)
}

struct Outputs<'a> {
    case: &'a Case,
    dir: &'a Path,
    gauges: std::fs::File,
    d: Driver,
}

impl Outputs<'_> {
    fn row(&mut self, t: f64, v: &[f64]) -> Result<(), RunError> {
        let mut line = format!("{t}");
        for x in v {
            line.push(',');
            line.push_str(&format!("{x}"));
        }
        line.push('\n');
        self.gauges
            .write_all(line.as_bytes())
            .map_err(io_err("gauges.csv"))?;
        self.gauges.flush().map_err(io_err("gauges.csv"))?;
        self.d.gauge_bytes += line.len() as u64;
        Ok(())
    }

    fn snapshots(&mut self, sim: &Simulation) -> Result<(), RunError> {
        let t = sim.clock.t;
        let eps = 1e-9;
        if let Some(iv) = self.case.output.vtu_interval {
            if t + eps >= self.d.next_vtu as f64 * iv {
                let dir = self.dir.join("vtu");
                std::fs::create_dir_all(&dir).map_err(io_err("vtu/"))?;
                let name = format!("snap_{:05}.vtu", self.d.next_vtu);
                let p = &sim.p;
                let pres: Vec<f64> = p.rho.iter().map(|&r| sim.par.eos.pressure(r)).collect();
                let kind: Vec<u8> = (0..p.len()).map(|i| u8::from(i >= p.nb)).collect();
                let snap = crate::io::vtu::Snapshot {
                    x: &p.x,
                    z: &p.z,
                    u: &p.u,
                    w: &p.w,
                    rho: &p.rho,
                    p: &pres,
                    kind: &kind,
                };
                crate::io::vtu::write_vtu(&dir.join(&name), &snap).map_err(io_err(name.clone()))?;
                self.d.vtu_files.push((t, format!("vtu/{name}")));
                crate::io::vtu::write_pvd(&self.dir.join("snapshots.pvd"), &self.d.vtu_files)
                    .map_err(io_err("snapshots.pvd"))?;
                self.d.next_vtu += 1;
            }
        }
        if let Some(iv) = self.case.output.png_interval {
            if t + eps >= self.d.next_png as f64 * iv {
                let dir = self.dir.join("png");
                std::fs::create_dir_all(&dir).map_err(io_err("png/"))?;
                let p = &sim.p;
                let kind: Vec<u8> = (0..p.len()).map(|i| u8::from(i >= p.nb)).collect();
                let path = dir.join(format!("snap_{:05}.png", self.d.next_png));
                let canopies = canopy_outlines(self.case);
                let frame = crate::plot::snapshot::Frame {
                    t,
                    dp: sim.par.dp,
                    x: &p.x,
                    z: &p.z,
                    u: &p.u,
                    kind: &kind,
                    canopies: &canopies,
                    crop: self.case.output.png_x,
                };
                crate::plot::snapshot::draw(&path, &frame)
                    .map_err(|e| RunError::Other(format!("png snapshot: {e}")))?;
                self.d.next_png += 1;
            }
        }
        Ok(())
    }
}

/// Run `case`, writing into `out_dir` (created if needed): `gauges.csv`, `summary.json`,
/// `vtu/` + `snapshots.pvd`, `png/`, and `checkpoint.bin` when asked. On a stop condition the
/// gauges written so far are kept and the error names time, particle, position and cause.
pub fn run_case(case: &Case, out_dir: &Path, opts: &RunOptions) -> Result<RunSummary, RunError> {
    if opts.threads == 0 {
        return Err(RunError::Other("threads = 0: must be ≥ 1".into()));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads)
        .build()
        .map_err(|e| RunError::Other(format!("thread pool: {e}")))?;
    pool.install(|| run_in_pool(case, out_dir, opts))
}

fn run_in_pool(case: &Case, out_dir: &Path, opts: &RunOptions) -> Result<RunSummary, RunError> {
    std::fs::create_dir_all(out_dir).map_err(io_err(out_dir.display().to_string()))?;
    let mut sim = simulation_for(case)?;
    let flume = &case.flume;
    let interval = case.output.gauge_interval;
    let duration = case.run.duration;
    let eps = 1e-9 * interval;
    let gpath = out_dir.join("gauges.csv");
    let ckpath = out_dir.join("checkpoint.bin");
    let mass0 = sim.fluid_mass();
    let mut out = if opts.resume {
        let ck = checkpoint::read(&ckpath)?;
        sim.restore(ck.particles, ck.clock);
        if let (Some(a), Some(st)) = (&mut sim.absorber, ck.absorber) {
            a.state = st;
        }
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .open(&gpath)
            .map_err(io_err("gauges.csv"))?;
        f.set_len(ck.driver.gauge_bytes)
            .map_err(io_err("gauges.csv"))?;
        f.seek(std::io::SeekFrom::End(0))
            .map_err(io_err("gauges.csv"))?;
        Outputs {
            case,
            dir: out_dir,
            gauges: f,
            d: ck.driver,
        }
    } else {
        let f = std::fs::File::create(&gpath).map_err(io_err("gauges.csv"))?;
        let mut o = Outputs {
            case,
            dir: out_dir,
            gauges: f,
            d: Driver {
                rho_min: f64::MAX,
                rho_max: f64::MIN,
                next_checkpoint: 1,
                ..Default::default()
            },
        };
        let mut header = String::from("time");
        for c in gauges::columns(&case.gauges) {
            header.push(',');
            header.push_str(&c);
        }
        header.push('\n');
        o.gauges
            .write_all(header.as_bytes())
            .map_err(io_err("gauges.csv"))?;
        o.d.gauge_bytes = header.len() as u64;
        let g0 = gauges::sample(&sim, flume, &case.gauges);
        o.row(0.0, &g0)?;
        o.d.next_out = 1;
        o.snapshots(&sim)?;
        o
    };
    let show = opts.progress && !opts.quiet && std::io::IsTerminal::is_terminal(&std::io::stderr());
    let bar = if show {
        let b = indicatif::ProgressBar::new((duration * 1000.0).round() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} t = {msg} ETA {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    let start = Instant::now();
    let steps0 = sim.clock.step;
    let nb = sim.p.nb;
    let result: Result<(), RunError> = (|| {
        loop {
            let finished = sim.clock.t >= duration - eps;
            let dt = if finished { 0.0 } else { sim.prepare() };
            if finished {
                sim.refresh_cells();
            }
            let t = sim.clock.t;
            let mut current = None;
            if let Some((tp, gp)) = out.d.pending.take() {
                let g = gauges::sample(&sim, flume, &case.gauges);
                loop {
                    let tk = out.d.next_out as f64 * interval;
                    if tk > t + eps || tk > duration + eps {
                        break;
                    }
                    let s = if t > tp { (tk - tp) / (t - tp) } else { 1.0 };
                    let row: Vec<f64> = gp.iter().zip(&g).map(|(a, b)| a + s * (b - a)).collect();
                    out.row(tk, &row)?;
                    out.d.next_out += 1;
                }
                current = Some(g);
            }
            if finished {
                break;
            }
            let tk = out.d.next_out as f64 * interval;
            if tk <= t + dt + eps && tk <= duration + eps {
                let g = current.unwrap_or_else(|| gauges::sample(&sim, flume, &case.gauges));
                out.d.pending = Some((t, g));
            }
            sim.advance()?;
            for &r in &sim.p.rho[nb..] {
                out.d.rho_min = out.d.rho_min.min(r);
                out.d.rho_max = out.d.rho_max.max(r);
            }
            out.snapshots(&sim)?;
            if let Some(every) = opts.checkpoint_every {
                if sim.clock.t + eps >= out.d.next_checkpoint as f64 * every {
                    out.d.next_checkpoint = (sim.clock.t / every).floor() as u64 + 1;
                    let ck = Checkpoint {
                        particles: sim.p.clone(),
                        clock: sim.clock.clone(),
                        driver: out.d.clone(),
                        absorber: sim.absorber.as_ref().map(|a| a.state),
                    };
                    checkpoint::write(&ckpath, &ck)?;
                }
            }
            if show {
                let el = start.elapsed().as_secs_f64().max(1e-9);
                bar.set_position((sim.clock.t * 1000.0) as u64);
                bar.set_message(format!(
                    "{:.3} s, {:.0} steps/s",
                    sim.clock.t,
                    (sim.clock.step - steps0) as f64 / el
                ));
            }
        }
        Ok(())
    })();
    bar.finish_and_clear();
    result?;
    let wall = start.elapsed().as_secs_f64();
    let steps = sim.clock.step - steps0;
    let summary = RunSummary {
        case: case.name.clone(),
        particles: sim.len(),
        fluid_particles: sim.p.nf(),
        boundary_particles: sim.p.nb,
        steps,
        simulated_seconds: sim.clock.t,
        wall_seconds: wall,
        particle_steps_per_second: sim.len() as f64 * steps as f64 / wall.max(1e-12),
        threads: rayon::current_num_threads(),
        mass_error: (sim.fluid_mass() - mass0) / mass0,
        rho_min: out.d.rho_min,
        rho_max: out.d.rho_max,
        dp: sim.par.dp,
        h: sim.par.h,
        c0: sim.par.eos.c0,
        vegetation: sim
            .vegetation
            .as_ref()
            .map(|v| v.report())
            .unwrap_or_default(),
    };
    let json =
        serde_json::to_string_pretty(&summary).map_err(|e| RunError::Other(e.to_string()))?;
    std::fs::write(out_dir.join("summary.json"), json).map_err(io_err("summary.json"))?;
    Ok(summary)
}

/// The canopy outlines of a case's patches for the PNG snapshots: the bed under each patch
/// (its end points and the bed vertices between them) and the canopy top at the rest height
/// above it; the drag height too where an effective height differs from it.
pub fn canopy_outlines(case: &crate::case::Case) -> Vec<crate::plot::snapshot::CanopyOutline> {
    case.vegetation
        .iter()
        .map(|p| {
            let mut xs = vec![p.x_start];
            xs.extend(
                case.flume
                    .bed
                    .iter()
                    .map(|v| v.0)
                    .filter(|&x| x > p.x_start && x < p.x_end),
            );
            xs.push(p.x_end);
            let line = |dz: f64| -> Vec<(f64, f64)> {
                xs.iter().map(|&x| (x, case.flume.bed_z(x) + dz)).collect()
            };
            crate::plot::snapshot::CanopyOutline {
                bed: line(0.0),
                top: line(p.height),
                drag_top: ((p.drag_height - p.height).abs() > 1e-9).then(|| line(p.drag_height)),
            }
        })
        .collect()
}
