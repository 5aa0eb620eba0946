//! How the workspace map finds every reachable voxel: a flood fill over the
//! voxel grid from seed configurations, each new voxel reached by a damped
//! least-squares step of a neighbour's configuration and confirmed on the
//! full chain.
//!
//! Uniform samples of the joint box pile up in the middle of the workspace
//! and rarely reach its thin parts, so a map made of them alone converges
//! slowly (`docs/reach.md`). The flood instead walks the grid: every filled
//! voxel keeps the active angles that reach it; an empty face neighbour is
//! tried from them by up to [`STEPS`] damped least-squares steps of the
//! position (`(J J^T + lambda I) y = c - p`, `dtheta = J^T y`, `J` the 3 x 2N
//! position rows of the real arm's Jacobian, eq. 1 through the chain rule)
//! toward the neighbour's centre `c`, within the exact joint box of eq. 28
//! (a coordinate at a bound the step drives further out is held and the
//! step solved again without it). The neighbour is filled when the end of
//! the full chain ([`Arm::fk_joints_unchecked`]) lands in it: every voxel
//! the flood fills is reached by a configuration within the limits.
//!
//! The fill goes in breadth-first layers, on all cores. An empty voxel is
//! tried, in a layer, only from its neighbour of that layer with the lowest
//! index, so the voxels filled and the angles kept do not depend on the
//! order nor on the number of threads; one a layer could not fill is tried
//! again from its neighbours of later layers.

use super::directions::DirectionBins;
use crate::arm::model::Arm;
use crate::error::{Error, Result};
use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU8, Ordering};

/// The grid of a build: the cube of side `2 reach + h` centred on the base
/// (the base at a voxel centre); or the grid of its dexterity cells (side
/// `k h`, the same low corner).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Grid {
    pub(crate) h: f64,
    pub(crate) origin: [f64; 3],
    pub(crate) n: usize,
}

impl Grid {
    /// The flat index of the voxel of `p`, when inside.
    #[inline(always)]
    pub(crate) fn index(&self, p: [f64; 3]) -> Option<usize> {
        let inv = 1.0 / self.h;
        let mut idx = 0;
        for k in (0..3).rev() {
            let u = (p[k] - self.origin[k]) * inv;
            if !(u >= 0.0 && u < self.n as f64) {
                return None;
            }
            idx = idx * self.n + u as usize;
        }
        Some(idx)
    }

    /// The indices along x, y, z of voxel `i`.
    #[inline(always)]
    fn coords(&self, i: usize) -> [usize; 3] {
        [i % self.n, (i / self.n) % self.n, i / (self.n * self.n)]
    }

    /// The centre of voxel `i` (m).
    pub(crate) fn centre(&self, i: usize) -> [f64; 3] {
        let v = self.coords(i);
        std::array::from_fn(|k| self.origin[k] + (v[k] as f64 + 0.5) * self.h)
    }

    /// The index, in this grid of cells of `k` voxels a side, of the cell of
    /// voxel `v` of `fine`.
    #[inline(always)]
    pub(crate) fn cell_of(&self, fine: &Grid, v: usize, k: usize) -> usize {
        let x = fine.coords(v);
        (x[2] / k * self.n + x[1] / k) * self.n + x[0] / k
    }
}

/// Not reached (yet).
pub(crate) const EMPTY: u8 = 0;
/// Reached in an earlier layer.
const FILLED: u8 = 1;
/// Reached in the layer being expanded.
const LAYER: u8 = 2;
/// Reached while expanding the layer: the next one.
const NEXT: u8 = 3;
/// Steps of a try toward a neighbour's centre.
pub(crate) const STEPS: usize = 3;
/// The damping `lambda` of a step relative to the trace of `J J^T`.
const DAMPING: f64 = 1e-9;
/// Entries of a layer per task of the thread pool.
const CHUNK: usize = 256;

/// The voxels of a flood and their state, and the cell masks of the
/// dexterity its configurations add their end axes to.
pub(crate) struct Flood<'a> {
    pub(crate) arm: &'a Arm,
    pub(crate) grid: &'a Grid,
    /// The dexterity cells: `grid` coarsened `k` times.
    pub(crate) cells: &'a Grid,
    pub(crate) k: usize,
    pub(crate) bins: &'a DirectionBins,
    pub(crate) masks: &'a [AtomicU32],
    /// One state per voxel of `grid`.
    pub(crate) state: &'a [AtomicU8],
}

/// One layer (or a part of one): the voxels and the angles that reach
/// them (`N` pairs each).
#[derive(Default)]
struct Layer {
    voxels: Vec<usize>,
    theta: Vec<[f64; 2]>,
}

/// The buffers of one thread's expansions.
struct Worker {
    /// The Jacobian of the voxel expanded.
    cols0: Vec<[f64; 6]>,
    /// The Jacobian of the try's angles.
    cols: Vec<[f64; 6]>,
    theta: Vec<[f64; 2]>,
    dq: Vec<f64>,
    free: Vec<bool>,
}

impl Flood<'_> {
    /// Fills from the configurations `seeds` (`N` pairs each, within the
    /// limits) until no layer adds a voxel; returns the voxels filled.
    ///
    /// # Errors
    /// [`Error::Interrupted`] once `stop` is raised (read between layers),
    /// with the layers done.
    pub(crate) fn run(&self, seeds: &[[f64; 2]], stop: &AtomicBool) -> Result<usize> {
        let n = self.arm.segment_count();
        let mut layer = Layer::default();
        for th in seeds.chunks_exact(n) {
            let f = self.arm.fk_joints_unchecked(th);
            let Some(v) = self.grid.index(f.translation.into()) else {
                continue;
            };
            if self.state[v].load(Ordering::Relaxed) == EMPTY {
                self.state[v].store(LAYER, Ordering::Relaxed);
                self.mark(v, &f.rotation.column(2).into_owned());
                layer.voxels.push(v);
                layer.theta.extend_from_slice(th);
            }
        }
        let (mut filled, mut layers) = (layer.voxels.len(), 0);
        let mut layer = vec![layer];
        while !layer.is_empty() {
            if stop.load(Ordering::Relaxed) {
                return Err(Error::Interrupted {
                    nodes_done: layers,
                    nodes: layers + 1,
                });
            }
            let next = self.expand(&layer);
            for (parts, st) in [(&layer, FILLED), (&next, LAYER)] {
                parts.par_iter().for_each(|p| {
                    for &v in &p.voxels {
                        self.state[v].store(st, Ordering::Relaxed);
                    }
                });
            }
            filled += next.iter().map(|p| p.voxels.len()).sum::<usize>();
            layers += 1;
            layer = next;
        }
        Ok(filled)
    }

    /// The next layer, in parts: every empty neighbour of `layer` it
    /// owns, tried.
    fn expand(&self, layer: &[Layer]) -> Vec<Layer> {
        let n = self.arm.segment_count();
        layer
            .par_iter()
            .flat_map(|part| {
                (0..part.voxels.len().div_ceil(CHUNK))
                    .into_par_iter()
                    .map(move |c| (part, c * CHUNK..((c + 1) * CHUNK).min(part.voxels.len())))
            })
            .map(|(part, range)| {
                let mut w = Worker::new(self.arm);
                let mut out = Layer::default();
                for i in range {
                    let th = &part.theta[i * n..(i + 1) * n];
                    self.expand_voxel(&mut w, part.voxels[i], th, &mut out);
                }
                out
            })
            .filter(|p| !p.voxels.is_empty())
            .collect()
    }

    /// Tries the empty neighbours of `v` (reached by `theta`) that `v`
    /// owns.
    fn expand_voxel(&self, w: &mut Worker, v: usize, theta: &[[f64; 2]], out: &mut Layer) {
        let mut p = None;
        let n = self.grid.n;
        let x = [v % n, (v / n) % n, v / (n * n)];
        for (nb, y) in self.neighbours(v, x).into_iter().flatten() {
            if self.state[nb].load(Ordering::Relaxed) != EMPTY || !self.owns(v, nb, y) {
                continue;
            }
            // the end and Jacobian of `theta`, once; every try starts there
            let p0 = *p.get_or_insert_with(|| {
                let f = self.arm.fk_joint_jacobian_into(theta, &mut w.cols0);
                f.translation
            });
            w.cols.copy_from_slice(&w.cols0);
            if self.try_voxel(w, theta, p0, nb) {
                self.state[nb].store(NEXT, Ordering::Relaxed);
                out.voxels.push(nb);
                out.theta.extend_from_slice(&w.theta);
            }
        }
    }

    /// Up to [`STEPS`] steps from `theta` (end `p`, its Jacobian in
    /// `w.cols`) toward the centre of `target`; true, with the angles in
    /// `w.theta`, when the end of the full chain lands in it.
    fn try_voxel(
        &self,
        w: &mut Worker,
        theta: &[[f64; 2]],
        p: Vector3<f64>,
        target: usize,
    ) -> bool {
        let c = Vector3::from(self.grid.centre(target));
        let mut p = p;
        w.theta.copy_from_slice(theta);
        for s in 0..STEPS {
            w.step(self.arm, &(c - p));
            let f = self.arm.fk_joints_unchecked(&w.theta);
            if self.grid.index(f.translation.into()) == Some(target) {
                self.mark(target, &f.rotation.column(2).into_owned());
                return true;
            }
            if s + 1 < STEPS {
                p = self
                    .arm
                    .fk_joint_jacobian_into(&w.theta, &mut w.cols)
                    .translation;
            }
        }
        false
    }

    /// Adds the bin of the end axis `a` to the mask of the cell of voxel `v`.
    fn mark(&self, v: usize, a: &Vector3<f64>) {
        let c = self.cells.cell_of(self.grid, v, self.k);
        let bit = 1u32 << self.bins.bin(&(*a).into());
        if self.masks[c].load(Ordering::Relaxed) & bit == 0 {
            self.masks[c].fetch_or(bit, Ordering::Relaxed);
        }
    }

    /// Whether `v`, of the layer being expanded, is the neighbour of the
    /// empty voxel `nb` (at `x`) with the lowest index in that layer.
    fn owns(&self, v: usize, nb: usize, x: [usize; 3]) -> bool {
        self.neighbours(nb, x)
            .into_iter()
            .flatten()
            .all(|(m, _)| m >= v || self.state[m].load(Ordering::Relaxed) != LAYER)
    }

    /// The six face neighbours inside the grid of voxel `v` at `x` (its
    /// indices along x, y, z), with theirs.
    #[inline(always)]
    fn neighbours(&self, v: usize, x: [usize; 3]) -> [Option<(usize, [usize; 3])>; 6] {
        let n = self.grid.n;
        let stride = [1, n, n * n];
        let mut out = [None; 6];
        for k in 0..3 {
            if x[k] > 0 {
                let mut y = x;
                y[k] -= 1;
                out[2 * k] = Some((v - stride[k], y));
            }
            if x[k] + 1 < n {
                let mut y = x;
                y[k] += 1;
                out[2 * k + 1] = Some((v + stride[k], y));
            }
        }
        out
    }
}

impl Worker {
    fn new(arm: &Arm) -> Self {
        let dof = arm.dof();
        Worker {
            cols0: vec![[0.0; 6]; dof],
            cols: vec![[0.0; 6]; dof],
            theta: vec![[0.0; 2]; arm.segment_count()],
            dq: vec![0.0; dof],
            free: vec![true; dof],
        }
    }

    /// One damped least-squares step of `self.theta` toward moving the end
    /// by `e` (m), by the position rows of `self.cols`, within the joint box:
    /// a coordinate at a bound the step drives outwards is held and the
    /// step solved again.
    fn step(&mut self, arm: &Arm, e: &Vector3<f64>) {
        self.free.fill(true);
        for pass in 0..2 {
            let mut a = Matrix3::zeros();
            for (c, _) in self.cols.iter().zip(&self.free).filter(|(_, f)| **f) {
                let j = Vector3::new(c[0], c[1], c[2]);
                a += j * j.transpose();
            }
            a += Matrix3::identity() * (DAMPING * a.trace()).max(f64::MIN_POSITIVE);
            let y = a.try_inverse().map_or_else(Vector3::zeros, |m| m * e);
            for ((d, c), f) in self.dq.iter_mut().zip(&self.cols).zip(&self.free) {
                *d = if *f {
                    c[0] * y[0] + c[1] * y[1] + c[2] * y[2]
                } else {
                    0.0
                };
            }
            let mut held = false;
            for (i, seg) in arm.segments().iter().enumerate() {
                for k in 0..2 {
                    let (t, d) = (self.theta[i][k], self.dq[2 * i + k]);
                    let out = (t >= seg.limits.upper[k] && d > 0.0)
                        || (t <= seg.limits.lower[k] && d < 0.0);
                    if out && self.free[2 * i + k] && pass == 0 {
                        self.free[2 * i + k] = false;
                        held = true;
                    }
                }
            }
            if !held {
                break;
            }
        }
        for (i, seg) in arm.segments().iter().enumerate() {
            let t = [
                self.theta[i][0] + self.dq[2 * i],
                self.theta[i][1] + self.dq[2 * i + 1],
            ];
            self.theta[i] = seg.limits.clamp(t);
        }
    }
}
