//! The direction bins of the workspace's dexterity: `B` points of a
//! Fibonacci sphere, and a lookup table that gives the bin of a unit vector
//! in a few operations.
//!
//! Bin j is the direction `(r cos(j g), r sin(j g), z_j)` with `z_j = 1 -
//! (2j + 1) / B`, `r = sqrt(1 - z_j^2)` and `g = pi (3 - sqrt 5)` the golden
//! angle: B nearly evenly spaced directions. A unit vector `a` is mapped to
//! the square `[-1, 1]^2` by the octahedral map (`a / |a|_1`, the lower half
//! folded over the diagonals), the square cut into `TABLE x TABLE` cells,
//! and each cell holds the bin nearest the direction at its centre: the bin
//! of `a` is the nearest bin but within a cell of the table's borders (a
//! cell spans at most about 4 deg along a side, 8 deg across).

use nalgebra::Vector3;

/// The side of the lookup table (cells per side of the octahedral square).
const TABLE: usize = 64;
/// The largest number of bins (one bit each in a voxel's mask).
pub const MAX_DIRECTION_BINS: usize = 32;

/// The bins and their lookup table.
#[derive(Debug, Clone)]
pub(crate) struct DirectionBins {
    bins: usize,
    table: Vec<u8>,
}

/// Bin `j` of `bins` (a unit vector).
pub(crate) fn bin_direction(j: usize, bins: usize) -> Vector3<f64> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let z = 1.0 - (2 * j + 1) as f64 / bins as f64;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (s, c) = (j as f64 * golden).sin_cos();
    Vector3::new(r * c, r * s, z)
}

/// The octahedral map of a (non-zero) vector to `[-1, 1]^2`.
#[inline(always)]
fn octahedral(a: &[f64; 3]) -> (f64, f64) {
    let l1 = a[0].abs() + a[1].abs() + a[2].abs();
    let (x, y) = (a[0] / l1, a[1] / l1);
    if a[2] >= 0.0 {
        (x, y)
    } else {
        ((1.0 - y.abs()).copysign(x), (1.0 - x.abs()).copysign(y))
    }
}

/// The unit vector at `(u, v)` of the octahedral square (inverse map).
fn unoctahedral(u: f64, v: f64) -> Vector3<f64> {
    let z = 1.0 - u.abs() - v.abs();
    let (x, y) = if z >= 0.0 {
        (u, v)
    } else {
        ((1.0 - v.abs()).copysign(u), (1.0 - u.abs()).copysign(v))
    };
    Vector3::new(x, y, z).normalize()
}

/// The nearest bin to `a` by brute force.
pub(crate) fn nearest_bin(a: &Vector3<f64>, bins: usize) -> usize {
    (0..bins)
        .map(|j| (j, bin_direction(j, bins).dot(a)))
        .fold((0, f64::NEG_INFINITY), |b, c| if c.1 > b.1 { c } else { b })
        .0
}

impl DirectionBins {
    /// `bins` bins (1..=[`MAX_DIRECTION_BINS`], checked by the caller).
    pub(crate) fn new(bins: usize) -> Self {
        let mut table = vec![0u8; TABLE * TABLE];
        for (c, t) in table.iter_mut().enumerate() {
            let (i, j) = (c % TABLE, c / TABLE);
            let u = -1.0 + (i as f64 + 0.5) * 2.0 / TABLE as f64;
            let v = -1.0 + (j as f64 + 0.5) * 2.0 / TABLE as f64;
            *t = nearest_bin(&unoctahedral(u, v), bins) as u8;
        }
        DirectionBins { bins, table }
    }

    /// The number of bins.
    pub(crate) fn len(&self) -> usize {
        self.bins
    }

    /// The bin of the unit vector `a` by the table.
    #[inline(always)]
    pub(crate) fn bin(&self, a: &[f64; 3]) -> usize {
        let (u, v) = octahedral(a);
        let half = 0.5 * TABLE as f64;
        let cell = |w: f64| (((w + 1.0) * half) as usize).min(TABLE - 1);
        self.table[cell(v) * TABLE + cell(u)] as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_octahedral_map_inverts() {
        let mut next = crate::math::simd::test_numbers(0x00c7_a3ed);
        for _ in 0..1000 {
            let a = Vector3::new(next(), next(), next()).normalize();
            let (u, v) = octahedral(&a.into());
            let b = unoctahedral(u, v);
            assert!((a - b).norm() < 1e-12, "{a:?} -> ({u}, {v}) -> {b:?}");
        }
    }

    #[test]
    fn the_table_gives_the_nearest_bin_but_near_its_borders() {
        let mut next = crate::math::simd::test_numbers(0x0b1e_55ed);
        for bins in [1, 8, 32] {
            let d = DirectionBins::new(bins);
            let (mut same, n) = (0, 4000);
            for _ in 0..n {
                let a = Vector3::new(next(), next(), next()).normalize();
                let (table, exact) = (d.bin(&a.into()), nearest_bin(&a, bins));
                if table == exact {
                    same += 1;
                } else {
                    // the table's bin is nearly as near as the nearest one: within
                    // about the diagonal of a cell (up to ~8 deg)
                    let cos = |j| bin_direction(j, bins).dot(&a).clamp(-1.0, 1.0).acos();
                    assert!(cos(table) - cos(exact) < 0.15, "bins {bins}: {a:?}");
                }
            }
            assert!(same as f64 > 0.95 * n as f64, "bins {bins}: {same} of {n}");
        }
    }
}
