//! How a workspace map is built: end frames of configurations drawn
//! uniformly from the joint box of eq. 28, on all cores.
//!
//! The arm is cut in two: the proximal segments (the first `ceil(N/2)`,
//! on the real base) and the distal ones (on an identity base). Since the
//! real chain is the product of its segments' transforms, the end frame of
//! a configuration is `F_prox * F_dist`, both by the full chain of their
//! sub-arm ([`Arm::fk_joints_unchecked`]). A batch draws `PROXIMAL`
//! proximal and `DISTAL` distal configurations and combines every pair:
//! `PROXIMAL * DISTAL` uniform samples of the whole arm for `PROXIMAL +
//! DISTAL` chain walks, each combination one rotation of the distal end
//! point and axis. Each sample marks its voxel and the bin of its end axis
//! in the voxel's bit mask (relaxed atomic OR: the union does not depend on
//! the order, so the map does not depend on the number of threads). Every
//! batch has its own generator, seeded from the options' seed and the
//! batch index.

use super::directions::{DirectionBins, MAX_DIRECTION_BINS};
use super::workspace::{arm_key, Workspace};
use crate::arm::model::Arm;
use crate::error::{short, Error, Result};
use crate::frame::Frame;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU64, Ordering};

/// Proximal configurations per batch.
const PROXIMAL: usize = 64;
/// Distal configurations per batch.
const DISTAL: usize = 1024;
/// Bytes per voxel while building (the bit mask) and after (the count).
const BYTES_PER_VOXEL: f64 = 5.0;

/// The options of [`Workspace::build`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkspaceOptions {
    /// Configurations sampled, rounded up to whole batches of 65 536
    /// (default 2^30).
    pub samples: u64,
    /// Direction bins of the dexterity, in 1..=32 (default 32).
    pub direction_bins: usize,
    /// Seed of the generators (default a fixed one: the same map every run).
    pub seed: u64,
    /// The most memory the build may take (bytes, default 2 GiB): 5 bytes
    /// per voxel of the cube of side `2 reach` about the base.
    pub max_memory: u64,
}

impl Default for WorkspaceOptions {
    fn default() -> Self {
        WorkspaceOptions {
            samples: 1 << 30,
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

/// The grid of a build: the cube of side `2 reach + h` centred on the base
/// (the base at a voxel centre).
#[derive(Debug, Clone, Copy)]
struct Grid {
    h: f64,
    origin: [f64; 3],
    n: usize,
}

impl Grid {
    /// The flat index of the voxel of `p`, when inside.
    #[inline(always)]
    fn index(&self, p: [f64; 3]) -> Option<usize> {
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
    let n = ((2.0 * reach + resolution) / resolution).ceil();
    let bytes = n.powi(3) * BYTES_PER_VOXEL;
    if bytes.is_nan() || bytes > options.max_memory as f64 {
        // the finest resolution within the budget
        let m = (options.max_memory as f64 / BYTES_PER_VOXEL).cbrt().floor();
        let finest = 2.0 * reach / (m - 1.0).max(1.0);
        return Err(Error::invalid(
            "resolution",
            short(resolution),
            format!(
                ">= {finest:.4e} m: at this resolution the map of an arm of reach {reach} m \
                 needs {bytes:.3e} bytes, more than max_memory = {} bytes",
                options.max_memory
            ),
        ));
    }
    let origin = std::array::from_fn(|k| arm.base().translation[k] - reach - 0.5 * resolution);
    Ok(Grid {
        h: resolution,
        origin,
        n: n as usize,
    })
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
    /// The workspace map of `arm` at `resolution` (m, the side of a voxel)
    /// from `options.samples` configurations uniform in the joint box of
    /// eq. 28 (the method at the `sampling` module), on all cores. The same
    /// inputs give the same map, whatever the number of threads.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] before any work: `resolution` not finite
    /// and > 0, or so fine that the build would need more than
    /// `options.max_memory` bytes (the message gives the finest resolution
    /// within it); `direction_bins` not in 1..=32; `samples` 0.
    pub fn build(arm: &Arm, resolution: f64, options: &WorkspaceOptions) -> Result<Workspace> {
        Workspace::build_until(arm, resolution, options, &AtomicBool::new(false))
    }

    /// [`Workspace::build`] that another thread can stop (an interrupt) by
    /// raising `stop`, read before every batch.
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
        let grid = grid(arm, resolution, options)?;
        let parts = split(arm)?;
        let bins = DirectionBins::new(options.direction_bins);
        let masks: Vec<AtomicU32> = (0..grid.n.pow(3))
            .into_par_iter()
            .map(|_| AtomicU32::new(0))
            .collect();
        let per = (PROXIMAL * DISTAL) as u64;
        let batches = options.samples.div_ceil(per);
        let done = AtomicU64::new(0);
        (0..batches).into_par_iter().for_each(|b| {
            if stop.load(Ordering::Relaxed) {
                return;
            }
            let mut rng = batch_rng(options.seed, b);
            batch(&parts, arm.base(), &grid, &bins, &mut rng, &masks);
            done.fetch_add(1, Ordering::Relaxed);
        });
        let done = done.into_inner();
        if done < batches {
            return Err(Error::Interrupted {
                nodes_done: usize::try_from(done).unwrap_or(usize::MAX),
                nodes: usize::try_from(batches).unwrap_or(usize::MAX),
            });
        }
        Ok(crop(arm, &grid, &masks, bins.len(), batches * per))
    }
}

/// The map of the reached voxels' box: one byte per voxel, the bins
/// reached.
fn crop(arm: &Arm, grid: &Grid, masks: &[AtomicU32], bins: usize, samples: u64) -> Workspace {
    let n = grid.n;
    // the low and high reached index along each axis, slab by slab in z
    let (lo, hi) = masks
        .par_chunks(n * n)
        .enumerate()
        .map(|(z, slab)| {
            let (mut lo, mut hi) = ([usize::MAX; 3], [0usize; 3]);
            for (i, m) in slab.iter().enumerate() {
                if m.load(Ordering::Relaxed) != 0 {
                    let v = [i % n, i / n, z];
                    for k in 0..3 {
                        lo[k] = lo[k].min(v[k]);
                        hi[k] = hi[k].max(v[k]);
                    }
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
        cells
            .par_chunks_mut(dims[0] * dims[1])
            .enumerate()
            .for_each(|(z, slab)| {
                for (j, row) in slab.chunks_exact_mut(dims[0]).enumerate() {
                    let at = ((lo[2] + z) * n + lo[1] + j) * n + lo[0];
                    for (c, m) in row.iter_mut().zip(&masks[at..at + dims[0]]) {
                        *c = m.load(Ordering::Relaxed).count_ones() as u8;
                    }
                }
            });
    }
    let reached = cells.iter().filter(|&&c| c > 0).count();
    Workspace {
        resolution: grid.h,
        origin: std::array::from_fn(|k| grid.origin[k] + lo[k] as f64 * grid.h),
        dims,
        bins,
        samples,
        arm: arm_key(arm),
        cells,
        reached,
    }
}
