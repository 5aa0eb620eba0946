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
//!
//! The tries of a chunk of a layer go together, a configuration per SIMD
//! lane: the end points, position Jacobians and `J J^T` of the chunk's
//! voxels that own an empty neighbour, the full-chain checks of the steps,
//! and the Jacobians of the tries stepped again
//! ([`Arm::fk_position_jacobian_many`], [`Arm::fk_joints_ends_many`]); a
//! voxel's damped `(J J^T + lambda I)^-1` is inverted once for all its
//! tries. A lane gives the single call's numbers bit for bit, so the map is
//! that of one try at a time, on every lane width.
//!
//! The flood fills only the voxels canonical under the arm's mirrors
//! (`mirrors`: a quarter of the grid when the joint box is symmetric and
//! the base upright); a seed whose end is not canonical is mirrored first.
//! Every voxel filled marks its mirror images' cells with the mirrored end
//! axis, and the images are filled at the end: the mirrored configuration
//! reaches them.

use super::directions::DirectionBins;
use super::mirrors::Mirrors;
use crate::arm::model::Arm;
use crate::arm::real::{ChainEnd, LaneColumn};
use crate::error::{Error, Result};
use crate::math::simd::{widest_lanes, MAX_LANES};
use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU8, Ordering};
use std::sync::Mutex;

/// The grid of a build: the cube of `2 m + 1` voxels a side centred on the
/// base (the base at the centre of voxel `m`, `m h >= reach`); or the grid
/// of its dexterity cells (side `k h`, the same low corner).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Grid {
    pub(crate) h: f64,
    pub(crate) origin: [f64; 3],
    pub(crate) n: usize,
}

impl Grid {
    /// The voxels a side of the grid of an arm of `reach` (m) at `h` (m).
    pub(crate) fn side(reach: f64, h: f64) -> f64 {
        2.0 * (reach / h).ceil() + 1.0
    }

    /// The grid of an arm of `reach` (m) with its base at `base` (m), `h`
    /// (m) a side.
    pub(crate) fn about(base: [f64; 3], reach: f64, h: f64) -> Grid {
        let n = Grid::side(reach, h);
        Grid {
            h,
            origin: base.map(|b| b - 0.5 * n * h),
            n: n as usize,
        }
    }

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
    pub(crate) fn coords(&self, i: usize) -> [usize; 3] {
        [i % self.n, (i / self.n) % self.n, i / (self.n * self.n)]
    }

    /// The centre of the voxel at indices `v` along x, y, z (m).
    #[inline(always)]
    fn centre_at(&self, v: [usize; 3]) -> [f64; 3] {
        std::array::from_fn(|k| self.origin[k] + (v[k] as f64 + 0.5) * self.h)
    }

    /// Whether `p` lies in the voxel at indices `v`: [`Grid::index`] of `p`
    /// is that voxel's.
    #[inline(always)]
    fn holds(&self, p: [f64; 3], v: [usize; 3]) -> bool {
        let inv = 1.0 / self.h;
        (0..3).all(|k| {
            let u = (p[k] - self.origin[k]) * inv;
            u >= 0.0 && u < self.n as f64 && u as usize == v[k]
        })
    }

    /// The index, in this grid of cells of `k` voxels a side, of the cell of
    /// the voxel at indices `x` of the fine grid.
    #[inline(always)]
    pub(crate) fn cell_at(&self, x: [usize; 3], k: usize) -> usize {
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
    /// The mirrors of the arm on `grid`: the flood fills the canonical
    /// voxels ([`Mirrors::is_canonical`]) and the mirrors give the others.
    pub(crate) mirrors: &'a Mirrors,
}

/// One layer (or a part of one): the voxels and the angles that reach
/// them (`N` pairs each).
#[derive(Default)]
struct Layer {
    voxels: Vec<usize>,
    theta: Vec<[f64; 2]>,
}

/// The tries of a chunk of a layer: each one's target voxel and the angles
/// that step toward it (`N` pairs each).
#[derive(Default)]
struct Tries {
    targets: Vec<Target>,
    theta: Vec<[f64; 2]>,
}

/// A voxel tried: its index and its indices along x, y, z.
#[derive(Clone, Copy)]
struct Target {
    v: usize,
    x: [usize; 3],
}

impl Tries {
    fn clear(&mut self) {
        self.targets.clear();
        self.theta.clear();
    }
}

/// The buffers of one thread's expansions, reused chunk after chunk.
struct Worker {
    bounds: JointBox,
    /// The lanes of the kernels ([`widest_lanes`]).
    lanes: usize,
    /// The voxels of the chunk with an owned empty neighbour: their angles,
    /// and how many tries go out of each.
    from: Vec<[f64; 2]>,
    fanout: Vec<usize>,
    /// The Jacobians (the position rows of 2N columns each), their `J J^T`
    /// and the end points of `from`, or of the tries stepped again.
    cols: Vec<[f64; 3]>,
    gram: Vec<[f64; 6]>,
    ends: Vec<[f64; 3]>,
    scratch: Vec<LaneColumn>,
    tries: Tries,
    again: Tries,
    checks: Vec<ChainEnd>,
    /// The dexterity cell's index along an axis of each voxel index.
    cell: Vec<usize>,
    dq: Vec<f64>,
    free: Vec<bool>,
}

impl Worker {
    fn new(arm: &Arm, grid: &Grid, k: usize) -> Self {
        let dof = arm.dof();
        Worker {
            bounds: JointBox::of(arm),
            lanes: widest_lanes(),
            from: Vec::new(),
            fanout: Vec::new(),
            cols: Vec::new(),
            gram: Vec::new(),
            ends: Vec::new(),
            scratch: vec![[[0.0; MAX_LANES]; 6]; dof],
            tries: Tries::default(),
            again: Tries::default(),
            checks: Vec::new(),
            cell: (0..grid.n).map(|i| i / k).collect(),
            dq: vec![0.0; dof],
            free: vec![true; dof],
        }
    }

    /// Room for the columns and end points of `k` configurations (the
    /// buffers grow, never shrink).
    fn room(&mut self, k: usize, dof: usize) {
        if self.cols.len() < k * dof {
            self.cols.resize(k * dof, [0.0; 3]);
            self.gram.resize(k, [0.0; 6]);
            self.ends.resize(k, [0.0; 3]);
        }
    }
}

impl Flood<'_> {
    /// Fills from the configurations `seeds` (`N` pairs each, within the
    /// limits) until no layer adds a voxel, then fills the mirror images.
    ///
    /// # Errors
    /// [`Error::Interrupted`] once `stop` is raised (read between layers),
    /// with the layers done.
    pub(crate) fn run(&self, seeds: &[[f64; 2]], stop: &AtomicBool) -> Result<()> {
        let n = self.arm.segment_count();
        let mut layer = Layer::default();
        for th in seeds.chunks_exact(n) {
            let Some((v, th, axis)) = self.canonical_seed(th) else {
                continue;
            };
            if self.state[v].load(Ordering::Relaxed) == EMPTY {
                self.state[v].store(LAYER, Ordering::Relaxed);
                let x = self.grid.coords(v);
                self.mark(x, axis, |c| self.cells.cell_at(c, self.k));
                layer.voxels.push(v);
                layer.theta.extend_from_slice(&th);
            }
        }
        let mut layers = 0;
        let mut layer = vec![layer];
        // one worker per thread of the pool, each locked by its thread alone
        let workers: Vec<Mutex<Worker>> = (0..rayon::current_num_threads())
            .map(|_| Mutex::new(Worker::new(self.arm, self.grid, self.k)))
            .collect();
        while !layer.is_empty() {
            if stop.load(Ordering::Relaxed) {
                return Err(Error::Interrupted {
                    nodes_done: layers,
                    nodes: layers + 1,
                });
            }
            let next = self.expand(&layer, &workers);
            for (parts, st) in [(&layer, FILLED), (&next, LAYER)] {
                parts.par_iter().for_each(|p| {
                    for &v in &p.voxels {
                        self.state[v].store(st, Ordering::Relaxed);
                    }
                });
            }
            layers += 1;
            layer = next;
        }
        self.reflect_states();
        Ok(())
    }

    /// The voxel of the end of seed `theta`, that seed's angles and its end
    /// axis, the seed mirrored when its end is not canonical; `None` when
    /// the end is outside the grid or its mirror image not canonical.
    fn canonical_seed(&self, theta: &[[f64; 2]]) -> Option<(usize, Vec<[f64; 2]>, [f64; 3])> {
        let mut th = theta.to_vec();
        let mut f = self.arm.fk_joints_unchecked(&th);
        let mut v = self.grid.index(f.translation.into())?;
        if let Some(m) = self.mirrors.to_canonical(self.grid.coords(v)) {
            m.reflect_theta(&mut th);
            f = self.arm.fk_joints_unchecked(&th);
            v = self.grid.index(f.translation.into())?;
        }
        let axis = f.rotation.column(2).into_owned().into();
        self.mirrors
            .is_canonical(self.grid.coords(v))
            .then_some((v, th, axis))
    }

    /// Fills the mirror images of every voxel the flood filled: the mirror
    /// image of its configuration reaches each. (A voxel this pass filled
    /// and reads again has the same images.)
    fn reflect_states(&self) {
        if self.mirrors.all().is_empty() {
            return;
        }
        let n = self.grid.n;
        (0..n).into_par_iter().for_each(|z| {
            for y in 0..n {
                let row = (z * n + y) * n;
                for x in 0..n {
                    if self.state[row + x].load(Ordering::Relaxed) == EMPTY {
                        continue;
                    }
                    for m in self.mirrors.all() {
                        let [a, b, c] = self.mirrors.image(m, [x, y, z]);
                        self.state[(c * n + b) * n + a].store(FILLED, Ordering::Relaxed);
                    }
                }
            }
        });
    }

    /// The next layer, in parts: every empty neighbour of `layer` it
    /// owns, tried.
    fn expand(&self, layer: &[Layer], workers: &[Mutex<Worker>]) -> Vec<Layer> {
        layer
            .par_iter()
            .flat_map(|part| {
                (0..part.voxels.len().div_ceil(CHUNK))
                    .into_par_iter()
                    .map(move |c| (part, c * CHUNK..((c + 1) * CHUNK).min(part.voxels.len())))
            })
            .map(|(part, range)| {
                let i = rayon::current_thread_index().unwrap_or(0) % workers.len();
                let mut w = workers[i].lock().unwrap_or_else(|e| e.into_inner());
                let mut out = Layer::default();
                self.expand_chunk(&mut w, part, range, &mut out);
                out
            })
            .filter(|p| !p.voxels.is_empty())
            .collect()
    }

    /// Tries the owned empty neighbours of the voxels `range` of `part`:
    /// a first step from each voxel's angles by its Jacobian, then up to
    /// [`STEPS`] checks, each failed one stepped again by the Jacobian of
    /// its angles; the ends and Jacobians a configuration per SIMD lane
    /// (each lane the single call's numbers, so the same map on every
    /// width).
    fn expand_chunk(&self, w: &mut Worker, part: &Layer, range: Range<usize>, out: &mut Layer) {
        let n = self.arm.segment_count();
        let dof = self.arm.dof();
        w.from.clear();
        w.fanout.clear();
        w.tries.clear();
        for i in range {
            let before = w.tries.targets.len();
            self.owned_empty_neighbours(part.voxels[i], &mut w.tries.targets);
            let fan = w.tries.targets.len() - before;
            if fan > 0 {
                w.from.extend_from_slice(&part.theta[i * n..(i + 1) * n]);
                w.fanout.push(fan);
            }
        }
        let k = pad(&mut w.from, n, w.lanes);
        w.room(k, dof);
        let (cols, gram, ends) = (&mut w.cols[..k * dof], &mut w.gram[..k], &mut w.ends[..k]);
        self.arm
            .fk_position_jacobian_many(&w.from, &mut w.scratch, cols, gram, ends);
        let mut t = 0;
        for (s, &fan) in w.fanout.iter().enumerate() {
            let cols = &w.cols[s * dof..(s + 1) * dof];
            let inverse = damped_inverse(w.gram[s]);
            for target in &w.tries.targets[t..t + fan] {
                let e = Vector3::from(self.grid.centre_at(target.x)) - Vector3::from(w.ends[s]);
                let at = w.tries.theta.len();
                w.tries.theta.extend_from_slice(&w.from[s * n..(s + 1) * n]);
                let th = &mut w.tries.theta[at..];
                step(&w.bounds, cols, inverse, th, &e, &mut w.dq, &mut w.free);
            }
            t += fan;
        }
        out.voxels.reserve(w.tries.targets.len());
        out.theta.reserve(w.tries.theta.len());
        for s in 0..STEPS {
            self.check_tries(w, out, s + 1 < STEPS);
            if w.again.targets.is_empty() {
                break;
            }
            self.step_again(w);
            std::mem::swap(&mut w.tries, &mut w.again);
        }
    }

    /// Pushes the empty neighbours of `v` (of the layer expanded) that `v`
    /// owns onto `out`.
    fn owned_empty_neighbours(&self, v: usize, out: &mut Vec<Target>) {
        let n = self.grid.n;
        let x = [v % n, (v / n) % n, v / (n * n)];
        let stride = [1, n, n * n];
        for k in 0..3 {
            for up in [false, true] {
                let (inside, nb) = if up {
                    (x[k] + 1 < n, v + stride[k])
                } else {
                    (x[k] > 0, v.wrapping_sub(stride[k]))
                };
                if !inside || self.state[nb].load(Ordering::Relaxed) != EMPTY {
                    continue;
                }
                let mut y = x;
                y[k] = if up { y[k] + 1 } else { y[k] - 1 };
                if self.mirrors.is_canonical(y) && self.owns(v, nb, y) {
                    out.push(Target { v: nb, x: y });
                }
            }
        }
    }

    /// The end of the full chain ([`Arm::fk_joints_unchecked`]) of every
    /// try: one that lands in its target fills it (into `out`); the others
    /// go to `w.again` when `retry`.
    fn check_tries(&self, w: &mut Worker, out: &mut Layer, retry: bool) {
        let n = self.arm.segment_count();
        let k = pad(&mut w.tries.theta, n, w.lanes);
        if w.checks.len() < k {
            w.checks.resize(k, ChainEnd::default());
        }
        self.arm
            .fk_joints_ends_many(&w.tries.theta, &mut w.checks[..k]);
        w.tries.theta.truncate(w.tries.targets.len() * n);
        w.again.clear();
        for (i, (&target, end)) in w.tries.targets.iter().zip(&w.checks).enumerate() {
            let th = &w.tries.theta[i * n..(i + 1) * n];
            if self.grid.holds(end.p, target.x) {
                let cn = self.cells.n;
                self.mark(target.x, end.z, |x| {
                    let [x, y, z] = x.map(|x| w.cell[x]);
                    (z * cn + y) * cn + x
                });
                self.state[target.v].store(NEXT, Ordering::Relaxed);
                out.voxels.push(target.v);
                out.theta.extend_from_slice(th);
            } else if retry {
                w.again.targets.push(target);
                w.again.theta.extend_from_slice(th);
            }
        }
    }

    /// One more step of every try of `w.again`, from its angles by their
    /// own Jacobian.
    fn step_again(&self, w: &mut Worker) {
        let (n, dof) = (self.arm.segment_count(), self.arm.dof());
        let k = pad(&mut w.again.theta, n, w.lanes);
        w.room(k, dof);
        let (cols, gram, ends) = (&mut w.cols[..k * dof], &mut w.gram[..k], &mut w.ends[..k]);
        self.arm
            .fk_position_jacobian_many(&w.again.theta, &mut w.scratch, cols, gram, ends);
        w.again.theta.truncate(w.again.targets.len() * n);
        for (i, target) in w.again.targets.iter().enumerate() {
            let cols = &w.cols[i * dof..(i + 1) * dof];
            let e = Vector3::from(self.grid.centre_at(target.x)) - Vector3::from(w.ends[i]);
            let th = &mut w.again.theta[i * n..(i + 1) * n];
            let inverse = damped_inverse(w.gram[i]);
            step(&w.bounds, cols, inverse, th, &e, &mut w.dq, &mut w.free);
        }
    }

    /// Adds the bin of the end axis `a` of the voxel at `x` to the mask of
    /// its dexterity cell (`cell`: the cell of a voxel's indices), and the
    /// mirror images of both to their cells'.
    fn mark(&self, x: [usize; 3], a: [f64; 3], cell: impl Fn([usize; 3]) -> usize) {
        self.mark_cell(cell(x), a);
        for m in self.mirrors.all() {
            self.mark_cell(cell(self.mirrors.image(m, x)), m.reflect_direction(a));
        }
    }

    /// Adds the bin of the end axis `a` to the mask of dexterity cell `c`.
    fn mark_cell(&self, c: usize, a: [f64; 3]) {
        let bit = 1u32 << self.bins.bin(&a);
        if self.masks[c].load(Ordering::Relaxed) & bit == 0 {
            self.masks[c].fetch_or(bit, Ordering::Relaxed);
        }
    }

    /// Whether `v`, of the layer being expanded, is the neighbour of the
    /// empty voxel `nb` (at `x`) with the lowest index in that layer.
    fn owns(&self, v: usize, nb: usize, x: [usize; 3]) -> bool {
        let n = self.grid.n;
        let stride = [1, n, n * n];
        let layer = |m: usize| m < v && self.state[m].load(Ordering::Relaxed) == LAYER;
        (0..3)
            .all(|k| !(x[k] > 0 && layer(nb - stride[k]) || x[k] + 1 < n && layer(nb + stride[k])))
    }
}

/// Repeats the last of the configurations of `theta` (`n` pairs each) up
/// to a multiple of `lanes` of them, so that a lane kernel runs whole
/// passes; returns how many there are now.
fn pad(theta: &mut Vec<[f64; 2]>, n: usize, lanes: usize) -> usize {
    let k = theta.len() / n.max(1);
    let last = theta.len().saturating_sub(n);
    for _ in k..k.next_multiple_of(lanes) {
        theta.extend_from_within(last..last + n);
    }
    k.next_multiple_of(lanes)
}

/// `(J J^T + lambda I)^-1` of the position rows `J` of the columns `cols`
/// that `free` marks, `lambda` [`DAMPING`] times the trace; `None` when
/// singular.
fn normal_inverse(cols: &[[f64; 3]], free: &[bool]) -> Option<Matrix3<f64>> {
    // J J^T is symmetric: its six entries, each summed column by column
    let mut a = [0.0; 6];
    for (c, _) in cols.iter().zip(free).filter(|(_, f)| **f) {
        a[0] += c[0] * c[0];
        a[1] += c[0] * c[1];
        a[2] += c[0] * c[2];
        a[3] += c[1] * c[1];
        a[4] += c[1] * c[2];
        a[5] += c[2] * c[2];
    }
    damped_inverse(a)
}

/// `(A + lambda I)^-1` of the symmetric `A = J J^T` of entries `a` (`xx,
/// xy, xz, yy, yz, zz`), `lambda` [`DAMPING`] times its trace; `None` when
/// singular.
fn damped_inverse(a: [f64; 6]) -> Option<Matrix3<f64>> {
    let d = (DAMPING * (a[0] + a[3] + a[5])).max(f64::MIN_POSITIVE);
    #[rustfmt::skip]
    let m = Matrix3::new(
        a[0] + d, a[1], a[2],
        a[1], a[3] + d, a[4],
        a[2], a[4], a[5] + d,
    );
    m.try_inverse()
}

/// The joint box of eq. 28 as `2N` lower and upper bounds (rad), in the
/// order of the Jacobian's columns.
struct JointBox {
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl JointBox {
    fn of(arm: &Arm) -> Self {
        let s = arm.segments();
        JointBox {
            lower: s.iter().flat_map(|s| s.limits.lower).collect(),
            upper: s.iter().flat_map(|s| s.limits.upper).collect(),
        }
    }
}

/// One damped least-squares step of `theta` toward moving the end by `e`
/// (m), `dtheta = J^T (J J^T + lambda I)^-1 e` by the position rows `J` of
/// `cols` (`inverse` their [`normal_inverse`]), within the joint box `b`:
/// a coordinate at a bound the step drives outwards is held and the step
/// solved again without it. `dq` and `free` are buffers of `2N`.
fn step(
    b: &JointBox,
    cols: &[[f64; 3]],
    inverse: Option<Matrix3<f64>>,
    theta: &mut [[f64; 2]],
    e: &Vector3<f64>,
    dq: &mut [f64],
    free: &mut [bool],
) {
    let theta = theta.as_flattened_mut();
    let dof = cols.len();
    let (theta, dq, free) = (&mut theta[..dof], &mut dq[..dof], &mut free[..dof]);
    let (lower, upper) = (&b.lower[..dof], &b.upper[..dof]);
    let y = inverse.map_or_else(Vector3::zeros, |m| m * e);
    let mut held = false;
    for i in 0..dof {
        let c = &cols[i];
        let d = c[0] * y[0] + c[1] * y[1] + c[2] * y[2];
        dq[i] = d;
        // without branches: whether a bound is hit is data, not a pattern
        let out = (theta[i] >= upper[i]) & (d > 0.0) | (theta[i] <= lower[i]) & (d < 0.0);
        free[i] = !out;
        held |= out;
    }
    if held {
        let y = normal_inverse(cols, free).map_or_else(Vector3::zeros, |m| m * e);
        for i in 0..dof {
            let c = &cols[i];
            dq[i] = if free[i] {
                c[0] * y[0] + c[1] * y[1] + c[2] * y[2]
            } else {
                0.0
            };
        }
    }
    for i in 0..dof {
        theta[i] = (theta[i] + dq[i]).clamp(lower[i], upper[i]);
    }
}
