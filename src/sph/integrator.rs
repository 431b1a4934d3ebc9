//! The solver state and the time step: symplectic position-Verlet predictor–corrector as
//! DualSPHysics (Domínguez et al. 2022, §2.4; Leimkuhler & Matthews 2015), with the variable time
//! step of Monaghan & Kos (1999) and dynamic boundary particles (Crespo et al. 2007).
//!
//! One step, as named stages (see [`Simulation::prepare`] and [`Simulation::advance`]):
//!
//! 1. `sort` — counting-sort both groups by cell (before every force evaluation);
//! 2. `forces(n)` — pressures from the EOS, then one gather pass per particle (pressure,
//!    viscosity, continuity, density diffusion; fluid also gets gravity);
//! 3. `dt` — `dt = CFL · min(dt_f, dt_cv)`, `dt_f = min_a √(h/|f_a|)`,
//!    `dt_cv = h / (max(c0, 10 v_max) + max_ab |h v_ab·r_ab/(r_ab² + η²)|)` (Monaghan & Kos 1999, as
//!    DualSPHysics computes it);
//! 4. predictor: `r^{n+½} = r^n + dt/2 v^n`, `v^{n+½} = v^n + dt/2 a^n`,
//!    `ρ^{n+½} = ρ^n + dt/2 Dρ^n`; the piston moves to `X(t + dt/2)`;
//! 5. `forces(n+½)`;
//! 6. corrector: `v^{n+1} = v^n + dt a^{n+½}`; then the velocity-only operators act on `v^{n+1}`:
//!    the damping zone (Altomare et al. 2017) and the vegetation hook; then
//!    `r^{n+1} = r^{n+½} + dt/2 v^{n+1}`; `ρ^{n+1} = ρ^n (2 − ε)/(2 + ε)`,
//!    `ε = −(Dρ^{n+½}/ρ^{n+½}) dt`; the piston moves to `X(t + dt)`.
//!
//! With a piston correction ([`PistonCorrection`]: active absorption, whose controller
//! [`crate::wavemaker::Absorber`] the run driver asks between [`Simulation::prepare`] and
//! [`Simulation::advance`], from an SWL probe on state `n`) the correction velocity `ΔU` is held
//! over the step: the piston's positions in stages 4 and 6 are `X(t) + X_c + ΔU (t − tⁿ)`, its
//! velocity `Ẋ(t) + ΔU`, and the correction stroke `X_c` takes in `ΔU dt` at the step's end.
//!
//! **Vegetation hook placement.** The drag is a velocity-only operator integrated implicitly
//! (`u ← u/(1 + dt·½Cd a|u|)`), i.e. an operator split applied once per full step. Placing it on
//! `v^{n+1}` right after the corrector's kick and before the final drift keeps the
//! position-Verlet structure (drift–kick–drift): the drag is part of the kick, and the final drift
//! `r^{n+1} = r^{n+½} + dt/2 v^{n+1}` carries the damped velocity, so positions and velocities stay
//! consistent; the positions it sees are the midpoint `r^{n+½}`, at which the kick's forces were
//! evaluated. The damping zone is applied at the same point for the same reason.
//!
//! Boundary particles: density from the continuity equation over fluid neighbours, pressure from
//! the EOS, density clamped to `≥ ρ0` (as DualSPHysics, to keep fluid from being absorbed),
//! positions prescribed (fixed, or the piston).
//!
//! Reproducibility: each particle's sums run over its neighbours in index order (gather; no
//! atomics), and the only reductions (min dt, max velocity) are min/max, which are exact and
//! order-independent; so 1 and 2 threads give the same bits.
use super::boundary::cloned_density;
use super::eos::Tait;
use super::gather::{
    gather_columns, velocity_sums, Consts, Fields, FluidAcc, FluidFluid, FluidOut, FluidWall,
    Ghost, GhostAcc, Pair, WallAcc, WallFluid,
};
use super::kernel::Wendland;
use super::neighbours::{permute_range, sort_by_cell, Grid};
use super::particles::{layout, FluidRegion, Particles, PISTON};
use super::single::{self, Fields32};
use super::terms;
use super::vegetation::VegetationDrag;
use super::view::View;
use crate::case::flume::{
    BoundaryModel, Damping, Diffusion, Flume, Numerics, PairPrecision, Slip, ViscosityForm,
};
use crate::wavemaker::Paddle;
use crate::G;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Derived constants of the scheme.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Particle spacing \[m\].
    pub dp: f64,
    /// Smoothing length h = coefh √2 dp \[m\].
    pub h: f64,
    /// Particle mass ρ0 dp² [kg/m].
    pub mass: f64,
    /// The kernel.
    pub kernel: Wendland,
    /// The equation of state (c0 = coefsound √(g·depth)).
    pub eos: Tait,
    /// CFL number.
    pub cfl: f64,
    /// α·c0·h of the artificial viscosity.
    pub alpha_c0_h: f64,
    /// η² = 0.01 h².
    pub eta2: f64,
    /// 2 δ h c0 of the density diffusion (0 if none).
    pub diff_k: f64,
    /// Whether the hydrostatic part is subtracted (Fourtakas).
    pub fourtakas: bool,
    /// Whether the linear part is subtracted by renormalised gradients (Antuono).
    pub antuono: bool,
    /// The viscosity's reconstructed form ([`terms::viscosity`]); absent in records made
    /// before it existed.
    #[serde(default)]
    pub recon: bool,
    /// Kernel-gradient correction of the pressure and continuity terms (CCSPH).
    pub ccsph: bool,
    /// Below this determinant of the correction tensor a particle is left uncorrected.
    pub ccsph_min_det: f64,
    /// The pair terms in `f32` ([`super::single`]); absent in checkpoints of `f64` runs made
    /// before it existed.
    #[serde(default)]
    pub single: bool,
    /// ρ0 g / c0²: the hydrostatic density difference per metre of height (see
    /// [`terms::diffusion`]).
    pub rhoh_per_m: f64,
    /// Still-water level used for the hydrostatic density \[m\].
    pub swl: f64,
    /// Accepted density range [kg/m³] (DualSPHysics' RhopOut limits 700–1300 for ρ0 = 1000).
    pub rho_bounds: (f64, f64),
    /// Wall model.
    pub boundary: BoundaryModel,
    /// Wall slip (mDBC).
    pub slip: Slip,
    /// Particle shifting coefficient A ([`terms::shifting`]; 0: off).
    pub shifting: f64,
    /// Its free-surface threshold.
    pub shifting_surface: f64,
    /// The free-surface threshold of density diffusion (0: everywhere).
    pub diffusion_surface: f64,
    /// The density deviation from ρ0 beyond which a surface-band particle keeps its diffusion
    /// ([`terms::diffusion::surface_weight`]): `2 ρ0 g (2h) / c0²`.
    pub diffusion_guard: f64,
}

impl Params {
    /// Constants for spacing `dp`, depth (for c0) `depth` and the numerics.
    pub fn new(dp: f64, depth: f64, num: &Numerics) -> Self {
        let h = num.smoothing_length(dp);
        let c0 = num.coefsound * (G * depth).sqrt();
        let eos = Tait::new(num.rho0, c0);
        let diff_k = match num.diffusion {
            Diffusion::None => 0.0,
            _ => 2.0 * num.delta * h * c0,
        };
        Self {
            dp,
            h,
            mass: num.rho0 * dp * dp,
            kernel: Wendland::new(h),
            eos,
            cfl: num.cfl,
            alpha_c0_h: num.viscosity * c0 * h,
            eta2: 0.01 * h * h,
            diff_k,
            fourtakas: num.diffusion == Diffusion::Fourtakas,
            antuono: num.diffusion == Diffusion::Antuono,
            recon: num.viscosity_form == ViscosityForm::Reconstructed,
            ccsph: num.ccsph_min_det.is_some(),
            ccsph_min_det: num.ccsph_min_det.unwrap_or(0.65),
            single: num.pair_precision == PairPrecision::F32,
            rhoh_per_m: if num.diffusion == Diffusion::Fourtakas {
                num.rho0 * G / (c0 * c0)
            } else {
                0.0
            },
            swl: depth,
            rho_bounds: (0.7 * num.rho0, 1.3 * num.rho0),
            boundary: num.boundary,
            slip: num.slip,
            shifting: num.shifting,
            shifting_surface: num.shifting_surface,
            diffusion_surface: num.diffusion_surface,
            diffusion_guard: 2.0 * num.rho0 * G * 2.0 * h / (c0 * c0),
        }
    }

    /// Hydrostatic density at height `z` below the still-water level (inverse EOS of
    /// `ρ0 g (swl − z)`).
    pub fn rho_hydrostatic(&self, z: f64) -> f64 {
        self.eos.density(self.eos.rho0 * G * (self.swl - z))
    }
}

/// The integrator state that a checkpoint must hold besides the particles.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Clock {
    /// Simulated time \[s\].
    pub t: f64,
    /// Steps done.
    pub step: u64,
    /// The last time step \[s\].
    pub dt: f64,
}

/// Particles per rayon work item (load balance vs. overhead).
const CHUNK: usize = 128;

/// Minimum items per rayon task in the element-wise loops.
const MIN_LEN: usize = 2048;

/// `out[i] = f(first + i)` for every `i`, in parallel chunks of [`CHUNK`] (each entry depends only
/// on its own index: the same bits on any number of threads).
fn par_fill<T: Send>(out: &mut [T], first: usize, f: impl Fn(usize) -> T + Sync) {
    out.par_chunks_mut(CHUNK)
        .enumerate()
        .for_each(|(c, chunk)| {
            for (j, o) in chunk.iter_mut().enumerate() {
                *o = f(first + c * CHUNK + j);
            }
        });
}

/// A correction of the piston's motion on top of the paddle signal `X(t)` (active absorption:
/// [`crate::wavemaker::absorption`]). Over the step that starts at `t_n` the piston stands at
/// `X(t) + offset + du (t − t_n)` and moves at `Ẋ(t) + du`; at the step's end `offset` takes in
/// `du dt` and `du` returns to 0 until [`Simulation::correct_piston`] sets it again (checkpointed).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PistonCorrection {
    /// Accumulated correction stroke `X_c` at the step start \[m\].
    pub offset: f64,
    /// Correction velocity `ΔU` over the current step [m/s].
    pub du: f64,
    /// Start time of the step `du` belongs to \[s\].
    pub t_n: f64,
}

/// The physical and numerical cause of a stopped run.
#[derive(Debug, Clone, PartialEq)]
pub struct Blowup {
    /// Simulated time \[s\].
    pub t: f64,
    /// Original particle index.
    pub particle: u32,
    /// Position \[m\].
    pub x: f64,
    /// Position \[m\].
    pub z: f64,
    /// What went wrong.
    pub cause: String,
}

/// The stages of a step that [`StageTimes`] times.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// The counting sort by cell and the permutation of the arrays.
    Sort,
    /// The mDBC wall states (ghost-node interpolation) or the DBC wall velocities.
    Walls,
    /// The EOS pressures and inverse densities.
    Pressures,
    /// The CCSPH correction tensors and Antuono's density gradients.
    Tensors,
    /// The fluid particles' gather pass.
    FluidForces,
    /// The DBC wall particles' density rates and the added mass.
    WallRates,
    /// The time step (a serial reduction).
    TimeStep,
    /// The predictor, kick (damping, vegetation), drift and piston updates.
    Update,
    /// The stop conditions.
    Check,
}

/// Wall-clock seconds spent in each stage of the steps since the timers were switched on
/// ([`Simulation::time_stages`]), the counterpart of DualSPHysics' `-svtimers` report. For
/// profiling only: the timers read the clock around each stage and change no result.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct StageTimes {
    /// [`Stage::Sort`] \[s\].
    pub sort: f64,
    /// [`Stage::Walls`] \[s\].
    pub walls: f64,
    /// [`Stage::Pressures`] \[s\].
    pub pressures: f64,
    /// [`Stage::Tensors`] \[s\].
    pub tensors: f64,
    /// [`Stage::FluidForces`] \[s\].
    pub fluid_forces: f64,
    /// [`Stage::WallRates`] \[s\].
    pub wall_rates: f64,
    /// [`Stage::TimeStep`] \[s\].
    pub time_step: f64,
    /// [`Stage::Update`] \[s\].
    pub update: f64,
    /// [`Stage::Check`] \[s\].
    pub check: f64,
}

impl StageTimes {
    /// The entry of `stage`.
    fn slot(&mut self, stage: Stage) -> &mut f64 {
        match stage {
            Stage::Sort => &mut self.sort,
            Stage::Walls => &mut self.walls,
            Stage::Pressures => &mut self.pressures,
            Stage::Tensors => &mut self.tensors,
            Stage::FluidForces => &mut self.fluid_forces,
            Stage::WallRates => &mut self.wall_rates,
            Stage::TimeStep => &mut self.time_step,
            Stage::Update => &mut self.update,
            Stage::Check => &mut self.check,
        }
    }

    /// The stages with their names, in step order.
    pub fn named(&self) -> [(&'static str, f64); 9] {
        [
            ("sort", self.sort),
            ("walls", self.walls),
            ("pressures", self.pressures),
            ("tensors", self.tensors),
            ("fluid forces", self.fluid_forces),
            ("wall rates", self.wall_rates),
            ("time step", self.time_step),
            ("update", self.update),
            ("check", self.check),
        ]
    }

    /// The sum over the stages \[s\].
    pub fn total(&self) -> f64 {
        self.named().iter().map(|(_, t)| t).sum()
    }
}

/// The `f32` copies of the fields the single-precision pair terms read ([`super::single`]),
/// remade from the `f64` state before each gather that reads them.
#[derive(Default)]
struct Narrow {
    u: Vec<f32>,
    w: Vec<f32>,
    rho: Vec<f32>,
    irho: Vec<f32>,
    pres: Vec<f32>,
    vu: Vec<f32>,
    vw: Vec<f32>,
    /// The velocity gradients' symmetric parts (reconstructed viscosity; zero on the
    /// boundary), else empty.
    s: [Vec<f32>; 3],
}

/// `dst[i] = src[i]` rounded to `f32` (element-wise, in parallel).
fn narrow_into(dst: &mut Vec<f32>, src: &[f64]) {
    dst.resize(src.len(), 0.0);
    (&mut dst[..], src)
        .into_par_iter()
        .with_min_len(MIN_LEN)
        .for_each(|(d, &s)| *d = s as f32);
}

impl Narrow {
    /// The state the ghost nodes read (velocity, density).
    fn state(&mut self, p: &Particles) {
        narrow_into(&mut self.u, &p.u);
        narrow_into(&mut self.w, &p.w);
        narrow_into(&mut self.rho, &p.rho);
    }

    /// Everything the force pass reads: the state after the walls' (their mDBC density), the
    /// pressures and inverse densities, the walls' viscous velocities.
    fn all(&mut self, p: &Particles, pres: &[f64], irho: &[f64], vu: &[f64], vw: &[f64]) {
        self.state(p);
        narrow_into(&mut self.pres, pres);
        narrow_into(&mut self.irho, irho);
        narrow_into(&mut self.vu, vu);
        narrow_into(&mut self.vw, vw);
    }

    /// The fields over the positions `x`, `z`.
    fn fields<'a>(&'a self, x: &'a [f64], z: &'a [f64]) -> Fields32<'a> {
        Fields32 {
            x,
            z,
            u: &self.u,
            w: &self.w,
            rho: &self.rho,
            irho: &self.irho,
            pres: &self.pres,
            s: [&self.s[0], &self.s[1], &self.s[2]],
        }
    }
}

/// A running simulation: particles, constants, grid and scratch.
pub struct Simulation {
    /// Particle arrays.
    pub p: Particles,
    /// Constants.
    pub par: Params,
    /// The grid of cells (2h).
    pub grid: Grid,
    /// Time and step.
    pub clock: Clock,
    /// The piston signal (None: the piston stays still).
    pub paddle: Option<Paddle>,
    /// The damping zone.
    pub damping: Option<Damping>,
    /// The vegetation drag (None: no vegetation).
    pub vegetation: Option<VegetationDrag>,
    /// The correction of the piston's motion (None: the paddle signal alone).
    pub piston_correction: Option<PistonCorrection>,
    /// Whether the cell list is that of the present positions (a sort since they last moved):
    /// the condition of [`Simulation::view`].
    cells_current: bool,
    // Pre-step state of the symplectic scheme.
    u0: Vec<f64>,
    w0: Vec<f64>,
    rho0: Vec<f64>,
    // Per-particle pressure and inverse density.
    pres: Vec<f64>,
    inv_rho: Vec<f64>,
    // The boundary velocity the viscous term sees (the wall's, or free-slip mirrored).
    vu: Vec<f64>,
    vw: Vec<f64>,
    ghost_out: Vec<(f64, f64, f64)>,
    // The `f32` copies the single-precision pair terms read ([`super::single`]).
    narrow: Narrow,
    /// The piston's acceleration at the last [`Simulation::piston`] time [m/s²] (mDBC pressure
    /// cloning on the piston's particles).
    piston_ax: f64,
    // Renormalised density gradients of the fluid (Antuono diffusion).
    grad: Vec<(f64, f64)>,
    // Kernel-gradient correction tensors of the fluid (CCSPH), (xx, xz, zz).
    kgc: Vec<[f64; 3]>,
    // Symmetric parts of the fluid's renormalised velocity gradients (reconstructed viscosity),
    // the columns xx, xz, zz.
    vgrad: [Vec<f64>; 3],
    // Forces.
    fout: Vec<FluidOut>,
    bdrho: Vec<f64>,
    // Cell starts of the two groups.
    start_b: Vec<u32>,
    start_f: Vec<u32>,
    // Scratch.
    key: Vec<u32>,
    perm: Vec<u32>,
    sf: Vec<Vec<f64>>,
    su: Vec<u32>,
    s8: Vec<u8>,
    dt_pending: f64,
    // Stage timers (None: not timed).
    timers: Option<StageTimes>,
}

impl Simulation {
    /// Build the initial state of a flume: layout, hydrostatic densities, grid. `back` is the
    /// largest backward piston excursion to allow for \[m\].
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        flume: &Flume,
        dp: f64,
        layers: usize,
        num: &Numerics,
        region: FluidRegion,
        paddle: Option<Paddle>,
        back: f64,
    ) -> Self {
        let swl = match region {
            FluidRegion::BelowSwl => flume.depth,
            FluidRegion::Box { z_max, .. } => z_max,
        };
        let par = Params::new(dp, swl, num);
        let mut p = layout(flume, dp, layers, region, back + 2.0 * par.h);
        for i in 0..p.len() {
            p.rho[i] = par.rho_hydrostatic(p.z[i].min(swl));
        }
        let (mut xmin, mut xmax, mut zmin) = (f64::MAX, f64::MIN, f64::MAX);
        for i in 0..p.len() {
            xmin = xmin.min(p.x[i]);
            xmax = xmax.max(p.x[i]);
            zmin = zmin.min(p.z[i]);
        }
        let m = 2.0 * par.h;
        let zmax =
            flume.bed.iter().map(|b| b.1).fold(0.0, f64::max) + 2.0 * flume.wall_height.max(swl);
        let grid = Grid::new(xmin - m, xmax + m, zmin - m, zmax, 2.0 * par.h);
        let n = p.len();
        let mut sim = Self {
            p,
            par,
            grid,
            clock: Clock {
                t: 0.0,
                step: 0,
                dt: 0.0,
            },
            paddle,
            damping: flume.damping.clone(),
            vegetation: None,
            piston_correction: None,
            cells_current: false,
            u0: vec![0.0; n],
            w0: vec![0.0; n],
            rho0: vec![0.0; n],
            pres: vec![0.0; n],
            inv_rho: vec![0.0; n],
            vu: Vec::new(),
            vw: Vec::new(),
            ghost_out: Vec::new(),
            narrow: Narrow::default(),
            piston_ax: 0.0,
            grad: Vec::new(),
            kgc: Vec::new(),
            vgrad: Default::default(),
            fout: Vec::new(),
            bdrho: Vec::new(),
            start_b: Vec::new(),
            start_f: Vec::new(),
            key: Vec::new(),
            perm: Vec::new(),
            sf: Vec::new(),
            su: Vec::new(),
            s8: Vec::new(),
            dt_pending: 0.0,
            timers: None,
        };
        sim.sort(true);
        sim.cells_current = true;
        sim
    }

    /// Replace the particle state and clock (resume from a checkpoint).
    pub fn restore(&mut self, p: Particles, clock: Clock) {
        self.p = p;
        self.clock = clock;
        // As the step that ended at `clock.t` left it (`Simulation::piston`).
        self.piston_ax = self.piston_acceleration(self.clock.t);
        self.sort(true);
        self.cells_current = true;
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.p.len()
    }

    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.p.is_empty()
    }

    /// Switch the stage timers on (from zero) or off.
    pub fn time_stages(&mut self, on: bool) {
        self.timers = on.then(StageTimes::default);
    }

    /// The stage times since [`Simulation::time_stages`] switched them on.
    pub fn stage_times(&self) -> Option<StageTimes> {
        self.timers
    }

    /// Run `f` as `stage`, timed when the timers are on.
    #[inline]
    fn timed<R>(&mut self, stage: Stage, f: impl FnOnce(&mut Self) -> R) -> R {
        if self.timers.is_none() {
            return f(self);
        }
        let start = std::time::Instant::now();
        let r = f(self);
        let dt = start.elapsed().as_secs_f64();
        if let Some(t) = &mut self.timers {
            *t.slot(stage) += dt;
        }
        r
    }

    /// A read-only view of the state for gauges ([`super::gauges`]). The cell list must be that
    /// of the present positions: after [`Simulation::prepare`] or [`Simulation::refresh_cells`],
    /// not after [`Simulation::advance`] (which moves the particles past the last sort); panics
    /// otherwise.
    pub fn view(&self) -> View<'_> {
        assert!(
            self.cells_current,
            "Simulation::view on a stale cell list: call prepare or refresh_cells first"
        );
        View {
            p: &self.p,
            par: &self.par,
            grid: &self.grid,
            fluid_starts: &self.start_f,
            vegetation: self.vegetation.as_ref(),
        }
    }

    /// Sort both groups by cell (stable counting sort), permuting every per-particle array
    /// (`with_pre`: also the pre-step arrays used by the corrector). Done before every force
    /// evaluation, as DualSPHysics re-divides cells at both stages of the symplectic step; when
    /// nothing changed cell the permutation is the identity and nothing is copied.
    fn sort(&mut self, with_pre: bool) {
        let nb = self.p.nb;
        let g = self.grid;
        // Boundary group.
        for group in 0..2 {
            let (lo, hi) = if group == 0 {
                (0, nb)
            } else {
                (nb, self.p.len())
            };
            let mut start = std::mem::take(if group == 0 {
                &mut self.start_b
            } else {
                &mut self.start_f
            });
            sort_by_cell(
                &g,
                &self.p.x[lo..hi],
                &self.p.z[lo..hi],
                &mut self.key,
                &mut self.perm,
                &mut start,
            );
            let identity = self.perm.iter().enumerate().all(|(i, &p)| p as usize == i);
            if !identity {
                let perm = &self.perm;
                let p = &mut self.p;
                let mut columns: Vec<&mut [f64]> = vec![
                    &mut p.x[lo..hi],
                    &mut p.z[lo..hi],
                    &mut p.u[lo..hi],
                    &mut p.w[lo..hi],
                    &mut p.rho[lo..hi],
                    &mut p.xrest[lo..hi],
                    &mut p.gdx[lo..hi],
                    &mut p.gdz[lo..hi],
                ];
                if with_pre {
                    columns.push(&mut self.u0[lo..hi]);
                    columns.push(&mut self.w0[lo..hi]);
                    columns.push(&mut self.rho0[lo..hi]);
                }
                // The fluid's velocity gradients (reconstructed viscosity) follow their
                // particles: the corrector's force evaluation reuses the predictor's.
                if group == 1 && self.vgrad[0].len() == hi - lo {
                    for col in self.vgrad.iter_mut() {
                        columns.push(&mut col[..]);
                    }
                }
                if self.sf.len() < columns.len() {
                    self.sf.resize_with(columns.len(), Vec::new);
                }
                let (su, s8) = (&mut self.su, &mut self.s8);
                let (id, kind) = (&mut p.id[lo..hi], &mut p.kind[lo..hi]);
                // Each array is permuted on its own (a copy: the same bits on any number of
                // threads), the arrays in parallel.
                rayon::join(
                    || {
                        columns
                            .into_par_iter()
                            .zip(self.sf.par_iter_mut())
                            .for_each(|(v, scratch)| permute_range(v, perm, scratch));
                    },
                    || {
                        permute_range(id, perm, su);
                        permute_range(kind, perm, s8);
                    },
                );
            }
            if group == 0 {
                self.start_b = start;
            } else {
                self.start_f = start;
            }
        }
    }

    /// Pressure (EOS) and inverse density of every particle (element-wise, in parallel).
    fn pressures(&mut self) {
        let eos = self.par.eos;
        (&mut self.pres[..], &mut self.inv_rho[..], &self.p.rho[..])
            .into_par_iter()
            .with_min_len(MIN_LEN)
            .for_each(|(p, ir, &r)| {
                *p = eos.pressure(r);
                *ir = 1.0 / r;
            });
    }

    /// One force evaluation: fills `fout` (fluid) and `bdrho` (boundary, DBC), after the stages
    /// they read (mDBC wall states, pressures, CCSPH tensors, Antuono's gradients; with the
    /// reconstructed viscosity the velocity gradients when `gradients`, else those of the
    /// step's first evaluation, sorted with their particles: half a step old at the corrector).
    fn forces(&mut self, gradients: bool) {
        self.timed(Stage::Walls, Self::walls);
        self.timed(Stage::Pressures, Self::pressures);
        self.timed(Stage::Tensors, |s| {
            if s.par.ccsph {
                s.correction_tensors();
            }
            if s.par.antuono {
                s.density_gradients();
            }
            if s.par.recon && !s.par.single && gradients {
                s.velocity_gradients();
            }
        });
        if self.par.single {
            self.timed(Stage::Pressures, |s| {
                s.narrow.all(&s.p, &s.pres, &s.inv_rho, &s.vu, &s.vw)
            });
            if self.par.recon {
                self.timed(Stage::Tensors, |s| {
                    if gradients {
                        s.velocity_gradients();
                    } else {
                        s.narrow_gradients();
                    }
                });
            }
        }
        let (nb, n) = (self.p.nb, self.p.len());
        let mut fout = std::mem::take(&mut self.fout);
        fout.resize(n - nb, FluidOut::default());
        self.timed(Stage::FluidForces, |s| s.fluid_forces(&mut fout));
        self.fout = fout;
        self.timed(Stage::WallRates, |s| {
            if s.par.boundary == BoundaryModel::Dbc {
                let mut bdrho = std::mem::take(&mut s.bdrho);
                bdrho.resize(nb, 0.0);
                s.wall_density_rates(&mut bdrho);
                s.bdrho = bdrho;
            }
            s.added_mass();
        });
    }

    /// The per-particle fields the gathers read.
    fn fields(&self) -> Fields<'_> {
        Fields {
            x: &self.p.x,
            z: &self.p.z,
            u: &self.p.u,
            w: &self.p.w,
            rho: &self.p.rho,
            pres: &self.pres,
            irho: &self.inv_rho,
        }
    }

    /// The constants of the pair terms.
    fn consts(&self) -> Consts {
        let par = &self.par;
        Consts {
            k: par.kernel,
            m: par.mass,
            cv: 2.0 * par.alpha_c0_h * par.mass,
            km: par.diff_k * par.mass,
            eta2: par.eta2,
            rhoh_per_m: par.rhoh_per_m,
            shift: par.shifting > 0.0 || par.diffusion_surface > 0.0,
            surf: par.diffusion_surface > 0.0,
            recon: par.recon,
        }
    }

    /// The forces on every fluid particle (`out[a − nb]`): each gathers
    /// ([`gather_columns`]) over the three contiguous column ranges of its neighbour cells,
    /// boundary group then fluid group per column, in index order; then the diffusion's
    /// free-surface band weight.
    fn fluid_forces(&self, out: &mut [FluidOut]) {
        let (par, grid, nb) = (self.par, self.grid, self.p.nb);
        let (f, c) = (self.fields(), self.consts());
        let (kgc, grad): (&[[f64; 3]], &[(f64, f64)]) = (
            if par.ccsph { &self.kgc } else { &[] },
            if par.antuono { &self.grad } else { &[] },
        );
        let vgrad: [&[f64]; 3] = if par.recon {
            [&self.vgrad[0], &self.vgrad[1], &self.vgrad[2]]
        } else {
            [&[]; 3]
        };
        let ff = FluidFluid {
            f,
            c,
            nb,
            kgc,
            grad,
            vgrad,
        };
        let fw = FluidWall {
            f,
            c,
            vu: &self.vu,
            vw: &self.vw,
            ccsph: par.ccsph,
        };
        let (sb, sf) = (&self.start_b, &self.start_f);
        let f32s = self.narrow.fields(f.x, f.z);
        let (vu32, vw32) = (&self.narrow.vu[..], &self.narrow.vw[..]);
        par_fill(out, nb, |a| {
            let ka = kgc.get(a - nb).copied().unwrap_or([1.0, 0.0, 1.0]);
            let ga = grad.get(a - nb).copied().unwrap_or((0.0, 0.0));
            let mut acc = FluidAcc::new(&f, &c, a, ka, ga);
            if par.recon {
                acc.sa = vgrad.map(|v| v[a - nb]);
            }
            let (ranges, nr) = grid.ranges(f.x[a], f.z[a]);
            let cols = ranges.map(|(lo, hi)| {
                (
                    sb[lo] as usize..sb[hi + 1] as usize,
                    nb + sf[lo] as usize..nb + sf[hi + 1] as usize,
                )
            });
            let mut o = if par.single {
                single::fluid_best(&f32s, &c, &acc, vu32, vw32, &cols[..nr])
            } else {
                gather_columns(&fw, &ff, &mut acc, &cols[..nr]);
                acc.o
            };
            if c.surf {
                let dev = f.rho[a] - par.eos.rho0;
                o.drho += terms::diffusion::surface_weight(
                    o.divr,
                    par.diffusion_surface,
                    dev,
                    par.diffusion_guard,
                ) * o.ddif;
            }
            o
        });
    }

    /// The density rate of every dynamic boundary particle (DBC) over its fluid neighbours.
    fn wall_density_rates(&self, out: &mut [f64]) {
        let (grid, nb, sf) = (self.grid, self.p.nb, &self.start_f);
        let (f, c) = (self.fields(), self.consts());
        let wf = WallFluid { f, c };
        let (single, f32s) = (self.par.single, self.narrow.fields(f.x, f.z));
        par_fill(out, 0, |a| {
            let (ranges, nr) = grid.ranges(f.x[a], f.z[a]);
            if single {
                let r = ranges.map(|(lo, hi)| nb + sf[lo] as usize..nb + sf[hi + 1] as usize);
                let (pos, vel) = ((f.x[a], f.z[a]), (f.u[a], f.w[a]));
                return single::wall_best(&f32s, &c.k, pos, vel, c.m * f.rho[a], &r[..nr]);
            }
            let mut acc = WallAcc::new(&f, &c, a);
            for &(lo, hi) in &ranges[..nr] {
                wf.gather(&mut acc, nb + sf[lo] as usize..nb + sf[hi + 1] as usize);
            }
            acc.drho
        });
    }

    /// Divide the fluid's accelerations inside a canopy by its added-mass factors (the Morison
    /// inertia of [`super::vegetation`]).
    fn added_mass(&mut self) {
        let Some(v) = self.vegetation.as_ref().filter(|v| v.has_inertia()) else {
            return;
        };
        let nb = self.p.nb;
        let (x, z) = (&self.p.x[nb..], &self.p.z[nb..]);
        (x, z, &mut self.fout[..])
            .into_par_iter()
            .with_min_len(MIN_LEN)
            .for_each(|(x, z, o)| {
                let (fx, fz) = v.inertia_factors(*x, *z);
                o.ax /= fx;
                o.az /= fz;
            });
    }

    /// The walls' state for a force evaluation: with mDBC each boundary particle's density
    /// extrapolated from the fluid at its ghost node ([`super::boundary`]), and the velocity the
    /// viscous term sees in it (`vu`, `vw`): the wall's own, or its free-slip mirror.
    fn walls(&mut self) {
        let nb = self.p.nb;
        self.vu.resize(nb, 0.0);
        self.vw.resize(nb, 0.0);
        if self.par.boundary != BoundaryModel::Mdbc {
            self.vu.copy_from_slice(&self.p.u[..nb]);
            self.vw.copy_from_slice(&self.p.w[..nb]);
            return;
        }
        let par = self.par;
        if par.single {
            self.narrow.state(&self.p);
        }
        let grid = self.grid;
        let rho_ref = par.eos.rho0;
        let free_slip = par.slip == Slip::FreeSlip;
        let p = &self.p;
        let (x, z, u, w, rho) = (&p.x, &p.z, &p.u, &p.w, &p.rho);
        let (gdx, gdz, kind) = (&p.gdx, &p.gdz, &p.kind);
        let piston_ax = self.piston_ax;
        let sf = &self.start_f;
        let gp = Ghost {
            x,
            z,
            u,
            w,
            rho,
            k: par.kernel,
            m: par.mass,
        };
        let f32s = self.narrow.fields(x, z);
        let ghost = |b: usize| -> (f64, f64, f64) {
            let (gx, gz) = (x[b] + gdx[b], z[b] + gdz[b]);
            let (ranges, nr) = grid.ranges(gx, gz);
            let s = if par.single {
                let r = ranges.map(|(lo, hi)| nb + sf[lo] as usize..nb + sf[hi + 1] as usize);
                single::ghost_best(&f32s, &par.kernel, par.mass, gx, gz, &r[..nr])
            } else {
                let mut acc = GhostAcc::new(gx, gz);
                let cols =
                    ranges.map(|(lo, hi)| (0..0, nb + sf[lo] as usize..nb + sf[hi + 1] as usize));
                gather_columns(&gp, &gp, &mut acc, &cols[..nr]);
                acc.s
            };
            let ax = if kind[b] == PISTON { piston_ax } else { 0.0 };
            let rg = s.ghost_density(par.dp, rho_ref);
            let rb = cloned_density(rg, gdx[b], gdz[b], -ax, -G, rho_ref, par.eos.c0);
            let (vu, vw) = match (free_slip, s.velocity()) {
                (true, Some((ug, wg))) => {
                    super::boundary::free_slip(ug, wg, u[b], w[b], gdx[b], gdz[b])
                }
                _ => (u[b], w[b]),
            };
            (rb, vu, vw)
        };
        let mut out = std::mem::take(&mut self.ghost_out);
        out.resize(nb, (0.0, 0.0, 0.0));
        par_fill(&mut out, 0, ghost);
        for (b, &(r, vu, vw)) in out.iter().enumerate() {
            self.p.rho[b] = r;
            self.vu[b] = vu;
            self.vw[b] = vw;
        }
        self.ghost_out = out;
    }

    /// The kernel-gradient correction tensor of every fluid particle (CCSPH; Bonet & Lok 1999,
    /// eq. 38; in the pair-symmetric form of GPUSPH's CCSPH, Sodi et al. 2022):
    /// `M_a = −Σ_b F_ab V_b r_ab ⊗ r_ab` over fluid and wall neighbours (≈ I in a full support;
    /// `∇W = F r`), stored as (xx, xz, zz); the identity where det M_a < `ccsph_min_det` (a
    /// truncated support near the free surface, where the inverse would amplify noise).
    fn correction_tensors(&mut self) {
        let nb = self.p.nb;
        let n = self.p.len();
        let par = self.par;
        let grid = self.grid;
        let k = &par.kernel;
        let m = par.mass;
        let (x, z, irho) = (&self.p.x, &self.p.z, &self.inv_rho);
        let (sb, sf) = (&self.start_b, &self.start_f);
        let min_det = par.ccsph_min_det;
        let tensor = |a: usize| -> [f64; 3] {
            let (xa, za) = (x[a], z[a]);
            let (mut mxx, mut mxz, mut mzz) = (0.0, 0.0, 0.0);
            let (ranges, nr) = grid.ranges(xa, za);
            for &(lo, hi) in &ranges[..nr] {
                let b_range = sb[lo] as usize..sb[hi + 1] as usize;
                let f_range = nb + sf[lo] as usize..nb + sf[hi + 1] as usize;
                for j in b_range.chain(f_range) {
                    let (dx, dz) = (xa - x[j], za - z[j]);
                    let r2 = dx * dx + dz * dz;
                    if r2 >= k.support2 || r2 == 0.0 {
                        continue;
                    }
                    let fv = k.f(r2.sqrt()) * m * irho[j];
                    mxx -= fv * dx * dx;
                    mxz -= fv * dx * dz;
                    mzz -= fv * dz * dz;
                }
            }
            if mxx * mzz - mxz * mxz < min_det {
                [1.0, 0.0, 1.0]
            } else {
                [mxx, mxz, mzz]
            }
        };
        let mut kgc = std::mem::take(&mut self.kgc);
        kgc.resize(n - nb, [1.0, 0.0, 1.0]);
        par_fill(&mut kgc, nb, tensor);
        self.kgc = kgc;
    }

    /// The renormalised density gradient of every fluid particle over its fluid neighbours
    /// ([`terms::diffusion::antuono_pair`]); zero where the renormalisation matrix is singular
    /// (an isolated particle), which leaves the Molteni–Colagrossi term there.
    fn density_gradients(&mut self) {
        let nb = self.p.nb;
        let n = self.p.len();
        let par = self.par;
        let grid = self.grid;
        let k = &par.kernel;
        let m = par.mass;
        let (x, z, rho, irho) = (&self.p.x, &self.p.z, &self.p.rho, &self.inv_rho);
        let sf = &self.start_f;
        let gradient = |a: usize| -> (f64, f64) {
            let (xa, za, ra) = (x[a], z[a], rho[a]);
            // M = Σ r_ba ⊗ ∇_a W V_b = −Σ F V r_ab ⊗ r_ab (symmetric), g = Σ (ρ_b − ρ_a) ∇_a W V_b.
            let (mut mxx, mut mxz, mut mzz, mut gx, mut gz) = (0.0, 0.0, 0.0, 0.0, 0.0);
            let (ranges, nr) = grid.ranges(xa, za);
            for &(lo, hi) in &ranges[..nr] {
                for j in nb + sf[lo] as usize..nb + sf[hi + 1] as usize {
                    let (dx, dz) = (xa - x[j], za - z[j]);
                    let r2 = dx * dx + dz * dz;
                    if r2 >= k.support2 || r2 == 0.0 {
                        continue;
                    }
                    let fv = k.f(r2.sqrt()) * m * irho[j];
                    mxx -= fv * dx * dx;
                    mxz -= fv * dx * dz;
                    mzz -= fv * dz * dz;
                    let d = (rho[j] - ra) * fv;
                    gx += d * dx;
                    gz += d * dz;
                }
            }
            let det = mxx * mzz - mxz * mxz;
            if det <= 1e-6 * (mxx + mzz) * (mxx + mzz) {
                return (0.0, 0.0);
            }
            ((mzz * gx - mxz * gz) / det, (mxx * gz - mxz * gx) / det)
        };
        let mut grad = std::mem::take(&mut self.grad);
        grad.resize(n - nb, (0.0, 0.0));
        par_fill(&mut grad, nb, gradient);
        self.grad = grad;
    }

    /// The symmetric part `S = ½(G + Gᵀ)` of every fluid particle's renormalised velocity
    /// gradient `G = g M⁻¹` over its fluid neighbours, `g = Σ_b V_b (v_b − v_a) ⊗ ∇_a W_ab`,
    /// `M = Σ_b V_b r_ba ⊗ ∇_a W_ab` (exact for a linear field), stored as (xx, xz, zz), for the
    /// reconstructed viscosity ([`terms::viscosity::reconstructed`]); zero where `M` is singular
    /// (an isolated particle), which leaves the plain term there.
    fn velocity_gradients(&mut self) {
        let nb = self.p.nb;
        let n = self.p.len();
        let par = self.par;
        let grid = self.grid;
        let k = &par.kernel;
        let m = par.mass;
        let f = self.fields();
        let sf = &self.start_f;
        let f32s = self.narrow.fields(f.x, f.z);
        let gradient = |a: usize| -> [f64; 3] {
            let (pos, vel) = ((f.x[a], f.z[a]), (f.u[a], f.w[a]));
            let (ranges, nr) = grid.ranges(pos.0, pos.1);
            let r = ranges.map(|(lo, hi)| nb + sf[lo] as usize..nb + sf[hi + 1] as usize);
            terms::viscosity::symmetric_gradient(if par.single {
                single::velocity_sums_best(&f32s, k, m, pos, vel, &r[..nr])
            } else {
                velocity_sums(&f, k, m, pos, vel, &r[..nr])
            })
        };
        let mut rows = Vec::new();
        rows.resize(n - nb, [0.0; 3]);
        par_fill(&mut rows, nb, gradient);
        for (c, col) in self.vgrad.iter_mut().enumerate() {
            col.clear();
            col.extend(rows.iter().map(|r| r[c]));
        }
        if par.single {
            self.narrow_gradients();
        }
    }

    /// The `f32` copies of the velocity gradients the single-precision pair terms read
    /// (indexed as the particles: zero on the boundary).
    fn narrow_gradients(&mut self) {
        let nb = self.p.nb;
        for (col, src) in self.narrow.s.iter_mut().zip(&self.vgrad) {
            col.clear();
            col.resize(nb, 0.0);
            col.extend(src.iter().map(|&v| v as f32));
        }
    }

    /// The time step from the current forces (Monaghan & Kos 1999, as DualSPHysics).
    fn time_step(&self) -> f64 {
        let h = self.par.h;
        let nb = self.p.nb;
        // Maxima over chunks, then over the chunks' maxima: `max` is exact and ignores NaN
        // either way, so the result does not depend on the split.
        let (fmax, visc, v2max) = self
            .fout
            .par_chunks(MIN_LEN)
            .zip(self.p.u[nb..].par_chunks(MIN_LEN))
            .zip(self.p.w[nb..].par_chunks(MIN_LEN))
            .map(|((o, u), w)| {
                let (mut fmax, mut visc, mut v2max): (f64, f64, f64) = (0.0, 0.0, 0.0);
                for ((o, &u), &w) in o.iter().zip(u).zip(w) {
                    fmax = fmax.max(o.ax * o.ax + o.az * o.az);
                    visc = visc.max(o.visc);
                    v2max = v2max.max(u * u + w * w);
                }
                (fmax, visc, v2max)
            })
            .reduce(
                || (0.0, 0.0, 0.0),
                |a, b| (a.0.max(b.0), a.1.max(b.1), a.2.max(b.2)),
            );
        let dt_f = if fmax > 0.0 {
            (h / fmax.sqrt()).sqrt()
        } else {
            f64::INFINITY
        };
        let cs = self.par.eos.c0.max(10.0 * v2max.sqrt());
        let dt_cv = h / (cs + h * visc);
        self.par.cfl * dt_f.min(dt_cv)
    }

    /// Stage 1–3 of a step: sort, forces at `t^n`, and the time step. The particle arrays then
    /// hold state `n`, sorted, so gauges may be evaluated on them. Returns `dt`.
    pub fn prepare(&mut self) -> f64 {
        self.timed(Stage::Sort, |s| s.sort(false));
        self.cells_current = true;
        self.forces(true);
        self.dt_pending = self.timed(Stage::TimeStep, |s| s.time_step());
        self.dt_pending
    }

    /// Set the piston's correction velocity `du` [m/s] for the coming step (after
    /// [`Simulation::prepare`], before [`Simulation::advance`]; see [`PistonCorrection`]).
    pub fn correct_piston(&mut self, du: f64) {
        let t = self.clock.t;
        let c = self.piston_correction.get_or_insert_with(Default::default);
        c.du = du;
        c.t_n = t;
    }

    /// Rebuild the cell list of the current state (sort), e.g. before sampling gauges on a state
    /// that [`Simulation::prepare`] has not seen.
    pub fn refresh_cells(&mut self) {
        self.sort(false);
        self.cells_current = true;
    }

    /// The piston's acceleration at `t` [m/s²]: a central difference of the paddle's exact
    /// velocity (the correction velocity of [`PistonCorrection`] is constant over a step and adds
    /// none); 0 without a paddle.
    fn piston_acceleration(&self, t: f64) -> f64 {
        const EPS: f64 = 1e-4;
        self.paddle.as_ref().map_or(0.0, |pd| {
            (pd.velocity(t + EPS) - pd.velocity(t - EPS)) / (2.0 * EPS)
        })
    }

    /// Piston position and velocity at time `t`.
    fn piston(&mut self, t: f64) {
        let (mut xp, mut vp) = match &self.paddle {
            Some(pd) => (pd.position(t), pd.velocity(t)),
            None => return,
        };
        self.piston_ax = self.piston_acceleration(t);
        if let Some(c) = &self.piston_correction {
            xp += c.offset + c.du * (t - c.t_n);
            vp += c.du;
        }
        for i in 0..self.p.nb {
            if self.p.kind[i] == PISTON {
                self.p.x[i] = self.p.xrest[i] + xp;
                self.p.u[i] = vp;
            }
        }
    }

    /// Stages 4–6 of a step (after [`Simulation::prepare`]): predictor, forces at `n+½`,
    /// corrector. Returns the first problem found (NaN, out of the grid, density out of bounds).
    pub fn advance(&mut self) -> Result<(), Blowup> {
        let dt = self.dt_pending;
        let half = 0.5 * dt;
        let t = self.clock.t;
        self.timed(Stage::Update, |s| {
            s.predict(half);
            s.piston(t + half);
        });
        // Forces at n+½ (the cell list is rebuilt on the moved particles).
        self.timed(Stage::Sort, |s| s.sort(true));
        self.forces(false);
        self.timed(Stage::Update, |s| {
            s.kick(dt);
            s.drift(dt);
            if let Some(c) = &mut s.piston_correction {
                c.offset += c.du * dt;
                c.t_n = t + dt;
                c.du = 0.0;
            }
            s.piston(t + dt);
        });
        self.clock.t = t + dt;
        self.clock.dt = dt;
        self.clock.step += 1;
        self.cells_current = false;
        self.timed(Stage::Check, |s| s.check())
    }

    /// Stage 4, the predictor over `half` = dt/2 (module doc), keeping the pre-step velocities
    /// and densities for the corrector. Element-wise, in parallel: each entry depends only on
    /// itself.
    fn predict(&mut self, half: f64) {
        let nb = self.p.nb;
        let rho_ref = self.par.eos.rho0;
        let n = self.p.len();
        self.u0.resize(n, 0.0);
        self.w0.resize(n, 0.0);
        self.rho0.resize(n, 0.0);
        let p = &mut self.p;
        self.u0[..nb].copy_from_slice(&p.u[..nb]);
        self.w0[..nb].copy_from_slice(&p.w[..nb]);
        self.rho0[..nb].copy_from_slice(&p.rho[..nb]);
        let (xs, zs) = (&mut p.x[nb..], &mut p.z[nb..]);
        let (us, ws, rs) = (&mut p.u[nb..], &mut p.w[nb..], &mut p.rho[nb..]);
        let (u0, w0, r0) = (&mut self.u0[nb..], &mut self.w0[nb..], &mut self.rho0[nb..]);
        ((xs, zs, us, ws, rs, &self.fout[..]), (u0, w0, r0))
            .into_par_iter()
            .with_min_len(MIN_LEN)
            .for_each(|((x, z, u, w, r, o), (u0, w0, r0))| {
                (*u0, *w0, *r0) = (*u, *w, *r);
                *x += half * *u;
                *z += half * *w;
                *u += half * o.ax;
                *w += half * o.az;
                *r += half * o.drho;
            });
        if self.par.boundary == BoundaryModel::Dbc {
            for i in 0..nb {
                p.rho[i] = (p.rho[i] + half * self.bdrho[i]).max(rho_ref);
            }
        }
    }

    /// The corrector's kick `v^{n+1} = v^n + dt a^{n+½}`, then the velocity-only operators on
    /// `v^{n+1}` at the midpoint positions `r^{n+½}`: the damping zone and the vegetation hook
    /// (module doc).
    fn kick(&mut self, dt: f64) {
        let nb = self.p.nb;
        let damping = self.damping.clone();
        let p = &mut self.p;
        let (xs, us, ws) = (&p.x[nb..], &mut p.u[nb..], &mut p.w[nb..]);
        (xs, us, ws, &self.u0[nb..], &self.w0[nb..], &self.fout[..])
            .into_par_iter()
            .with_min_len(MIN_LEN)
            .for_each(|(x, u, w, u0, w0, o)| {
                *u = u0 + dt * o.ax;
                *w = w0 + dt * o.az;
                if let Some(d) = &damping {
                    let f = terms::damping::factor(*x, d.x_start, d.x_end, d.coefficient, dt);
                    *u *= f;
                    *w *= f;
                }
            });
        if let Some(veg) = &self.vegetation {
            veg.apply(&p.x[nb..], &p.z[nb..], &mut p.u[nb..], &mut p.w[nb..], dt);
        }
    }

    /// The corrector's drift `r^{n+1} = r^{n+½} + dt/2 v^{n+1}` (plus the shifting displacement
    /// from the n+½ sums) and density `ρ^{n+1} = ρ^n (2 − ε)/(2 + ε)` (module doc).
    fn drift(&mut self, dt: f64) {
        let nb = self.p.nb;
        let half = 0.5 * dt;
        let rho_ref = self.par.eos.rho0;
        let (sa, h, ts) = (self.par.shifting, self.par.h, self.par.shifting_surface);
        let p = &mut self.p;
        let (xs, zs) = (&mut p.x[nb..], &mut p.z[nb..]);
        let (us, ws, rs) = (&p.u[nb..], &p.w[nb..], &mut p.rho[nb..]);
        (xs, zs, us, ws, rs, &self.rho0[nb..], &self.fout[..])
            .into_par_iter()
            .with_min_len(MIN_LEN)
            .for_each(|(x, z, u, w, r, r0, o)| {
                *x += half * u;
                *z += half * w;
                if sa > 0.0 {
                    let speed = (u * u + w * w).sqrt();
                    let (sx, sz) =
                        terms::shifting::displacement(sa, h, speed, dt, o.gcx, o.gcz, o.divr, ts);
                    *x += sx;
                    *z += sz;
                }
                let eps = -(o.drho / *r) * dt;
                *r = r0 * (2.0 - eps) / (2.0 + eps);
            });
        if self.par.boundary == BoundaryModel::Dbc {
            for i in 0..nb {
                let eps = -(self.bdrho[i] / p.rho[i]) * dt;
                p.rho[i] = (self.rho0[i] * (2.0 - eps) / (2.0 + eps)).max(rho_ref);
            }
        }
    }

    /// Stop conditions: NaN, a particle outside the grid, a density out of bounds. The first
    /// offending particle in index order is reported (`find_map_first`: deterministic).
    pub fn check(&self) -> Result<(), Blowup> {
        let (lo, hi) = self.par.rho_bounds;
        let p = &self.p;
        let g = &self.grid;
        let (x1, z1) = (g.x1(), g.z1());
        // Whether particle `i` is inside the grid with its density in bounds and its velocity
        // finite (NaN fails every comparison, ±∞ the bounds): branch-free, so that the common
        // case — nothing wrong — is one cheap pass over chunks.
        let sound = |i: usize| {
            let (x, z, r) = (p.x[i], p.z[i], p.rho[i]);
            (x >= g.x0)
                & (x < x1)
                & (z >= g.z0)
                & (z < z1)
                & (r >= lo)
                & (r <= hi)
                & p.u[i].is_finite()
                & p.w[i].is_finite()
        };
        let any = (0..p.len())
            .into_par_iter()
            .with_min_len(MIN_LEN)
            .fold(|| false, |acc, i| acc | !sound(i))
            .reduce(|| false, |a, b| a | b);
        // Then the first offender in index order, and what is wrong with it.
        let found = any
            .then(|| (0..p.len()).find(|&i| !sound(i)))
            .flatten()
            .map(|i| {
                let (x, z, r) = (p.x[i], p.z[i], p.rho[i]);
                let cause = if ![x, z, p.u[i], p.w[i], r].iter().all(|v| v.is_finite()) {
                    "NaN or infinite value".to_string()
                } else if !g.contains(x, z) {
                    format!(
                        "left the domain [{:.4}, {:.4}] × [{:.4}, {:.4}] m",
                        g.x0, x1, g.z0, z1
                    )
                } else {
                    format!("density {r:.3} kg/m³ outside [{lo}, {hi}]")
                };
                (i, cause)
            });
        match found {
            None => Ok(()),
            Some((i, cause)) => Err(Blowup {
                t: self.clock.t,
                particle: p.id[i],
                x: p.x[i],
                z: p.z[i],
                cause,
            }),
        }
    }

    /// One full step (prepare + advance). Returns dt.
    pub fn step(&mut self) -> Result<f64, Blowup> {
        let dt = self.prepare();
        self.advance()?;
        Ok(dt)
    }

    /// Total fluid mass [kg/m] (particle masses are constant, so this changes only if particles
    /// are lost).
    pub fn fluid_mass(&self) -> f64 {
        self.p.nf() as f64 * self.par.mass
    }
}
