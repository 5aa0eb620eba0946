//! Independent references for the statics tests: the bodies placed by the
//! kinematics the core already has (`Arm::joint_frames`,
//! `Arm::chain_frames`), their potential energy, and the Lagrangian of the
//! chain with the mass matrix from finite-difference Jacobians.

use hyperarm::nalgebra::{Matrix3, Vector3};
use hyperarm::{Arm, Frame, Payload};

/// A rigid body: mass, centre and inertia in its own frame.
#[derive(Clone, Copy)]
pub struct Body {
    pub mass: f64,
    pub com: Vector3<f64>,
    pub inertia: Matrix3<f64>,
}

/// The bodies of the arm, link by link base to tip, then the payload.
pub fn bodies(arm: &Arm, payload: &Payload) -> Vec<Body> {
    let mut out = Vec::new();
    for (seg, link) in arm.segments().iter().zip(&arm.mass_model().segments) {
        for _ in 0..seg.subsegments {
            out.push(Body {
                mass: link.mass,
                com: link.com,
                inertia: link.inertia,
            });
        }
    }
    out.push(Body {
        mass: payload.mass,
        com: payload.com,
        inertia: payload.inertia,
    });
    out
}

/// Which coordinates the reference takes: the N active pairs (flattened) or
/// every axis angle in DH-table order.
#[derive(Clone, Copy)]
pub enum Level {
    Active,
    Axes,
}

/// The frames of the bodies (link frames at their joint centres, then the
/// end frame) from the link-end frames the kinematics return.
pub fn body_frames(arm: &Arm, q: &[f64], level: Level) -> Vec<Frame> {
    let ends = match level {
        Level::Active => {
            let theta: Vec<[f64; 2]> = q.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
            arm.joint_frames(&theta).unwrap()
        }
        Level::Axes => arm.chain_frames(q).unwrap(),
    };
    let mut out: Vec<Frame> = ends
        .windows(2)
        .map(|w| Frame::new(w[1].rotation, w[0].translation))
        .collect();
    out.push(*ends.last().unwrap());
    out
}

/// `V = -sum m g . c` (J).
pub fn potential(arm: &Arm, payload: &Payload, q: &[f64], level: Level) -> f64 {
    let g = arm.mass_model().gravity;
    body_frames(arm, q, level)
        .iter()
        .zip(bodies(arm, payload))
        .map(|(f, b)| -b.mass * g.dot(&(f.translation + f.rotation * b.com)))
        .sum()
}

/// Central difference of `f` at `x` along `dir`, Richardson-extrapolated
/// (error O(h^4)).
pub fn richardson<T, F>(f: F, h: f64) -> T
where
    F: Fn(f64) -> T,
    T: std::ops::Sub<Output = T> + std::ops::Mul<f64, Output = T> + std::ops::Add<Output = T>,
{
    let d = |h: f64| (f(h) - f(-h)) * (0.5 / h);
    let (d1, d2) = (d(h), d(0.5 * h));
    d2 * (4.0 / 3.0) + d1 * (-1.0 / 3.0)
}

/// `q + s e`.
pub fn moved(q: &[f64], e: &[f64], s: f64) -> Vec<f64> {
    q.iter().zip(e).map(|(a, b)| a + s * b).collect()
}

fn unit(d: usize, i: usize) -> Vec<f64> {
    let mut e = vec![0.0; d];
    e[i] = 1.0;
    e
}

/// The gradient of the potential by Richardson central differences.
pub fn potential_gradient(arm: &Arm, payload: &Payload, q: &[f64], level: Level) -> Vec<f64> {
    (0..q.len())
        .map(|i| {
            let e = unit(q.len(), i);
            richardson(|s| potential(arm, payload, &moved(q, &e, s), level), 1e-3)
        })
        .collect()
}

/// The body velocities `(v_c, w)` of the centres along `dq` at `q`, by
/// differences of the placed bodies.
fn velocities(
    arm: &Arm,
    bodies: &[Body],
    q: &[f64],
    dq: &[f64],
    level: Level,
) -> Vec<(Vector3<f64>, Vector3<f64>)> {
    let place = |s: f64| -> Vec<(Vector3<f64>, Matrix3<f64>)> {
        body_frames(arm, &moved(q, dq, s), level)
            .iter()
            .zip(bodies)
            .map(|(f, b)| (f.translation + f.rotation * b.com, f.rotation))
            .collect()
    };
    let at = place(0.0);
    let h = 1e-4;
    let d = |h: f64| {
        let (p, m) = (place(h), place(-h));
        p.iter()
            .zip(&m)
            .map(|(a, b)| ((a.0 - b.0) / (2.0 * h), (a.1 - b.1) / (2.0 * h)))
            .collect::<Vec<_>>()
    };
    let (d1, d2) = (d(h), d(0.5 * h));
    d1.iter()
        .zip(&d2)
        .zip(&at)
        .map(|((a, b), (_, r))| {
            let v = b.0 * (4.0 / 3.0) - a.0 / 3.0;
            let rd = b.1 * (4.0 / 3.0) - a.1 / 3.0;
            let w = rd * r.transpose();
            (v, Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]))
        })
        .collect()
}

/// The mass matrix `M(q) = sum_b m J_v^T J_v + J_w^T I_w J_w`, row-major,
/// from difference Jacobians.
pub fn mass_matrix(arm: &Arm, payload: &Payload, q: &[f64], level: Level) -> Vec<f64> {
    let bodies = bodies(arm, payload);
    let d = q.len();
    let frames = body_frames(arm, q, level);
    let cols: Vec<_> = (0..d)
        .map(|i| velocities(arm, &bodies, q, &unit(d, i), level))
        .collect();
    let mut m = vec![0.0; d * d];
    for (bi, b) in bodies.iter().enumerate() {
        let r = frames[bi].rotation;
        let iw = r * b.inertia * r.transpose();
        for i in 0..d {
            for j in 0..d {
                let (vi, wi) = cols[i][bi];
                let (vj, wj) = cols[j][bi];
                m[i * d + j] += b.mass * vi.dot(&vj) + wi.dot(&(iw * wj));
            }
        }
    }
    m
}

fn mat_vec(m: &[f64], v: &[f64]) -> Vec<f64> {
    let d = v.len();
    (0..d)
        .map(|i| (0..d).map(|j| m[i * d + j] * v[j]).sum())
        .collect()
}

/// The Lagrangian torques `M q_ddot + M_dot q_dot - 1/2 d(q_dot^T M q_dot)/dq
/// + dV/dq`, every derivative of `M` by Richardson differences.
pub fn lagrange_torques(
    arm: &Arm,
    payload: &Payload,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    level: Level,
) -> Vec<f64> {
    let d = q.len();
    let m = mass_matrix(arm, payload, q, level);
    let mdot = richardson(
        |s| Mat(mass_matrix(arm, payload, &moved(q, qd, s), level)),
        1e-3,
    );
    let g = potential_gradient(arm, payload, q, level);
    let a = mat_vec(&m, qdd);
    let b = mat_vec(&mdot.0, qd);
    (0..d)
        .map(|i| {
            let e = unit(d, i);
            let dmi = richardson(
                |s| Mat(mass_matrix(arm, payload, &moved(q, &e, s), level)),
                1e-3,
            );
            let quad: f64 = mat_vec(&dmi.0, qd).iter().zip(qd).map(|(x, y)| x * y).sum();
            a[i] + b[i] - 0.5 * quad + g[i]
        })
        .collect()
}

/// A matrix as a vector space for [`richardson`].
#[derive(Clone)]
pub struct Mat(pub Vec<f64>);

impl std::ops::Sub for Mat {
    type Output = Mat;
    fn sub(self, o: Mat) -> Mat {
        Mat(self.0.iter().zip(&o.0).map(|(a, b)| a - b).collect())
    }
}
impl std::ops::Add for Mat {
    type Output = Mat;
    fn add(self, o: Mat) -> Mat {
        Mat(self.0.iter().zip(&o.0).map(|(a, b)| a + b).collect())
    }
}
impl std::ops::Mul<f64> for Mat {
    type Output = Mat;
    fn mul(self, s: f64) -> Mat {
        Mat(self.0.iter().map(|a| a * s).collect())
    }
}

/// Eq. 1 as a matrix: the 2 sum(n_i) axis angles are `C theta` (flattened
/// theta), row-major.
pub fn coupling(arm: &Arm) -> Vec<f64> {
    let (dof, axes) = (arm.dof(), arm.axis_count());
    let mut c = vec![0.0; axes * dof];
    for (k, row) in arm.dh_table().iter().enumerate() {
        c[k * dof + 2 * row.segment + row.active] = 1.0;
    }
    c
}

/// `C v` for flattened active values.
pub fn expand(arm: &Arm, v: &[f64]) -> Vec<f64> {
    let (dof, axes) = (arm.dof(), arm.axis_count());
    let c = coupling(arm);
    (0..axes)
        .map(|k| (0..dof).map(|j| c[k * dof + j] * v[j]).sum())
        .collect()
}

/// `C^T tau` for axis values.
pub fn contract(arm: &Arm, tau: &[f64]) -> Vec<f64> {
    let (dof, axes) = (arm.dof(), arm.axis_count());
    let c = coupling(arm);
    (0..dof)
        .map(|j| (0..axes).map(|k| c[k * dof + j] * tau[k]).sum())
        .collect()
}
