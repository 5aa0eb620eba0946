//! The links of the real arm as segments between consecutive joint centres
//! of the full chain, and the gradients of a clearance with respect to the
//! active angles.
//!
//! The gradient follows from the envelope theorem: with `x` the closest point
//! of the link's axis and `n` the unit gradient of `sdf` there,
//! `d clearance / d theta_m = n . (d x / d theta_m)`, and the point `x` on link
//! k moves with every axis of joints 0..=k: by eq. 1,
//! `d x / d theta_m = sum over those axes j driven by theta_m of z_j x (x - c_j)`
//! (axis direction `z_j`, joint centre `c_j`), summed over the joints up to
//! link k from the axes and centres [`LinkGeometry`] keeps per joint.

use super::distance::Contact;
use super::obstacles::{validate_obstacles, Clearance, Obstacle};
use crate::arm::model::Arm;
use crate::error::{Error, Result};
use crate::frame::Cols;
use nalgebra::Vector3;

/// The links of the real arm for one configuration: the joint centres and
/// the two axes of every joint, from which the velocity of any point of a
/// link follows (the axes of joints 0..=k, through their centres, move link
/// k). Build once per arm ([`LinkGeometry::new`]); then
/// [`LinkGeometry::update`] does not allocate.
#[derive(Debug, Clone)]
pub struct LinkGeometry {
    dof: usize,
    /// Joint centres: the base, then every link end (1 + sum(n_i) points).
    points: Vec<Vector3<f64>>,
    /// Per joint k (at `points[k]`, the start of link k): the axes of its
    /// pitch and yaw, driven by the active angles `2 i` and `2 i + 1` of its
    /// segment i.
    axes: Vec<[Vector3<f64>; 2]>,
    /// Per joint: its segment.
    segment: Vec<usize>,
    /// The active angles' `[s1, c1, s2, c2]` per segment.
    sc: Vec<[f64; 4]>,
    /// Per active angle m: the sum over its joints of the chain's length
    /// from the joint to the end, the longest lever of each
    /// ([`LinkGeometry::point_speed_bound`]).
    lever: Vec<f64>,
}

impl LinkGeometry {
    /// Buffers for `arm`.
    pub fn new(arm: &Arm) -> Self {
        let links = arm.axis_count() / 2;
        let segment = (arm.segments().iter().enumerate())
            .flat_map(|(i, s)| std::iter::repeat_n(i, s.subsegments))
            .collect();
        let mut lever = vec![0.0; arm.dof()];
        let mut beyond = 0.0;
        for (i, s) in arm.segments().iter().enumerate().rev() {
            for _ in 0..s.subsegments {
                beyond += s.link_length;
                lever[2 * i] += beyond;
                lever[2 * i + 1] += beyond;
            }
        }
        LinkGeometry {
            dof: arm.dof(),
            points: vec![Vector3::zeros(); links + 1],
            axes: vec![[Vector3::zeros(); 2]; links],
            segment,
            sc: vec![[0.0; 4]; arm.segment_count()],
            lever,
        }
    }

    /// Number of links, sum(n_i).
    pub fn links(&self) -> usize {
        self.points.len() - 1
    }

    /// The joint centres (1 + sum(n_i) points, base first).
    pub fn points(&self) -> &[Vector3<f64>] {
        &self.points
    }

    /// The ends of link k.
    pub fn link(&self, k: usize) -> (&Vector3<f64>, &Vector3<f64>) {
        (&self.points[k], &self.points[k + 1])
    }

    /// Walks the full chain at the active angles `theta` (N pairs, not
    /// checked), with the axis convention of [`crate::arm::real`].
    pub fn update(&mut self, arm: &Arm, theta: &[[f64; 2]]) {
        // every axis turns two columns of the running rotation
        let mut r = Cols::of(&arm.base().rotation);
        let mut p = arm.base().translation;
        self.points[0] = p;
        let mut link = 0;
        arm.active_sin_cos_into(theta, &mut self.sc);
        for (seg, &[s1, c1, s2, c2]) in arm
            .segments()
            .iter()
            .zip(&self.sc[..theta.len().min(self.sc.len())])
        {
            for j in 0..seg.subsegments {
                let axes = &mut self.axes[link];
                if j % 2 == 0 {
                    axes[0] = r.col(1);
                    r.turn_y(s1, c1);
                    axes[1] = r.col(0);
                    r.turn_x(s2, c2);
                } else {
                    axes[1] = r.col(0);
                    r.turn_x(s2, c2);
                    axes[0] = r.col(1);
                    r.turn_y(s1, c1);
                }
                p += r.col(2) * seg.link_length;
                link += 1;
                self.points[link] = p;
            }
        }
    }

    /// The gradient of a distance whose closest point `x` lies on link `k`,
    /// with unit gradient `normal` at `x`: `out_m = normal . sum_j (z_j x (x
    /// - c_j))` over the axes j of angle m up to joint k (`z_j` through
    /// `c_j`).
    pub fn gradient(&self, k: usize, x: &Vector3<f64>, normal: &Vector3<f64>, out: &mut [f64]) {
        out[..self.dof].fill(0.0);
        for j in 0..=k {
            // normal . (z x d) = z . (d x normal)
            let c = (x - self.points[j]).cross(normal);
            let (m, [pitch, yaw]) = (2 * self.segment[j], &self.axes[j]);
            out[m] += pitch.dot(&c);
            out[m + 1] += yaw.dot(&c);
        }
    }

    /// The largest speed of a point of the arm (m/s) under the active-angle
    /// rates `rate` (2N): the speeds are affine along a link, so the largest
    /// is at a joint centre. A point `x` moved by joints 0..=k has the
    /// velocity `w_k x x - m_k` with the running sums `w_k = sum_j rate_j
    /// z_j` and `m_k = sum_j rate_j z_j x c_j` over their axes.
    pub fn max_point_speed(&self, rate: &[f64]) -> f64 {
        let mut top2 = 0.0f64;
        let (mut w, mut m) = (Vector3::zeros(), Vector3::zeros());
        for (k, ([pitch, yaw], &i)) in self.axes.iter().zip(&self.segment).enumerate() {
            let turn = pitch * rate[2 * i] + yaw * rate[2 * i + 1];
            w += turn;
            m += turn.cross(&self.points[k]);
            top2 = top2.max((w.cross(&self.points[k + 1]) - m).norm_squared());
        }
        top2.sqrt()
    }

    /// An upper bound of [`LinkGeometry::max_point_speed`] that needs no
    /// configuration: `sum_m |rate_m| lever_m`, since a unit axis moves a
    /// point at most as fast as the chain's length from the axis to it.
    pub fn point_speed_bound(&self, rate: &[f64]) -> f64 {
        rate.iter().zip(&self.lever).map(|(r, l)| r.abs() * l).sum()
    }

    /// The velocity Jacobian of a point `x` of link `k` (3 x 2N, one column
    /// per active angle).
    pub fn point_jacobian(&self, k: usize, x: &Vector3<f64>) -> Vec<Vector3<f64>> {
        let mut cols = vec![Vector3::zeros(); self.dof];
        for j in 0..=k {
            let d = x - self.points[j];
            let (m, [pitch, yaw]) = (2 * self.segment[j], &self.axes[j]);
            cols[m] += pitch.cross(&d);
            cols[m + 1] += yaw.cross(&d);
        }
        cols
    }

    /// The clearance of link `k` to `obstacle` with links of `link_radius`.
    pub fn contact(&self, k: usize, obstacle: &Obstacle, link_radius: f64) -> Contact {
        let (p0, p1) = self.link(k);
        let mut c = obstacle.segment_distance(p0, p1);
        c.distance -= link_radius;
        c
    }

    /// The closest link-obstacle pair (`None` without obstacles).
    pub fn closest(&self, obstacles: &[Obstacle], link_radius: f64) -> Option<Clearance> {
        let mut best: Option<Clearance> = None;
        for k in 0..self.links() {
            for (j, o) in obstacles.iter().enumerate() {
                let d = self.contact(k, o, link_radius).distance;
                if best.is_none_or(|b| d < b.distance) {
                    best = Some(Clearance {
                        distance: d,
                        link: k,
                        obstacle: j,
                    });
                }
            }
        }
        best
    }
}

/// The clearance of one link to one obstacle, with its gradient.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkClearance {
    /// Link index (0-based).
    pub link: usize,
    /// Obstacle index (0-based).
    pub obstacle: usize,
    /// Closest approach (the distance is between the surfaces: the link's
    /// radius is subtracted).
    pub contact: Contact,
    /// `d distance / d theta` (2N, flat `theta_1_1, theta_1_2, ...`; m/rad).
    pub gradient: Vec<f64>,
}

impl Arm {
    /// The clearance of every link (capsules of `link_radius`) to every
    /// obstacle at the active angles `theta`, with gradients; link-major
    /// order (`link * obstacles.len() + obstacle`).
    pub fn link_clearances(
        &self,
        theta: &[[f64; 2]],
        obstacles: &[Obstacle],
        link_radius: f64,
    ) -> Result<Vec<LinkClearance>> {
        self.check_theta(theta)?;
        validate_obstacles(obstacles)?;
        if !link_radius.is_finite() || link_radius < 0.0 {
            return Err(Error::invalid(
                "link_radius",
                link_radius,
                "finite and >= 0 m",
            ));
        }
        let mut g = LinkGeometry::new(self);
        g.update(self, theta);
        let mut out = Vec::with_capacity(g.links() * obstacles.len());
        for k in 0..g.links() {
            for (j, o) in obstacles.iter().enumerate() {
                let contact = g.contact(k, o, link_radius);
                let mut gradient = vec![0.0; self.dof()];
                g.gradient(k, &contact.point, &contact.normal, &mut gradient);
                out.push(LinkClearance {
                    link: k,
                    obstacle: j,
                    contact,
                    gradient,
                });
            }
        }
        Ok(out)
    }

    /// The closest link-obstacle pair at the active angles `theta` (`None`
    /// without obstacles).
    pub fn min_clearance(
        &self,
        theta: &[[f64; 2]],
        obstacles: &[Obstacle],
        link_radius: f64,
    ) -> Result<Option<Clearance>> {
        self.check_theta(theta)?;
        validate_obstacles(obstacles)?;
        let mut g = LinkGeometry::new(self);
        g.update(self, theta);
        Ok(g.closest(obstacles, link_radius))
    }
}
