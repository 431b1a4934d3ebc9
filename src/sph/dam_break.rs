//! The dam break: a water column `a` wide and `2a` high against the back wall of a dry tank,
//! released at t = 0 without a gate, and the position of its surge front, in the dimensionless
//! form of Martin & Moyce (1952, Phil. Trans. R. Soc. A 244, 312–324): `T* = t √(2g/a)`,
//! `Z* = X/a`.
//!
//! * Geometries: [`DamBreak::martin_moyce`] (`a` = 0.146 m, the size of Koshizuka & Oka 1996,
//!   Nucl. Sci. Eng. 123, 421–434; tank 4a, walls 3a) and [`DamBreak::dualsphysics`]
//!   (DualSPHysics 5.4's 2D example `examples/main/01_DamBreak`, CaseDambreakVal2D: a 1 m × 2 m
//!   column in a 4 m tank with 3 m walls).
//! * [`dualsphysics_numerics`]: that example's numerics in meadow's terms.
//! * [`run_front`]: run a geometry and record the front ([`FrontRecord`]) by two measures:
//!   the half-mass leading edge of the connected fluid ([`super::gauges::front`]), the
//!   measure of DualSPHysics' own record, the largest `x` of the fluid particles near the bed
//!   (see [`FrontRecord::tip`]), and the foremost fluid particle ([`FrontRecord::nose`]).
//! * The references, embedded from `data/dam_break/`: [`SURGE_FRONT_CSV`] (Martin & Moyce 1952,
//!   Koshizuka & Oka 1996 and the file DualSPHysics ships under K&O's name; its header says which
//!   of them are independent measurements) and [`DUALSPHYSICS_FRONT_CSV`] (DualSPHysics 5.4's
//!   front on its example), read by [`parse_series`] and [`parse_dualsphysics`].
use super::integrator::{Blowup, Simulation};
use super::particles::FluidRegion;
use crate::case::flume::{BoundaryModel, Diffusion, Flume, Numerics, NumericsFile, Slip};
use crate::G;
use std::time::Instant;

/// `data/dam_break/surge_front.csv`: experimental surge fronts (series, t_star, z_star).
pub const SURGE_FRONT_CSV: &str = include_str!("../../data/dam_break/surge_front.csv");
/// `data/dam_break/dualsphysics_5.4_front.csv`: DualSPHysics 5.4 on its own 2D dam-break example.
pub const DUALSPHYSICS_FRONT_CSV: &str =
    include_str!("../../data/dam_break/dualsphysics_5.4_front.csv");

/// Height below which DualSPHysics' record takes fluid particles as on the bed, in units of `a`
/// (0.05 m for its 1 m column).
pub const BED_BAND: f64 = 0.05;

/// A dam-break geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DamBreak {
    /// Column width `a` \[m\].
    pub a: f64,
    /// Column height \[m\].
    pub height: f64,
    /// Tank length from the back wall \[m\].
    pub tank: f64,
    /// Wall height \[m\].
    pub wall: f64,
}

impl DamBreak {
    /// Martin & Moyce's column (n² = 2) at Koshizuka & Oka's size: `a` = 0.146 m, 2a high, in a
    /// tank 4a long with walls 3a high.
    pub fn martin_moyce() -> Self {
        let a = 0.146;
        Self {
            a,
            height: 2.0 * a,
            tank: 4.0 * a,
            wall: 3.0 * a,
        }
    }

    /// DualSPHysics 5.4's CaseDambreakVal2D: 1 m × 2 m column, 4 m tank, 3 m walls.
    pub fn dualsphysics() -> Self {
        Self {
            a: 1.0,
            height: 2.0,
            tank: 4.0,
            wall: 3.0,
        }
    }

    /// `√(2g/a)`: multiplies t \[s\] into `T*`.
    pub fn time_scale(&self) -> f64 {
        (2.0 * G / self.a).sqrt()
    }

    /// The tank as a flume (flat bed, no damping zone); its `depth` is the column height, which
    /// sets c0 = coefsound √(g · height) as DualSPHysics does for a dam break.
    pub fn flume(&self) -> Flume {
        Flume {
            length: self.tank,
            depth: self.height,
            wall_height: self.wall,
            bed: vec![(0.0, 0.0)],
            damping: None,
        }
    }
}

/// The numerics of DualSPHysics 5.4's CaseDambreakVal2D in meadow's terms: dynamic boundary
/// particles (no-slip), coefh 1.0, coefsound 20, artificial viscosity α = 0.02, Fourtakas density
/// diffusion δ = 0.1, CFL 0.2, no shifting. (Its Verlet time stepping has no counterpart here: meadow steps
/// with the symplectic scheme.) Use 3 boundary layers (they fill 2h = 2.83 dp).
pub fn dualsphysics_numerics() -> Numerics {
    NumericsFile {
        coefh: Some(1.0),
        coefsound: Some(20.0),
        cfl: Some(0.2),
        viscosity: Some(0.02),
        diffusion: Some(Diffusion::Fourtakas),
        delta: Some(0.1),
        boundary: Some(BoundaryModel::Dbc),
        slip: Some(Slip::NoSlip),
        shifting: Some(0.0),
        // DualSPHysics applies its density diffusion to every fluid particle.
        diffusion_surface: Some(0.0),
        ..NumericsFile::default()
    }
    .validate()
    .expect("the DualSPHysics example's numerics are valid")
}

/// A simulated front record.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FrontRecord {
    /// Column width `a` \[m\].
    pub a: f64,
    /// Particle spacing \[m\].
    pub dp: f64,
    /// Times \[s\].
    pub t: Vec<f64>,
    /// `T*` of each sample.
    pub t_star: Vec<f64>,
    /// `Z*` of the half-mass leading edge ([`super::gauges::front`]), from the back wall's
    /// surface (x = 0, where the fluid's material edge starts).
    pub edge: Vec<f64>,
    /// `Z*` by DualSPHysics' measure in DualSPHysics' frame: the largest `x` of fluid particles
    /// less than [`BED_BAND`]·a above the bed, with `x` and `z` counted from the wall and bed
    /// particles nearest the fluid. meadow's nearest wall and bed particles sit dp/2 behind the
    /// wall and below the bed surface, DualSPHysics' on x = 0 and z = 0 (its fluid fills
    /// x ∈ [dp, a], z ∈ [dp, 2a]; meadow's x ∈ [dp/2, a − dp/2]), so meadow's positions are
    /// shifted by +dp/2 here: the initial column reads Z* = 1 in both.
    pub tip: Vec<f64>,
    /// `Z*` of the foremost fluid particle at any height, `x + dp/2`: its material edge from the
    /// back wall's surface (and DualSPHysics' `z_star_all` in its frame). With a wide kernel a
    /// tongue one or two particles thick runs ahead of the half-mass edge.
    pub nose: Vec<f64>,
    /// Particles (fluid and boundary).
    pub particles: usize,
    /// Time steps taken.
    pub steps: u64,
    /// Wall-clock time of the run \[s\].
    pub wall_seconds: f64,
}

/// The three front measures of the current state (see [`FrontRecord`]), in `Z*`: edge, tip,
/// nose.
fn measure(sim: &mut Simulation, geom: &DamBreak) -> (f64, f64, f64) {
    sim.refresh_cells();
    let dp = sim.par.dp;
    let edge = super::gauges::front(&sim.view(), 0.0, geom.height) / geom.a;
    let p = &sim.p;
    let band = BED_BAND * geom.a;
    let tip = (p.nb..p.len())
        .filter(|&i| p.z[i] + 0.5 * dp < band)
        .map(|i| p.x[i] + 0.5 * dp)
        .fold(f64::NAN, f64::max)
        / geom.a;
    let nose = (p.nb..p.len())
        .map(|i| p.x[i] + 0.5 * dp)
        .fold(f64::NAN, f64::max)
        / geom.a;
    (edge, tip, nose)
}

/// Run the dam break `geom` at spacing `dp` with `num` and `layers` boundary layers up to
/// `T* = t_star_end`, recording the three front measures every `dt_star` (the first sample at T* = 0;
/// each later one at the first step end at or after its time, which is recorded).
/// `progress` is called with each sample's `T*`.
pub fn run_front(
    geom: &DamBreak,
    dp: f64,
    num: &Numerics,
    layers: usize,
    t_star_end: f64,
    dt_star: f64,
    mut progress: impl FnMut(f64),
) -> Result<FrontRecord, Blowup> {
    let region = FluidRegion::Box {
        x_max: geom.a,
        z_max: geom.height,
    };
    let mut sim = Simulation::new(&geom.flume(), dp, layers, num, region, None, 0.0);
    let scale = geom.time_scale();
    let start = Instant::now();
    let mut rec = FrontRecord {
        a: geom.a,
        dp,
        t: Vec::new(),
        t_star: Vec::new(),
        edge: Vec::new(),
        tip: Vec::new(),
        nose: Vec::new(),
        particles: sim.len(),
        steps: 0,
        wall_seconds: 0.0,
    };
    let mut k = 0u64;
    loop {
        let target = k as f64 * dt_star;
        if target > t_star_end + 1e-12 {
            break;
        }
        while sim.clock.t * scale < target {
            sim.step()?;
        }
        let (edge, tip, nose) = measure(&mut sim, geom);
        rec.t.push(sim.clock.t);
        rec.t_star.push(sim.clock.t * scale);
        rec.edge.push(edge);
        rec.tip.push(tip);
        rec.nose.push(nose);
        progress(sim.clock.t * scale);
        k += 1;
    }
    rec.steps = sim.clock.step;
    rec.wall_seconds = start.elapsed().as_secs_f64();
    Ok(rec)
}

/// A reference series `Z*(T*)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Its name (`MM1952`, `KO1996`, …, or `DualSPHysics 5.4`).
    pub name: String,
    /// `T*`.
    pub t_star: Vec<f64>,
    /// `Z*`.
    pub z_star: Vec<f64>,
}

/// Data rows of a CSV text: lines that are neither comments (`#`) nor blank, the header skipped.
fn rows(text: &str) -> impl Iterator<Item = (usize, Vec<&str>)> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.starts_with('#') && !l.trim().is_empty())
        .skip(1)
        .map(|(n, l)| (n + 1, l.split(',').map(str::trim).collect()))
}

/// Parse field `k` of a row as a number, naming the line on failure.
fn number(line: usize, fields: &[&str], k: usize) -> Result<f64, String> {
    fields
        .get(k)
        .and_then(|s| s.parse::<f64>().ok())
        .ok_or_else(|| format!("line {line}: field {} is not a number", k + 1))
}

/// The series of a `series,t_star,z_star` text ([`SURGE_FRONT_CSV`]), in order of appearance.
pub fn parse_series(text: &str) -> Result<Vec<Series>, String> {
    let mut out: Vec<Series> = Vec::new();
    for (line, f) in rows(text) {
        let (t, z) = (number(line, &f, 1)?, number(line, &f, 2)?);
        match out.iter_mut().find(|s| s.name == f[0]) {
            Some(s) => {
                s.t_star.push(t);
                s.z_star.push(z);
            }
            None => out.push(Series {
                name: f[0].to_string(),
                t_star: vec![t],
                z_star: vec![z],
            }),
        }
    }
    Ok(out)
}

/// DualSPHysics' front record (`t,t_star,z_star,z_star_all`, [`DUALSPHYSICS_FRONT_CSV`]): the
/// bed front `z_star` against `t_star`.
pub fn parse_dualsphysics(text: &str) -> Result<Series, String> {
    let mut s = Series {
        name: "DualSPHysics 5.4".into(),
        t_star: Vec::new(),
        z_star: Vec::new(),
    };
    for (line, f) in rows(text) {
        s.t_star.push(number(line, &f, 1)?);
        s.z_star.push(number(line, &f, 2)?);
    }
    Ok(s)
}

/// The named series of [`SURGE_FRONT_CSV`] (panics if absent: the file is embedded and tested).
pub fn reference(name: &str) -> Series {
    parse_series(SURGE_FRONT_CSV)
        .expect("embedded surge_front.csv parses")
        .into_iter()
        .find(|s| s.name == name)
        .unwrap_or_else(|| panic!("surge_front.csv has no series {name}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The embedded references parse: the four series of surge_front.csv with their point
    /// counts, and DualSPHysics' record from T* = 0 (Z* = 1) to T* ≈ 3.
    #[test]
    fn references_parse() {
        let all = parse_series(SURGE_FRONT_CSV).unwrap();
        let names: Vec<(&str, usize)> = all
            .iter()
            .map(|s| (s.name.as_str(), s.t_star.len()))
            .collect();
        assert_eq!(
            names,
            [
                ("MM1952", 10),
                ("KO1996", 9),
                ("MM1952_table", 14),
                ("DSPH_KO", 15)
            ]
        );
        let d = parse_dualsphysics(DUALSPHYSICS_FRONT_CSV).unwrap();
        assert_eq!(d.t_star.len(), 69);
        assert_eq!((d.t_star[0], d.z_star[0]), (0.0, 1.0));
        assert!((d.t_star[68] - 3.01202).abs() < 1e-12);
        assert!(parse_series("h\nX,1,oops\n")
            .unwrap_err()
            .contains("line 2"));
    }

    /// The initial column reads Z* = 1 by all three measures (edge: the material edge x = a;
    /// tip and nose: the last column at a − dp/2, plus dp/2).
    #[test]
    fn initial_column_reads_one() {
        let g = DamBreak::martin_moyce();
        let num = dualsphysics_numerics();
        let r = run_front(&g, g.a / 30.0, &num, 3, 0.0, 0.1, |_| {}).unwrap();
        assert_eq!(r.t_star, [0.0]);
        assert!((r.edge[0] - 1.0).abs() < 0.002, "{}", r.edge[0]);
        assert!((r.tip[0] - 1.0).abs() < 1e-12, "{}", r.tip[0]);
        assert!((r.nose[0] - 1.0).abs() < 1e-12, "{}", r.nose[0]);
    }
}
