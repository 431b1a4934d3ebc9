//! The run driver: a case end to end ([`run_case`]) — build the solver and the wavemaker's
//! controller ([`setup`]), step to the duration, sample the gauges at the output times
//! ([`gauges`]), write `gauges.csv` (flushed as it goes) and the VTU/PVD and PNG snapshots
//! ([`outputs`]), checkpoints ([`checkpoint`]), and `summary.json` ([`RunSummary`], with the wall
//! time of each stage of the loop).
//!
//! One step of the loop, at the step boundary `tⁿ`:
//!
//! 1. `prepare` — [`Simulation::prepare`]: sort, forces on state `n`, the time step;
//! 2. `absorption` — with `[wavemaker.absorption]`: the SWL elevation at the controller's probe on
//!    state `n` in, the piston's correction velocity for the step out
//!    ([`crate::wavemaker::Absorber`], [`Simulation::correct_piston`]);
//! 3. `gauges` — the rows whose output times fall in the step that ends at `tⁿ`, interpolated
//!    between the sample held at its start and one on state `n`; the sample on state `n` held if
//!    an output time falls in the coming step ([`gauges::GaugeClock`]);
//! 4. `advance` — [`Simulation::advance`] to `tⁿ⁺¹`, the stop checks (the solver's, and the
//!    absorption's stroke limit), the density extremes;
//! 5. `snapshots`, `checkpoints` — those due at `tⁿ⁺¹`.
//!
//! The gauges read the particles through a read-only view ([`crate::sph::view::View`]); the
//! solver calls neither the gauges nor the driver.
pub mod bench;
pub mod checkpoint;
pub mod gauges;
pub mod outputs;
pub mod setup;

pub use bench::{
    bench_case, validation_bench_case, BENCH_CASE, VALIDATION_BENCH_CASE, VALIDATION_BENCH_DP,
};
pub use setup::simulation_for;

use crate::case::Case;
use crate::io::checkpoint::CheckpointError;
use crate::sph::integrator::{Blowup, Simulation};
use crate::sph::particles::PISTON;
use crate::wavemaker::Absorber;
use checkpoint::{Checkpoint, DriverState};
use outputs::GaugeCsv;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::time::Instant;

/// How to run a case.
#[derive(Debug, Clone)]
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
    /// Drive this bar (a line of the caller's `indicatif::MultiProgress`, e.g. `meadow
    /// validate`'s) instead of a bar of the run's own; the caller draws or hides it.
    pub bar: Option<indicatif::ProgressBar>,
    /// Name the run by this label in progress lines: when no bar is drawn (stderr is not a
    /// terminal, or the caller's bar is hidden), a line `label: t = … of … s, …, ETA …` is
    /// written to stderr at every tenth of the duration — for logs of long runs.
    pub label: Option<String>,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            threads: 2,
            progress: true,
            checkpoint_every: None,
            quiet: false,
            resume: false,
            bar: None,
            label: None,
        }
    }
}

/// Wall-clock seconds of each stage of the step loop (module doc), of this session; their sum
/// is `wall_seconds` less the progress bar and the loop's own bookkeeping.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct StageSeconds {
    /// Sort, forces on state `n` and the time step.
    pub prepare: f64,
    /// The absorption probe and controller.
    pub absorption: f64,
    /// Gauge samples and `gauges.csv` rows.
    pub gauges: f64,
    /// Predictor, forces at `n+½`, corrector, stop checks and density extremes.
    pub advance: f64,
    /// VTU/PVD and PNG snapshots.
    pub snapshots: f64,
    /// Checkpoints.
    pub checkpoints: f64,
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
    /// Wall-clock time of the step loop of this session \[s\].
    pub wall_seconds: f64,
    /// particles × steps / wall seconds.
    pub particle_steps_per_second: f64,
    /// Wall-clock time of each stage of the loop \[s\] (zeros when read from a `summary.json`
    /// without it).
    #[serde(default)]
    pub stage_seconds: StageSeconds,
    /// Threads used.
    pub threads: usize,
    /// Relative change of the fluid mass (particle masses are constant: 0 unless particles are
    /// lost).
    pub mass_error: f64,
    /// Lowest fluid density seen at a step end [kg/m³].
    pub rho_min: f64,
    /// Highest fluid density seen at a step end [kg/m³].
    pub rho_max: f64,
    /// Particle spacing \[m\].
    pub dp: f64,
    /// Smoothing length \[m\].
    pub h: f64,
    /// Sound speed [m/s].
    pub c0: f64,
    /// The vegetation hook's report, per patch.
    pub vegetation: Vec<crate::sph::vegetation::PatchReport>,
    /// The numerics the run used: the case's `[numerics]` with this build's defaults filled in
    /// (absent from summaries written before they were recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub numerics: Option<crate::case::flume::Numerics>,
    /// The gauges the run recorded, with the kind this build resolved for each (absent from
    /// summaries written before they were recorded, when a gauge without `kind` was the SWL
    /// `elevation` gauge).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gauges: Option<Vec<crate::case::gauges::GaugeRecord>>,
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
    /// The piston signal or the absorption controller could not be built.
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

pub(crate) fn io_err(context: impl Into<String>) -> impl FnOnce(std::io::Error) -> RunError {
    let context = context.into();
    move |source| RunError::Io { context, source }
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
    let (mut sim, absorber) = setup::build(case)?;
    let mass0 = sim.fluid_mass();
    let mut driver = if opts.resume {
        Driver::resume(case, out_dir, opts, &mut sim, absorber)?
    } else {
        Driver::start(case, out_dir, opts, &sim, absorber)?
    };
    let progress = Progress::new(opts, case.run.duration, &sim);
    let start = Instant::now();
    let steps0 = sim.clock.step;
    let result = driver.steps(&mut sim, &progress);
    progress.bar.finish_and_clear();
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
        stage_seconds: driver.seconds,
        threads: rayon::current_num_threads(),
        mass_error: (sim.fluid_mass() - mass0) / mass0,
        rho_min: driver.state.rho_min,
        rho_max: driver.state.rho_max,
        dp: sim.par.dp,
        h: sim.par.h,
        c0: sim.par.eos.c0,
        vegetation: sim
            .vegetation
            .as_ref()
            .map(|v| v.report())
            .unwrap_or_default(),
        numerics: Some(case.numerics.clone()),
        gauges: Some(crate::case::gauges::records(&case.gauges)),
    };
    let json =
        serde_json::to_string_pretty(&summary).map_err(|e| RunError::Other(e.to_string()))?;
    std::fs::write(out_dir.join("summary.json"), json).map_err(io_err("summary.json"))?;
    Ok(summary)
}

/// A run's progress: a bar with the simulated time, the throughput and the ETA — the caller's
/// ([`RunOptions::bar`]) or the run's own (only if asked for and stderr is a terminal) — and,
/// when no bar is drawn and the run has a label, a line at every tenth of the duration.
struct Progress {
    bar: indicatif::ProgressBar,
    show: bool,
    /// The label of the lines, when they are written.
    lines: Option<String>,
    duration: f64,
    /// Simulated time and step at the start of this session.
    t0: f64,
    step0: u64,
    /// The next tenth of the duration at which a line is due.
    next_tenth: std::cell::Cell<u32>,
    start: Instant,
    particles: usize,
}

/// The bar's style: simulated time, throughput, ETA (`{prefix}` holds a caller's label).
pub fn bar_style() -> indicatif::ProgressStyle {
    indicatif::ProgressStyle::with_template("{prefix}{bar:32} {msg} ETA {eta}")
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
}

impl Progress {
    fn new(opts: &RunOptions, duration: f64, sim: &Simulation) -> Self {
        let own =
            opts.progress && !opts.quiet && std::io::IsTerminal::is_terminal(&std::io::stderr());
        let bar = match (&opts.bar, own) {
            (Some(b), _) => b.clone(),
            (None, true) => indicatif::ProgressBar::new(0),
            (None, false) => indicatif::ProgressBar::hidden(),
        };
        let show = !bar.is_hidden();
        if show {
            bar.set_style(bar_style());
            bar.set_length((duration * 1000.0).round() as u64);
            bar.set_position((sim.clock.t * 1000.0) as u64);
            bar.reset_eta();
        }
        let (t0, tenth) = (
            sim.clock.t,
            (10.0 * sim.clock.t / duration.max(1e-12)) as u32,
        );
        Self {
            bar,
            show,
            lines: if show { None } else { opts.label.clone() },
            duration,
            t0,
            step0: sim.clock.step,
            next_tenth: std::cell::Cell::new(tenth + 1),
            start: Instant::now(),
            particles: sim.len(),
        }
    }

    /// Show the simulated time, the throughput since the start of this session and the ETA:
    /// on the bar at every step, as a line when the next tenth of the duration is reached.
    fn update(&self, sim: &Simulation) {
        let tenth = self.next_tenth.get();
        let line_due = self.lines.is_some()
            && tenth < 10
            && sim.clock.t >= self.duration * f64::from(tenth) / 10.0;
        if !self.show && !line_due {
            return;
        }
        let el = self.start.elapsed().as_secs_f64().max(1e-9);
        let rate = (sim.clock.step - self.step0) as f64 * self.particles as f64 / el;
        if self.show {
            self.bar.set_position((sim.clock.t * 1000.0) as u64);
            self.bar.set_message(format!(
                "t = {:.2} of {:.1} s, {:.2} M particle-steps/s,",
                sim.clock.t,
                self.duration,
                rate / 1e6
            ));
        } else if let Some(label) = &self.lines {
            self.next_tenth
                .set((10.0 * sim.clock.t / self.duration) as u32 + 1);
            let done = (sim.clock.t - self.t0).max(1e-12);
            let eta = el / done * (self.duration - sim.clock.t).max(0.0);
            eprintln!(
                "{label}: t = {:.1} of {:.1} s, {:.2} M particle-steps/s, ETA {}",
                sim.clock.t,
                self.duration,
                rate / 1e6,
                minutes_seconds(eta)
            );
        }
    }
}

/// `seconds` as `1 h 02 min`, `4 min 05 s` or `12 s`.
pub fn minutes_seconds(seconds: f64) -> String {
    let s = seconds.max(0.0).round() as u64;
    match (s / 3600, s % 3600 / 60, s % 60) {
        (0, 0, s) => format!("{s} s"),
        (0, m, s) => format!("{m} min {s:02} s"),
        (h, m, _) => format!("{h} h {m:02} min"),
    }
}

/// Seconds since `t0`, added to `total`.
fn add_since(total: &mut f64, t0: Instant) {
    *total += t0.elapsed().as_secs_f64();
}

/// The run in progress: the case, where its outputs go, the gauge file, the driver's position,
/// the absorption controller and the stage timers.
struct Driver<'a> {
    case: &'a Case,
    dir: &'a Path,
    checkpoint_every: Option<f64>,
    csv: GaugeCsv,
    state: DriverState,
    absorber: Option<Absorber>,
    seconds: StageSeconds,
}

impl<'a> Driver<'a> {
    /// A fresh run: the header and the row at t = 0 of `gauges.csv`, the snapshots at t = 0.
    fn start(
        case: &'a Case,
        dir: &'a Path,
        opts: &RunOptions,
        sim: &Simulation,
        absorber: Option<Absorber>,
    ) -> Result<Self, RunError> {
        checkpoint::MadeWith::of(case)
            .write(dir)
            .map_err(io_err(checkpoint::MADE_WITH_FILE))?;
        let columns = gauges::columns(&case.gauges);
        let mut csv = GaugeCsv::create(&dir.join("gauges.csv"), &columns)?;
        let mut state = DriverState::default();
        csv.row(0.0, &gauges::sample(&sim.view(), &case.flume, &case.gauges))?;
        state.gauges.next_out = 1;
        state
            .snapshots
            .write_due(case, dir, sim.clock.t, &sim.p, &sim.par)?;
        Ok(Self {
            case,
            dir,
            checkpoint_every: opts.checkpoint_every,
            csv,
            state,
            absorber,
            seconds: StageSeconds::default(),
        })
    }

    /// A run continued from `dir/checkpoint.bin`: the particles, clock, piston correction and
    /// controller state restored, `gauges.csv` cut back to what the checkpoint had written.
    fn resume(
        case: &'a Case,
        dir: &'a Path,
        opts: &RunOptions,
        sim: &mut Simulation,
        mut absorber: Option<Absorber>,
    ) -> Result<Self, RunError> {
        if checkpoint::MadeWith::of(case).matches_record(dir) == Some(false) {
            return Err(RunError::Other(format!(
                "{}: the run was started with other numerics, vegetation or gauge kinds than this build \
                 resolves from the case ({} in that folder); run it again without --resume",
                dir.join(checkpoint::FILE).display(),
                checkpoint::MADE_WITH_FILE
            )));
        }
        let ck: Checkpoint = crate::io::checkpoint::read(&dir.join(checkpoint::FILE))?;
        sim.restore(ck.particles, ck.clock);
        if let (Some(a), Some((correction, state))) = (&mut absorber, ck.absorber) {
            sim.piston_correction = Some(correction);
            a.state = state;
        }
        let csv = GaugeCsv::resume(&dir.join("gauges.csv"), ck.driver.gauge_bytes)?;
        Ok(Self {
            case,
            dir,
            checkpoint_every: opts.checkpoint_every,
            csv,
            state: ck.driver,
            absorber,
            seconds: StageSeconds::default(),
        })
    }

    /// Step to the case's duration (module doc), the last rows written on the final state.
    fn steps(&mut self, sim: &mut Simulation, progress: &Progress) -> Result<(), RunError> {
        let duration = self.case.run.duration;
        let eps = 1e-9 * self.case.output.gauge_interval;
        loop {
            let finished = sim.clock.t >= duration - eps;
            let dt = if finished {
                sim.refresh_cells();
                0.0
            } else {
                self.prepare(sim)
            };
            let now = self.rows(sim)?;
            if finished {
                return Ok(());
            }
            self.hold(sim, dt, now);
            self.advance(sim)?;
            let t0 = Instant::now();
            self.state
                .snapshots
                .write_due(self.case, self.dir, sim.clock.t, &sim.p, &sim.par)?;
            add_since(&mut self.seconds.snapshots, t0);
            self.checkpoint(sim, eps)?;
            progress.update(sim);
        }
    }

    /// Stages 1–2: the solver's prepare, then the absorption controller's correction for the
    /// step. Returns dt.
    fn prepare(&mut self, sim: &mut Simulation) -> f64 {
        let t0 = Instant::now();
        let dt = sim.prepare();
        add_since(&mut self.seconds.prepare, t0);
        if let Some(a) = &mut self.absorber {
            let t0 = Instant::now();
            let p = a.probe;
            let eta = crate::sph::gauges::elevation_with(&sim.view(), p.x, p.bed_z, p.depth);
            let stroke = sim.piston_correction.map_or(0.0, |c| c.offset);
            let du = a.correction(sim.clock.t, dt, eta, stroke);
            sim.correct_piston(du);
            add_since(&mut self.seconds.absorption, t0);
        }
        dt
    }

    /// The rows due at this step boundary, if a sample is pending; returns the sample taken on
    /// the present state, if one was.
    fn rows(&mut self, sim: &Simulation) -> Result<Option<Vec<f64>>, RunError> {
        if self.state.gauges.pending.is_none() {
            return Ok(None);
        }
        let t0 = Instant::now();
        let (case, t) = (self.case, sim.clock.t);
        let now = gauges::sample(&sim.view(), &case.flume, &case.gauges);
        let (interval, duration) = (case.output.gauge_interval, case.run.duration);
        let eps = 1e-9 * interval;
        for (tk, row) in self.state.gauges.rows(t, &now, interval, duration, eps) {
            self.csv.row(tk, &row)?;
        }
        add_since(&mut self.seconds.gauges, t0);
        Ok(Some(now))
    }

    /// Hold the present state's sample (`now`, or one taken here) if an output time falls in
    /// the coming step `[t, t + dt]`.
    fn hold(&mut self, sim: &Simulation, dt: f64, now: Option<Vec<f64>>) {
        let (case, t) = (self.case, sim.clock.t);
        let (interval, duration) = (case.output.gauge_interval, case.run.duration);
        let eps = 1e-9 * interval;
        if self.state.gauges.due_within(t, dt, interval, duration, eps) {
            let t0 = Instant::now();
            let g = now.unwrap_or_else(|| gauges::sample(&sim.view(), &case.flume, &case.gauges));
            self.state.gauges.hold(t, g);
            add_since(&mut self.seconds.gauges, t0);
        }
    }

    /// Stage 4: the solver's advance; the stop conditions (the absorption's stroke limit first,
    /// then the solver's); the fluid's density extremes.
    fn advance(&mut self, sim: &mut Simulation) -> Result<(), RunError> {
        let t0 = Instant::now();
        let stepped = sim.advance();
        if let Some(a) = &self.absorber {
            let stroke = sim.piston_correction.map_or(0.0, |c| c.offset);
            a.check_stroke(stroke)
                .map_err(|cause| piston_stopped(sim, cause))?;
        }
        stepped?;
        for &r in &sim.p.rho[sim.p.nb..] {
            self.state.rho_min = self.state.rho_min.min(r);
            self.state.rho_max = self.state.rho_max.max(r);
        }
        add_since(&mut self.seconds.advance, t0);
        Ok(())
    }

    /// A checkpoint, if one is due at the present time (`eps`: the tolerance on times \[s\]).
    fn checkpoint(&mut self, sim: &Simulation, eps: f64) -> Result<(), RunError> {
        let Some(every) = self.checkpoint_every else {
            return Ok(());
        };
        if sim.clock.t + eps < self.state.next_checkpoint as f64 * every {
            return Ok(());
        }
        let t0 = Instant::now();
        self.state.next_checkpoint = (sim.clock.t / every).floor() as u64 + 1;
        self.state.gauge_bytes = self.csv.bytes;
        let ck = Checkpoint {
            particles: sim.p.clone(),
            clock: sim.clock.clone(),
            driver: self.state.clone(),
            absorber: self
                .absorber
                .as_ref()
                .map(|a| (sim.piston_correction.unwrap_or_default(), a.state)),
        };
        crate::io::checkpoint::write(&self.dir.join(checkpoint::FILE), &ck)?;
        add_since(&mut self.seconds.checkpoints, t0);
        Ok(())
    }
}

/// The stop of a run by the absorption controller, named at the piston's first particle.
fn piston_stopped(sim: &Simulation, cause: String) -> RunError {
    let p = &sim.p;
    let i = (0..p.nb).find(|&i| p.kind[i] == PISTON).unwrap_or(0);
    RunError::Unstable {
        t: sim.clock.t,
        particle: p.id[i],
        x: p.x[i],
        z: p.z[i],
        cause,
    }
}

#[cfg(test)]
mod tests {
    use super::minutes_seconds;

    #[test]
    fn durations_read_as_hours_minutes_seconds() {
        assert_eq!(minutes_seconds(12.4), "12 s");
        assert_eq!(minutes_seconds(245.0), "4 min 05 s");
        assert_eq!(minutes_seconds(3725.0), "1 h 02 min");
        assert_eq!(minutes_seconds(-3.0), "0 s");
    }
}
