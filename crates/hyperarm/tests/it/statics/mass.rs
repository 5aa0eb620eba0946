//! The mass model: the default tube against a quadrature of its volume, the
//! arm's setters, and typed errors for bad masses, centres and inertias.

use crate::common::*;
use hyperarm::nalgebra::{Matrix3, Vector3};
use hyperarm::{Arm, Error, Frame, JointLimits, LinkMass, MassModel, Payload, Segment};

/// Mass, centre and inertia about the centre of a tube by a midpoint
/// quadrature over (r, phi, z).
fn tube_by_quadrature(l: f64, ro: f64, ri: f64, rho: f64) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let (nr, np, nz) = (40, 90, 60);
    let (mut m, mut s, mut second) = (0.0, Vector3::zeros(), Matrix3::zeros());
    for a in 0..nr {
        let r = ri + (ro - ri) * (a as f64 + 0.5) / nr as f64;
        for b in 0..np {
            let p = std::f64::consts::TAU * (b as f64 + 0.5) / np as f64;
            for c in 0..nz {
                let z = l * (c as f64 + 0.5) / nz as f64;
                let dm = rho * r * (ro - ri) / nr as f64 * std::f64::consts::TAU / np as f64 * l
                    / nz as f64;
                let x = Vector3::new(r * p.cos(), r * p.sin(), z);
                m += dm;
                s += x * dm;
                second += x * x.transpose() * dm;
            }
        }
    }
    let c = s / m;
    let sc = second - c * c.transpose() * m;
    (m, c, Matrix3::identity() * sc.trace() - sc)
}

#[test]
fn the_default_link_is_the_stated_aluminium_tube() {
    let arm = Arm::paper();
    let link = arm.mass_model().segments[0];
    // 50 mm outer diameter, 2 mm wall, 0.1 m, 2700 kg/m^3
    let mass = 2700.0 * std::f64::consts::PI * (0.025f64.powi(2) - 0.023f64.powi(2)) * 0.1;
    assert!((link.mass - mass).abs() < 1e-15);
    assert!((link.mass - 0.0814).abs() < 1e-4);
    assert!((arm.total_mass(&Payload::none()) - 30.0 * mass).abs() < 1e-13);
    let (m, c, i) = tube_by_quadrature(0.1, 0.025, 0.023, 2700.0);
    assert!((m - link.mass).abs() < 1e-6 * m);
    assert!((c - link.com).norm() < 1e-12);
    // the midpoint rule in r and z is second order: 1e-3 relative here
    assert!((i - link.inertia).abs().max() < 1e-3 * link.inertia.abs().max());
    assert_eq!(arm.mass_model().gravity, Vector3::new(0.0, 0.0, -9.81));
    // every arm gets defaults: the section from the shortest link
    let mixed = Arm::new(
        vec![
            Segment {
                link_length: 0.2,
                ..Segment::paper()
            },
            Segment::paper(),
        ],
        Frame::identity(),
    )
    .unwrap();
    let s = &mixed.mass_model().segments;
    assert!((s[0].mass - 2.0 * s[1].mass).abs() < 1e-15);
    assert_eq!(s[1], link);
}

#[test]
fn the_arm_keeps_its_masses_through_its_setters() {
    let link = LinkMass {
        mass: 0.2,
        com: Vector3::new(0.0, 0.001, 0.04),
        inertia: Matrix3::from_diagonal(&Vector3::new(2e-4, 2e-4, 1e-4)),
    };
    let arm = Arm::paper().with_segment_mass(3, link).unwrap();
    assert_eq!(arm.mass_model().segments[3], link);
    assert_eq!(
        arm.mass_model().segments[2],
        Arm::paper().mass_model().segments[2]
    );
    let moved = arm
        .with_base(Frame::new(Matrix3::identity(), Vector3::new(1.0, 0.0, 0.0)))
        .unwrap();
    assert_eq!(moved.mass_model(), arm.mass_model());
    let g = Vector3::new(0.0, -9.81, 0.0);
    let sideways = arm.with_gravity(g).unwrap();
    assert_eq!(sideways.mass_model().gravity, g);
    let model = MassModel {
        segments: vec![LinkMass::massless(); 5],
        gravity: g,
    };
    let light = arm.with_mass_model(model.clone()).unwrap();
    assert_eq!(light.mass_model(), &model);
    assert_eq!(
        light.total_mass(&Payload::point(1.5, Vector3::zeros())),
        1.5
    );
}

fn invalid(e: Error) -> (String, String, String) {
    match e {
        Error::InvalidParameter { field, value, rule } => (field, value, rule),
        other => panic!("not an invalid parameter: {other}"),
    }
}

#[test]
fn bad_masses_are_typed_errors_naming_field_value_and_rule() {
    let arm = Arm::paper();
    let good = arm.mass_model().segments[0];
    let set = |l: LinkMass| invalid(arm.with_segment_mass(2, l).unwrap_err());
    let (f, v, r) = set(LinkMass { mass: -1.0, ..good });
    assert_eq!(
        (f.as_str(), v.as_str()),
        ("mass_model.segments[2].mass", "-1")
    );
    assert!(r.contains(">= 0"), "{r}");
    let (f, v, _) = set(LinkMass {
        mass: f64::NAN,
        ..good
    });
    assert_eq!(
        (f.as_str(), v.as_str()),
        ("mass_model.segments[2].mass", "NaN")
    );
    let (f, _, r) = set(LinkMass {
        com: Vector3::new(0.0, f64::INFINITY, 0.0),
        ..good
    });
    assert_eq!(f, "mass_model.segments[2].com[1]");
    assert!(r.contains("finite"));
    // not positive definite
    let (f, v, r) = set(LinkMass {
        inertia: Matrix3::from_diagonal(&Vector3::new(1e-4, -1e-5, 1e-4)),
        ..good
    });
    assert_eq!(f, "mass_model.segments[2].inertia");
    assert!(v.contains("principal moments [-0.00001, "), "{v}");
    assert_eq!(r, "positive definite");
    // positive definite but no rigid body: 1 + 1 < 3
    let (_, v, r) = set(LinkMass {
        inertia: Matrix3::from_diagonal(&Vector3::new(1e-4, 1e-4, 3e-4)),
        ..good
    });
    assert!(r.contains("triangle inequality"), "{r}");
    assert!(v.contains("0.0003]"), "{v}");
    // the same moments turned: still refused (the check is on principal moments)
    let rot = hyperarm::frame::rot_x(0.4) * hyperarm::frame::rot_y(-0.3);
    let turned = rot * Matrix3::from_diagonal(&Vector3::new(1e-4, 1e-4, 3e-4)) * rot.transpose();
    let (_, _, r) = set(LinkMass {
        inertia: turned,
        ..good
    });
    assert!(r.contains("triangle inequality"));
    let (_, _, r) = set(LinkMass {
        inertia: Matrix3::new(1e-4, 2e-5, 0.0, 0.0, 1e-4, 0.0, 0.0, 0.0, 1e-4),
        ..good
    });
    assert!(r.starts_with("symmetric"), "{r}");
    let (f, _, r) = set(LinkMass {
        inertia: good.inertia * f64::NAN,
        ..good
    });
    assert_eq!(f, "mass_model.segments[2].inertia");
    assert!(r.starts_with("finite"));
    // a massless link must have no inertia
    let (_, _, r) = set(LinkMass { mass: 0.0, ..good });
    assert!(r.contains("zero when the mass is zero"));
    // a thin disk (I_z = I_x + I_y) is a rigid body
    arm.with_segment_mass(
        2,
        LinkMass {
            inertia: Matrix3::from_diagonal(&Vector3::new(1e-4, 1e-4, 2e-4)),
            ..good
        },
    )
    .unwrap();
    let (f, _, _) = invalid(arm.with_segment_mass(5, good).unwrap_err());
    assert_eq!(f, "segment");
    let (f, v, r) = invalid(
        arm.with_mass_model(MassModel {
            segments: vec![good; 4],
            gravity: Vector3::zeros(),
        })
        .unwrap_err(),
    );
    assert_eq!(
        (f.as_str(), v.as_str()),
        ("mass_model.segments", "4 entries")
    );
    assert!(r.contains("(5)"));
    let (f, _, _) = invalid(
        arm.with_gravity(Vector3::new(0.0, 0.0, f64::NEG_INFINITY))
            .unwrap_err(),
    );
    assert_eq!(f, "mass_model.gravity[2]");
    let (f, _, r) = invalid(arm.with_gravity(Vector3::new(0.0, 0.0, -1e4)).unwrap_err());
    assert_eq!(f, "mass_model.gravity");
    assert!(r.contains("1000"));
}

#[test]
fn bad_payloads_are_typed_errors_and_a_point_mass_is_fine() {
    assert!(Payload::point(2.0, Vector3::new(0.0, 0.0, 0.1))
        .validate()
        .is_ok());
    assert!(Payload::none().validate().is_ok());
    let (f, v, _) = invalid(
        Payload::point(-0.5, Vector3::zeros())
            .validate()
            .unwrap_err(),
    );
    assert_eq!((f.as_str(), v.as_str()), ("payload.mass", "-0.5"));
    let (f, v, _) = invalid(
        Payload::point(1e7, Vector3::zeros())
            .validate()
            .unwrap_err(),
    );
    assert_eq!((f.as_str(), v.as_str()), ("payload.mass", "10000000"));
    let p = Payload {
        mass: 1.0,
        com: Vector3::zeros(),
        inertia: Matrix3::from_diagonal(&Vector3::new(1.0, 0.0, 1.0)),
    };
    let (f, _, r) = invalid(p.validate().unwrap_err());
    assert_eq!(
        (f.as_str(), r.as_str()),
        ("payload.inertia", "positive definite")
    );
    let p = Payload { mass: 0.0, ..p };
    let (_, _, r) = invalid(p.validate().unwrap_err());
    assert!(r.contains("zero when the mass is zero"));
}

#[test]
fn existing_literals_still_build_arms() {
    let seg = Segment {
        subsegments: 4,
        link_length: 0.08,
        limits: JointLimits::symmetric(0.2),
    };
    let arm = Arm::new(vec![seg; 3], Frame::identity()).unwrap();
    assert_eq!(arm.mass_model().segments.len(), 3);
    assert!(arm.mass_model().segments[0].validate("x").is_ok());
    assert_eq!(uniform_arm(2, 3, 0.1).mass_model().segments.len(), 2);
}
