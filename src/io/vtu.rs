//! VTK XML UnstructuredGrid (`.vtu`) particle snapshots and the ParaView `.pvd` collection that
//! indexes them by time (VTK file formats, Kitware, "VTK User's Guide" ch. 19). ASCII, one
//! `VTK_VERTEX` cell per particle; points are `(x, 0, z)` so that ParaView shows the x–z plane.
use std::io::Write;
use std::path::Path;

/// One snapshot's arrays (any order; boundary and fluid together).
pub struct Snapshot<'a> {
    /// x \[m\].
    pub x: &'a [f64],
    /// z \[m\].
    pub z: &'a [f64],
    /// Horizontal velocity [m/s].
    pub u: &'a [f64],
    /// Vertical velocity [m/s].
    pub w: &'a [f64],
    /// Density [kg/m³].
    pub rho: &'a [f64],
    /// Pressure \[Pa\].
    pub p: &'a [f64],
    /// 0 boundary, 1 fluid.
    pub kind: &'a [u8],
}

/// Write a `.vtu` file.
pub fn write_vtu(path: &Path, s: &Snapshot) -> std::io::Result<()> {
    let n = s.x.len();
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(f, "<?xml version=\"1.0\"?>")?;
    writeln!(
        f,
        "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">"
    )?;
    writeln!(
        f,
        "<UnstructuredGrid><Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">"
    )?;
    writeln!(f, "<PointData Scalars=\"rho\" Vectors=\"velocity\">")?;
    writeln!(
        f,
        "<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">"
    )?;
    for i in 0..n {
        writeln!(f, "{} 0 {}", s.u[i], s.w[i])?;
    }
    writeln!(f, "</DataArray>")?;
    for (name, a) in [("rho", s.rho), ("pressure", s.p)] {
        writeln!(
            f,
            "<DataArray type=\"Float64\" Name=\"{name}\" format=\"ascii\">"
        )?;
        for v in a {
            writeln!(f, "{v}")?;
        }
        writeln!(f, "</DataArray>")?;
    }
    writeln!(
        f,
        "<DataArray type=\"UInt8\" Name=\"type\" format=\"ascii\">"
    )?;
    for v in s.kind {
        writeln!(f, "{v}")?;
    }
    writeln!(f, "</DataArray></PointData>")?;
    writeln!(
        f,
        "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">"
    )?;
    for i in 0..n {
        writeln!(f, "{} 0 {}", s.x[i], s.z[i])?;
    }
    writeln!(f, "</DataArray></Points>")?;
    writeln!(
        f,
        "<Cells><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">"
    )?;
    for i in 0..n {
        writeln!(f, "{i}")?;
    }
    writeln!(
        f,
        "</DataArray><DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">"
    )?;
    for i in 0..n {
        writeln!(f, "{}", i + 1)?;
    }
    writeln!(
        f,
        "</DataArray><DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">"
    )?;
    for _ in 0..n {
        writeln!(f, "1")?;
    }
    writeln!(
        f,
        "</DataArray></Cells></Piece></UnstructuredGrid></VTKFile>"
    )?;
    f.flush()
}

/// Write a `.pvd` collection listing `(time, relative file name)`.
pub fn write_pvd(path: &Path, entries: &[(f64, String)]) -> std::io::Result<()> {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(f, "<?xml version=\"1.0\"?>")?;
    writeln!(
        f,
        "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\"><Collection>"
    )?;
    for (t, name) in entries {
        writeln!(
            f,
            "<DataSet timestep=\"{t}\" group=\"\" part=\"0\" file=\"{name}\"/>"
        )?;
    }
    writeln!(f, "</Collection></VTKFile>")?;
    f.flush()
}
