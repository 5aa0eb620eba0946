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

#[test]
fn the_hot_path_does_not_allocate() {
    // SAFETY: every pointer below is valid for the call, every length right.
    unsafe {
        let mut arm = null_mut();
        ok(hyperarm_arm_new(5, 6, 0.1, 15f64.to_radians(), &mut arm));
        let mut nodes = vec![HyperarmNode::default(); 101];
        let mut count = 0;
        ok(hyperarm_paper_arc(
            nodes.as_mut_ptr(),
            nodes.len(),
            &mut count,
        ));
        let mut t = null_mut();
        ok(hyperarm_tracker_new(arm, null(), null(), 0, &mut t));
        let mut x = [0.0; 10];
        ok(hyperarm_tracker_initial_state(t, x.as_mut_ptr(), 10));
        ok(hyperarm_tracker_approach(
            t,
            x.as_mut_ptr(),
            10,
            &nodes[0],
            null_mut(),
            null_mut(),
        ));
        let mut e = HyperarmErrors::default();
        let steps = allocations(|| {
            for k in 0..2000 {
                let node = &nodes[1 + k / 100];
                ok(hyperarm_tracker_step(t, x.as_mut_ptr(), 10, node, &mut e));
            }
        });
        assert_eq!(steps, 0, "2000 steps allocated {steps} times");
        assert!(e.position < 1e-5, "the loop tracks: {e:?}");
        let (mut frame, mut q, mut theta) = ([0.0; 16], [0.0; 10], [0.0; 10]);
        let kinematics = allocations(|| {
            ok(hyperarm_tracker_measure(
                t,
                x.as_ptr(),
                10,
                &nodes[20],
                &mut e,
            ));
            ok(hyperarm_arm_equivalent(
                arm,
                x.as_ptr(),
                10,
                q.as_mut_ptr(),
                10,
            ));
            ok(hyperarm_arm_joint_angles(
                arm,
                q.as_ptr(),
                10,
                theta.as_mut_ptr(),
                10,
            ));
            ok(hyperarm_arm_fk(arm, q.as_ptr(), 10, frame.as_mut_ptr(), 16));
            ok(hyperarm_arm_fk_joints(
                arm,
                x.as_ptr(),
                10,
                frame.as_mut_ptr(),
                16,
            ));
            ok(hyperarm_arm_node_errors(
                arm,
                x.as_ptr(),
                10,
                &nodes[20],
                &mut e,
            ));
        });
        assert_eq!(kinematics, 0);
        // sampling a planned motion
        let mut m = null_mut();
        ok(crate::motion::hyperarm_motion_plan_paper(
            arm,
            null(),
            null(),
            0,
            null(),
            &mut m,
        ));
        let mut point = crate::motion::HyperarmMotionPoint::default();
        let sampling = allocations(|| {
            for k in 0..200 {
                let t = 0.05 * k as f64;
                let s = crate::motion::hyperarm_motion_sample(
                    m,
                    t,
                    &mut point,
                    theta.as_mut_ptr(),
                    q.as_mut_ptr(),
                    null_mut(),
                    10,
                );
                ok(s);
            }
        });
        assert_eq!(sampling, 0, "200 samples allocated {sampling} times");
        crate::motion::hyperarm_motion_free(m);
        // the counter does see the calls that allocate
        let mut t2 = null_mut();
        assert!(allocations(|| ok(hyperarm_tracker_new(arm, null(), null(), 0, &mut t2))) > 0);
        hyperarm_tracker_free(t2);
        hyperarm_tracker_free(t);
        hyperarm_arm_free(arm);
    }
}
