//! A frame in SIMD lanes and the Jacobian column store, shared by the walks
//! of the equivalent arm ([`super::equivalent`]) and of the real arm
//! ([`super::real`]).

use crate::frame::Frame;
use crate::math::simd::{Lanes, Vec3, MAX_LANES};
use nalgebra::{Matrix3, Vector3};

/// A frame as three rotation columns and a translation ([`Vec3`]s): one
/// pose (`[f64; 3]` or [`Lanes::Packed3`]) or one per SIMD lane (`[V; 3]`).
#[derive(Clone, Copy)]
pub(crate) struct Pose<W> {
    pub(crate) r: [W; 3],
    pub(crate) p: W,
}

impl<W: Vec3> Pose<W> {
    /// `f` in every lane.
    #[inline(always)]
    pub(crate) fn splat(f: &Frame) -> Self {
        let (m, p) = (&f.rotation, &f.translation);
        let k = <W::S as Lanes>::splat;
        Pose {
            r: [
                W::new([k(m[(0, 0)]), k(m[(1, 0)]), k(m[(2, 0)])]),
                W::new([k(m[(0, 1)]), k(m[(1, 1)]), k(m[(2, 1)])]),
                W::new([k(m[(0, 2)]), k(m[(1, 2)]), k(m[(2, 2)])]),
            ],
            p: W::new([k(p[0]), k(p[1]), k(p[2])]),
        }
    }
}

impl<W: Vec3<S = f64>> Pose<W> {
    #[inline(always)]
    pub(crate) fn frame(&self) -> Frame {
        let [c0, c1, c2] = self.r;
        Frame {
            rotation: Matrix3::from_columns(&[c0.get().into(), c1.get().into(), c2.get().into()]),
            translation: self.p.get().into(),
        }
    }
}

impl<V: Lanes> Pose<[V; 3]> {
    /// The first `out.len()` (at most `V::LANES`) lanes as frames.
    #[inline(always)]
    pub(crate) fn frames_into(&self, out: &mut [Frame]) {
        let mut v = [[0.0; MAX_LANES]; 12];
        for (k, c) in self.r.iter().flatten().chain(&self.p).enumerate() {
            c.store(&mut v[k]);
        }
        for (l, o) in out.iter_mut().enumerate() {
            *o = Frame {
                rotation: Matrix3::new(
                    v[0][l], v[3][l], v[6][l], v[1][l], v[4][l], v[7][l], v[2][l], v[5][l], v[8][l],
                ),
                translation: Vector3::new(v[9][l], v[10][l], v[11][l]),
            };
        }
    }
}

/// Columns `2i` and `2i + 1` of the `V::LANES` configurations of `cols`
/// (2N = `dof` columns each) from the lanes of `pair`.
#[inline(always)]
pub(crate) fn store_lane_columns<V: Lanes>(
    cols: &mut [[f64; 6]],
    dof: usize,
    i: usize,
    pair: &[[V; 6]; 2],
) {
    for (k, col) in pair.iter().enumerate() {
        let mut v = [[0.0; MAX_LANES]; 6];
        for (v, x) in v.iter_mut().zip(col) {
            x.store(v);
        }
        for (j, c) in cols.chunks_exact_mut(dof).enumerate() {
            c[2 * i + k] = std::array::from_fn(|r| v[r][j]);
        }
    }
}

/// [`add_end_moments`] for the `V::LANES` configurations of `cols` (2N =
/// `dof` columns each), lane j's end point for the j-th.
#[inline(always)]
pub(crate) fn add_lane_end_moments<V: Lanes>(cols: &mut [[f64; 6]], dof: usize, pe: [V; 3]) {
    let mut e = [[0.0; MAX_LANES]; 3];
    for (v, x) in e.iter_mut().zip(pe) {
        x.store(v);
    }
    for (j, c) in cols.chunks_exact_mut(dof).enumerate() {
        add_end_moments(c, [e[0][j], e[1][j], e[2][j]]);
    }
}

/// Adds `w x p_E` to the linear part of every column (`w` its angular part):
/// the columns of the segment walks then are eqs. 7-12.
#[inline(always)]
pub(crate) fn add_end_moments(cols: &mut [[f64; 6]], pe: [f64; 3]) {
    for col in cols.iter_mut() {
        let v = [col[3], col[4], col[5]].cross(pe);
        col[0] += v[0];
        col[1] += v[1];
        col[2] += v[2];
    }
}
