//! `meadow theory stream`: a steady nonlinear regular wave by the stream-function method
//! (Rienecker & Fenton 1981; Fenton 1988; [`crate::theory::stream`]): wavenumber and celerity
//! with amplitude dispersion, the mean currents, crest and trough, the surface harmonics, the
//! harmonics of the horizontal velocity at chosen levels against Airy's for the same fundamental,
//! and, for a canopy, how much faster or slower its fundamental height decays than Dalrymple
//! et al. (1984) predict for a linear wave.
use crate::theory::stream::{highest_wave, Canopy, Current, HeightMeasure, StreamWave, WaveFamily};
use crate::theory::vegetation::{check_non_negative, check_positive, InputError};
use crate::theory::Dispersion;
use serde::Serialize;
use std::f64::consts::PI;
use std::process::ExitCode;

/// Which of Stokes' definitions the current value refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum CurrentKind {
    /// The depth-mean mass-transport velocity ū₂ (0 = a closed wave flume: no net flux).
    MassTransport,
    /// The time-mean Eulerian velocity ū_E at a fixed point (0 = Stokes' classical celerity).
    Eulerian,
}

/// Arguments of `meadow theory stream`.
#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Crest-to-trough wave height H \[m\] (> 0, below the highest steady wave).
    #[arg(long)]
    pub height: f64,
    /// Wave period T \[s\] in the fixed frame (> 0).
    #[arg(long)]
    pub period: f64,
    /// Still-water depth h \[m\] (> 0).
    #[arg(long)]
    pub depth: f64,
    /// Which mean current is prescribed.
    #[arg(long, value_enum, default_value = "mass-transport")]
    pub current_kind: CurrentKind,
    /// Value of that current [m/s].
    #[arg(long, default_value_t = 0.0)]
    pub current: f64,
    /// Number of Fourier modes N (4–128).
    #[arg(long, default_value_t = 24)]
    pub modes: usize,
    /// Levels z \[m\] (up from the still-water level, bed at −depth; comma-separated) at which to
    /// give the velocity harmonics.
    #[arg(long, value_delimiter = ',')]
    pub z: Vec<f64>,
    /// Canopy height above the bed \[m\]: with --cd and --a, the decay factor against Dalrymple.
    #[arg(long)]
    pub canopy: Option<f64>,
    /// Bulk drag coefficient of the canopy.
    #[arg(long, default_value_t = 1.0)]
    pub cd: f64,
    /// Frontal area per unit volume a = N b of the canopy [1/m].
    #[arg(long, default_value_t = 0.0)]
    pub a: f64,
    /// Print JSON (keys: wave, linear, harmonics, velocity, dalrymple_factor).
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct Level {
    z: f64,
    /// Amplitudes of the first five harmonics of u at z [m/s].
    u: Vec<f64>,
    /// Airy's fundamental u for the same fundamental elevation amplitude E₁ (linear k) [m/s].
    airy_same_e1: f64,
}

/// Nonlinear decay rate over Dalrymple's at the same measured height, for both measures.
#[derive(Serialize)]
struct DecayFactors {
    fundamental: f64,
    crest_to_trough: f64,
}

#[derive(Serialize)]
struct Out<'a> {
    wave: &'a StreamWave,
    linear: Dispersion,
    /// Surface harmonics E₁…E₅ [m].
    harmonics: Vec<f64>,
    ursell: f64,
    highest_wave: f64,
    energy_flux: f64,
    velocity: Vec<Level>,
    dalrymple_factor: Option<DecayFactors>,
}

/// Run `meadow theory stream`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let opt = |e: InputError| e.as_option();
    let h = check_positive("depth", args.depth).map_err(opt)?;
    let t = check_positive("period", args.period).map_err(opt)?;
    let height = check_positive("height", args.height).map_err(opt)?;
    let current = match args.current_kind {
        CurrentKind::MassTransport => Current::MassTransport(args.current),
        CurrentKind::Eulerian => Current::Eulerian(args.current),
    };
    for &z in &args.z {
        if !(z.is_finite() && z >= -h) {
            return Err(
                InputError::new("z", z, format!("must be a level >= -depth = {}", -h)).as_option(),
            );
        }
    }
    let w = StreamWave::solve(h, height, t, current, args.modes)?;
    for &z in &args.z {
        if z > w.trough {
            return Err(InputError::new(
                "z",
                z,
                format!("must be below the trough ({:.5} m): the harmonics of u at a fixed point are defined where it is always wet", w.trough),
            )
            .as_option());
        }
    }
    let lin = Dispersion::from_period(t, h);
    let out = Out {
        wave: &w,
        linear: lin,
        harmonics: (1..=5).map(|j| w.eta_harmonic(j)).collect(),
        ursell: height * w.wavelength * w.wavelength / (h * h * h),
        highest_wave: highest_wave(h, w.wavelength),
        energy_flux: w.energy_flux(1000.0),
        velocity: levels(&args.z, &w, &lin),
        dalrymple_factor: decay_factors(&args, &w, current)?,
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        print_text(&args, &out, current);
    }
    Ok(ExitCode::SUCCESS)
}

/// The velocity harmonics at the levels `z`, with Airy's fundamental for the same E₁.
fn levels(z: &[f64], w: &StreamWave, lin: &Dispersion) -> Vec<Level> {
    let h = w.depth;
    let omega = 2.0 * PI / w.period;
    z.iter()
        .map(|&z| Level {
            z,
            u: (1..=5).map(|j| w.u_harmonic(j, z)).collect(),
            airy_same_e1: w.eta_harmonic(1) * omega * (lin.k * (z + h)).cosh() / lin.kh.sinh(),
        })
        .collect()
}

/// With `--canopy`: the decay over the canopy relative to Dalrymple et al. (1984) at the same
/// height, for the fundamental and for crest-to-trough heights.
fn decay_factors(
    args: &Args,
    w: &StreamWave,
    current: Current,
) -> anyhow::Result<Option<DecayFactors>> {
    let Some(l) = args.canopy else {
        return Ok(None);
    };
    let opt = |e: InputError| e.as_option();
    check_positive("canopy", l).map_err(opt)?;
    check_non_negative("cd", args.cd).map_err(opt)?;
    check_positive("a", args.a).map_err(opt)?;
    let fam = WaveFamily {
        depth: w.depth,
        period: w.period,
        current,
        modes: args.modes,
    };
    let canopy = Canopy {
        height: l,
        cd: args.cd,
        a: args.a,
    };
    let f = |measured, measure| {
        fam.dalrymple_factor(measured, measure, &canopy)
            .map(|d| d.factor)
    };
    Ok(Some(DecayFactors {
        fundamental: f(2.0 * w.eta_harmonic(1), HeightMeasure::Fundamental)?,
        crest_to_trough: f(w.height, HeightMeasure::CrestToTrough)?,
    }))
}

fn print_text(args: &Args, out: &Out, current: Current) {
    let (w, lin) = (out.wave, &out.linear);
    let (height, t, h) = (w.height, w.period, w.depth);
    println!(
        "stream-function wave (Fenton 1988, N = {}), H = {height} m, T = {t} s, h = {h} m, {:?}",
        args.modes, current
    );
    println!("  k            {:.6} 1/m   (linear {:.6})", w.k, lin.k);
    println!(
        "  wavelength   {:.5} m     (linear {:.5})",
        w.wavelength, lin.wavelength
    );
    println!(
        "  celerity     {:.5} m/s   (linear {:.5})",
        w.celerity, lin.celerity
    );
    println!(
        "  ū_E, ū₂      {:.4e}, {:.4e} m/s",
        w.mean_eulerian, w.mass_transport
    );
    println!("  crest/trough {:.5} / {:.5} m", w.crest, w.trough);
    println!(
        "  H/H_max      {:.3} (Fenton 1990),  Ursell H L²/h³ {:.2}",
        height / out.highest_wave,
        out.ursell
    );
    let list = |v: &[f64], sep: &str| {
        v.iter()
            .map(|e| format!("{e:.4e}"))
            .collect::<Vec<_>>()
            .join(sep)
    };
    println!(
        "  surface harmonics E1..E5 [m]: {}",
        list(&out.harmonics, "  ")
    );
    println!(
        "  energy flux  {:.5} W/m   (E c_g of H: {:.5})",
        out.energy_flux,
        0.125 * 1000.0 * crate::G * height * height * lin.group_velocity
    );
    for l in &out.velocity {
        println!(
            "  z = {:.3} m: u harmonics {}  | u1 / Airy(E1) = {:.4}",
            l.z,
            list(&l.u, " "),
            l.u[0] / l.airy_same_e1
        );
    }
    if let Some(f) = &out.dalrymple_factor {
        println!(
            "  decay over the canopy / Dalrymple et al. (1984) at the same height: {:.4} for the fundamental H1 = {:.4e} m, {:.4} for H",
            f.fundamental,
            2.0 * w.eta_harmonic(1),
            f.crest_to_trough
        );
    }
}
