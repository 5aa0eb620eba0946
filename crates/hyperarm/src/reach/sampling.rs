//! How a workspace map is built: a flood fill over the voxel grid finds
//! the reachable voxels (`flood`), and end frames of configurations drawn
//! uniformly from the joint box of eq. 28, on all cores, give the
//! dexterity of the cells they land in.
//!
//! The dexterity is counted per cell of `k x k x k` voxels
//! ([`dexterity_cell`]: the cell is chosen so that the samples are at least
//! [`SAMPLES_PER_CELL`] per cell of the reach ball), a bit mask of the
//! direction bins per cell; the flood adds the end axis of every voxel it
//! fills to its cell's mask. A reached voxel's dexterity is its cell's.
//!
//! The samples are cheap because the arm is cut in two: the proximal
//! segments (the first `ceil(N/2)`, on the real base) and the distal ones
//! (on an identity base). Since the real chain is the product of its
//! segments' transforms, the end frame of a configuration is `F_prox *
//! F_dist`, both by the full chain of their sub-arm
//! ([`Arm::fk_joints_unchecked`]). A batch draws `PROXIMAL` proximal and
//! `DISTAL` distal configurations and combines every pair: `PROXIMAL *
//! DISTAL` uniform samples of the whole arm for `PROXIMAL + DISTAL` chain
//! walks, each combination one rotation of the distal end point and axis.
//! Each sample marks the bin of its end axis in its cell's mask (relaxed
//! atomic OR: the union does not depend on the order, so the map does not
//! depend on the number of threads). Every batch has its own generator,
//! seeded from the options' seed and the batch index.

use super::directions::{DirectionBins, MAX_DIRECTION_BINS};
use super::flood::{Flood, Grid, EMPTY};
use super::mirrors::Mirrors;
use super::workspace::{arm_key, Workspace};
use crate::arm::model::Arm;
use crate::error::{short, Error, Result};
use crate::frame::Frame;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU64, AtomicU8, Ordering};

/// Proximal configurations per batch.
const PROXIMAL: usize = 64;
/// Distal configurations per batch.
const DISTAL: usize = 1024;
/// Bytes per voxel while building (the flood's state) and after (the
/// count of bins).
const BYTES_PER_VOXEL: f64 = 2.0;
/// Bytes per dexterity cell (the bit mask of its bins).
const BYTES_PER_CELL: f64 = 4.0;
/// The flood's layers at their largest, in entries per voxel of a face of
/// the grid (`n^2`): measured on the paper arm at 1 to 3 cm, the two layers
/// alive and the slack of their growth.
const LAYER_ENTRIES_PER_FACE_VOXEL: f64 = 20.0;
/// Configurations the flood starts from, uniform in the joint box (and the
/// centre of the box, the straight arm).
pub const FLOOD_SEEDS: usize = 4096;
/// The samples per dexterity cell of the reach ball that
/// [`dexterity_cell`] aims at.
pub const SAMPLES_PER_CELL: f64 = 64.0;

/// The options of [`Workspace::build`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkspaceOptions {
    /// Configurations sampled for the dexterity, rounded up to whole batches
    /// of 65 536 (default 2^24; docs/reach.md has how the dexterity
    /// converges with them). The reached voxels are the flood's.
    pub samples: u64,
    /// Direction bins of the dexterity, in 1..=32 (default 32).
    pub direction_bins: usize,
    /// Seed of the generators (default a fixed one: the same map every run).
    pub seed: u64,
    /// The most memory the build may take (bytes, default 2 GiB): 2 bytes
    /// per voxel of the cube of `2 ceil(reach / h) + 1` voxels a side about
    /// the base, 4 per
    /// dexterity cell, and the flood's layers (`20 n^2` entries of `8 + 16
    /// N` bytes for `n` voxels a side).
    pub max_memory: u64,
}

impl Default for WorkspaceOptions {
    fn default() -> Self {
        WorkspaceOptions {
            samples: 1 << 24,
            direction_bins: MAX_DIRECTION_BINS,
            seed: 0x005e_ed0f_3ac4,
            max_memory: 2 << 30,
        }
    }
}

/// SplitMix64.
#[derive(Debug, Clone, Copy)]
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The side of a dexterity cell in voxels for an arm of `reach` (m) mapped
/// at `resolution` (m) with `samples` samples: the smallest `k >= 1` with
/// at least [`SAMPLES_PER_CELL`] samples per cell of side `k h` in the ball
/// of radius `reach`.
pub fn dexterity_cell(reach: f64, resolution: f64, samples: u64) -> usize {
    let ball = 4.0 / 3.0 * std::f64::consts::PI * reach.powi(3);
    let side = (ball * SAMPLES_PER_CELL / samples.max(1) as f64).cbrt();
    let k = (side / resolution - 1e-9).ceil();
    if k.is_finite() {
        k.clamp(1.0, 1e6) as usize
    } else {
        1
    }
}

/// The bytes a build of an arm of `segments` at `resolution` takes: the
/// voxel states and counts, the cell masks, and the flood's layers (a voxel
/// index and `N` angle pairs per entry).
fn build_bytes(reach: f64, segments: usize, resolution: f64, samples: u64) -> f64 {
    let n = Grid::side(reach, resolution);
    let m = (n / dexterity_cell(reach, resolution, samples) as f64).ceil();
    let entry = (8 + 16 * segments) as f64;
    n.powi(3) * BYTES_PER_VOXEL
        + m.powi(3) * BYTES_PER_CELL
        + n.powi(2) * LAYER_ENTRIES_PER_FACE_VOXEL * entry
}

/// Checks the inputs of a build and returns its grid.
fn grid(arm: &Arm, resolution: f64, options: &WorkspaceOptions) -> Result<Grid> {
    if !(resolution.is_finite() && resolution > 0.0) {
        return Err(Error::invalid(
            "resolution",
            short(resolution),
            "finite and > 0 m",
        ));
    }
    if !(1..=MAX_DIRECTION_BINS).contains(&options.direction_bins) {
        return Err(Error::invalid(
            "direction_bins",
            options.direction_bins,
            format!("in 1..={MAX_DIRECTION_BINS}"),
        ));
    }
    if options.samples == 0 {
        return Err(Error::invalid("samples", 0, ">= 1"));
    }
    let reach = arm.reach();
    let samples = rounded_samples(options.samples);
    let segments = arm.segment_count();
    let bytes = build_bytes(reach, segments, resolution, samples);
    let budget = options.max_memory as f64;
    if bytes.is_nan() || bytes > budget {
        // the finest resolution within the budget: from the voxels alone,
        // then coarser by 1 % until the cells and layers fit too, up to the
        // coarsest grid (3 voxels a side, h = reach)
        let m = (budget / BYTES_PER_VOXEL).cbrt().floor();
        let mut finest = 2.0 * reach / (m - 1.0).max(1.0);
        while finest < reach && build_bytes(reach, segments, finest, samples) > budget {
            finest = (finest * 1.01).min(reach);
        }
        let needed = build_bytes(reach, segments, finest, samples);
        if needed > budget {
            return Err(Error::invalid(
                "max_memory",
                options.max_memory,
                format!(
                    ">= {needed:.3e} bytes: the coarsest map of an arm of reach {reach:.6} m \
                     (h = {finest:.6} m) needs that much"
                ),
            ));
        }
        return Err(Error::invalid(
            "resolution",
            short(resolution),
            format!(
                ">= {finest:.4e} m: at this resolution the map of an arm of reach {reach:.6} m \
                 needs {bytes:.3e} bytes, more than max_memory = {} bytes",
                options.max_memory
            ),
        ));
    }
    Ok(Grid::about(
        arm.base().translation.into(),
        reach,
        resolution,
    ))
}

/// `samples` rounded up to whole batches.
fn rounded_samples(samples: u64) -> u64 {
    let per = (PROXIMAL * DISTAL) as u64;
    samples.div_ceil(per).saturating_mul(per)
}

/// The two sub-arms of a build: proximal (`None` for one segment) and
/// distal.
fn split(arm: &Arm) -> Result<(Option<Arm>, Arm)> {
    let segs = arm.segments();
    let k = segs.len().div_ceil(2).min(segs.len() - 1);
    let distal = Arm::new(segs[k..].to_vec(), Frame::identity())?;
    let proximal = if k == 0 {
        None
    } else {
        Some(Arm::new(segs[..k].to_vec(), *arm.base())?)
    };
    Ok((proximal, distal))
}

/// Draws a configuration of `arm` uniform in its joint box into `theta`.
fn draw(arm: &Arm, rng: &mut SplitMix, theta: &mut [[f64; 2]]) {
    for (t, s) in theta.iter_mut().zip(arm.segments()) {
        for (k, v) in t.iter_mut().enumerate() {
            *v = s.limits.lower[k] + (s.limits.upper[k] - s.limits.lower[k]) * rng.unit();
        }
    }
}

/// One batch: marks the voxels and bins of its `PROXIMAL * DISTAL`
/// samples in `masks`.
fn batch(
    parts: &(Option<Arm>, Arm),
    base: &Frame,
    grid: &Grid,
    bins: &DirectionBins,
    rng: &mut SplitMix,
    masks: &[AtomicU32],
) {
    let (proximal, distal) = parts;
    let mut theta = vec![[0.0; 2]; distal.segment_count()];
    let mut ends = Vec::with_capacity(DISTAL);
    let mut frames = [*base; PROXIMAL];
    // one segment: the distal part is the whole arm on the base, drawn
    // PROXIMAL times
    let (rounds, used) = if proximal.is_some() {
        (1, PROXIMAL)
    } else {
        (PROXIMAL, 1)
    };
    for _ in 0..rounds {
        ends.clear();
        for _ in 0..DISTAL {
            draw(distal, rng, &mut theta);
            let f = distal.fk_joints_unchecked(&theta);
            ends.push((f.translation, f.rotation.column(2).into_owned()));
        }
        if let Some(p) = proximal {
            let mut th = vec![[0.0; 2]; p.segment_count()];
            for f in frames.iter_mut() {
                draw(p, rng, &mut th);
                *f = p.fk_joints_unchecked(&th);
            }
        }
        for f in &frames[..used] {
            for (d, a) in &ends {
                let Some(i) = grid.index((f.rotation * d + f.translation).into()) else {
                    continue;
                };
                let bit = 1u32 << bins.bin(&(f.rotation * a).into());
                if masks[i].load(Ordering::Relaxed) & bit == 0 {
                    masks[i].fetch_or(bit, Ordering::Relaxed);
                }
            }
        }
    }
}

/// The generator of batch `b`.
fn batch_rng(seed: u64, b: u64) -> SplitMix {
    let mut s = SplitMix(seed.wrapping_add(b.wrapping_mul(0xA076_1D64_78BD_642F)));
    SplitMix(s.next())
}

impl Workspace {
    /// The workspace map of `arm` at `resolution` (m, the side of a voxel):
    /// the voxels a flood fill from [`FLOOD_SEEDS`] configurations reaches
    /// (the method at the `flood` module), their dexterity from
    /// `options.samples` configurations uniform in the joint box of eq. 28
    /// (the method at the `sampling` module), on all cores. The same inputs
    /// give the same map, whatever the number of threads. The flood fills
    /// one part of the grid when the arm's mirrors map the rest onto it
    /// (the `mirrors` module).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] before any work: `resolution` not finite
    /// and > 0, or so fine that the build would need more than
    /// `options.max_memory` bytes (the message gives the finest resolution
    /// within it); `max_memory` too small for the coarsest map of the arm;
    /// `direction_bins` not in 1..=32; `samples` 0.
    pub fn build(arm: &Arm, resolution: f64, options: &WorkspaceOptions) -> Result<Workspace> {
        Workspace::build_until(arm, resolution, options, &AtomicBool::new(false))
    }

    /// [`Workspace::build`] that another thread can stop (an interrupt) by
    /// raising `stop`, read before every batch and every layer of the flood.
    ///
    /// # Errors
    /// Those of [`Workspace::build`]; [`Error::Interrupted`] with the
    /// batches done, once `stop` was raised.
    pub fn build_until(
        arm: &Arm,
        resolution: f64,
        options: &WorkspaceOptions,
        stop: &AtomicBool,
    ) -> Result<Workspace> {
        build(arm, resolution, options, stop, Mirrors::of)
    }
}

/// [`Workspace::build_until`], the flood filling the voxels canonical under
/// `mirrors` of the arm and its grid.
fn build(
    arm: &Arm,
    resolution: f64,
    options: &WorkspaceOptions,
    stop: &AtomicBool,
    mirrors: fn(&Arm, usize) -> Mirrors,
) -> Result<Workspace> {
    let grid = grid(arm, resolution, options)?;
    let parts = split(arm)?;
    let bins = DirectionBins::new(options.direction_bins);
    let samples = rounded_samples(options.samples);
    let k = dexterity_cell(arm.reach(), resolution, samples);
    let cells = Grid {
        h: k as f64 * resolution,
        origin: grid.origin,
        n: grid.n.div_ceil(k),
    };
    let masks: Vec<AtomicU32> = (0..cells.n.pow(3))
        .into_par_iter()
        .map(|_| AtomicU32::new(0))
        .collect();
    let batches = samples / (PROXIMAL * DISTAL) as u64;
    let done = AtomicU64::new(0);
    (0..batches).into_par_iter().for_each(|b| {
        if stop.load(Ordering::Relaxed) {
            return;
        }
        let mut rng = batch_rng(options.seed, b);
        batch(&parts, arm.base(), &cells, &bins, &mut rng, &masks);
        done.fetch_add(1, Ordering::Relaxed);
    });
    let done = done.into_inner();
    if done < batches {
        return Err(Error::Interrupted {
            nodes_done: usize::try_from(done).unwrap_or(usize::MAX),
            nodes: usize::try_from(batches).unwrap_or(usize::MAX),
        });
    }
    let state: Vec<AtomicU8> = (0..grid.n.pow(3))
        .into_par_iter()
        .map(|_| AtomicU8::new(EMPTY))
        .collect();
    let flood = Flood {
        arm,
        grid: &grid,
        cells: &cells,
        k,
        bins: &bins,
        masks: &masks,
        state: &state,
        mirrors: &mirrors(arm, grid.n),
    };
    flood.run(&flood_seeds(arm, options.seed), stop)?;
    Ok(crop(arm, &flood, samples))
}

/// The seeds of the flood: the centre of the joint box, then
/// [`FLOOD_SEEDS`] configurations uniform in it (`N` pairs each).
fn flood_seeds(arm: &Arm, seed: u64) -> Vec<[f64; 2]> {
    let n = arm.segment_count();
    let mut out = vec![[0.0; 2]; n * (FLOOD_SEEDS + 1)];
    for (t, s) in out[..n].iter_mut().zip(arm.segments()) {
        *t = std::array::from_fn(|k| 0.5 * (s.limits.lower[k] + s.limits.upper[k]));
    }
    let mut rng = batch_rng(seed ^ 0x00f1_00d5_eed5, u64::MAX);
    for th in out[n..].chunks_exact_mut(n) {
        draw(arm, &mut rng, th);
    }
    out
}

/// The map of the reached voxels' box: one byte per voxel, the bins its
/// cell reached.
fn crop(arm: &Arm, flood: &Flood<'_>, samples: u64) -> Workspace {
    let (grid, state) = (flood.grid, flood.state);
    let n = grid.n;
    let reached = |i: usize| state[i].load(Ordering::Relaxed) != EMPTY;
    // the low and high reached index along each axis, slab by slab in z
    let (lo, hi) = (0..n)
        .into_par_iter()
        .map(|z| {
            let (mut lo, mut hi) = ([usize::MAX; 3], [0usize; 3]);
            for y in 0..n {
                let row = (z * n + y) * n;
                let Some(first) = (0..n).find(|&x| reached(row + x)) else {
                    continue;
                };
                let last = (first..n)
                    .rev()
                    .find(|&x| reached(row + x))
                    .unwrap_or(first);
                for (k, l, h) in [(0, first, last), (1, y, y), (2, z, z)] {
                    lo[k] = lo[k].min(l);
                    hi[k] = hi[k].max(h);
                }
            }
            (lo, hi)
        })
        .reduce(
            || ([usize::MAX; 3], [0usize; 3]),
            |a, b| {
                (
                    std::array::from_fn(|k| a.0[k].min(b.0[k])),
                    std::array::from_fn(|k| a.1[k].max(b.1[k])),
                )
            },
        );
    let (lo, dims) = if lo[0] == usize::MAX {
        ([0; 3], [0; 3])
    } else {
        (lo, std::array::from_fn(|k| hi[k] - lo[k] + 1))
    };
    let mut cells = vec![0u8; dims[0] * dims[1] * dims[2]];
    if !cells.is_empty() {
        let (k, cn) = (flood.k, flood.cells.n);
        let cell_x: Vec<usize> = (lo[0]..lo[0] + dims[0]).map(|x| x / k).collect();
        cells
            .par_chunks_mut(dims[0] * dims[1])
            .enumerate()
            .for_each(|(z, slab)| {
                for (j, row) in slab.chunks_exact_mut(dims[0]).enumerate() {
                    let (y, z) = (lo[1] + j, lo[2] + z);
                    let at = (z * n + y) * n + lo[0];
                    let cell_row = (z / k * cn + y / k) * cn;
                    for (x, c) in row.iter_mut().enumerate() {
                        if reached(at + x) {
                            let m = &flood.masks[cell_row + cell_x[x]];
                            *c = m.load(Ordering::Relaxed).count_ones() as u8;
                        }
                    }
                }
            });
    }
    let reached = cells.iter().filter(|&&c| c > 0).count();
    Workspace {
        resolution: grid.h,
        origin: std::array::from_fn(|k| grid.origin[k] + lo[k] as f64 * grid.h),
        dims,
        bins: flood.bins.len(),
        samples,
        arm: arm_key(arm),
        cells,
        reached,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arm::model::Segment;
    use nalgebra::Vector3;

    #[test]
    fn the_mirrored_flood_holds_what_the_whole_flood_holds() {
        let s = Segment {
            subsegments: 3,
            ..Segment::paper()
        };
        let arm = Arm::uniform(3, s).expect("arm");
        let o = WorkspaceOptions {
            samples: 1 << 16,
            ..WorkspaceOptions::default()
        };
        let stop = AtomicBool::new(false);
        let h = 0.02;
        let mirrored = build(&arm, h, &o, &stop, Mirrors::of).expect("map");
        let whole = build(&arm, h, &o, &stop, Mirrors::none).expect("map");
        assert_eq!(mirrored.origin, whole.origin);
        assert_eq!(mirrored.dims, whole.dims);
        let (a, b) = (mirrored.reached_voxels(), whole.reached_voxels());
        // the two differ only at the boundary, where which neighbour a
        // voxel is tried from decides whether a step lands in it
        let only = |x: &Workspace, y: &Workspace| {
            let c = x.cells.iter().zip(&y.cells);
            c.filter(|(x, y)| **x > 0 && **y == 0).count()
        };
        let (more, fewer) = (only(&mirrored, &whole), only(&whole, &mirrored));
        eprintln!("{a} {b}: {more} held by the mirrored map only, {fewer} by the whole only");
        assert!(
            a > 10_000 && (more + fewer) * 50 <= b,
            "{a} {b}: {more} {fewer}"
        );
        // the mirrored map is symmetric about the base's x = 0 and y = 0
        let (centres, _) = mirrored.reached_centres();
        for c in centres.iter().step_by(37) {
            for m in [[-1.0, 1.0, 1.0], [1.0, -1.0, 1.0], [-1.0, -1.0, 1.0]] {
                let p = Vector3::from(std::array::from_fn(|k| m[k] * c[k]));
                assert!(mirrored.contains(&p), "{c:?}");
            }
        }
    }
}
