//! No heap allocation in the calls of a control loop's hot path: the
//! tracker's step and measure, both forward kinematics, the mapping and the
//! node errors, through the C entry points.
//!
//! With the counting global allocator of the core's tests, in the unit-test
//! binary of this crate (an integration test cannot link this crate: its
//! library has the core's name, `hyperarm`); the allocator counts per
//! thread, so the other unit tests are not affected.

use crate::arm::*;
use crate::paths::{hyperarm_paper_arc, HyperarmNode};
use crate::status::HyperarmStatus;
use crate::tracker::*;
use std::ptr::{null, null_mut};

#[path = "../../hyperarm/tests/common/counting.rs"]
mod counting;
use counting::allocations;

fn ok(s: HyperarmStatus) {
    assert_eq!(s, HyperarmStatus::Ok);
}

#[test]
fn the_counter_counts() {
    assert_eq!(allocations(|| drop(std::hint::black_box(vec![1u8; 10]))), 1);
}

/// The paper's arm, its 101 nodes, a tracker and its state after the
/// approach to node 0.
struct Setup {
    arm: *mut HyperarmArm,
    nodes: Vec<HyperarmNode>,
    tracker: *mut HyperarmTracker,
    x: [f64; 10],
}

impl Setup {
    fn new() -> Self {
        let mut s = Setup {
            arm: null_mut(),
            nodes: vec![HyperarmNode::default(); 101],
            tracker: null_mut(),
            x: [0.0; 10],
        };
        let mut count = 0;
        // SAFETY: every pointer is valid for its call, every length right.
        unsafe {
            ok(hyperarm_arm_new(5, 6, 0.1, 15f64.to_radians(), &mut s.arm));
            ok(hyperarm_paper_arc(s.nodes.as_mut_ptr(), 101, &mut count));
            ok(hyperarm_tracker_new(
                s.arm,
                null(),
                null(),
                0,
                &mut s.tracker,
            ));
            ok(hyperarm_tracker_initial_state(
                s.tracker,
                s.x.as_mut_ptr(),
                10,
            ));
            let x = s.x.as_mut_ptr();
            ok(hyperarm_tracker_approach(
                s.tracker,
                x,
                10,
                &s.nodes[0],
                null_mut(),
                null_mut(),
            ));
        }
        s
    }
}

impl Drop for Setup {
    fn drop(&mut self) {
        // SAFETY: the handles of Setup::new, freed once.
        unsafe {
            hyperarm_tracker_free(self.tracker);
            hyperarm_arm_free(self.arm);
        }
    }
}

#[test]
fn tracker_steps_do_not_allocate() {
    let mut s = Setup::new();
    let mut e = HyperarmErrors::default();
    let steps = allocations(|| {
        for k in 0..2000 {
            let node = &s.nodes[1 + k / 100];
            // SAFETY: valid handles and buffers.
            ok(unsafe { hyperarm_tracker_step(s.tracker, s.x.as_mut_ptr(), 10, node, &mut e) });
        }
    });
    assert_eq!(steps, 0, "2000 steps allocated {steps} times");
    assert!(e.position < 1e-5, "the loop tracks: {e:?}");
    // the counter does see the calls that allocate
    let mut t2 = null_mut();
    // SAFETY: valid handles.
    let n = allocations(|| ok(unsafe { hyperarm_tracker_new(s.arm, null(), null(), 0, &mut t2) }));
    assert!(n > 0);
    // SAFETY: the handle just made.
    unsafe { hyperarm_tracker_free(t2) };
}

#[test]
fn kinematics_and_the_mapping_do_not_allocate() {
    let s = Setup::new();
    let (mut frame, mut q, mut theta) = ([0.0; 16], [0.0; 10], [0.0; 10]);
    let mut e = HyperarmErrors::default();
    let (x, node) = (s.x.as_ptr(), &s.nodes[20]);
    // SAFETY: valid handles and buffers of the right lengths.
    let n = allocations(|| unsafe {
        ok(hyperarm_tracker_measure(s.tracker, x, 10, node, &mut e));
        ok(hyperarm_arm_equivalent(s.arm, x, 10, q.as_mut_ptr(), 10));
        ok(hyperarm_arm_joint_angles(
            s.arm,
            q.as_ptr(),
            10,
            theta.as_mut_ptr(),
            10,
        ));
        ok(hyperarm_arm_fk(
            s.arm,
            q.as_ptr(),
            10,
            frame.as_mut_ptr(),
            16,
        ));
        ok(hyperarm_arm_fk_joints(s.arm, x, 10, frame.as_mut_ptr(), 16));
        ok(hyperarm_arm_node_errors(s.arm, x, 10, node, &mut e));
    });
    assert_eq!(n, 0);
}

#[test]
fn sampling_a_motion_does_not_allocate() {
    use crate::motion::{hyperarm_motion_free, hyperarm_motion_plan_paper, hyperarm_motion_sample};
    let s = Setup::new();
    let mut m = null_mut();
    // SAFETY: a valid arm handle.
    ok(unsafe { hyperarm_motion_plan_paper(s.arm, null(), null(), 0, null(), &mut m) });
    let mut point = crate::motion::HyperarmMotionPoint::default();
    let (mut th, mut thd, mut thdd) = ([0.0; 10], [0.0; 10], [0.0; 10]);
    let n = allocations(|| {
        for k in 0..200 {
            let t = 0.05 * k as f64;
            let (a, b, c) = (th.as_mut_ptr(), thd.as_mut_ptr(), thdd.as_mut_ptr());
            // SAFETY: a valid motion and buffers of 2N values.
            ok(unsafe { hyperarm_motion_sample(m, t, &mut point, a, b, c, 10) });
        }
    });
    assert_eq!(n, 0, "200 samples allocated {n} times");
    // SAFETY: the handle just made.
    unsafe { hyperarm_motion_free(m) };
}

#[test]
fn steps_of_a_tracker_with_obstacles_do_not_allocate() {
    use crate::obstacles::{HyperarmObstacle, HyperarmObstacleKind};
    let s = Setup::new();
    // a ball beside the arc and a box the links pass near
    let obstacles = [
        HyperarmObstacle {
            kind: HyperarmObstacleKind::Sphere as u32,
            a: [0.0, 0.9, 1.0],
            radius: 0.05,
            ..HyperarmObstacle::default()
        },
        HyperarmObstacle {
            kind: HyperarmObstacleKind::Box as u32,
            a: [0.3, -0.2, 0.2],
            b: [0.5, 0.2, 0.4],
            ..HyperarmObstacle::default()
        },
    ];
    let mut t = null_mut();
    let mut x = s.x;
    let mut e = HyperarmErrors::default();
    // SAFETY: valid handles, two obstacles, buffers of 2N values.
    unsafe {
        ok(hyperarm_tracker_new_avoiding(
            s.arm,
            null(),
            null(),
            0,
            obstacles.as_ptr(),
            2,
            null(),
            &mut t,
        ));
        let n = allocations(|| {
            for k in 0..1000 {
                let node = &s.nodes[1 + k / 100];
                ok(hyperarm_tracker_step(t, x.as_mut_ptr(), 10, node, &mut e));
            }
        });
        assert_eq!(n, 0, "1000 steps with obstacles allocated {n} times");
        hyperarm_tracker_free(t);
    }
    assert!(e.position < 1e-5, "the loop tracks: {e:?}");
}
