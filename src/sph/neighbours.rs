//! Cell-linked neighbour search with cells of the kernel support (2h), and the naive all-pairs
//! oracle the tests compare it with.
//!
//! Particles are kept SORTED by cell (a stable counting sort, so the order is deterministic), with
//! per-cell start offsets `start[c] .. start[c+1]`. The cell index is column-major,
//! `c = cx·ncz + cz`, so the three cells `cz−1 ..= cz+1` of one column are contiguous and a
//! particle's neighbours lie in three contiguous index ranges (one per column `cx−1 ..= cx+1`).
//! Column-major rather than row-major (`cz·ncx + cx`, the same 3-range structure transposed)
//! because a flume is long and shallow: the three columns a particle reads span ~3·ncz cells
//! (tens of kB) instead of three full rows of the flume (hundreds of kB at dp = 0.01 m), so the
//! gather stays in cache. Boundary and fluid particles are two groups, each sorted and indexed
//! separately, so that the fluid stays one contiguous block.
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Particles per parallel task of the cell keys.
const KEY_CHUNK: usize = 2048;

/// A uniform grid of square cells covering the domain.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// Lower-left corner x \[m\].
    pub x0: f64,
    /// Lower-left corner z \[m\].
    pub z0: f64,
    /// Cell size (≥ the kernel support 2h) \[m\].
    pub size: f64,
    /// Cells along x.
    pub ncx: usize,
    /// Cells along z.
    pub ncz: usize,
}

impl Grid {
    /// A grid covering `[x0, x1] × [z0, z1]` with cells of `size`.
    pub fn new(x0: f64, x1: f64, z0: f64, z1: f64, size: f64) -> Self {
        let ncx = (((x1 - x0) / size).ceil() as usize).max(1);
        let ncz = (((z1 - z0) / size).ceil() as usize).max(1);
        Self {
            x0,
            z0,
            size,
            ncx,
            ncz,
        }
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.ncx * self.ncz
    }

    /// Upper x bound \[m\].
    pub fn x1(&self) -> f64 {
        self.x0 + self.size * self.ncx as f64
    }

    /// Upper z bound \[m\].
    pub fn z1(&self) -> f64 {
        self.z0 + self.size * self.ncz as f64
    }

    /// `(cx, cz)` of a point, clamped into the grid (points outside are caught by the run's
    /// domain check; clamping keeps the search safe meanwhile).
    #[inline(always)]
    pub fn cell_xz(&self, x: f64, z: f64) -> (usize, usize) {
        // Truncation equals floor for non-negative values, and `as usize` saturates negatives
        // and NaN to 0 (clamped like every point outside the grid).
        let cx = (((x - self.x0) / self.size) as usize).min(self.ncx - 1);
        let cz = (((z - self.z0) / self.size) as usize).min(self.ncz - 1);
        (cx, cz)
    }

    /// Cell index `cx·ncz + cz` of a point (column-major, see the module doc).
    #[inline(always)]
    pub fn cell(&self, x: f64, z: f64) -> usize {
        let (cx, cz) = self.cell_xz(x, z);
        cx * self.ncz + cz
    }

    /// Whether a point lies inside the grid.
    pub fn contains(&self, x: f64, z: f64) -> bool {
        x >= self.x0 && x < self.x1() && z >= self.z0 && z < self.z1()
    }

    /// The (up to) three contiguous cell-index ranges `[lo, hi]` around point `(x, z)`: for each
    /// column `cx−1 ..= cx+1` inside the grid, the first and last cell of `cz−1 ..= cz+1`.
    #[inline(always)]
    pub fn ranges(&self, x: f64, z: f64) -> ([(usize, usize); 3], usize) {
        let (cx, cz) = self.cell_xz(x, z);
        let lo_z = cz.saturating_sub(1);
        let hi_z = (cz + 1).min(self.ncz - 1);
        let mut out = [(0, 0); 3];
        let mut n = 0;
        let lo_x = cx.saturating_sub(1);
        let hi_x = (cx + 1).min(self.ncx - 1);
        for col in lo_x..=hi_x {
            out[n] = (col * self.ncz + lo_z, col * self.ncz + hi_z);
            n += 1;
        }
        (out, n)
    }
}

/// A stable counting sort of `n` particles by cell: returns the permutation `perm` (new position
/// `i` holds old particle `perm[i]`) and the cell start offsets (`cells + 1` entries). `key` is
/// reused scratch (the cell of each old particle).
pub fn sort_by_cell(
    grid: &Grid,
    x: &[f64],
    z: &[f64],
    key: &mut Vec<u32>,
    perm: &mut Vec<u32>,
    start: &mut Vec<u32>,
) {
    let n = x.len();
    let nc = grid.cells();
    key.clear();
    key.resize(n, 0);
    // The keys in parallel (each depends only on its own particle).
    key.par_chunks_mut(KEY_CHUNK)
        .zip(x.par_chunks(KEY_CHUNK).zip(z.par_chunks(KEY_CHUNK)))
        .for_each(|(k, (x, z))| {
            for ((k, &x), &z) in k.iter_mut().zip(x).zip(z) {
                *k = grid.cell(x, z) as u32;
            }
        });
    start.clear();
    start.resize(nc + 1, 0);
    for &k in key.iter() {
        start[k as usize + 1] += 1;
    }
    for c in 0..nc {
        start[c + 1] += start[c];
    }
    perm.clear();
    perm.resize(n, 0);
    // Scatter with a running cursor per cell (stable: old order kept within a cell).
    let mut cursor: Vec<u32> = start[..nc].to_vec();
    for (i, &k) in key.iter().enumerate() {
        let c = &mut cursor[k as usize];
        perm[*c as usize] = i as u32;
        *c += 1;
    }
}

/// Apply a permutation to a slice in place (`v[i] ← v_old[perm[i]]`) through `scratch`.
pub fn permute_range<T: Copy>(v: &mut [T], perm: &[u32], scratch: &mut Vec<T>) {
    scratch.clear();
    scratch.extend(perm.iter().map(|&p| v[p as usize]));
    v.copy_from_slice(scratch);
}

/// Neighbours of every point within `radius` (strictly closer), by the cell list, each list
/// sorted by index. `x`, `z` need not be sorted; used by the tests and as a reference API.
pub fn neighbours_cell_list(x: &[f64], z: &[f64], radius: f64) -> Vec<Vec<usize>> {
    let (mut xmin, mut xmax, mut zmin, mut zmax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (&a, &b) in x.iter().zip(z) {
        xmin = xmin.min(a);
        xmax = xmax.max(a);
        zmin = zmin.min(b);
        zmax = zmax.max(b);
    }
    let grid = Grid::new(
        xmin - radius,
        xmax + radius,
        zmin - radius,
        zmax + radius,
        radius,
    );
    let (mut key, mut perm, mut start) = (Vec::new(), Vec::new(), Vec::new());
    sort_by_cell(&grid, x, z, &mut key, &mut perm, &mut start);
    let r2 = radius * radius;
    (0..x.len())
        .map(|a| {
            let (ranges, nr) = grid.ranges(x[a], z[a]);
            let mut out = Vec::new();
            for &(lo, hi) in &ranges[..nr] {
                for &p in &perm[start[lo] as usize..start[hi + 1] as usize] {
                    let b = p as usize;
                    let (dx, dz) = (x[a] - x[b], z[a] - z[b]);
                    if b != a && dx * dx + dz * dz < r2 {
                        out.push(b);
                    }
                }
            }
            out.sort_unstable();
            out
        })
        .collect()
}

/// The naive O(n²) oracle: neighbours of every point within `radius` (strictly closer).
pub fn neighbours_naive(x: &[f64], z: &[f64], radius: f64) -> Vec<Vec<usize>> {
    let r2 = radius * radius;
    (0..x.len())
        .map(|a| {
            (0..x.len())
                .filter(|&b| {
                    let (dx, dz) = (x[a] - x[b], z[a] - z[b]);
                    b != a && dx * dx + dz * dz < r2
                })
                .collect()
        })
        .collect()
}
