//! A case's solver and wavemaker controller: the piston signal, the absorption controller with
//! its probe placed and checked, the particle layout (with room behind the piston for its
//! largest backward excursion) and the vegetation hook.
use super::RunError;
use crate::case::Case;
use crate::sph::integrator::Simulation;
use crate::sph::particles::FluidRegion;
use crate::sph::vegetation::VegetationDrag;
use crate::wavemaker::absorption::{Absorber, Probe};
use crate::wavemaker::Paddle;

/// The simulation of a case (particles, piston signal, vegetation hook) and, with
/// `[wavemaker.absorption]`, the controller that corrects the piston ([`Absorber`]; the run
/// driver asks it at every step).
pub fn build(case: &Case) -> Result<(Simulation, Option<Absorber>), RunError> {
    let depth = case.flume.local_depth(0.0);
    let paddle = Paddle::new(&case.wavemaker, depth, case.run.duration)
        .map_err(|e| RunError::Paddle(e.to_string()))?;
    // Largest backward excursion of the piston over the run (sampled every 5 ms).
    let n = (case.run.duration / 0.005).ceil() as usize + 1;
    let back = (0..n)
        .map(|i| -paddle.position(i as f64 * 0.005))
        .fold(0.0, f64::max);
    // The probe is checked before the layout, which leaves room for the correction stroke.
    let absorber = absorber_for(case, &paddle)?;
    let back = back + absorber.as_ref().map_or(0.0, |a| a.max_correction);
    let mut sim = Simulation::new(
        &case.flume,
        case.particles.dp,
        case.particles.boundary_layers,
        &case.numerics,
        FluidRegion::BelowSwl,
        Some(paddle),
        back,
    );
    sim.vegetation = vegetation_of(case);
    Ok((sim, absorber))
}

/// The vegetation drag of a case (none without patches): over the flume's bed, each particle
/// weighing its drag over its `dp × dp` cell with `numerics.canopy_cells` (the default), else a
/// point. Its [`VegetationDrag::report`] is what a run's `summary.json` records.
pub fn vegetation_of(case: &Case) -> Option<VegetationDrag> {
    if case.vegetation.is_empty() {
        return None;
    }
    let flume = case.flume.clone();
    Some(
        VegetationDrag::new(&case.vegetation, move |x| flume.bed_z(x)).with_particle_size(
            if case.numerics.canopy_cells {
                case.particles.dp
            } else {
                0.0
            },
        ),
    )
}

/// The simulation of a case alone ([`build`] without the absorption controller, which only the
/// run driver applies): for benchmarks and tests that step the solver themselves.
pub fn simulation_for(case: &Case) -> Result<Simulation, RunError> {
    Ok(build(case)?.0)
}

/// The absorption controller of a case (None without `[wavemaker.absorption]`). The probe
/// stands at `gauge_x`, by default clear of the piston's kernel: `2h + max|X| + 2 dp` from its
/// rest position; one given closer than `2h + max|X|` (where it would see the piston's
/// particles) or outside the flume is refused.
fn absorber_for(case: &Case, paddle: &Paddle) -> Result<Option<Absorber>, RunError> {
    let Some(a) = &case.wavemaker.absorption else {
        return Ok(None);
    };
    let h = case.numerics.smoothing_length(case.particles.dp);
    let min_x = 2.0 * h + paddle.max_stroke().0;
    let x = a.gauge_x.unwrap_or(min_x + 2.0 * case.particles.dp);
    if a.gauge_x.is_some() && (x < min_x || x >= case.flume.length) {
        return Err(RunError::Paddle(format!(
            "wavemaker.absorption.gauge_x = {x} m: must be at least {min_x:.4} m (the kernel support 2h plus the largest stroke max|X|, so that the probe does not see the piston) and inside the flume (< {} m)",
            case.flume.length
        )));
    }
    let probe = Probe {
        x,
        bed_z: case.flume.bed_z(x),
        depth: case.flume.depth,
    };
    Ok(Some(Absorber::new(
        a,
        probe,
        paddle.target(x),
        case.wavemaker.order == 2,
        case.flume.local_depth(0.0),
        paddle.ramp_duration(),
    )))
}
