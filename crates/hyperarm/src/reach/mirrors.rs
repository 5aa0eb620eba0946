//! The mirror symmetries of an arm's workspace that map the voxel grid onto
//! itself, so that a flood fills one part of the grid and the mirrors give
//! the rest.
//!
//! Every rotation of the real chain turns about its joint's x- or y-axis
//! (`theta_i2` about x, `theta_i1` about y, eqs. 1-3) and every link runs
//! along z. The reflection `M_x` (x to -x, in the base frame) keeps a
//! rotation about x and reverses one about y, so the chain at `theta` with
//! every `theta_i1` negated ends at the mirror image of its end: its end
//! point `M_x p` and its end axis `M_x z` (in the base frame). Likewise
//! `M_y` negates every `theta_i2`, and `M_x M_y` (a half turn about the base
//! z-axis) both. A mirror belongs to the arm when the joint box of eq. 28
//! is symmetric in the angles it negates (every segment's `lower = -upper`),
//! and to the grid when, in the world frame, it flips world axes only
//! (`R_base M R_base^T` diagonal): then it maps voxel centres, which sit at
//! whole voxels from the base, onto voxel centres.

use crate::arm::model::Arm;
use nalgebra::{Matrix3, Vector3};

/// How far a base rotation's entry may be from 0 or +-1 for a mirror to
/// count as flipping world axes (the rotation's own rounding).
const AXIS_TOLERANCE: f64 = 1e-12;

/// One mirror: the world axes it flips about the base voxel, and the
/// active angles it negates (`[theta_i1, theta_i2]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Mirror {
    pub(crate) flip: [bool; 3],
    pub(crate) angles: [bool; 2],
}

impl Mirror {
    /// `theta` (`N` pairs) with the angles this mirror negates negated.
    pub(crate) fn reflect_theta(&self, theta: &mut [[f64; 2]]) {
        for t in theta {
            for (v, &negate) in t.iter_mut().zip(&self.angles) {
                if negate {
                    *v = -*v;
                }
            }
        }
    }

    /// The world direction `a` mirrored.
    #[inline(always)]
    pub(crate) fn reflect_direction(&self, a: [f64; 3]) -> [f64; 3] {
        std::array::from_fn(|k| if self.flip[k] { -a[k] } else { a[k] })
    }
}

/// The mirrors of an arm on its grid (the identity left out) and the base
/// voxel they reflect about.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Mirrors {
    centre: [usize; 3],
    all: Vec<Mirror>,
}

impl Mirrors {
    /// The mirrors of `arm` that map its grid of `n` voxels a side (`n`
    /// odd, the base at the centre of the middle voxel) onto itself.
    pub(crate) fn of(arm: &Arm, n: usize) -> Mirrors {
        let r = arm.base().rotation;
        let symmetric = |k: usize| {
            arm.segments()
                .iter()
                .all(|s| s.limits.lower[k] == -s.limits.upper[k])
        };
        // base M_x negates theta_i1, M_y theta_i2, their product both
        let candidates = [
            (
                Matrix3::from_diagonal(&Vector3::new(-1.0, 1.0, 1.0)),
                [true, false],
            ),
            (
                Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0)),
                [false, true],
            ),
            (
                Matrix3::from_diagonal(&Vector3::new(-1.0, -1.0, 1.0)),
                [true, true],
            ),
        ];
        let all = candidates
            .iter()
            .filter(|(_, angles)| (0..2).all(|k| !angles[k] || symmetric(k)))
            .filter_map(|(m, angles)| {
                let world = r * m * r.transpose();
                let flip = world_flips(&world)?;
                Some(Mirror {
                    flip,
                    angles: *angles,
                })
            })
            .collect();
        Mirrors {
            centre: [n / 2; 3],
            all,
        }
    }

    /// No mirror: the flood fills the whole grid (for any `_arm`).
    #[cfg(test)]
    pub(crate) fn none(_arm: &Arm, n: usize) -> Mirrors {
        Mirrors {
            centre: [n / 2; 3],
            all: Vec::new(),
        }
    }

    /// The mirrors, the identity left out.
    pub(crate) fn all(&self) -> &[Mirror] {
        &self.all
    }

    /// The voxel at indices `x` mirrored by `m`.
    #[inline(always)]
    pub(crate) fn image(&self, m: &Mirror, x: [usize; 3]) -> [usize; 3] {
        std::array::from_fn(|k| {
            if m.flip[k] {
                2 * self.centre[k] - x[k]
            } else {
                x[k]
            }
        })
    }

    /// Whether the voxel at `x` is the one of its images with the lowest
    /// flat index (z, then y, then x): the part of the grid the flood fills.
    #[inline(always)]
    pub(crate) fn is_canonical(&self, x: [usize; 3]) -> bool {
        self.all.iter().all(|m| {
            // the image's index is lower when, on the most significant
            // flipped axis where it differs, its index is lower
            (0..3)
                .rev()
                .find(|&k| m.flip[k] && x[k] != self.centre[k])
                .is_none_or(|k| x[k] < self.centre[k])
        })
    }

    /// The mirror that takes the voxel at `x` to its canonical image, or
    /// `None` when it is canonical itself.
    pub(crate) fn to_canonical(&self, x: [usize; 3]) -> Option<Mirror> {
        if self.is_canonical(x) {
            return None;
        }
        self.all
            .iter()
            .copied()
            .find(|m| self.is_canonical(self.image(m, x)))
    }
}

/// The world axes a diagonal `world` (within [`AXIS_TOLERANCE`]) flips, or
/// `None` when it is not a diagonal of +-1.
fn world_flips(world: &Matrix3<f64>) -> Option<[bool; 3]> {
    let mut flip = [false; 3];
    for r in 0..3 {
        for c in 0..3 {
            let v = world[(r, c)];
            let ok = if r == c {
                (v.abs() - 1.0).abs() <= AXIS_TOLERANCE
            } else {
                v.abs() <= AXIS_TOLERANCE
            };
            if !ok {
                return None;
            }
        }
        flip[r] = world[(r, r)] < 0.0;
    }
    Some(flip)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arm::model::{JointLimits, Segment};
    use crate::frame::Frame;

    /// The voxels a side of the grids of the tests.
    const N: usize = 13;

    fn arm(limits: JointLimits, base: Frame) -> Arm {
        let s = Segment {
            subsegments: 3,
            link_length: 0.07,
            limits,
        };
        Arm::new(vec![s; 3], base).expect("arm")
    }

    #[test]
    fn a_mirrored_configuration_ends_at_the_mirror_image() {
        let turned = Frame::new(
            Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0),
            Vector3::new(0.3, -0.2, 0.1),
        );
        let limits = JointLimits::symmetric(0.4);
        for base in [Frame::identity(), turned] {
            let arm = arm(limits, base);
            let mirrors = Mirrors::of(&arm, N);
            assert_eq!(mirrors.all().len(), 3);
            let theta = [[0.31, -0.12], [-0.25, 0.38], [0.05, 0.2]];
            let f = arm.fk_joints_unchecked(&theta);
            let b = base.translation;
            for m in mirrors.all() {
                let mut th = theta;
                m.reflect_theta(&mut th);
                let g = arm.fk_joints_unchecked(&th);
                let p: [f64; 3] = (f.translation - b).into();
                let want = Vector3::from(m.reflect_direction(p)) + b;
                assert!((g.translation - want).norm() < 1e-14, "{m:?}");
                let axis = m.reflect_direction(f.rotation.column(2).into_owned().into());
                assert!((g.rotation.column(2) - Vector3::from(axis)).norm() < 1e-14);
            }
        }
    }

    #[test]
    fn only_the_symmetries_of_the_box_and_the_grid_count() {
        let lopsided = JointLimits {
            lower: [-0.4, -0.2],
            upper: [0.4, 0.3],
        };
        let m = Mirrors::of(&arm(lopsided, Frame::identity()), N);
        assert_eq!(
            m.all(),
            &[Mirror {
                flip: [true, false, false],
                angles: [true, false]
            }]
        );
        // a base turned about z by 30 deg keeps only the half turn
        let (s, c) = 30f64.to_radians().sin_cos();
        let spun = Frame::new(
            Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
            Vector3::zeros(),
        );
        let m = Mirrors::of(&arm(JointLimits::symmetric(0.4), spun), N);
        assert_eq!(
            m.all(),
            &[Mirror {
                flip: [true, true, false],
                angles: [true, true]
            }]
        );
    }

    #[test]
    fn every_voxel_has_one_canonical_image() {
        let arm = arm(JointLimits::symmetric(0.4), Frame::identity());
        for mirrors in [Mirrors::of(&arm, N), Mirrors::none(&arm, N)] {
            let mut canonical = 0;
            for z in 0..N {
                for y in 0..N {
                    for x in 0..N {
                        let v = [x, y, z];
                        canonical += usize::from(mirrors.is_canonical(v));
                        let to = mirrors.to_canonical(v);
                        let c = to.map_or(v, |m| mirrors.image(&m, v));
                        assert!(mirrors.is_canonical(c), "{v:?}");
                    }
                }
            }
            // the quadrant x, y <= 6 of the 13^3 grid, or all of it
            let want = if mirrors.all().is_empty() { 13 } else { 7 };
            assert_eq!(canonical, want * want * 13);
        }
    }
}
