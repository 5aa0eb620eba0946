//! The workspace file: a small binary format, little-endian.
//!
//! | bytes | field |
//! |---|---|
//! | 8 | magic `HYARMWS` and a zero byte |
//! | 4 | version (u32, 1) |
//! | 4 | direction bins B (u32, 1..=32) |
//! | 8 | resolution h (f64, m, finite, > 0) |
//! | 24 | origin: low corner of voxel (0, 0, 0) (3 f64, m, world frame) |
//! | 24 | dims: voxels along x, y, z (3 u64) |
//! | 8 | samples (u64) |
//! | 4 | K, the number of arm parameters (u32, 6N + 12) |
//! | 8 K | the arm: per segment n_i, L_i, lower[0..2], upper[0..2]; the base rotation row by row and translation (f64) |
//! | 8 | payload length in bytes (u64) |
//! | ... | payload: the voxels (bins reached, one byte each, x fastest, then y, then z), as runs: a u32 count of zero voxels, a u32 count `c` of non-zero voxels, then their `c` bytes; repeated until every voxel is given |
//!
//! Loading checks every field against its rule and the payload against
//! the dims, and refuses trailing bytes.

use super::directions::MAX_DIRECTION_BINS;
use super::workspace::Workspace;
use crate::arm::model::MAX_SEGMENTS;
use crate::error::{short, Error, Result};
use std::path::Path;

const MAGIC: &[u8; 8] = b"HYARMWS\0";
/// The version of the format this build writes and reads.
pub const WORKSPACE_FILE_VERSION: u32 = 1;
/// The most voxels a file may hold (16 GiB of payload at most).
pub const MAX_FILE_VOXELS: u64 = 1 << 34;

impl Workspace {
    /// The map in the workspace file format (module `file`).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(128 + 8 * self.arm.len() + self.reached + 1024);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&WORKSPACE_FILE_VERSION.to_le_bytes());
        out.extend_from_slice(&(self.bins as u32).to_le_bytes());
        out.extend_from_slice(&self.resolution.to_le_bytes());
        for v in self.origin {
            out.extend_from_slice(&v.to_le_bytes());
        }
        for d in self.dims {
            out.extend_from_slice(&(d as u64).to_le_bytes());
        }
        out.extend_from_slice(&self.samples.to_le_bytes());
        out.extend_from_slice(&(self.arm.len() as u32).to_le_bytes());
        for v in &self.arm {
            out.extend_from_slice(&v.to_le_bytes());
        }
        let payload = encode(&self.cells);
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&payload);
        out
    }

    /// A map from the workspace file format.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field of the file that breaks
    /// its rule (`workspace file: version must be 1, got 2`).
    pub fn from_bytes(bytes: &[u8]) -> Result<Workspace> {
        parse(bytes, "workspace file")
    }

    /// Writes the map to `path` in the workspace file format.
    ///
    /// # Errors
    /// [`Error::Io`] when the file cannot be written.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        std::fs::write(path, self.to_bytes()).map_err(|e| io_error(path, e))
    }

    /// Reads a map written by [`Workspace::save`].
    ///
    /// # Errors
    /// [`Error::Io`] when the file cannot be read; [`Error::InvalidParameter`]
    /// naming the file and the field that breaks its rule.
    pub fn load(path: impl AsRef<Path>) -> Result<Workspace> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|e| io_error(path, e))?;
        parse(&bytes, &format!("workspace file {}", path.display()))
    }
}

fn io_error(path: &Path, e: std::io::Error) -> Error {
    Error::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// The runs of the payload.
fn encode(cells: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    let mut i = 0;
    let cap = u32::MAX as usize;
    while i < cells.len() {
        let z = cells[i..].iter().take(cap).take_while(|&&c| c == 0).count();
        let start = i + z;
        let c = cells[start..]
            .iter()
            .take(cap)
            .take_while(|&&c| c != 0)
            .count();
        out.extend_from_slice(&(z as u32).to_le_bytes());
        out.extend_from_slice(&(c as u32).to_le_bytes());
        out.extend_from_slice(&cells[start..start + c]);
        i = start + c;
    }
    out
}

/// A reader of the file's fields that names the field it failed on.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
    what: &'a str,
}

impl<'a> Reader<'a> {
    fn bad(&self, field: &str, value: impl std::fmt::Display, rule: impl Into<String>) -> Error {
        Error::invalid(format!("{}: {field}", self.what), value.to_string(), rule)
    }

    fn take(&mut self, field: &str, n: usize) -> Result<&'a [u8]> {
        let left = self.bytes.len() - self.at;
        if n > left {
            return Err(self.bad(
                field,
                format!("{left} bytes left"),
                format!("{n} bytes (the file is cut short)"),
            ));
        }
        let s = &self.bytes[self.at..self.at + n];
        self.at += n;
        Ok(s)
    }

    fn u32(&mut self, field: &str) -> Result<u32> {
        let mut b = [0u8; 4];
        b.copy_from_slice(self.take(field, 4)?);
        Ok(u32::from_le_bytes(b))
    }

    fn u64(&mut self, field: &str) -> Result<u64> {
        let mut b = [0u8; 8];
        b.copy_from_slice(self.take(field, 8)?);
        Ok(u64::from_le_bytes(b))
    }

    fn f64(&mut self, field: &str) -> Result<f64> {
        let v = f64::from_bits(self.u64(field)?);
        if !v.is_finite() {
            return Err(self.bad(field, v, "finite"));
        }
        Ok(v)
    }
}

/// Parses a file; `what` names it in the errors.
fn parse(bytes: &[u8], what: &str) -> Result<Workspace> {
    let mut r = Reader { bytes, at: 0, what };
    let magic = r.take("magic", 8)?;
    if magic != MAGIC {
        return Err(r.bad(
            "magic",
            format!("{magic:?}"),
            format!("{MAGIC:?} (not a workspace file)"),
        ));
    }
    let version = r.u32("version")?;
    if version != WORKSPACE_FILE_VERSION {
        return Err(r.bad("version", version, WORKSPACE_FILE_VERSION.to_string()));
    }
    let bins = r.u32("direction_bins")? as usize;
    if !(1..=MAX_DIRECTION_BINS).contains(&bins) {
        return Err(r.bad(
            "direction_bins",
            bins,
            format!("in 1..={MAX_DIRECTION_BINS}"),
        ));
    }
    let resolution = r.f64("resolution")?;
    if resolution <= 0.0 {
        return Err(r.bad("resolution", short(resolution), "finite and > 0 m"));
    }
    let origin = [r.f64("origin")?, r.f64("origin")?, r.f64("origin")?];
    let dims64 = [r.u64("dims")?, r.u64("dims")?, r.u64("dims")?];
    let voxels = dims64
        .iter()
        .try_fold(1u64, |a, &d| a.checked_mul(d))
        .filter(|&v| v <= MAX_FILE_VOXELS);
    let Some(voxels) = voxels else {
        return Err(r.bad(
            "dims",
            format!("{dims64:?}"),
            format!("at most {MAX_FILE_VOXELS} voxels in all"),
        ));
    };
    let samples = r.u64("samples")?;
    let k = r.u32("arm parameters")? as usize;
    if k < 18 || !(k - 12).is_multiple_of(6) || (k - 12) / 6 > MAX_SEGMENTS {
        return Err(r.bad(
            "arm parameters",
            k,
            format!("6 N + 12 with N in 1..={MAX_SEGMENTS}"),
        ));
    }
    let arm = (0..k).map(|_| r.f64("arm")).collect::<Result<Vec<f64>>>()?;
    let len = r.u64("payload length")?;
    let payload = r.take("payload", usize::try_from(len).unwrap_or(usize::MAX))?;
    if r.at != bytes.len() {
        return Err(r.bad(
            "length",
            bytes.len(),
            format!("{} bytes (trailing bytes)", r.at),
        ));
    }
    let cells = decode(&r, payload, voxels as usize, bins)?;
    let reached = cells.iter().filter(|&&c| c > 0).count();
    Ok(Workspace {
        resolution,
        origin,
        dims: dims64.map(|d| d as usize),
        bins,
        samples,
        arm,
        cells,
        reached,
    })
}

/// The voxels of the payload's runs (exactly `voxels`, each at most `bins`).
fn decode(r: &Reader, payload: &[u8], voxels: usize, bins: usize) -> Result<Vec<u8>> {
    let mut cells = Vec::with_capacity(voxels);
    let mut p = Reader {
        bytes: payload,
        at: 0,
        what: r.what,
    };
    while p.at < payload.len() {
        let z = p.u32("payload run")? as usize;
        let c = p.u32("payload run")? as usize;
        if cells.len() + z + c > voxels {
            return Err(r.bad(
                "payload",
                format!("more than {voxels} voxels"),
                "one byte per voxel of dims",
            ));
        }
        cells.resize(cells.len() + z, 0);
        let lit = p.take("payload run", c)?;
        if let Some(v) = lit.iter().find(|&&v| v == 0 || v as usize > bins) {
            return Err(r.bad(
                "payload",
                v,
                format!("a count of bins reached in 1..={bins}"),
            ));
        }
        cells.extend_from_slice(lit);
    }
    if cells.len() != voxels {
        return Err(r.bad(
            "payload",
            format!("{} voxels", cells.len()),
            format!("{voxels} voxels (the product of dims)"),
        ));
    }
    Ok(cells)
}
