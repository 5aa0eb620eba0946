//! Bindings of the paths (eqs. 25-27): the spatial arc, lines, waypoints,
//! as arrays of target positions and unit directions; and the paper's arc,
//! which Python reads from here (`PAPER_ARC`, `PAPER_DIRECTION`).

use crate::args;
use crate::errors::{guard, invalid, raise, Class, IntoPyResult};
use crate::numpy_io::{batch_shape, output, read, vec3};
use hyperarm::nalgebra::Vector3;
use hyperarm::paths::{self, paper_direction_rule, Arc, DirectionRule, Node};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

pub(crate) fn points(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<Vec<Vector3<f64>>> {
    let input = read(py, obj, name)?;
    if input.shape.len() != 2 || input.shape[1] != 3 {
        return Err(raise(
            py,
            Class::Shape,
            format!("{name}: expected shape (k, 3), got {}", input.describe()),
        ));
    }
    batch_shape(py, &input, name, &[3], "points, m")?;
    Ok(input
        .data
        .chunks_exact(3)
        .map(|c| Vector3::new(c[0], c[1], c[2]))
        .collect())
}

/// A direction rule: "tangent", a 3-vector (fixed), or a (k, 3) array (per node).
fn direction_rule(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<DirectionRule> {
    if let Ok(s) = obj.cast::<PyString>() {
        let s = s.to_string();
        return match s.as_str() {
            "tangent" => Ok(DirectionRule::Tangent),
            _ => Err(invalid(
                py,
                format!("direction must be \"tangent\", a 3-vector or one unit vector per node, got {s:?}"),
            )),
        };
    }
    let input = read(py, obj, "direction")?;
    match input.shape.as_slice() {
        [3] => {
            batch_shape(py, &input, "direction", &[3], "a direction vector")?;
            let d = &input.data;
            Ok(DirectionRule::Fixed(Vector3::new(d[0], d[1], d[2])))
        }
        [_, 3] => Ok(DirectionRule::PerNode(points(py, obj, "direction")?)),
        _ => Err(raise(
            py,
            Class::Shape,
            format!(
                "direction: expected \"tangent\", shape (3,) or (k, 3), got {}",
                input.describe()
            ),
        )),
    }
}

fn nodes_out<'py>(
    py: Python<'py>,
    nodes: &[Node],
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let k = nodes.len();
    let column = |f: fn(&Node) -> &Vector3<f64>| -> Vec<f64> {
        nodes.iter().flat_map(|n| f(n).iter().copied()).collect()
    };
    Ok((
        output(py, &column(|n| &n.position), &[k, 3])?,
        output(py, &column(|n| &n.direction), &[k, 3])?,
    ))
}

/// A node count, in 2..=[`paths::MAX_NODES`].
fn count(py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<usize> {
    let n = args::integer_in(py, "nodes", v, (2, paths::MAX_NODES as i64))?;
    Ok(n as usize)
}

/// Nodes of the spatial arc of eqs. 25-26: (positions (k, 3), directions (k, 3)).
#[pyfunction]
#[pyo3(signature = (centre, normal, radius, eta_start, eta_end, nodes, direction))]
#[allow(clippy::too_many_arguments)]
fn path_arc<'py>(
    py: Python<'py>,
    centre: &Bound<'py, PyAny>,
    normal: &Bound<'py, PyAny>,
    radius: &Bound<'py, PyAny>,
    eta_start: &Bound<'py, PyAny>,
    eta_end: &Bound<'py, PyAny>,
    nodes: &Bound<'py, PyAny>,
    direction: &Bound<'py, PyAny>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    guard(py, || {
        let rule = direction_rule(py, direction)?;
        let n = paths::arc(
            vec3(py, centre, "centre")?,
            vec3(py, normal, "normal")?,
            vec3(py, radius, "radius")?,
            args::number(py, "eta_start", eta_start)?,
            args::number(py, "eta_end", eta_end)?,
            count(py, nodes)?,
            &rule,
        )
        .py_err(py)?;
        nodes_out(py, &n)
    })
}

/// Nodes of a straight line: (positions (k, 3), directions (k, 3)).
#[pyfunction]
fn path_line<'py>(
    py: Python<'py>,
    start: &Bound<'py, PyAny>,
    end: &Bound<'py, PyAny>,
    nodes: &Bound<'py, PyAny>,
    direction: &Bound<'py, PyAny>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    guard(py, || {
        let rule = direction_rule(py, direction)?;
        let n = paths::line(
            vec3(py, start, "start")?,
            vec3(py, end, "end")?,
            count(py, nodes)?,
            &rule,
        )
        .py_err(py)?;
        nodes_out(py, &n)
    })
}

/// Nodes at given positions (k, 3): (positions, directions).
#[pyfunction]
fn path_waypoints<'py>(
    py: Python<'py>,
    positions: &Bound<'py, PyAny>,
    direction: &Bound<'py, PyAny>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    guard(py, || {
        let rule = direction_rule(py, direction)?;
        let n = paths::waypoints(&points(py, positions, "positions")?, &rule).py_err(py)?;
        nodes_out(py, &n)
    })
}

/// Registers the path functions and the paper's arc.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(path_arc, m)?)?;
    m.add_function(wrap_pyfunction!(path_line, m)?)?;
    m.add_function(wrap_pyfunction!(path_waypoints, m)?)?;
    let a = Arc::paper();
    let d = PyDict::new(m.py());
    let v3 = |v: &Vector3<f64>| (v[0], v[1], v[2]);
    d.set_item("centre", v3(&a.centre))?;
    d.set_item("normal", v3(&a.normal))?;
    d.set_item("radius", v3(&a.radius))?;
    d.set_item("eta_start", a.eta_start)?;
    d.set_item("eta_end", a.eta_end)?;
    d.set_item("nodes", a.nodes)?;
    m.add("PAPER_ARC", d)?;
    let DirectionRule::Fixed(dir) = paper_direction_rule() else {
        return Err(invalid(
            m.py(),
            "the paper's direction rule is not a fixed direction",
        ));
    };
    m.add("PAPER_DIRECTION", v3(&dir))?;
    Ok(())
}
