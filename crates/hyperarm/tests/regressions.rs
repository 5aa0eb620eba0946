//! Regression tests for the bugs the property tests and the fuzzers found
//! (issue 7), one test per bug, each with the input that exposed it.
#![allow(clippy::unwrap_used)]

use hyperarm::frame::wrap_angle;
use std::f64::consts::PI;

/// `wrap_angle` returned values far outside (-pi, pi] for huge angles
/// (`wrap_angle(2.4e82) = -3.4e66`): `angle - TAU * floor(...)` cancels
/// catastrophically. Found by `properties::wrap_angle_range`.
#[test]
fn wrap_angle_stays_in_range_for_huge_angles() {
    for x in [
        2.399090149661984e82,
        -2.399090149661984e82,
        1e17,
        -1e17,
        1e300,
        f64::MAX,
        f64::MIN,
        3.0 * PI,
        -3.0 * PI,
        PI,
        -PI,
    ] {
        let w = wrap_angle(x);
        assert!(w > -PI && w <= PI, "wrap_angle({x:e}) = {w:e}");
    }
    assert_eq!(wrap_angle(-PI), PI);
    assert_eq!(wrap_angle(PI), PI);
    assert!((wrap_angle(7.0) - (7.0 - 2.0 * PI)).abs() < 1e-15);
    assert!(wrap_angle(f64::NAN).is_nan());
}
