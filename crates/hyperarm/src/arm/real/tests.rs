//! Unit tests of the real arm's walks: every lane width against the scalar
//! path, and the walk against the DH chain.

use super::*;
use crate::arm::model::{JointLimits, Segment};
use crate::frame::{rot_x_sc, rot_y_sc};

#[test]
fn the_active_sines_and_cosines_are_each_angles() {
    crate::math::simd::for_each_width!(active_sin_cos_lanes_match);
}

/// [`Arm::active_sin_cos_lanes`] in `V` lanes for 1 to 12 segments (whole
/// and partial blocks), against the standard library's to 1 ulp.
fn active_sin_cos_lanes_match<V: Lanes>() {
    let mut next = crate::math::simd::test_numbers(0x2f8c_11d3_5a07_e4b1);
    for segments in 1..=12 {
        let a = arm(segments, 3);
        let theta: Vec<[f64; 2]> = (0..segments).map(|_| [next() * 2.0, next()]).collect();
        let mut out = vec![[f64::NAN; 4]; segments];
        a.active_sin_cos_lanes::<V>(&theta, &mut out);
        for (t, o) in theta.iter().zip(&out) {
            let (s1, c1) = t[0].sin_cos();
            let (s2, c2) = t[1].sin_cos();
            for (got, want) in o.iter().zip([s1, c1, s2, c2]) {
                assert!(
                    (got - want).abs() <= f64::EPSILON,
                    "{segments}: {got} vs {want}"
                );
            }
        }
    }
}

#[test]
fn the_simd_joint_walk_gives_the_scalar_numbers_bit_for_bit() {
    crate::math::simd::for_each_width!(joint_walk_lanes);
}

/// The walk with the sines and cosines in `V` lanes, and the public
/// entry point (the widest lanes), against the scalar walk.
fn joint_walk_lanes<V: Lanes>() {
    let mut next = crate::math::simd::test_numbers(0x9e37_79b9_7f4a_7c15);
    let bits = |f: &Frame| {
        f.rotation
            .iter()
            .chain(f.translation.iter())
            .map(|v| v.to_bits())
            .collect::<Vec<_>>()
    };
    let cb = |c: &[[f64; 6]]| {
        c.as_flattened()
            .iter()
            .map(|v| v.to_bits())
            .collect::<Vec<_>>()
    };
    for n_seg in 1..=10 {
        // runs of segments with as many joints share a pass; their link
        // lengths differ
        let segs = (0..n_seg)
            .map(|i| Segment {
                subsegments: [6, 6, 6, 6, 6, 5, 5, 1, 12, 12][i],
                link_length: 0.1 + 0.013 * i as f64,
                limits: JointLimits::symmetric(0.26),
            })
            .collect();
        let arm = Arm::new(segs, Frame::identity()).expect("a valid arm");
        // (straight and nearly straight segments among the others, so
        // a batch's lanes mix the two branches of the bend axis)
        let (mut batch, mut expected) = (Vec::new(), Vec::new());
        for c in 0..203 {
            let scale = [1e-9, 0.01, 0.3, 2.0, 1e6, 0.0, 1e-160][c % 7];
            let theta: Vec<[f64; 2]> = (0..n_seg)
                .map(|_| [next() * scale, next() * scale])
                .collect();
            batch.extend_from_slice(&theta);
            let (mut a, mut b, mut d) = (
                vec![[0.0; 6]; arm.dof()],
                vec![[0.0; 6]; arm.dof()],
                vec![[0.0; 6]; arm.dof()],
            );
            let fa = arm.fk_joint_jacobian_walk::<V>(&theta, &mut a);
            let fb = arm.fk_joint_jacobian_walk::<f64>(&theta, &mut b);
            let fd = arm.fk_joint_jacobian_into(&theta, &mut d);
            assert_eq!(bits(&fa), bits(&fb), "frame, theta = {theta:?}");
            assert_eq!(bits(&fd), bits(&fb), "frame, theta = {theta:?}");
            assert_eq!(cb(&a), cb(&b), "columns, theta = {theta:?}");
            assert_eq!(cb(&d), cb(&b), "columns, theta = {theta:?}");
            expected.extend_from_slice(&b);
        }
        // a batch, one configuration per lane
        let (mut many, mut many_v) = (
            vec![[0.0; 6]; expected.len()],
            vec![[0.0; 6]; expected.len()],
        );
        arm.joint_jacobian_many(&batch, &mut many)
            .expect("a valid batch");
        arm.joint_jacobian_many_lanes::<V>(&batch, &mut many_v);
        assert_eq!(cb(&many_v), cb(&expected), "batch lanes, {n_seg} segments");
        assert_eq!(cb(&many), cb(&expected), "batch, {n_seg} segments");
    }
}

#[test]
fn joint_jacobian_many_checks_its_input() {
    let arm = Arm::paper();
    let mut cols = vec![[0.0; 6]; 20];
    let err = arm.joint_jacobian_many(&[[0.0; 2]; 9], &mut cols);
    let err = err.expect_err("an error").to_string();
    // theta flattened: 2 configurations of 10 values, 18 given
    assert!(
        err.contains("theta") && err.contains("20 values") && err.contains("got 18"),
        "{err}"
    );
    let err = arm.joint_jacobian_many(&[[0.0; 2]; 10], &mut cols[..15]);
    let err = err.expect_err("an error").to_string();
    assert!(err.contains("cols") && err.contains("15"), "{err}");
    let mut theta = vec![[0.1; 2]; 10];
    theta[7][1] = f64::NAN;
    let err = arm
        .joint_jacobian_many(&theta, &mut cols)
        .expect_err("an error")
        .to_string();
    assert!(
        err.contains("theta") && err.contains("15") && err.contains("NaN"),
        "{err}"
    );
    arm.joint_jacobian_many(&[], &mut [])
        .expect("nothing to do");
}

/// The joint Jacobian the long way: every axis of every joint by 3x3
/// products, its column `[a x (p_E - c); a]` summed per active angle.
fn joint_jacobian_walk(arm: &Arm, theta: &[[f64; 2]]) -> Vec<[f64; 6]> {
    let mut cols = vec![[0.0; 6]; arm.dof()];
    let mut f = *arm.base();
    for (i, (seg, t)) in arm.segments().iter().zip(theta).enumerate() {
        let (s1, c1) = t[0].sin_cos();
        let (s2, c2) = t[1].sin_cos();
        let ry = rot_y_sc(s1, c1);
        let rx = rot_x_sc(s2, c2);
        let mut w = [Vector3::zeros(); 2];
        let mut m = [Vector3::zeros(); 2];
        for j in 0..seg.subsegments {
            let c = f.translation;
            let order: [(usize, usize, Matrix3<f64>); 2] = if j % 2 == 0 {
                [(0, 1, ry), (1, 0, rx)]
            } else {
                [(1, 0, rx), (0, 1, ry)]
            };
            for (k, column, rot) in order {
                let a = f.rotation.column(column).into_owned();
                w[k] += a;
                m[k] -= a.cross(&c);
                f.rotation *= rot;
            }
            f.translation += f.rotation.column(2) * seg.link_length;
        }
        for k in 0..2 {
            cols[2 * i + k] = [m[k][0], m[k][1], m[k][2], w[k][0], w[k][1], w[k][2]];
        }
    }
    let pe = f.translation;
    for col in cols.iter_mut() {
        let v = Vector3::new(col[3], col[4], col[5]).cross(&pe);
        for r in 0..3 {
            col[r] += v[r];
        }
    }
    cols
}

/// Runs of three segments of n and n + 1 joints, the link lengths all
/// different.
fn arm(segments: usize, n: usize) -> Arm {
    let segs = (0..segments)
        .map(|i| Segment {
            subsegments: n + (i / 3) % 2,
            link_length: 0.1 + 0.01 * i as f64,
            limits: JointLimits::symmetric(1.2),
        })
        .collect();
    let base = Frame::new(
        crate::frame::rot_z(0.3) * crate::frame::rot_x(-0.7),
        Vector3::new(0.1, -0.2, 0.3),
    );
    Arm::new(segs, base).expect("valid arm")
}

#[test]
fn fast_paths_match_the_long_way() {
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for segments in [1, 2, 5, 8] {
        for n in 1..=10 {
            let arm = arm(segments, n);
            for trial in 0..20 {
                let mut theta: Vec<[f64; 2]> = (0..segments)
                    .map(|_| [1.2 * (2.0 * next() - 1.0), 1.2 * (2.0 * next() - 1.0)])
                    .collect();
                if trial == 0 {
                    theta.iter_mut().for_each(|t| *t = [0.0, 0.0]);
                }
                if trial == 1 {
                    theta[0] = [1e-170, -1e-170];
                }
                if trial == 2 {
                    theta[0] = [0.0, 1e-9];
                }
                if trial == 3 {
                    theta[0] = [2.4e-310, 0.0];
                }
                let fast = arm.joint_jacobian(&theta).expect("valid");
                let slow = joint_jacobian_walk(&arm, &theta);
                for (a, b) in fast.iter().zip(&slow) {
                    for r in 0..6 {
                        assert!(
                            (a[r] - b[r]).abs() < 1e-12,
                            "{segments}x{n}: {a:?} vs {b:?}"
                        );
                    }
                }
                let angles = arm.expand(&theta).expect("valid");
                let dh = arm.fk_chain_dh(&angles).expect("valid");
                for f in [
                    arm.fk_joints(&theta).expect("valid"),
                    arm.fk_chain(&angles).expect("valid"),
                ] {
                    assert!((f.translation - dh.translation).norm() < 1e-12);
                    assert!((f.rotation - dh.rotation).abs().max() < 1e-12);
                }
            }
        }
    }
}

#[test]
fn every_width_gives_the_full_chain_ends_bit_for_bit() {
    crate::math::simd::for_each_width!(chain_ends_lanes);
}

/// [`Arm::fk_joints_ends_lanes`] in `V` lanes (whole and partial passes,
/// even and odd joint counts, a turned and moved base), and the public
/// entry point, against [`Arm::fk_joints_unchecked`] one configuration at
/// a time.
fn chain_ends_lanes<V: Lanes>() {
    let mut next = crate::math::simd::test_numbers(0x51a7_e0d5_c4a1_9b23);
    for (segments, n) in [(1, 1), (2, 3), (5, 6), (7, 4)] {
        let a = arm(segments, n);
        let k = 2 * MAX_LANES + 3;
        let theta: Vec<[f64; 2]> = (0..k * segments)
            .map(|i| [next() * [2.0, 0.01, 1e-9][i % 3], next()])
            .collect();
        let (mut lanes, mut widest) = (vec![ChainEnd::default(); k], vec![ChainEnd::default(); k]);
        a.fk_joints_ends_lanes::<V>(&theta, &mut lanes);
        a.fk_joints_ends_many(&theta, &mut widest);
        for (j, th) in theta.chunks_exact(segments).enumerate() {
            let f = a.fk_joints_unchecked(th);
            let want = ChainEnd {
                p: f.translation.into(),
                z: f.rotation.column(2).into_owned().into(),
            };
            let bits = |e: &ChainEnd| {
                e.p.iter()
                    .chain(&e.z)
                    .map(|v| v.to_bits())
                    .collect::<Vec<_>>()
            };
            assert_eq!(bits(&lanes[j]), bits(&want), "lanes, {segments} x {n}, {j}");
            assert_eq!(
                bits(&widest[j]),
                bits(&want),
                "widest, {segments} x {n}, {j}"
            );
        }
    }
}

#[test]
fn every_width_gives_the_joint_walk_ends_bit_for_bit() {
    crate::math::simd::for_each_width!(joint_walk_ends_lanes);
}

/// [`Arm::fk_joint_jacobian_many_lanes`] and
/// [`Arm::fk_position_jacobian_lanes`] in `V` lanes: the end points are the
/// single call's translation, the columns (or their position rows) its
/// columns, the products of the rows their sums from zero.
fn joint_walk_ends_lanes<V: Lanes>() {
    let mut next = crate::math::simd::test_numbers(0x0c3e_77a1_9d2f_4b85);
    for (segments, n) in [(1, 2), (5, 6), (6, 3)] {
        let a = arm(segments, n);
        let (k, dof) = (2 * MAX_LANES + 1, a.dof());
        let theta: Vec<[f64; 2]> = (0..k * segments).map(|_| [next(), next()]).collect();
        let (mut cols, mut ends) = (vec![[0.0; 6]; k * dof], vec![[0.0; 3]; k]);
        a.fk_joint_jacobian_many_lanes::<V>(&theta, &mut cols, &mut ends);
        // whole passes only
        let w = k / V::LANES * V::LANES;
        let mut scratch = vec![[[0.0; MAX_LANES]; 6]; dof];
        let (mut rows, mut gram, mut pos) = (
            vec![[0.0; 3]; w * dof],
            vec![[0.0; 6]; w],
            vec![[0.0; 3]; w],
        );
        a.fk_position_jacobian_lanes::<V>(&theta, &mut scratch, &mut rows, &mut gram, &mut pos);
        let mut one = vec![[0.0; 6]; dof];
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        for (j, th) in theta.chunks_exact(segments).enumerate() {
            let f = a.fk_joint_jacobian_into(th, &mut one);
            let p: [f64; 3] = f.translation.into();
            assert_eq!(bits(&ends[j]), bits(&p), "{segments} x {n}, {j}");
            let c = &cols[j * dof..(j + 1) * dof];
            assert_eq!(
                bits(c.as_flattened()),
                bits(one.as_flattened()),
                "{segments} x {n}, {j}"
            );
            if j >= w {
                continue;
            }
            assert_eq!(bits(&pos[j]), bits(&p), "{segments} x {n}, {j}");
            let mut g = [0.0; 6];
            for (c, r) in one.iter().zip(&rows[j * dof..(j + 1) * dof]) {
                assert_eq!(bits(r), bits(&c[..3]), "rows, {segments} x {n}, {j}");
                for (s, (x, y)) in
                    g.iter_mut()
                        .zip([(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)])
                {
                    *s += c[x] * c[y];
                }
            }
            assert_eq!(bits(&gram[j]), bits(&g), "J J^T, {segments} x {n}, {j}");
        }
    }
}
