//! What a run writes besides `summary.json`: `gauges.csv` (flushed row by row, so a stopped or
//! interrupted run keeps what it measured), the VTU/PVD snapshots for ParaView and the PNG
//! snapshots.
use super::{io_err, RunError};
use crate::case::Case;
use crate::sph::integrator::Params;
use crate::sph::particles::Particles;
use serde::{Deserialize, Serialize};
use std::io::{Seek, Write};
use std::path::Path;

/// `gauges.csv`: a header `time,<columns>` and one row per output time, each value in Rust's
/// shortest round-trip form.
pub struct GaugeCsv {
    file: std::fs::File,
    /// Bytes written so far (what a checkpoint records; the file is cut back to it on resume).
    pub bytes: u64,
}

impl GaugeCsv {
    /// A new file at `path` with the header of `columns`.
    pub fn create(path: &Path, columns: &[String]) -> Result<Self, RunError> {
        let file = std::fs::File::create(path).map_err(io_err("gauges.csv"))?;
        let mut csv = Self { file, bytes: 0 };
        let mut header = String::from("time");
        for c in columns {
            header.push(',');
            header.push_str(c);
        }
        header.push('\n');
        csv.write(&header)?;
        Ok(csv)
    }

    /// The file at `path` cut back to its first `bytes` bytes (what a checkpoint recorded), to
    /// be continued.
    pub fn resume(path: &Path, bytes: u64) -> Result<Self, RunError> {
        let mut file = std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(io_err("gauges.csv"))?;
        file.set_len(bytes).map_err(io_err("gauges.csv"))?;
        file.seek(std::io::SeekFrom::End(0))
            .map_err(io_err("gauges.csv"))?;
        Ok(Self { file, bytes })
    }

    /// One row: time `t`, then the values.
    pub fn row(&mut self, t: f64, values: &[f64]) -> Result<(), RunError> {
        let mut line = format!("{t}");
        for x in values {
            line.push(',');
            line.push_str(&format!("{x}"));
        }
        line.push('\n');
        self.write(&line)
    }

    fn write(&mut self, text: &str) -> Result<(), RunError> {
        self.file
            .write_all(text.as_bytes())
            .map_err(io_err("gauges.csv"))?;
        self.file.flush().map_err(io_err("gauges.csv"))?;
        self.bytes += text.len() as u64;
        Ok(())
    }
}

/// Which snapshots have been written (checkpointed).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
pub struct Snapshots {
    /// Next VTU index.
    pub next_vtu: u64,
    /// Next PNG index.
    pub next_png: u64,
    /// VTU files written so far `(t, name)` (the PVD collection lists them all).
    pub vtu_files: Vec<(f64, String)>,
}

impl Snapshots {
    /// Write the snapshots due at time `t` into `dir`: `vtu/snap_NNNNN.vtu` (and the PVD
    /// collection `snapshots.pvd`) every `output.vtu_interval`, `png/snap_NNNNN.png` every
    /// `output.png_interval`.
    pub fn write_due(
        &mut self,
        case: &Case,
        dir: &Path,
        t: f64,
        p: &Particles,
        par: &Params,
    ) -> Result<(), RunError> {
        let eps = 1e-9;
        if let Some(iv) = case.output.vtu_interval {
            if t + eps >= self.next_vtu as f64 * iv {
                self.vtu(dir, t, p, par)?;
            }
        }
        if let Some(iv) = case.output.png_interval {
            if t + eps >= self.next_png as f64 * iv {
                self.png(case, dir, t, p, par)?;
            }
        }
        Ok(())
    }

    fn vtu(&mut self, dir: &Path, t: f64, p: &Particles, par: &Params) -> Result<(), RunError> {
        let vdir = dir.join("vtu");
        std::fs::create_dir_all(&vdir).map_err(io_err("vtu/"))?;
        let name = format!("snap_{:05}.vtu", self.next_vtu);
        let pres: Vec<f64> = p.rho.iter().map(|&r| par.eos.pressure(r)).collect();
        let kind = fluid_flags(p);
        let snap = crate::io::vtu::Snapshot {
            x: &p.x,
            z: &p.z,
            u: &p.u,
            w: &p.w,
            rho: &p.rho,
            p: &pres,
            kind: &kind,
        };
        crate::io::vtu::write_vtu(&vdir.join(&name), &snap).map_err(io_err(name.clone()))?;
        self.vtu_files.push((t, format!("vtu/{name}")));
        crate::io::vtu::write_pvd(&dir.join("snapshots.pvd"), &self.vtu_files)
            .map_err(io_err("snapshots.pvd"))?;
        self.next_vtu += 1;
        Ok(())
    }

    fn png(
        &mut self,
        case: &Case,
        dir: &Path,
        t: f64,
        p: &Particles,
        par: &Params,
    ) -> Result<(), RunError> {
        let pdir = dir.join("png");
        std::fs::create_dir_all(&pdir).map_err(io_err("png/"))?;
        let kind = fluid_flags(p);
        let path = pdir.join(format!("snap_{:05}.png", self.next_png));
        let canopies = canopy_outlines(case);
        let frame = crate::plot::snapshot::Frame {
            t,
            dp: par.dp,
            x: &p.x,
            z: &p.z,
            u: &p.u,
            kind: &kind,
            canopies: &canopies,
            crop: case.output.png_x,
        };
        crate::plot::snapshot::draw(&path, &frame)
            .map_err(|e| RunError::Other(format!("png snapshot: {e}")))?;
        self.next_png += 1;
        Ok(())
    }
}

/// 0 for a boundary particle, 1 for a fluid one, in index order.
fn fluid_flags(p: &Particles) -> Vec<u8> {
    (0..p.len()).map(|i| u8::from(i >= p.nb)).collect()
}

/// The canopy outlines of a case's patches for the PNG snapshots: the bed under each patch
/// (its end points and the bed vertices between them) and the canopy top at the rest height
/// above it; the drag height too where an effective height differs from it.
pub fn canopy_outlines(case: &Case) -> Vec<crate::plot::snapshot::CanopyOutline> {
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
