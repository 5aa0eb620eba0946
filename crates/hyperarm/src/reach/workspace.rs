//! The arm's workspace as a voxel map: which voxels the end point reaches
//! within the joint limits of eq. 28, and in each the share of the
//! direction bins its end axis reaches in the voxel's dexterity cell (the
//! dexterity).
//!
//! Built by a flood fill over the grid and by sampling ([`Workspace::build`],
//! `flood`, `sampling`): every voxel it holds is reached by a configuration
//! within the limits (its end point lies in it), and the flood misses few
//! (`docs/reach.md` has the check against the solver and how the dexterity
//! converges with the samples). Stored as one byte per voxel (the number of
//! bins reached, 0 for none) over the box of the reached voxels, world axes.

use crate::arm::model::Arm;
use crate::frame::Frame;
use nalgebra::{Matrix3, Vector3};

/// A workspace map of one arm.
#[derive(Debug, Clone, PartialEq)]
pub struct Workspace {
    pub(crate) resolution: f64,
    /// The low corner of voxel (0, 0, 0) (m, world frame).
    pub(crate) origin: [f64; 3],
    /// Voxels along x, y, z.
    pub(crate) dims: [usize; 3],
    pub(crate) bins: usize,
    pub(crate) samples: u64,
    /// The arm's parameters ([`arm_key`]).
    pub(crate) arm: Vec<f64>,
    /// Bins reached per voxel, x fastest, then y, then z.
    pub(crate) cells: Vec<u8>,
    /// Voxels with at least one bin.
    pub(crate) reached: usize,
}

/// A plane of the workspace through the base axis ([`Workspace::slice`]).
#[derive(Debug, Clone, PartialEq)]
pub struct WorkspaceSlice {
    /// The azimuth of the plane about the base z-axis, from the base x-axis
    /// (rad).
    pub azimuth: f64,
    /// The side of a cell (m), the map's resolution.
    pub resolution: f64,
    /// The base origin (m, world frame): the cell coordinates are measured
    /// from it.
    pub centre: [f64; 3],
    /// The in-plane axis perpendicular to the base axis (unit, world
    /// frame): `R_base (cos azimuth, sin azimuth, 0)`.
    pub radial: [f64; 3],
    /// The base z-axis (unit, world frame).
    pub axis: [f64; 3],
    /// Coordinates `(s, t)` (m) of the centre of cell (0, 0) along
    /// `radial` and `axis`; cell `(i, j)` is at `(s + i h, t + j h)`.
    pub origin: [f64; 2],
    /// Cells along `radial` (columns) and along `axis` (rows).
    pub dims: [usize; 2],
    /// The dexterity of each cell (0: not reached), row by row (row j at
    /// `t + j h`), `dims[0]` per row.
    pub dexterity: Vec<f64>,
}

/// The parameters of an arm a map belongs to: per segment `n_i, L_i` and
/// the four limits, then the base rotation (row by row) and translation.
pub(crate) fn arm_key(arm: &Arm) -> Vec<f64> {
    let mut k = Vec::with_capacity(6 * arm.segment_count() + 12);
    for s in arm.segments() {
        k.extend_from_slice(&[s.subsegments as f64, s.link_length]);
        k.extend_from_slice(&s.limits.lower);
        k.extend_from_slice(&s.limits.upper);
    }
    let b = arm.base();
    for r in 0..3 {
        k.extend((0..3).map(|c| b.rotation[(r, c)]));
    }
    k.extend_from_slice(b.translation.as_slice());
    k
}

impl Workspace {
    /// The side of a voxel (m).
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// The low corner of voxel (0, 0, 0) (m, world frame).
    pub fn origin(&self) -> [f64; 3] {
        self.origin
    }

    /// The voxels along x, y and z.
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }

    /// The number of direction bins.
    pub fn direction_bins(&self) -> usize {
        self.bins
    }

    /// The samples (configurations) the map was built from.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// The number of reached voxels.
    pub fn reached_voxels(&self) -> usize {
        self.reached
    }

    /// The reach of the map's arm (m): the length of its straight arm.
    pub fn reach(&self) -> f64 {
        let n = (self.arm.len() - 12) / 6;
        (0..n).map(|i| self.arm[6 * i] * self.arm[6 * i + 1]).sum()
    }

    /// The base pose of the map's arm.
    pub fn base(&self) -> Frame {
        let k = &self.arm[self.arm.len() - 12..];
        Frame::new(
            Matrix3::from_row_slice(&k[..9]),
            Vector3::new(k[9], k[10], k[11]),
        )
    }

    /// Whether the map was built for `arm` (same segments, limits and base).
    pub fn matches(&self, arm: &Arm) -> bool {
        let k = arm_key(arm);
        k.len() == self.arm.len()
            && k.iter()
                .zip(&self.arm)
                .all(|(a, b)| a.to_bits() == b.to_bits())
    }

    /// The volume of the reached voxels (m^3): the workspace's volume and
    /// the part of the voxels the boundary cuts that lies outside it, which
    /// shrinks with the resolution.
    pub fn volume(&self) -> f64 {
        self.reached as f64 * self.resolution.powi(3)
    }

    /// The box of the reached voxels, low and high corners (m, world
    /// frame); `None` when none is.
    pub fn bounds(&self) -> Option<([f64; 3], [f64; 3])> {
        if self.reached == 0 {
            return None;
        }
        let hi = std::array::from_fn(|k| self.origin[k] + self.dims[k] as f64 * self.resolution);
        Some((self.origin, hi))
    }

    /// The voxel indices of `p`, when inside the map's box.
    fn voxel(&self, p: &Vector3<f64>) -> Option<[usize; 3]> {
        let mut v = [0; 3];
        for k in 0..3 {
            let u = ((p[k] - self.origin[k]) / self.resolution).floor();
            if !(u >= 0.0 && u < self.dims[k] as f64) {
                return None;
            }
            v[k] = u as usize;
        }
        Some(v)
    }

    fn index(&self, v: [usize; 3]) -> usize {
        (v[2] * self.dims[1] + v[1]) * self.dims[0] + v[0]
    }

    fn centre(&self, v: [usize; 3]) -> [f64; 3] {
        std::array::from_fn(|k| self.origin[k] + (v[k] as f64 + 0.5) * self.resolution)
    }

    /// Whether the voxel of `p` (m, world frame) was reached.
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        self.voxel(p).is_some_and(|v| self.cells[self.index(v)] > 0)
    }

    /// The share of the direction bins the end axis reached in the
    /// dexterity cell of the voxel of `p`, in [0, 1] (0 where the voxel is
    /// not reached).
    pub fn dexterity(&self, p: &Vector3<f64>) -> f64 {
        match self.voxel(p) {
            Some(v) => self.cells[self.index(v)] as f64 / self.bins as f64,
            None => 0.0,
        }
    }

    /// The centres of the reached voxels (m, world frame) and their
    /// dexterities, x fastest, then y, then z.
    pub fn reached_centres(&self) -> (Vec<[f64; 3]>, Vec<f64>) {
        self.reached_centres_at_most(usize::MAX)
    }

    /// [`Workspace::reached_centres`] of at most `max` voxels: every
    /// `ceil(reached / max)`-th reached voxel in that order (all when `max`
    /// is at least the reached voxels; none when 0).
    pub fn reached_centres_at_most(&self, max: usize) -> (Vec<[f64; 3]>, Vec<f64>) {
        if max == 0 {
            return (Vec::new(), Vec::new());
        }
        let every = self.reached.div_ceil(max).max(1);
        let k = self.reached.div_ceil(every);
        let mut centres = Vec::with_capacity(k);
        let mut dexterity = Vec::with_capacity(k);
        let [nx, ny, _] = self.dims;
        let held = self.cells.iter().enumerate().filter(|(_, &c)| c > 0);
        for (i, &c) in held.step_by(every) {
            centres.push(self.centre([i % nx, (i / nx) % ny, i / (nx * ny)]));
            dexterity.push(c as f64 / self.bins as f64);
        }
        (centres, dexterity)
    }

    /// The centre of the reached voxel nearest `p` and its distance (m);
    /// `None` when no voxel is reached. Searched in cubic shells about the
    /// voxel of `p` (clamped into the map) until no nearer centre can lie
    /// further out.
    pub fn nearest(&self, p: &Vector3<f64>) -> Option<([f64; 3], f64)> {
        if self.reached == 0 {
            return None;
        }
        let h = self.resolution;
        let c: [usize; 3] = std::array::from_fn(|k| {
            let u = ((p[k] - self.origin[k]) / h).floor();
            u.clamp(0.0, (self.dims[k] - 1) as f64) as usize
        });
        let cc = self.centre(c);
        let d0 = (0..3).map(|k| (cc[k] - p[k]).powi(2)).sum::<f64>().sqrt();
        let mut best: Option<([f64; 3], f64)> = None;
        let max_r = *self.dims.iter().max().unwrap_or(&0);
        for r in 0..=max_r {
            if best.is_some_and(|(_, d)| r as f64 * h - d0 > d) {
                break;
            }
            self.shell(c, r, |v| {
                if self.cells[self.index(v)] > 0 {
                    let x = self.centre(v);
                    let d = (0..3).map(|k| (x[k] - p[k]).powi(2)).sum::<f64>().sqrt();
                    if best.is_none_or(|(_, b)| d < b) {
                        best = Some((x, d));
                    }
                }
            });
        }
        best
    }

    /// Calls `visit` on every voxel of the map at Chebyshev distance `r`
    /// from `c`: whole rows of x where z or y is on the shell, else the two
    /// ends of the row.
    fn shell(&self, c: [usize; 3], r: usize, mut visit: impl FnMut([usize; 3])) {
        let range = |k: usize| c[k].saturating_sub(r)..=(c[k] + r).min(self.dims[k] - 1);
        let on = |k: usize, v: usize| v.abs_diff(c[k]) == r;
        for z in range(2) {
            for y in range(1) {
                if on(2, z) || on(1, y) {
                    for x in range(0) {
                        visit([x, y, z]);
                    }
                    continue;
                }
                if let Some(x) = c[0].checked_sub(r) {
                    visit([x, y, z]);
                }
                if c[0] + r < self.dims[0] {
                    visit([c[0] + r, y, z]);
                }
            }
        }
    }

    /// The plane through the base axis at `azimuth` (rad, about the base
    /// z-axis from the base x-axis), `reach` on either side of the base
    /// along both in-plane axes, sampled at the map's resolution: each cell
    /// holds the dexterity of the voxel of its centre.
    pub fn slice(&self, azimuth: f64) -> WorkspaceSlice {
        let h = self.resolution;
        let b = self.base();
        let (s, c) = azimuth.sin_cos();
        let radial = b.rotation * Vector3::new(c, s, 0.0);
        let axis = b.rotation * Vector3::z();
        let half = (self.reach() / h).ceil() as usize;
        let n = 2 * half + 1;
        let o = -(half as f64) * h;
        let mut dexterity = Vec::with_capacity(n * n);
        for j in 0..n {
            for i in 0..n {
                let p = b.translation + radial * (o + i as f64 * h) + axis * (o + j as f64 * h);
                dexterity.push(self.dexterity(&p));
            }
        }
        WorkspaceSlice {
            azimuth,
            resolution: h,
            centre: b.translation.into(),
            radial: radial.into(),
            axis: axis.into(),
            origin: [o, o],
            dims: [n, n],
            dexterity,
        }
    }
}
