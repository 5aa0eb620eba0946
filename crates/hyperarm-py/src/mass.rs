//! The mass model of `Arm(...)`'s arguments (`link_mass`, `link_com`,
//! `link_inertia`, `gravity`), read into the core's `MassModel`.

use crate::errors::{raise, Class, IntoPyResult};
use crate::numpy_io::{batch_shape, read, read_single};
use hyperarm::nalgebra::{Matrix3, Vector3};
use hyperarm::{Arm, MassModel};
use pyo3::prelude::*;

/// The Python name of a core field of the mass model: `link_mass[i]` (or
/// `link_mass` when given once), `link_com[i][k]`, `link_inertia[i]`,
/// `gravity[k]`.
fn mass_field(field: String, once: [bool; 3]) -> String {
    if let Some(rest) = field.strip_prefix("mass_model.gravity") {
        return format!("gravity{rest}");
    }
    let Some(rest) = field.strip_prefix("mass_model.segments[") else {
        return field;
    };
    let Some((i, rest)) = rest.split_once("].") else {
        return field;
    };
    let (name, tail) = match rest.split_once('[') {
        Some((name, tail)) => (name, format!("[{tail}")),
        None => (rest, String::new()),
    };
    let which = match name {
        "mass" => 0,
        "com" => 1,
        _ => 2,
    };
    let py_name = ["link_mass", "link_com", "link_inertia"][which];
    if once[which] {
        format!("{py_name}{tail}")
    } else {
        format!("{py_name}[{i}]{tail}")
    }
}

/// Values of shape `core` given once or per segment `(N, *core)`; whether
/// given once.
fn per_segment_array(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    name: &str,
    n: usize,
    core: &[usize],
    what: &str,
) -> PyResult<(Vec<Vec<f64>>, bool)> {
    let input = read(py, obj, name)?;
    let batch = batch_shape(py, &input, name, core, what)?;
    let len: usize = core.iter().product::<usize>().max(1);
    if batch.is_empty() {
        return Ok((vec![input.data; n], true));
    }
    if batch != [n] {
        let shape = format!("{core:?}").replace('[', "").replace(']', "");
        return Err(raise(
            py,
            Class::Shape,
            format!(
                "{name}: expected one value of shape ({shape}) or one per segment ({n}, {shape}) ({what}), got {}",
                input.describe()
            ),
        ));
    }
    Ok((input.data.chunks(len).map(<[f64]>::to_vec).collect(), false))
}

/// `arm` with the mass model of `Arm(...)`'s arguments: `link_mass` (kg, once
/// or per segment), `link_com` (m, link frame, (3,) or (N, 3)),
/// `link_inertia` (kg m^2 about the centre, (3, 3) or (N, 3, 3)), `gravity`
/// (m/s^2, world, (3,)). A mass given without an inertia scales the default
/// tube's inertia by the ratio of the masses (the same tube of another
/// density); a centre not given stays the default's.
pub(crate) fn with_mass_args<'py>(
    py: Python<'py>,
    arm: Arm,
    link_mass: Option<&Bound<'py, PyAny>>,
    link_com: Option<&Bound<'py, PyAny>>,
    link_inertia: Option<&Bound<'py, PyAny>>,
    gravity: Option<&Bound<'py, PyAny>>,
) -> PyResult<Arm> {
    let given = |o: Option<&Bound<'py, PyAny>>| o.filter(|o| !o.is_none()).cloned();
    let (m, c, i, g) = (
        given(link_mass),
        given(link_com),
        given(link_inertia),
        given(gravity),
    );
    if m.is_none() && c.is_none() && i.is_none() && g.is_none() {
        return Ok(arm);
    }
    let n = arm.segment_count();
    let mut model: MassModel = arm.mass_model().clone();
    let mut once = [true; 3];
    if let Some(m) = &m {
        let (v, o) = per_segment_array(py, m, "link_mass", n, &[], "kg")?;
        once[0] = o;
        for (link, v) in model.segments.iter_mut().zip(v) {
            let new = v[0];
            let scale = if link.mass > 0.0 {
                new / link.mass
            } else {
                0.0
            };
            if i.is_none() {
                link.inertia *= scale;
            }
            link.mass = new;
        }
    }
    if let Some(c) = &c {
        let (v, o) = per_segment_array(py, c, "link_com", n, &[3], "m, link frame")?;
        once[1] = o;
        for (link, v) in model.segments.iter_mut().zip(v) {
            link.com = Vector3::new(v[0], v[1], v[2]);
        }
    }
    if let Some(i) = &i {
        let (v, o) = per_segment_array(py, i, "link_inertia", n, &[3, 3], "kg m^2")?;
        once[2] = o;
        for (link, v) in model.segments.iter_mut().zip(v) {
            link.inertia = Matrix3::from_row_slice(&v);
        }
    }
    if let Some(g) = &g {
        let v = read_single(py, g, "gravity", &[3], "m/s^2, world frame")?;
        model.gravity = Vector3::new(v[0], v[1], v[2]);
    }
    arm.with_mass_model(model)
        .map_err(|e| e.map_field(|f| mass_field(f, once)))
        .py_err(py)
}
