//! The `cables=` argument of `Arm(...)`: the drive-cable routing, read
//! strictly, with the core's defaults for what is not given.

use crate::args;
use crate::errors::{invalid, IntoPyResult};
use hyperarm::cables::{CableModel, CableRouting};
use hyperarm::Arm;
use pyo3::prelude::*;
use pyo3::types::PyDict;

const ROUTING_KEYS: [&str; 6] = ["count", "hole_radius", "offset", "h1", "h2", "drum_radius"];

/// Builds the cable model from the `cables=` argument of `Arm(...)`: None
/// for the defaults, or a dict with any of `count` (k), `hole_radius`,
/// `offset` (rad), `h1`, `h2`, `drum_radius` (m), each a number or one per segment.
pub(crate) fn routing_from_py(
    py: Python<'_>,
    arm: &Arm,
    obj: Option<&Bound<'_, PyAny>>,
) -> PyResult<CableModel> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return CableModel::default_for(arm).py_err(py);
    };
    let dict = obj.cast::<PyDict>().map_err(|_| {
        invalid(
            py,
            format!("cables must be a dict with keys {ROUTING_KEYS:?}, got {obj}"),
        )
    })?;
    for key in dict.keys() {
        let k = args::text(py, "cables: a key", &key)?;
        if !ROUTING_KEYS.contains(&k.as_str()) {
            return Err(invalid(
                py,
                format!("cables.{k} is not a cable routing key; expected one of {ROUTING_KEYS:?}"),
            ));
        }
    }
    let n = arm.segment_count();
    let mut routing = match dict.get_item("count")? {
        None => CableRouting::default_for(arm),
        Some(c) => {
            let max = hyperarm::cables::MAX_CABLES as i64;
            let k = args::integer_in(py, "cables.count", &c, (3, max))?;
            CableRouting::with_cables(arm, k as usize)
        }
    };
    for key in &ROUTING_KEYS[1..] {
        if let Some(v) = dict.get_item(key)? {
            let (values, _) = args::per_segment(py, &v, n, &format!("cables.{key}"), args::number)?;
            for (seg, x) in routing.segments.iter_mut().zip(values) {
                match *key {
                    "hole_radius" => seg.hole_radius = x,
                    "offset" => seg.offset = x,
                    "h1" => seg.h1 = x,
                    "h2" => seg.h2 = x,
                    _ => seg.drum_radius = x,
                }
            }
        }
    }
    CableModel::new(arm, routing).py_err(py)
}
