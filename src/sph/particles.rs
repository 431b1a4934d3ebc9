//! Particle state as a structure of arrays, and the initial layout of a flume.
//!
//! Boundary particles come first (`0 .. nb`), fluid particles after (`nb .. n`); each group is
//! kept sorted by cell (see [`crate::sph::neighbours`]), so the fluid is one contiguous block that
//! the vegetation hook receives as plain slices.
//!
//! Layout (all on one lattice of spacing dp, offset by dp/2 so that each fluid particle owns the
//! square `dp × dp` around it): fluid at `x = (i + ½) dp`, `z = (j + ½) dp` wherever
//! `z_bed(x) < z < depth` (or inside the dam-break box); bed particles in the `layers` lattice rows
//! below the bed; the end wall in `layers` columns beyond `x = length`; the piston in `layers`
//! columns behind `x = 0`, above the bed, from the bed to the wall top. The bed continues behind
//! the piston far enough for its largest backward excursion. With dynamic boundaries the wall acts
//! about dp/2 in front of the first boundary layer, i.e. at the bed `z = 0`, at `x = 0` and at
//! `x = length`.
use crate::case::flume::Flume;
use serde::{Deserialize, Serialize};

/// Boundary particle that does not move.
pub const FIXED: u8 = 0;
/// Boundary particle moving with the piston.
pub const PISTON: u8 = 1;

/// The particle arrays (SoA). Indices `0..nb` are boundary, `nb..` fluid.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct Particles {
    /// Number of boundary particles.
    pub nb: usize,
    /// x \[m\].
    pub x: Vec<f64>,
    /// z \[m\].
    pub z: Vec<f64>,
    /// Horizontal velocity [m/s].
    pub u: Vec<f64>,
    /// Vertical velocity [m/s].
    pub w: Vec<f64>,
    /// Density [kg/m³].
    pub rho: Vec<f64>,
    /// Original index (stable identity through the reordering).
    pub id: Vec<u32>,
    /// Boundary: `FIXED` or `PISTON` (fluid entries unused).
    pub kind: Vec<u8>,
    /// Boundary: rest x of the particle (the piston adds its displacement).
    pub xrest: Vec<f64>,
    /// Boundary: x offset from the particle to its ghost node, its mirror image across the
    /// wall (modified dynamic boundary, [`crate::sph::boundary`]); fluid entries 0.
    pub gdx: Vec<f64>,
    /// Boundary: z offset from the particle to its ghost node; fluid entries 0.
    pub gdz: Vec<f64>,
}

impl Particles {
    /// Total number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Number of fluid particles.
    pub fn nf(&self) -> usize {
        self.x.len() - self.nb
    }
}

/// Where the fluid starts: below the still-water level everywhere, or a dam-break box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FluidRegion {
    /// `z_bed(x) < z < depth` over the whole flume.
    BelowSwl,
    /// `0 < x < x_max`, `z_bed < z < z_max` (a column released at t = 0).
    Box {
        /// Right edge of the column \[m\].
        x_max: f64,
        /// Column height \[m\].
        z_max: f64,
    },
}

/// Build the initial particles. Densities are set by the caller (hydrostatic).
/// `back` is the length the bed extends behind the piston \[m\].
pub fn layout(flume: &Flume, dp: f64, layers: usize, region: FluidRegion, back: f64) -> Particles {
    let mut p = Particles::default();
    let layers = layers as i64;
    let nx = (flume.length / dp).round() as i64; // fluid columns 0..nx
    let top = flume.wall_height;
    let nzt = (top / dp).round() as i64;
    let nback = (back / dp).ceil() as i64 + layers;
    let push_b = |x: f64, z: f64, kind: u8, p: &mut Particles| {
        p.x.push(x);
        p.z.push(z);
        p.kind.push(kind);
        p.xrest.push(x);
    };
    let lat = |i: i64| (i as f64 + 0.5) * dp;
    // Bed: rows below the local bed height, for columns from behind the piston to the end wall.
    for i in -nback..nx + layers {
        let x = lat(i);
        let zb = flume.bed_z(x.clamp(0.0, flume.length));
        let jb = (zb / dp).round() as i64; // the lattice row index where fluid starts
        for j in jb - layers..jb {
            push_b(x, lat(j), FIXED, &mut p);
        }
    }
    // End wall: columns beyond the flume end, from the bed to the wall top.
    let zb_end = flume.bed_z(flume.length);
    let jb_end = (zb_end / dp).round() as i64;
    for i in nx..nx + layers {
        for j in jb_end..(nzt + jb_end) {
            push_b(lat(i), lat(j), FIXED, &mut p);
        }
    }
    // Piston: columns behind x = 0, from the bed to the wall top.
    let jb0 = (flume.bed_z(0.0) / dp).round() as i64;
    for i in -layers..0 {
        for j in jb0..(nzt + jb0) {
            push_b(lat(i), lat(j), PISTON, &mut p);
        }
    }
    p.nb = p.x.len();
    // Fluid.
    let nz = ((flume.depth.max(flume.wall_height)) / dp).ceil() as i64 + 1;
    for i in 0..nx {
        let x = lat(i);
        let zb = flume.bed_z(x);
        let jb = (zb / dp).round() as i64;
        for j in jb..nz {
            let z = lat(j);
            let inside = match region {
                FluidRegion::BelowSwl => z < flume.depth,
                FluidRegion::Box { x_max, z_max } => x < x_max && z < z_max,
            };
            if inside && z > zb {
                p.x.push(x);
                p.z.push(z);
                p.kind.push(FIXED);
                p.xrest.push(x);
            }
        }
    }
    let n = p.x.len();
    let (gdx, gdz) =
        super::boundary::ghost_offsets(flume, &p.x[..p.nb], &p.z[..p.nb], &p.kind[..p.nb]);
    p.gdx = gdx;
    p.gdz = gdz;
    p.gdx.resize(n, 0.0);
    p.gdz.resize(n, 0.0);
    p.u = vec![0.0; n];
    p.w = vec![0.0; n];
    p.rho = vec![0.0; n];
    p.id = (0..n as u32).collect();
    p
}
