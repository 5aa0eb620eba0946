//! The workspace map: every voxel it holds is reachable, the flood finds
//! the voxels the solver reaches, its dexterity and slices agree with the
//! map, and its file round-trips and refuses damage.

use crate::common::{random_theta, uniform_arm, Rng};
use hyperarm::nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use hyperarm::reach::{ik_many, IkOptions, IkTarget, Workspace, WorkspaceOptions};
use hyperarm::{Arm, Frame, JointLimits, Segment};

fn build(arm: &Arm, h: f64, samples: u64) -> Workspace {
    let o = WorkspaceOptions {
        samples,
        ..WorkspaceOptions::default()
    };
    Workspace::build(arm, h, &o).unwrap()
}

#[test]
fn the_map_holds_the_ends_of_random_configurations() {
    let arm = uniform_arm(3, 4, 0.1);
    let w = build(&arm, 0.02, 1 << 18);
    let mut rng = Rng(0x3a_0001);
    let (mut held, n) = (0, 2000);
    for _ in 0..n {
        let th = random_theta(&mut rng, 3, 15f64.to_radians());
        let p = arm.fk_joints(&th).unwrap().translation;
        held += usize::from(w.contains(&p));
        assert!(w.dexterity(&p) <= 1.0);
        assert_eq!(w.contains(&p), w.dexterity(&p) > 0.0);
    }
    // the flood misses (almost) no voxel a configuration reaches
    assert!(held as f64 >= 0.995 * n as f64, "{held} of {n}");
    // the base's own column below it is not reached; far away neither
    assert!(!w.contains(&Vector3::new(0.0, 0.0, -0.6)));
    assert!(!w.contains(&Vector3::new(5.0, 0.0, 0.0)));
    assert_eq!(w.dexterity(&Vector3::new(5.0, 0.0, 0.0)), 0.0);
}

#[test]
fn arms_with_fewer_mirror_symmetries_are_mapped_whole() {
    // one box axis lopsided (the flood mirrors across one plane), a base
    // turned a quarter about x (that plane is another world axis's), and a
    // base turned 30 deg about an oblique axis (no mirror maps the grid)
    let s = Segment {
        subsegments: 4,
        link_length: 0.1,
        limits: JointLimits {
            lower: [-0.26, -0.1],
            upper: [0.26, 0.35],
        },
    };
    let quarter = Frame::new(
        Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0),
        Vector3::new(0.2, 0.1, -0.3),
    );
    let oblique = Frame::new(
        *Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::new(1.0, 2.0, 3.0)), 0.52)
            .matrix(),
        Vector3::zeros(),
    );
    let mut rng = Rng(0x3a_0002);
    for base in [Frame::identity(), quarter, oblique] {
        let arm = Arm::uniform(3, s).unwrap().with_base(base).unwrap();
        let w = build(&arm, 0.02, 1 << 18);
        let n = 2000;
        let held = (0..n)
            .filter(|_| {
                let th: Vec<[f64; 2]> = (0..3)
                    .map(|_| {
                        std::array::from_fn(|k| rng.uniform(s.limits.lower[k], s.limits.upper[k]))
                    })
                    .collect();
                w.contains(&arm.fk_joints(&th).unwrap().translation)
            })
            .count();
        assert!(held as f64 >= 0.995 * n as f64, "{held} of {n}");
    }
}

#[test]
fn every_voxel_held_is_reachable() {
    // the centres of held voxels are within a voxel's half-diagonal of a
    // point the solver reaches
    let arm = uniform_arm(3, 4, 0.1);
    let h = 0.04;
    let w = build(&arm, h, 1 << 20);
    let slice = w.slice(0.7);
    let radial = Vector3::from(slice.radial);
    let axis = Vector3::from(slice.axis);
    let centre = Vector3::from(slice.centre);
    let mut checked = 0;
    for j in (0..slice.dims[1]).step_by(3) {
        for i in (0..slice.dims[0]).step_by(3) {
            if slice.dexterity[j * slice.dims[0] + i] == 0.0 {
                continue;
            }
            let s = slice.origin[0] + i as f64 * h;
            let t = slice.origin[1] + j as f64 * h;
            // the slice's point lies somewhere in a held voxel: its centre
            let p = centre + radial * s + axis * t;
            let o = Vector3::from(w.origin());
            let p = o + ((p - o) / h).map(|u| (u.floor() + 0.5) * h);
            assert!(w.contains(&p));
            let r = arm
                .ik(&IkTarget::position_only(p).unwrap(), &IkOptions::default())
                .unwrap();
            let d = if r.ok { 0.0 } else { r.pos_err };
            assert!(d <= 0.5 * 3f64.sqrt() * h + 1e-9, "{p:?}: {d}");
            checked += 1;
        }
    }
    assert!(checked > 10, "{checked}");
}

#[test]
fn the_flood_finds_the_voxels_the_solver_reaches_and_no_others() {
    // the truth checked independently: a position-only solve at the centres
    // of random voxels of the map's box grown by two voxels
    let arm = uniform_arm(2, 3, 0.1);
    let h = 0.01;
    let w = build(&arm, h, 1 << 18);
    let (lo, hi) = w.bounds().unwrap();
    let mut rng = Rng(0x3a_f100d);
    let centres: Vec<Vector3<f64>> = (0..3000)
        .map(|_| {
            Vector3::from_fn(|k, _| {
                let u = ((rng.uniform(lo[k] - 2.0 * h, hi[k] + 2.0 * h) - lo[k]) / h).floor();
                lo[k] + (u + 0.5) * h
            })
        })
        .collect();
    let targets: Vec<IkTarget> = centres
        .iter()
        .map(|c| IkTarget::position_only(*c).unwrap())
        .collect();
    let o = IkOptions {
        diagnose: false,
        ..IkOptions::default()
    };
    let solved = ik_many(&arm, &targets, &o).unwrap();
    let (mut reachable, mut missed, mut held) = (0, 0, 0);
    let thorough = IkOptions {
        max_restarts: 2000,
        ..IkOptions::default()
    };
    for (c, r) in centres.iter().zip(&solved) {
        let inside = w.contains(c);
        held += usize::from(inside);
        if r.ok {
            reachable += 1;
            missed += usize::from(!inside);
        } else if inside {
            // a held voxel whose centre the solver cannot reach: its centre
            // is within one voxel of a reachable point (the boundary cuts
            // the voxel), by a thorough solve
            let again = arm
                .ik(&IkTarget::position_only(*c).unwrap(), &thorough)
                .unwrap();
            assert!(again.ok || again.pos_err <= h, "{c:?}: {:?}", again.reason);
        }
    }
    eprintln!("{missed} of {reachable} reachable centres not held; {held} held");
    assert!(reachable > 300 && held > 300, "{reachable} {held}");
    assert!(
        missed as f64 <= 0.01 * reachable as f64,
        "{missed} of {reachable} reachable centres missed"
    );
}

#[test]
fn the_voxels_do_not_depend_on_the_samples_nor_on_the_threads() {
    let arm = uniform_arm(3, 4, 0.1);
    let a = build(&arm, 0.03, 1 << 16);
    let b = build(&arm, 0.03, 1 << 20);
    assert_eq!(a.reached_voxels(), b.reached_voxels());
    assert_eq!(build(&arm, 0.03, 1 << 16), a);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| build(&arm, 0.03, 1 << 16));
    assert_eq!(one, a);
    let (lo, hi) = b.bounds().unwrap();
    for k in 0..3 {
        assert!(lo[k] >= -arm.reach() - 0.03 && hi[k] <= arm.reach() + 0.03);
    }
    // the whole reach sphere bounds the volume
    assert!(b.volume() < 4.0 / 3.0 * std::f64::consts::PI * arm.reach().powi(3));
}

#[test]
fn the_tip_of_the_straight_arm_is_less_dexterous_than_the_best_voxel() {
    let arm = uniform_arm(3, 4, 0.1);
    let w = build(&arm, 0.03, 1 << 22);
    let tip = Vector3::new(0.0, 0.0, arm.reach() - 0.005);
    let s = w.slice(0.0);
    let best = s.dexterity.iter().copied().fold(0.0, f64::max);
    assert!(w.dexterity(&tip) > 0.0);
    assert!(
        w.dexterity(&tip) < 0.5 * best,
        "{} vs {best}",
        w.dexterity(&tip)
    );
    assert!(best <= 1.0);
}

#[test]
fn a_slice_agrees_with_the_map() {
    let arm = uniform_arm(2, 3, 0.1);
    let w = build(&arm, 0.03, 1 << 18);
    let s = w.slice(0.0);
    assert_eq!(s.dexterity.len(), s.dims[0] * s.dims[1]);
    let mut any = false;
    for j in 0..s.dims[1] {
        for i in 0..s.dims[0] {
            let p = Vector3::new(
                s.origin[0] + i as f64 * s.resolution,
                0.0,
                s.origin[1] + j as f64 * s.resolution,
            );
            assert_eq!(s.dexterity[j * s.dims[0] + i], w.dexterity(&p));
            any |= w.contains(&p);
        }
    }
    assert!(any);
}

#[test]
fn files_round_trip_and_refuse_damage() {
    let arm = uniform_arm(2, 3, 0.1);
    let w = build(&arm, 0.03, 1 << 18);
    let bytes = w.to_bytes();
    assert_eq!(Workspace::from_bytes(&bytes).unwrap(), w);
    let dir = std::env::temp_dir().join(format!("hyperarm-ws-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("map.ws");
    w.save(&path).unwrap();
    assert_eq!(Workspace::load(&path).unwrap(), w);
    std::fs::remove_dir_all(&dir).unwrap();
    let mut bad = bytes.clone();
    bad[8] = 9; // version
    assert!(Workspace::from_bytes(&bad)
        .unwrap_err()
        .to_string()
        .contains("version"));
    let cut = &bytes[..bytes.len() - 1];
    assert!(Workspace::from_bytes(cut).is_err());
    let mut long = bytes.clone();
    long.push(0);
    assert!(Workspace::from_bytes(&long).is_err());
    assert!(Workspace::from_bytes(b"nonsense").is_err());
    let e = Workspace::load("/nonexistent/dir/map.ws")
        .unwrap_err()
        .to_string();
    assert!(e.contains("map.ws"), "{e}");
}

#[test]
fn a_resolution_needing_too_much_memory_is_refused_before_work() {
    let arm = Arm::paper();
    for (h, o) in [
        (1e-5, WorkspaceOptions::default()),
        (
            0.01,
            WorkspaceOptions {
                max_memory: 100_000_000,
                ..WorkspaceOptions::default()
            },
        ),
    ] {
        let e = Workspace::build(&arm, h, &o).unwrap_err().to_string();
        assert!(e.contains("resolution") && e.contains("max_memory"), "{e}");
    }
    // a budget no grid fits: the bound is on max_memory
    let o = WorkspaceOptions {
        max_memory: 1000,
        ..WorkspaceOptions::default()
    };
    let e = Workspace::build(&arm, 0.01, &o).unwrap_err().to_string();
    assert!(e.starts_with("max_memory must be >= "), "{e}");
    for h in [0.0, -0.1, f64::NAN] {
        let e = Workspace::build(&arm, h, &WorkspaceOptions::default()).unwrap_err();
        assert!(e.to_string().contains("resolution"), "{e}");
    }
    let o = WorkspaceOptions {
        direction_bins: 33,
        ..WorkspaceOptions::default()
    };
    assert!(Workspace::build(&arm, 0.1, &o)
        .unwrap_err()
        .to_string()
        .contains("direction_bins"));
    let o = WorkspaceOptions {
        samples: 0,
        ..WorkspaceOptions::default()
    };
    assert!(Workspace::build(&arm, 0.1, &o)
        .unwrap_err()
        .to_string()
        .contains("samples"));
}

#[test]
fn the_reached_centres_are_the_held_voxels() {
    let arm = uniform_arm(2, 3, 0.1);
    let w = build(&arm, 0.04, 1 << 18);
    let (c, d) = w.reached_centres();
    assert_eq!(c.len(), w.reached_voxels());
    for (p, x) in c.iter().zip(&d) {
        let p = Vector3::from(*p);
        assert!(w.contains(&p));
        assert_eq!(w.dexterity(&p), *x);
    }
}
