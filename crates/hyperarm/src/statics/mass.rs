//! The mass model of the arm: the mass, centre of mass and inertia of the
//! links of every segment, the gravity vector, and a payload carried at the
//! end. Plain data, checked when an arm takes it ([`crate::Arm::with_mass_model`]).
//!
//! Units: kg, m, kg m^2, m/s^2. The defaults (an aluminium tube per link,
//! [`LinkMass::tube`]) are documented in `docs/statics.md`.

use crate::error::{short, Error, Result};
use nalgebra::{Matrix3, Vector3};

/// Density of aluminium (kg/m^3), the material of the default links.
pub const ALUMINIUM_DENSITY: f64 = 2700.0;
/// Outer radius of the default link tube as a fraction of the arm's shortest
/// link: 0.25, i.e. 25 mm (a 50 mm tube) for the paper's 0.1 m links.
pub const DEFAULT_TUBE_RADIUS_PER_LINK: f64 = 0.25;
/// Wall of the default link tube as a fraction of the arm's shortest link:
/// 0.02, i.e. 2 mm for 0.1 m links.
pub const DEFAULT_TUBE_WALL_PER_LINK: f64 = 0.02;
/// Standard gravity (m/s^2); the default gravity vector is `(0, 0, -G0)`.
pub const STANDARD_GRAVITY: f64 = 9.81;
/// Largest mass of a link or a payload (kg); larger ones are surely a unit
/// mistake.
pub const MAX_MASS: f64 = 1e6;
/// Largest offset of a centre of mass from its frame, per axis (m).
pub const MAX_COM_OFFSET: f64 = 1e3;
/// Largest magnitude of the gravity vector (m/s^2).
pub const MAX_GRAVITY: f64 = 1e3;

/// The mass of one rigid link: every link of a segment has the same.
///
/// The link frame is the frame of the link after its universal joint has
/// turned, with its origin at the joint centre and z along the link (the
/// link runs from the origin to `(0, 0, L)`): the frame of
/// [`crate::Arm::joint_frames`] moved back by `L` along its z-axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkMass {
    /// Mass (kg): finite, `0 <= m <= MAX_MASS`.
    pub mass: f64,
    /// Centre of mass in the link frame (m).
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass, in the axes of the link frame
    /// (kg m^2): symmetric positive definite, principal moments satisfying
    /// the triangle inequality; zero when the mass is zero.
    pub inertia: Matrix3<f64>,
}

impl LinkMass {
    /// A thin-walled-to-thick tube of `length` (m) along z from the origin,
    /// outer radius `outer_radius`, wall `wall` (m), material of `density`
    /// (kg/m^3): `m = rho pi (ro^2 - ri^2) L`, centre `(0, 0, L/2)`,
    /// `Izz = m (ro^2 + ri^2) / 2`, `Ixx = Iyy = m (3 (ro^2 + ri^2) + L^2) / 12`.
    /// A wall of `outer_radius` or more gives a solid cylinder. No checks (see
    /// [`LinkMass::validate`]).
    pub fn tube(length: f64, outer_radius: f64, wall: f64, density: f64) -> Self {
        let ro2 = outer_radius * outer_radius;
        let ri = (outer_radius - wall).max(0.0);
        let ri2 = ri * ri;
        let mass = density * std::f64::consts::PI * (ro2 - ri2) * length;
        let izz = 0.5 * mass * (ro2 + ri2);
        let ixx = mass * (3.0 * (ro2 + ri2) + length * length) / 12.0;
        LinkMass {
            mass,
            com: Vector3::new(0.0, 0.0, 0.5 * length),
            inertia: Matrix3::from_diagonal(&Vector3::new(ixx, ixx, izz)),
        }
    }

    /// The default link of `length` (m) in an arm whose shortest link is
    /// `shortest` (m): an aluminium tube ([`ALUMINIUM_DENSITY`]) of outer
    /// radius [`DEFAULT_TUBE_RADIUS_PER_LINK`] `* shortest` and wall
    /// [`DEFAULT_TUBE_WALL_PER_LINK`] `* shortest` (a 50 x 2 mm tube,
    /// 81.4 g per 0.1 m link, for the paper's arm). The section scales with the
    /// shortest link as the cable holes do, so the cables (at 0.2 L_min) run
    /// inside the tube.
    pub fn default_for(length: f64, shortest: f64) -> Self {
        LinkMass::tube(
            length,
            DEFAULT_TUBE_RADIUS_PER_LINK * shortest,
            DEFAULT_TUBE_WALL_PER_LINK * shortest,
            ALUMINIUM_DENSITY,
        )
    }

    /// A massless link (mass, centre and inertia zero).
    pub fn massless() -> Self {
        LinkMass {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }

    /// Checks the link; `field` names it in errors (e.g.
    /// `mass_model.segments[2]`).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `<field>.mass`, `<field>.com[k]` or
    /// `<field>.inertia`: mass finite in `[0, MAX_MASS]` kg, centre finite
    /// within [`MAX_COM_OFFSET`] m per axis, inertia as in
    /// [`check_inertia`] (positive definite when the mass is positive, zero when
    /// it is zero).
    pub fn validate(&self, field: &str) -> Result<()> {
        check_body(field, self.mass, &self.com, &self.inertia, false)
    }
}

/// A payload rigidly held at the end of the arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Payload {
    /// Mass (kg): finite, `0 <= m <= MAX_MASS`.
    pub mass: f64,
    /// Centre of mass in the end frame (m).
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass in the axes of the end frame
    /// (kg m^2): zero (a point mass) or symmetric positive definite with
    /// principal moments satisfying the triangle inequality.
    pub inertia: Matrix3<f64>,
}

impl Default for Payload {
    fn default() -> Self {
        Payload::none()
    }
}

impl Payload {
    /// No payload (mass zero).
    pub fn none() -> Self {
        Payload {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }

    /// A point mass of `mass` kg at `com` (m, end frame).
    pub fn point(mass: f64, com: Vector3<f64>) -> Self {
        Payload {
            mass,
            com,
            inertia: Matrix3::zeros(),
        }
    }

    /// Checks the payload.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `payload.mass`, `payload.com[k]` or
    /// `payload.inertia` with the value and the rule (as [`LinkMass::validate`],
    /// except that a zero inertia, a point mass, is allowed).
    pub fn validate(&self) -> Result<()> {
        check_body("payload", self.mass, &self.com, &self.inertia, true)
    }
}

/// The mass model of an arm: one [`LinkMass`] per segment (every link of the
/// segment the same) and the gravity vector.
#[derive(Debug, Clone, PartialEq)]
pub struct MassModel {
    /// The links of each segment, base to tip.
    pub segments: Vec<LinkMass>,
    /// Gravitational acceleration in the world frame (the frame of the arm's
    /// base pose and of every frame the kinematics return), m/s^2. Default
    /// `(0, 0, -9.81)`.
    pub gravity: Vector3<f64>,
}

impl MassModel {
    /// The default mass model of an arm whose links are `lengths` m long
    /// (one per segment): [`LinkMass::default_for`] with the shortest of them,
    /// and gravity `(0, 0, -STANDARD_GRAVITY)`.
    pub fn default_for_lengths(lengths: &[f64]) -> Self {
        let shortest = lengths.iter().copied().fold(f64::INFINITY, f64::min);
        MassModel {
            segments: lengths
                .iter()
                .map(|&l| LinkMass::default_for(l, shortest))
                .collect(),
            gravity: Vector3::new(0.0, 0.0, -STANDARD_GRAVITY),
        }
    }

    /// Checks the model against an arm of `segments` segments.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `mass_model.segments` (one entry per
    /// segment), `mass_model.segments[i].<field>` ([`LinkMass::validate`]) or
    /// `mass_model.gravity[k]` (finite, `|g| <= MAX_GRAVITY`).
    pub fn validate(&self, segments: usize) -> Result<()> {
        if self.segments.len() != segments {
            return Err(Error::invalid(
                "mass_model.segments",
                format!("{} entries", self.segments.len()),
                format!("one entry per arm segment ({segments})"),
            ));
        }
        for (i, s) in self.segments.iter().enumerate() {
            s.validate(&format!("mass_model.segments[{i}]"))?;
        }
        check_gravity(&self.gravity)
    }
}

/// Checks a gravity vector (m/s^2): finite, `|g| <= MAX_GRAVITY`.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `mass_model.gravity[k]` or
/// `mass_model.gravity`.
pub fn check_gravity(g: &Vector3<f64>) -> Result<()> {
    for (k, &v) in g.iter().enumerate() {
        if !v.is_finite() {
            return Err(Error::invalid(
                format!("mass_model.gravity[{k}]"),
                v,
                "finite (m/s^2)",
            ));
        }
    }
    if g.norm() > MAX_GRAVITY {
        return Err(Error::invalid(
            "mass_model.gravity",
            format!("a vector of magnitude {}", short(g.norm())),
            format!("of magnitude <= {MAX_GRAVITY} m/s^2"),
        ));
    }
    Ok(())
}

fn check_body(
    field: &str,
    mass: f64,
    com: &Vector3<f64>,
    inertia: &Matrix3<f64>,
    point_allowed: bool,
) -> Result<()> {
    if !(mass.is_finite() && (0.0..=MAX_MASS).contains(&mass)) {
        return Err(Error::invalid(
            format!("{field}.mass"),
            short(mass),
            format!("finite, >= 0 and <= {MAX_MASS:e} kg"),
        ));
    }
    for (k, &v) in com.iter().enumerate() {
        if !(v.is_finite() && v.abs() <= MAX_COM_OFFSET) {
            return Err(Error::invalid(
                format!("{field}.com[{k}]"),
                short(v),
                format!("finite and within +-{MAX_COM_OFFSET} m"),
            ));
        }
    }
    let zero = inertia.iter().all(|&v| v == 0.0);
    if mass == 0.0 {
        if zero {
            return Ok(());
        }
        return Err(Error::invalid(
            format!("{field}.inertia"),
            matrix_text(inertia),
            "zero when the mass is zero (kg m^2)",
        ));
    }
    if zero && point_allowed {
        return Ok(());
    }
    check_inertia_of(inertia).map_err(|e| e.named(&format!("{field}.inertia")))
}

/// Checks an inertia about a centre of mass (kg m^2): finite, symmetric (to
/// 1e-9 of its largest entry), positive definite, and principal moments
/// satisfying the triangle inequality `I_a + I_b >= I_c` (to 1e-9 of the
/// trace), which every rigid body's do.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `field` (e.g. `payload.inertia`), with
/// the matrix or its principal moments and the rule broken.
pub fn check_inertia(field: &str, inertia: &Matrix3<f64>) -> Result<()> {
    check_inertia_of(inertia).map_err(|e| e.named(field))
}

/// Why an inertia is not a rigid body's, if it is not (the rules of
/// [`check_inertia`]); nothing is allocated when it is.
fn check_inertia_of(inertia: &Matrix3<f64>) -> std::result::Result<(), InertiaError> {
    if let Some(&v) = inertia.iter().find(|v| !v.is_finite()) {
        return Err(InertiaError::NonFinite(v));
    }
    let scale = inertia.abs().max();
    if (inertia - inertia.transpose()).abs().max() > 1e-9 * scale {
        return Err(InertiaError::Asymmetric(*inertia));
    }
    let sym = (inertia + inertia.transpose()) * 0.5;
    let mut moments = sym.symmetric_eigenvalues();
    moments
        .as_mut_slice()
        .sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    let moments = [moments[0], moments[1], moments[2]];
    if moments[0] <= 0.0 {
        return Err(InertiaError::Indefinite(moments));
    }
    let trace = moments[0] + moments[1] + moments[2];
    if moments[0] + moments[1] < moments[2] - 1e-9 * trace {
        return Err(InertiaError::NonRigid(moments));
    }
    Ok(())
}

/// The rule an inertia breaks, with what the message shows.
enum InertiaError {
    NonFinite(f64),
    Asymmetric(Matrix3<f64>),
    Indefinite([f64; 3]),
    NonRigid([f64; 3]),
}

impl InertiaError {
    /// The error naming `field`.
    fn named(self, field: &str) -> Error {
        let text = |m: [f64; 3]| {
            format!(
                "principal moments [{}, {}, {}] kg m^2",
                short(m[0]),
                short(m[1]),
                short(m[2])
            )
        };
        match self {
            InertiaError::NonFinite(v) => Error::invalid(field, v, "finite (kg m^2)"),
            InertiaError::Asymmetric(m) => {
                Error::invalid(field, matrix_text(&m), "symmetric (kg m^2)")
            }
            InertiaError::Indefinite(m) => Error::invalid(field, text(m), "positive definite"),
            InertiaError::NonRigid(m) => Error::invalid(
                field,
                text(m),
                "a rigid body's inertia: each principal moment <= the sum of the other two (triangle inequality)",
            ),
        }
    }
}

fn matrix_text(m: &Matrix3<f64>) -> String {
    let row = |r: usize| {
        format!(
            "[{}, {}, {}]",
            short(m[(r, 0)]),
            short(m[(r, 1)]),
            short(m[(r, 2)])
        )
    };
    format!("[{}, {}, {}]", row(0), row(1), row(2))
}
