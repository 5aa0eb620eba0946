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
    let mut once = Vec::new();
    for key in &ROUTING_KEYS[1..] {
        if let Some(v) = dict.get_item(key)? {
            let (values, scalar) =
                args::per_segment(py, &v, n, &format!("cables.{key}"), args::number)?;
            if scalar {
                once.push(*key);
            }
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
    CableModel::new(arm, routing)
        .map_err(|e| e.map_field(|f| cables_field(f, &once)))
        .py_err(py)
}

/// The `cables=` name of a core routing field: `routing.segments[i].key`
/// as `cables.key` (given once) or `cables.key[i]`, `routing.cables` as
/// `cables.count`.
fn cables_field(field: String, once: &[&str]) -> String {
    if field == "routing.cables" {
        return "cables.count".into();
    }
    let parsed = field
        .strip_prefix("routing.segments[")
        .and_then(|rest| rest.split_once("]."));
    let Some((i, rest)) = parsed else {
        return field;
    };
    let key_len = rest
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(rest.len());
    let (key, tail) = rest.split_at(key_len);
    if once.contains(&key) || tail.contains("routing.") {
        format!("cables.{key}{tail}").replace("routing.segments[", "cables[")
    } else {
        format!("cables.{key}[{i}]{tail}")
    }
}
