//! The real arm's walks of many configurations at once, one per SIMD lane:
//! the batch Jacobian, the end points and position Jacobians the workspace
//! flood steps with, and the end points of the full chain (eqs. 1-2) it
//! checks its steps with. Each lane gives the single call's numbers bit for
//! bit, so a result does not depend on the lane width.

use super::segment::{local_segment, place_segment};
use crate::arm::model::{Arm, Segment};
use crate::arm::pose::{add_lane_end_moments, store_lane_columns, Pose};
use crate::error::Result;
use crate::math::simd::{simd_kernel, strided, turn_x, turn_y, Lanes, Vec3, MAX_LANES};

/// The end of one configuration of the full chain: the end point (m) and
/// the end axis (the z column of the end rotation), world frame.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct ChainEnd {
    pub(crate) p: [f64; 3],
    pub(crate) z: [f64; 3],
}

impl Arm {
    /// [`Arm::joint_jacobian_into`] of many configurations: `theta` holds `k`
    /// configurations of N active pairs one after the other, `cols` gets
    /// their 2N columns each (`k * 2N` columns). Eight configurations at a
    /// time in AVX-512 lanes, or four in AVX2 lanes, where the CPU has them;
    /// each lane gives the single call's numbers bit for bit.
    pub fn joint_jacobian_many(&self, theta: &[[f64; 2]], cols: &mut [[f64; 6]]) -> Result<()> {
        let k = self.batch_columns(cols.len())?;
        self.check_batch("theta", theta.as_flattened(), k)?;
        self.joint_jacobian_many_unchecked(theta, cols);
        Ok(())
    }

    simd_kernel! {
        /// [`Arm::joint_jacobian_many`] without the checks (`theta.len() * 2 ==
        /// cols.len()` is still required: configurations beyond it are left out).
        pub fn joint_jacobian_many_unchecked(&self, theta: &[[f64; 2]], cols: &mut [[f64; 6]]) = joint_jacobian_many_lanes;
    }

    #[inline(always)]
    pub(super) fn joint_jacobian_many_lanes<V: Lanes>(
        &self,
        theta: &[[f64; 2]],
        cols: &mut [[f64; 6]],
    ) {
        self.fk_joint_jacobian_many_lanes::<V>(theta, cols, &mut []);
    }

    /// [`Arm::joint_jacobian_many_unchecked`] `V::LANES` configurations at
    /// a time, the last `k mod V::LANES` by the single call, and each one's
    /// end point (the single call's translation) into `ends` (as many as it
    /// holds).
    #[inline(always)]
    pub(super) fn fk_joint_jacobian_many_lanes<V: Lanes>(
        &self,
        theta: &[[f64; 2]],
        cols: &mut [[f64; 6]],
        ends: &mut [[f64; 3]],
    ) {
        let (n, dof) = (self.segment_count(), self.dof());
        let mut blocks = cols.chunks_exact_mut(dof * V::LANES);
        let mut ts = theta.chunks_exact(n * V::LANES);
        let mut first = 0;
        for (c, tb) in (&mut blocks).zip(&mut ts) {
            // a configuration's N pairs are its 2N = dof values
            let tb = tb.as_flattened();
            let mut f = Pose::splat(self.base());
            for (i, seg) in self.segments().iter().enumerate() {
                let pair = walk_segment::<V>(&mut f, tb, dof, i, seg);
                store_lane_columns(c, dof, i, &pair);
            }
            add_lane_end_moments(c, dof, f.p);
            store_lane_points(f.p, ends.iter_mut().skip(first).take(V::LANES));
            first += V::LANES;
        }
        let rest = ts.remainder().chunks_exact(n);
        for (k, (c, ti)) in blocks
            .into_remainder()
            .chunks_exact_mut(dof)
            .zip(rest)
            .enumerate()
        {
            let f = self.fk_joint_jacobian_into(ti, c);
            if let Some(e) = ends.get_mut(first + k) {
                *e = f.translation.into();
            }
        }
    }

    simd_kernel! {
        /// The end points and the position rows of the Jacobians of the
        /// configurations of `theta` (N active pairs each), as many as fill
        /// whole passes of the widest lanes (`widest_lanes`): configuration
        /// k's end point into `ends[k]` and its 2N position rows into
        /// `rows[k * 2N..]` (the [`Arm::fk_joint_jacobian_into`] translation
        /// and first three rows, bit for bit), and the six sums of `J J^T`
        /// (`xx, xy, xz, yy, yz, zz`, column by column, from zero) into
        /// `gram[k]`. `scratch` holds 2N lane columns.
        pub(crate) fn fk_position_jacobian_many(
            &self,
            theta: &[[f64; 2]],
            scratch: &mut [LaneColumn],
            rows: &mut [[f64; 3]],
            gram: &mut [[f64; 6]],
            ends: &mut [[f64; 3]],
        ) = fk_position_jacobian_lanes;
    }

    /// [`Arm::fk_position_jacobian_many`] in `V` lanes: the segment walk of
    /// [`Arm::joint_jacobian_many_unchecked`] into `scratch`, then per
    /// column its end moment, its position rows and their products.
    #[inline(always)]
    pub(super) fn fk_position_jacobian_lanes<V: Lanes>(
        &self,
        theta: &[[f64; 2]],
        scratch: &mut [LaneColumn],
        rows: &mut [[f64; 3]],
        gram: &mut [[f64; 6]],
        ends: &mut [[f64; 3]],
    ) {
        let (n, dof) = (self.segment_count(), self.dof());
        let scratch = &mut scratch[..dof];
        let blocks = rows.chunks_exact_mut(dof * V::LANES);
        let passes = blocks.zip(theta.chunks_exact(n * V::LANES)).zip(
            gram.chunks_exact_mut(V::LANES)
                .zip(ends.chunks_exact_mut(V::LANES)),
        );
        for ((r, tb), (g, e)) in passes {
            let tb = tb.as_flattened();
            let mut f = Pose::<[V; 3]>::splat(self.base());
            for (i, seg) in self.segments().iter().enumerate() {
                let pair = walk_segment::<V>(&mut f, tb, dof, i, seg);
                for (col, out) in pair.iter().zip(&mut scratch[2 * i..2 * i + 2]) {
                    for (x, o) in col.iter().zip(out.iter_mut()) {
                        x.store(o);
                    }
                }
            }
            let mut a = [V::splat(0.0); 6];
            for (c, col) in scratch.iter().enumerate() {
                let [l0, l1, l2, w0, w1, w2] = std::array::from_fn(|k| loaded::<V>(&col[k]));
                // the column's w x p_E term ([`add_end_moments`])
                let [v0, v1, v2] = [w0, w1, w2].cross(f.p);
                let j = [l0 + v0, l1 + v1, l2 + v2];
                for (s, (x, y)) in a.iter_mut().zip(GRAM_PAIRS) {
                    *s = *s + j[x] * j[y];
                }
                store_lane_points(j, r.iter_mut().skip(c).step_by(dof));
            }
            store_lane_points(f.p, e.iter_mut());
            let mut v = [[0.0; MAX_LANES]; 6];
            for (v, x) in v.iter_mut().zip(a) {
                x.store(v);
            }
            for (j, g) in g.iter_mut().enumerate() {
                *g = std::array::from_fn(|k| v[k][j]);
            }
        }
    }

    simd_kernel! {
        /// The ends of the full chain ([`Arm::fk_joints_unchecked`], bit for
        /// bit) of the configurations of `theta` (N active pairs each, one
        /// after the other) into `out` (as many as both hold).
        pub(crate) fn fk_joints_ends_many(&self, theta: &[[f64; 2]], out: &mut [ChainEnd]) = fk_joints_ends_lanes;
    }

    /// [`Arm::fk_joints_ends_many`] `V::LANES` configurations at a time: the
    /// walk of [`Arm::fk_joints_unchecked`] (the same operations in the same
    /// order) with a configuration per lane; the last `k mod V::LANES` by
    /// the single call.
    #[inline(always)]
    pub(super) fn fk_joints_ends_lanes<V: Lanes>(&self, theta: &[[f64; 2]], out: &mut [ChainEnd]) {
        let (n, dof) = (self.segment_count(), self.dof());
        let k = out.len().min(theta.len() / n.max(1));
        let mut blocks = out[..k].chunks_exact_mut(V::LANES);
        let mut ts = theta[..k * n].chunks_exact(n * V::LANES);
        for (o, tb) in (&mut blocks).zip(&mut ts) {
            let tb = tb.as_flattened();
            let Pose { mut r, mut p } = Pose::<[V; 3]>::splat(self.base());
            for (i, seg) in self.segments().iter().enumerate() {
                let (s1, c1) = strided::<V>(tb, dof, 2 * i).sin_cos();
                let (s2, c2) = strided::<V>(tb, dof, 2 * i + 1).sin_cos();
                let l = V::splat(seg.link_length);
                // eq. 1: the axes of odd joints come in the other order
                for _ in 0..seg.subsegments / 2 {
                    turn_y(&mut r, s1, c1);
                    turn_x(&mut r, s2, c2);
                    p = p.add(r[2].scale(l));
                    turn_x(&mut r, s2, c2);
                    turn_y(&mut r, s1, c1);
                    p = p.add(r[2].scale(l));
                }
                if seg.subsegments % 2 == 1 {
                    turn_y(&mut r, s1, c1);
                    turn_x(&mut r, s2, c2);
                    p = p.add(r[2].scale(l));
                }
            }
            store_lane_ends(&p, &r[2], o);
        }
        let rest = ts.remainder().chunks_exact(n);
        for (o, ti) in blocks.into_remainder().iter_mut().zip(rest) {
            let f = self.fk_joints_unchecked(ti);
            *o = ChainEnd {
                p: f.translation.into(),
                z: f.rotation.column(2).into_owned().into(),
            };
        }
    }
}

/// Segment `i` of the joint walk of the configurations of `tb` (`dof`
/// values each, one per lane): `f` moved to its end, and the two columns
/// of its active angles ([`place_segment`]).
#[inline(always)]
fn walk_segment<V: Lanes>(
    f: &mut Pose<[V; 3]>,
    tb: &[f64],
    dof: usize,
    i: usize,
    seg: &Segment,
) -> [[V; 6]; 2] {
    let (s1, c1) = strided::<V>(tb, dof, 2 * i).sin_cos();
    let (s2, c2) = strided::<V>(tb, dof, 2 * i + 1).sin_cos();
    let (l, m) = (V::splat(seg.link_length), seg.subsegments);
    let local = local_segment(l, m, [s1, c1, s2, c2]);
    place_segment(f, &local, m % 2 == 1)
}

/// The six rows of a Jacobian column in SIMD lanes, value by value.
pub(crate) type LaneColumn = [[f64; MAX_LANES]; 6];

/// The index pairs of the six entries of the symmetric `J J^T`.
const GRAM_PAIRS: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];

/// The first `V::LANES` values of `a` as lanes (a function, not a closure,
/// in the lane kernels).
#[inline(always)]
fn loaded<V: Lanes>(a: &[f64; MAX_LANES]) -> V {
    V::from_fn(|j| a[j])
}

/// The lanes of the points `p` into `out`, lane j into the j-th.
#[inline(always)]
fn store_lane_points<'a, V: Lanes>(p: [V; 3], out: impl Iterator<Item = &'a mut [f64; 3]>) {
    let mut v = [[0.0; MAX_LANES]; 3];
    for (v, x) in v.iter_mut().zip(p) {
        x.store(v);
    }
    for (j, o) in out.enumerate() {
        *o = [v[0][j], v[1][j], v[2][j]];
    }
}

/// The lanes of the end points `p` and axes `z` into `out`, lane j into
/// the j-th.
#[inline(always)]
fn store_lane_ends<V: Lanes>(p: &[V; 3], z: &[V; 3], out: &mut [ChainEnd]) {
    let mut v = [[0.0; MAX_LANES]; 6];
    for (v, x) in v.iter_mut().zip(p.iter().chain(z)) {
        x.store(v);
    }
    for (j, o) in out.iter_mut().enumerate() {
        *o = ChainEnd {
            p: [v[0][j], v[1][j], v[2][j]],
            z: [v[3][j], v[4][j], v[5][j]],
        };
    }
}
