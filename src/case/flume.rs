//! `[flume]`, `[particles]`, `[numerics]`, `[output]` and `[run]` sections: the geometry of the
//! flume (length, still-water depth, piecewise-linear bed, wall height, damping zone), the particle
//! resolution, the SPH scheme's parameters and the run/output control.
//!
//! Coordinates (those of the solver): `x` from the paddle's mean position, `z` up with the bed at
//! `z = 0` at the paddle and the still-water level (SWL) at `z = depth`.
//!
//! The `[numerics]` defaults: mDBC walls with free slip, coefh = 2.0, coefsound = 20, CFL = 0.2,
//! Monaghan α = 0.001, Fourtakas density diffusion δ = 0.1 (off in the free-surface band,
//! ∇·r < 1.9), ρ0 = 1000 kg/m³. [`NumericsFile`]
//! gives the bare-flume scan they were chosen on.
use super::{check_positive, check_range, CaseError};
use serde::{Deserialize, Serialize};

/// One `[[flume.beach]]` slope as written: from `x_start` on, the bed rises with `slope` (dz/dx)
/// until the next beach entry starts (slopes add up: the bed is continuous and piecewise linear).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BeachFile {
    /// Where the slope starts [m from the paddle].
    pub x_start: f64,
    /// Bed slope dz/dx from `x_start` on (may be negative; |slope| ≤ 1).
    pub slope: f64,
}

/// `[flume.damping]` as written: the absorbing zone of Altomare et al. (2017).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DampingFile {
    /// Start of the zone \[m\].
    pub x_start: f64,
    /// End of the zone \[m\] (default: the flume length).
    #[serde(default)]
    pub x_end: Option<f64>,
    /// Maximum reduction rate β [1/s] of Altomare et al. (2017) (default 10, as DualSPHysics'
    /// `redumax`).
    #[serde(default)]
    pub coefficient: Option<f64>,
}

/// `[flume]` as written.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FlumeFile {
    /// Flume length from the paddle's mean position to the end wall \[m\].
    pub length: f64,
    /// Still-water depth at the paddle \[m\].
    pub depth: f64,
    /// Height of the side walls (paddle and end wall) above the bed \[m\] (default 1.5 × depth).
    #[serde(default)]
    pub wall_height: Option<f64>,
    /// Beach slopes (piecewise-linear bed), in increasing `x_start`.
    #[serde(default)]
    pub beach: Vec<BeachFile>,
    /// Alternatively, the bed as `[[x, z], …]` points (z above the bed at the paddle), increasing
    /// in x; linear in between, flat beyond the ends. Exclusive with `beach`.
    #[serde(default)]
    pub bed: Option<Vec<[f64; 2]>>,
    /// The damping zone at the far end (none if absent).
    #[serde(default)]
    pub damping: Option<DampingFile>,
}

/// The Altomare et al. (2017) damping zone, validated.
#[derive(Debug, Clone, Serialize)]
pub struct Damping {
    /// Start \[m\].
    pub x_start: f64,
    /// End \[m\].
    pub x_end: f64,
    /// β [1/s].
    pub coefficient: f64,
}

/// Validated flume geometry.
#[derive(Debug, Clone, Serialize)]
pub struct Flume {
    /// Flume length \[m\].
    pub length: f64,
    /// Still-water depth at the paddle \[m\].
    pub depth: f64,
    /// Wall height above the bed at the paddle \[m\].
    pub wall_height: f64,
    /// Bed vertices `(x, z)`, increasing in x; the bed is flat at `z = bed[0].1` before the first
    /// and at the last value after the last. Always starts with `(0, 0)`.
    pub bed: Vec<(f64, f64)>,
    /// The damping zone.
    pub damping: Option<Damping>,
}

impl Flume {
    /// Bed height `z_b(x)` \[m\] (linear interpolation of the vertices, flat beyond them).
    pub fn bed_z(&self, x: f64) -> f64 {
        let b = &self.bed;
        if x <= b[0].0 {
            return b[0].1;
        }
        for w in b.windows(2) {
            let ((x0, z0), (x1, z1)) = (w[0], w[1]);
            if x <= x1 {
                return z0 + (z1 - z0) * (x - x0) / (x1 - x0);
            }
        }
        b[b.len() - 1].1
    }

    /// Local still-water depth `depth − z_b(x)` \[m\] (≤ 0 on a dry beach).
    pub fn local_depth(&self, x: f64) -> f64 {
        self.depth - self.bed_z(x)
    }
}

impl FlumeFile {
    /// Check the geometry.
    pub fn validate(&self) -> Result<Flume, CaseError> {
        let length = check_range("flume.length", self.length, 0.05, 1.0e4, "m")?;
        let depth = check_range("flume.depth", self.depth, 0.01, 100.0, "m")?;
        let wall_height = match self.wall_height {
            Some(w) => check_range("flume.wall_height", w, depth, 100.0 * depth, "m (≥ depth)")?,
            None => 1.5 * depth,
        };
        let bed = match (&self.bed, self.beach.is_empty()) {
            (Some(_), false) => {
                return Err(CaseError::new(
                    "flume.bed",
                    "given together with [[flume.beach]]",
                    "give either `bed` or `[[flume.beach]]`, not both",
                ))
            }
            (Some(points), true) => bed_points(points, depth, wall_height)?,
            (None, _) => beach_bed(&self.beach, length)?,
        };
        let damping = self
            .damping
            .as_ref()
            .map(|d| d.validate(length))
            .transpose()?;
        let flume = Flume {
            length,
            depth,
            wall_height,
            bed,
            damping,
        };
        if flume.local_depth(0.0) <= 0.0 {
            return Err(CaseError::new(
                "flume.bed",
                flume.bed_z(0.0),
                "the paddle must stand in water",
            ));
        }
        Ok(flume)
    }
}

/// The bed vertices of `[[flume.beach]]` slopes (each from its `x_start` to the next's, the last
/// to the flume's end), starting flat at `(0, 0)`.
fn beach_bed(beach: &[BeachFile], length: f64) -> Result<Vec<(f64, f64)>, CaseError> {
    let mut bed = vec![(0.0, 0.0)];
    let (mut last_x, mut z, mut slope) = (0.0, 0.0, 0.0);
    for (i, b) in beach.iter().enumerate() {
        let f = format!("flume.beach[{i}].x_start");
        let x = check_range(
            &f,
            b.x_start,
            last_x,
            length,
            "m (increasing, inside the flume)",
        )?;
        check_range(&format!("flume.beach[{i}].slope"), b.slope, -1.0, 1.0, "")?;
        z += slope * (x - last_x);
        if x > last_x {
            bed.push((x, z));
        }
        last_x = x;
        slope = b.slope;
    }
    if !beach.is_empty() {
        z += slope * (length - last_x);
        bed.push((length, z));
    }
    Ok(bed)
}

/// The bed vertices of `bed = [[x, z], …]`: x strictly increasing, z a bed height.
fn bed_points(
    points: &[[f64; 2]],
    depth: f64,
    wall_height: f64,
) -> Result<Vec<(f64, f64)>, CaseError> {
    let mut bed = Vec::new();
    let mut prev = f64::NEG_INFINITY;
    for (i, p) in points.iter().enumerate() {
        let f = format!("flume.bed[{i}]");
        if !(p[0].is_finite() && p[0] > prev) {
            return Err(CaseError::new(
                f,
                p[0],
                "x must be finite and strictly increasing",
            ));
        }
        check_range(&f, p[1], -depth, wall_height, "m (bed height)")?;
        prev = p[0];
        bed.push((p[0], p[1]));
    }
    if bed.is_empty() {
        return Err(CaseError::new(
            "flume.bed",
            "[]",
            "needs at least one point",
        ));
    }
    Ok(bed)
}

impl DampingFile {
    /// Check the zone against the flume's length.
    fn validate(&self, length: f64) -> Result<Damping, CaseError> {
        let x_start = check_range("flume.damping.x_start", self.x_start, 0.0, length, "m")?;
        let x_end = match self.x_end {
            Some(e) => check_range("flume.damping.x_end", e, x_start, length, "m")?,
            None => length,
        };
        if x_end <= x_start {
            return Err(CaseError::new(
                "flume.damping.x_end",
                x_end,
                format!("must be > damping.x_start = {x_start}"),
            ));
        }
        let coefficient = match self.coefficient {
            Some(c) => check_range("flume.damping.coefficient", c, 0.0, 1.0e3, "1/s")?,
            None => 10.0,
        };
        Ok(Damping {
            x_start,
            x_end,
            coefficient,
        })
    }
}

/// `[particles]` as written.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ParticlesFile {
    /// Initial particle spacing \[m\] (default depth / 20).
    pub dp: Option<f64>,
    /// Layers of boundary particles in bed, walls and piston (default: enough to fill the
    /// kernel support 2h, [`Numerics::default_boundary_layers`]).
    pub boundary_layers: Option<usize>,
}

/// Validated particle resolution.
#[derive(Debug, Clone, Serialize)]
pub struct Particles {
    /// Initial particle spacing \[m\].
    pub dp: f64,
    /// Boundary layers.
    pub boundary_layers: usize,
}

impl ParticlesFile {
    /// Check the resolution against the flume.
    pub fn validate(&self, flume: &Flume, num: &Numerics) -> Result<Particles, CaseError> {
        let dp = self.dp.unwrap_or(flume.depth / 20.0);
        let dp = check_range(
            "particles.dp",
            dp,
            flume.depth / 2000.0,
            flume.depth / 4.0,
            "m (depth/2000 … depth/4)",
        )?;
        let layers = self
            .boundary_layers
            .unwrap_or_else(|| num.default_boundary_layers());
        if !(1..=8).contains(&layers) {
            return Err(CaseError::new(
                "particles.boundary_layers",
                layers,
                "must lie in [1, 8]",
            ));
        }
        let n = (flume.length / dp) * (flume.wall_height / dp);
        if n > 5.0e7 {
            return Err(CaseError::new(
                "particles.dp",
                dp,
                format!("gives ~{n:.0} particles; at most 5e7 allowed"),
            ));
        }
        Ok(Particles {
            dp,
            boundary_layers: layers,
        })
    }
}

/// Density-diffusion term of the continuity equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Diffusion {
    /// None.
    None,
    /// Molteni & Colagrossi (2009).
    Molteni,
    /// Fourtakas et al. (2019) (hydrostatic part subtracted; DualSPHysics' "DDT2").
    Fourtakas,
    /// Antuono et al. (2010) (the linear part of the density field subtracted through
    /// renormalised density gradients: consistent at the free surface).
    Antuono,
}

/// The form of the artificial viscosity ([`crate::sph::terms::viscosity`]); also the value of
/// `meadow bench --viscosity-form` and `meadow dambreak --viscosity-form`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum ViscosityForm {
    /// Monaghan (1992) on the whole approach velocity of a pair (DualSPHysics' form).
    #[default]
    Monaghan,
    /// On what a limited linear reconstruction of the velocity leaves of the approach (after
    /// Rosswog 2015 and Frontiere, Raskin & Owen 2017): a smooth wave is not damped, particle
    /// noise is.
    Reconstructed,
}

impl ViscosityForm {
    /// Whether this is the default (a run record leaves it out then, as records made before
    /// the field existed do).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// The wall model of bed, piston and end wall ([`crate::sph::boundary`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BoundaryModel {
    /// Dynamic boundary particles (Crespo et al. 2007): density by continuity, clamped at ρ0.
    Dbc,
    /// Modified dynamic boundary (English et al. 2022): density extrapolated from the fluid at
    /// each particle's mirror image across the wall.
    Mdbc,
}

/// The tangential condition at the walls (with `boundary = "mdbc"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Slip {
    /// The viscous term sees the wall's velocity (the fluid is sheared against the wall).
    NoSlip,
    /// The viscous term sees the fluid's mirrored velocity (no shear at the wall).
    FreeSlip,
}

/// The number type of the pair terms (`[numerics] pair_precision`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PairPrecision {
    /// `f64` throughout (four neighbours per AVX2 register). `Default` only for reading run
    /// records written before the field existed (they were `f64`); the case file's default is
    /// resolved in [`NumericsFile::validate`] (`f32` where available).
    #[default]
    F64,
    /// The pair terms in `f32` with positions and the particles' state in `f64`, eight
    /// neighbours per AVX2 register, as DualSPHysics computes them (`crate::sph::single`).
    F32,
}

/// `[numerics]` as written (all optional).
///
/// Numerics are chosen for carrying waves over many wavelengths, on bare flumes against linear
/// theory and Biésel's paddle target (never on a case the harness judges). The bare-flume scan
/// below makes **mDBC walls with free slip and coefh 2.0** the defaults. (With English et al.'s
/// gradient extrapolation of the wall density three quick-tier runs — h/dp 8, irregular waves
/// with large strokes, a 1:30 beach — stopped within 1–6 s on a boundary particle deep under the
/// bed behind the piston or under the beach's shoreline; the pressure cloning and conditioning
/// test of [`crate::sph::boundary`] run them through.)
///
/// - **Walls: mDBC with free slip** (`boundary = "mdbc"`, `slip = "free-slip"`;
///   [`crate::sph::boundary`]). Regular waves H 0.06 m, T 2 s, h 0.4 m, h/dp 12, coefsound 10,
///   12 m flume (damping from 8 m), second-order paddle, incident and reflected waves separated
///   on the mass-column gauges 1–7 m over 8–16 s (`examples/flume_accuracy.rs`): the dynamic
///   boundary generates the wave 5.1 % below the paddle's target (the gap of ~h it opens at the
///   piston and bed) and loses 1.46 %/m; mDBC with free slip generates it −0.7 % low and loses
///   1.28 %/m; mDBC no-slip generates alike and loses more (a sheared bed).
/// - **coefh 2.0** (h = 2.83 dp, support 5.66 dp, ~50 neighbours). With the mDBC walls the loss
///   along the flume falls from 1.28 %/m (coefh 1.5) to 0.90 (1.75) and 0.33 %/m (2.0; generation
///   −1.3 %), and the waves' wavenumber is within 0.8 % of linear dispersion. This is the
///   kernel-width dependence reported by Colagrossi, Souto-Iglesias, Antuono & Marrone (2013,
///   Phys. Rev. E 87, 023302): with too few neighbours, spurious vorticity and lattice noise
///   over-damp gravity waves. Wider kernels (2.25, 2.5) did not help further (0.8 %/m), and the
///   kernel-gradient correction (`ccsph_min_det`) let the waves grow (an energy source at the
///   wall–free-surface corner), so it is off.
/// - **No density diffusion in the free-surface band** (`diffusion_surface = 1.9`, the
///   default; 0 applies it everywhere). With it up to the surface it is the largest loss of a
///   short wave: a T 1.2 s standing wave (kh 1.54, λ = 49 dp at h/dp 12) loses the equivalent of
///   2.0 %/m, 0.54 %/m with the term off where ∇·r < 1.9; in the bare flume that wave arrives
///   −3.0 % at 7 m instead of −12.5 %. A guard gives the term back to a band particle whose
///   density strays from ρ0 (a thin swash sheet). Table, guard and cost in
///   [`crate::sph::terms::diffusion`].
/// - **α = 0.001** (the default). Monaghan's artificial viscosity acts as a kinematic viscosity
///   ν = α h c0 / (2(d + 2)) = α h c0 / 8 in 2D (Monaghan 2005, Rep. Prog. Phys. 68, 1703). At
///   α = 0.01 that is ~10⁻³ m²/s here, a thousand times water's, and linear theory's laminar
///   dissipation — bottom boundary layer (Hunt 1952) plus bulk (Lamb 1932, art. 348) — predicts
///   several per cent of height lost per metre. At α = 0.001 Lamb's decay `2νk²` of that ν is
///   0.57 %/m for the T 1.2 s wave at h/dp 12 (the standing-wave tank measured 0.51 %/m between
///   α 0.001 and 0 on an earlier build; with this one, over 30 periods, its mode decays alike with
///   and without α) and ~0.1 %/m for a T 2 s wave in 0.4 m; α is kept for robustness. Without
///   it (`viscosity = 0`) a regular T 0.8 s wave (30 dp) keeps its height along the bare flume
///   (2.65 → 0.06 %/m), the T 1.2 s wave of `validation/regular_generation` arrives −3.4 % at
///   10 m instead of −5.4 %, and the T 2 s and 2.5 s waves and the JONSWAP sea of
///   `validation/generation_jonswap` do not change; but without it the particles' disorder is
///   undamped (the closed tank's kinetic energy grows at h/dp 12 while its mode decays, and at
///   h/dp 8 the mode grows over the test's ten periods), so α stays until long runs show that
///   disorder does not matter (`docs/studies/artificial_viscosity/`).
/// - **Viscosity form: Monaghan's** (`viscosity_form = "monaghan"`, the default). The
///   reconstructed form (`"reconstructed"`, [`crate::sph::terms::viscosity`]) lets the term act
///   only on what a limited linear reconstruction of the velocity leaves of a pair's approach:
///   at α 0.001 the T 1.2 s wave of `validation/regular_generation` arrives within 3 % at every
///   gauge 1–10 m (+1.1 … −2.9 %, against +0.6 … −5.5 % with Monaghan's form and +0.8 … −3.8 %
///   without viscosity), the T 0.8 s wave loses 1.2 %/m instead of 2.65, and the closed tank's
///   mode loses half as much while its disorder is damped (`docs/studies/artificial_viscosity/`).
///   It costs 1.33× the default's time per particle-step (`meadow bench --preset validation
///   --viscosity-form reconstructed`, one thread: 0.70 M against 0.94 M particle-steps/s; the
///   velocity gradients are one more gather per step, the reconstruction ~20 % more pair
///   arithmetic; 1.30× its instructions per particle-step, issue 14's limit). Measured with it
///   since: `validation/regular_generation` 29 → 33 of 48, the dam break within 0.1 point, the
///   quick tier 15 of 15 (`docs/studies/artificial_viscosity/`); issue 14's T 2 s wave
///   generated 0.5 point higher and losing nothing along the flume either way; a T 1.09 s wave
///   at h/dp 12 loses 0.22 %/m after 20 s against 0.37, and the quarter-height sea of
///   Anderson & Smith's row 1 0.50 %/m of Hm0 over 10 m against 0.68, what the default loses at
///   h/dp 16 (`docs/studies/irregular_convergence/`); `validation/generation_jonswap`'s Hm0
///   −5.1 → −4.0 % (its README). It is not the default yet: eight full-tier cases run with it
///   since 2026-12-25 (in their `[tier.full]` sets; `docs/validation.md`, *Reconstructed
///   viscosity on the full tier*: 160 → 167 of 223 checks), and Anderson & Smith is still to
///   be re-made with it (issue 14 item 8).
/// - **Particle shifting off** (`shifting = 0`; [`crate::sph::terms::shifting`]). With A = 2 and
///   the surface band left unshifted it removes the T = 2 s wave's loss along the flume over
///   8–16 s (0.45 → 0.06 %/m at h/dp 12) but lowers the generated wave by 0.8 % and does not
///   help a T = 1.2 s wave (kh 1.55), which loses ~2 %/m either way; and after 20 s a T 1.09 s
///   wave loses 1.2–2.5 %/m with it against 0.3–0.45 without (its wavenumber drifting by
///   −1.4 %); the tables are in that module.
/// - **Pair terms in `f32`** (`pair_precision = "f32"`; `crate::sph::single`, as DualSPHysics
///   computes them). These numerics run 1.4–1.5× faster than with `"f64"`, and the four regular
///   waves of `validation/regular_generation` arrive within 0.2 % (mean absolute, 0.6 % at most)
///   of their `f64` heights; zhu_2021_kelp5 and ciem_posidonia pass the same checks either way
///   (`docs/validation.md`, Speed). With `ccsph_min_det` or Antuono's diffusion, whose terms are
///   `f64` only, the default is `"f64"`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct NumericsFile {
    /// h = coefh·√2·dp (default 2.0).
    pub coefh: Option<f64>,
    /// c0 = coefsound·√(g·depth) (default 20).
    pub coefsound: Option<f64>,
    /// CFL number (default 0.2).
    pub cfl: Option<f64>,
    /// Monaghan artificial-viscosity α (default 0.001).
    pub viscosity: Option<f64>,
    /// `monaghan` (default) or `reconstructed`: the viscosity acting only on what a limited
    /// linear reconstruction of the velocity leaves (`crate::sph::terms::viscosity`).
    pub viscosity_form: Option<ViscosityForm>,
    /// `fourtakas` (default), `molteni` or `none`.
    pub diffusion: Option<Diffusion>,
    /// Density-diffusion δ (default 0.1).
    pub delta: Option<f64>,
    /// Reference density ρ0 [kg/m³] (default 1000).
    pub rho0: Option<f64>,
    /// Wall model: `mdbc` (default) or `dbc`.
    pub boundary: Option<BoundaryModel>,
    /// Wall slip with `mdbc`: `free-slip` (default) or `no-slip` (`dbc` is always no-slip).
    pub slip: Option<Slip>,
    /// Kernel-gradient correction (CCSPH) with this minimum determinant (none if absent).
    pub ccsph_min_det: Option<f64>,
    /// Weigh each particle's vegetation drag by its cell's fraction inside the canopy
    /// (`crate::sph::vegetation`, *Particle cells*; default true; false: a particle is a point,
    /// which gives a canopy 2.3 dp tall on a slope about half its flow's drag work).
    pub canopy_cells: Option<bool>,
    /// Particle shifting coefficient A (Lind et al. 2012 with Skillen et al. 2013's
    /// D = A h |v| Δt; `crate::sph::terms::shifting`), 0 (off) to 6; default 0 (off; the
    /// bare-flume table there says why).
    pub shifting: Option<f64>,
    /// Divergence of position below which a particle counts as free surface and is not shifted
    /// (1 to 2; default 1.8).
    pub shifting_surface: Option<f64>,
    /// Divergence of position below which a particle's density diffusion is switched off
    /// (the free-surface band; 1 to 2, or 0 = diffusion everywhere; default 1.9,
    /// `crate::sph::terms::diffusion::DIVR_SURFACE`, chosen on the table there).
    pub diffusion_surface: Option<f64>,
    /// The pair terms' number type: `f32` (default; `crate::sph::single`; not with
    /// `ccsph_min_det` or `diffusion = "antuono"`, whose default is `f64`) or `f64`.
    pub pair_precision: Option<PairPrecision>,
}

/// Validated numerical parameters (a run's `summary.json` records them, so that `--reuse` can
/// tell a run made with other defaults from one of this build).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Numerics {
    /// coefh.
    pub coefh: f64,
    /// coefsound.
    pub coefsound: f64,
    /// CFL.
    pub cfl: f64,
    /// Artificial viscosity α.
    pub viscosity: f64,
    /// The viscosity's form (absent in the records of runs made before it existed, and left
    /// out of a record when it is the default).
    #[serde(default, skip_serializing_if = "ViscosityForm::is_default")]
    pub viscosity_form: ViscosityForm,
    /// Density diffusion kind.
    pub diffusion: Diffusion,
    /// δ.
    pub delta: f64,
    /// ρ0.
    pub rho0: f64,
    /// Wall model.
    pub boundary: BoundaryModel,
    /// Wall slip.
    pub slip: Slip,
    /// CCSPH minimum determinant (None: no correction).
    pub ccsph_min_det: Option<f64>,
    /// Vegetation drag weighted by particle-cell fractions.
    pub canopy_cells: bool,
    /// Particle shifting coefficient A (0: off).
    pub shifting: f64,
    /// Free-surface threshold of shifting (divergence of position).
    pub shifting_surface: f64,
    /// Free-surface threshold of density diffusion (0: diffusion everywhere).
    pub diffusion_surface: f64,
    /// The pair terms' number type (absent in the records of runs made before it existed,
    /// which were `f64`).
    #[serde(default)]
    pub pair_precision: PairPrecision,
}

impl Numerics {
    /// The smoothing length `h = coefh √(2 dp²)` \[m\] of a 2D case, DualSPHysics' definition
    /// from the particle spacing (its user guide's `coefh`; √(3 dp²) in 3D): the solver's kernel
    /// ([`crate::sph::integrator::Params::new`]) and every check made before a run use it.
    pub fn smoothing_length(&self, dp: f64) -> f64 {
        self.coefh * std::f64::consts::SQRT_2 * dp
    }

    /// The default boundary layers: with mDBC, the layers that fill the kernel support
    /// 2h = 2√2 coefh dp beyond the wall (DualSPHysics' guidance: a boundary at least 2h thick),
    /// so that a fluid particle at the wall sees a full support (5 layers at coefh 1.5, 6 at
    /// coefh 2); with dynamic boundaries 3, as before.
    pub fn default_boundary_layers(&self) -> usize {
        match self.boundary {
            BoundaryModel::Dbc => 3,
            BoundaryModel::Mdbc => {
                (2.0 * std::f64::consts::SQRT_2 * self.coefh - 1e-9).ceil() as usize
            }
        }
    }
}

impl Default for Numerics {
    fn default() -> Self {
        NumericsFile::default()
            .validate()
            .expect("defaults are valid")
    }
}

impl NumericsFile {
    /// Check the numerical parameters.
    pub fn validate(&self) -> Result<Numerics, CaseError> {
        // The wall model resolved once: the slip's default and its check follow this value, not
        // the written one (until 2026-12-22 they read the written one, so an unwritten
        // `boundary`, i.e. mDBC, had no-slip walls).
        let boundary = self.boundary.unwrap_or(BoundaryModel::Mdbc);
        Ok(Numerics {
            coefh: check_range("numerics.coefh", self.coefh.unwrap_or(2.0), 0.5, 3.0, "")?,
            coefsound: check_range(
                "numerics.coefsound",
                self.coefsound.unwrap_or(20.0),
                5.0,
                200.0,
                "",
            )?,
            cfl: check_range("numerics.cfl", self.cfl.unwrap_or(0.2), 0.01, 0.5, "")?,
            viscosity: check_range(
                "numerics.viscosity",
                self.viscosity.unwrap_or(0.001),
                0.0,
                1.0,
                "",
            )?,
            viscosity_form: self.viscosity_form.unwrap_or_default(),
            diffusion: self.diffusion.unwrap_or(Diffusion::Fourtakas),
            delta: check_range("numerics.delta", self.delta.unwrap_or(0.1), 0.0, 1.0, "")?,
            rho0: check_range(
                "numerics.rho0",
                self.rho0.unwrap_or(1000.0),
                1.0,
                1.0e5,
                "kg/m³",
            )?,
            ccsph_min_det: self
                .ccsph_min_det
                .map(|d| check_range("numerics.ccsph_min_det", d, 0.0, 1.0, ""))
                .transpose()?,
            boundary,
            canopy_cells: self.canopy_cells.unwrap_or(true),
            shifting: check_range(
                "numerics.shifting",
                self.shifting.unwrap_or(0.0),
                0.0,
                6.0,
                "",
            )?,
            shifting_surface: check_range(
                "numerics.shifting_surface",
                self.shifting_surface
                    .unwrap_or(crate::sph::terms::shifting::DIVR_SURFACE),
                1.0,
                2.0,
                "",
            )?,
            diffusion_surface: match self.diffusion_surface {
                None => crate::sph::terms::diffusion::DIVR_SURFACE,
                Some(0.0) => 0.0,
                Some(t) => check_range("numerics.diffusion_surface", t, 1.0, 2.0, "(or 0: off)")?,
            },
            slip: match (boundary, self.slip) {
                (BoundaryModel::Mdbc, s) => s.unwrap_or(Slip::FreeSlip),
                (BoundaryModel::Dbc, Some(Slip::FreeSlip)) => {
                    return Err(CaseError::new(
                        "numerics.slip",
                        "free-slip",
                        "needs numerics.boundary = \"mdbc\" (dynamic boundaries are no-slip)",
                    ))
                }
                _ => Slip::NoSlip,
            },
            pair_precision: match self.pair_precision {
                // The default: f32 where the f32 pair terms exist, f64 with the two options
                // that have f64 terms only.
                None if self.ccsph_min_det.is_some()
                    || self.diffusion == Some(Diffusion::Antuono) =>
                {
                    PairPrecision::F64
                }
                None => PairPrecision::F32,
                Some(PairPrecision::F32) if self.ccsph_min_det.is_some() => {
                    return Err(CaseError::new(
                        "numerics.pair_precision",
                        "f32",
                        "is not available with numerics.ccsph_min_det (the corrected terms are \
                         f64 only): use \"f64\" or drop ccsph_min_det",
                    ))
                }
                Some(PairPrecision::F32) if self.diffusion == Some(Diffusion::Antuono) => {
                    return Err(CaseError::new(
                        "numerics.pair_precision",
                        "f32",
                        "is not available with numerics.diffusion = \"antuono\" (f64 only): use \
                         \"f64\" or another diffusion",
                    ))
                }
                Some(p) => p,
            },
        })
    }
}

/// `[output]` as written.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OutputFile {
    /// Gauge sampling interval \[s\] (default 0.02).
    pub gauge_interval: Option<f64>,
    /// VTU snapshot interval \[s\] (none if absent).
    pub vtu_interval: Option<f64>,
    /// PNG snapshot interval \[s\] (none if absent).
    pub png_interval: Option<f64>,
    /// PNG snapshots show only `x0 ≤ x ≤ x1` \[m\] (default: the whole flume).
    pub png_x: Option<[f64; 2]>,
}

/// Validated outputs.
#[derive(Debug, Clone, Serialize)]
pub struct Output {
    /// Gauge sampling interval \[s\].
    pub gauge_interval: f64,
    /// VTU interval \[s\].
    pub vtu_interval: Option<f64>,
    /// PNG interval \[s\].
    pub png_interval: Option<f64>,
    /// PNG x range \[m\].
    pub png_x: Option<(f64, f64)>,
}

impl OutputFile {
    /// Check the outputs.
    pub fn validate(&self) -> Result<Output, CaseError> {
        let opt =
            |f: &str, v: Option<f64>| v.map(|v| check_range(f, v, 1e-4, 1e6, "s")).transpose();
        Ok(Output {
            gauge_interval: check_range(
                "output.gauge_interval",
                self.gauge_interval.unwrap_or(0.02),
                1e-4,
                1e6,
                "s",
            )?,
            vtu_interval: opt("output.vtu_interval", self.vtu_interval)?,
            png_interval: opt("output.png_interval", self.png_interval)?,
            png_x: match self.png_x {
                None => None,
                Some([a, b]) => {
                    if !(a.is_finite() && b.is_finite() && b > a) {
                        return Err(CaseError::new(
                            "output.png_x",
                            format!("[{a}, {b}]"),
                            "must be two finite x positions [x0, x1] in m with x0 < x1",
                        ));
                    }
                    Some((a, b))
                }
            },
        })
    }
}

/// `[run]` as written.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RunFile {
    /// Simulated duration \[s\] (default 10).
    pub duration: Option<f64>,
}

/// Validated run control.
#[derive(Debug, Clone, Serialize)]
pub struct Run {
    /// Simulated duration \[s\].
    pub duration: f64,
}

impl RunFile {
    /// Check the run control.
    pub fn validate(&self) -> Result<Run, CaseError> {
        Ok(Run {
            duration: check_positive("run.duration", self.duration.unwrap_or(10.0))?,
        })
    }
}
