//! Target nodes: the C layout of a node and the paper's arc (eqs. 25-27).

use crate::ffi::{self, place};
use crate::status::{guard, CResult, Failure, HyperarmStatus};
use hyperarm::nalgebra::Vector3;
use hyperarm::paths::Node;

/// A target of the path: the end point's position `p_t` (m, world frame)
/// and the direction `a_t` the end z-axis must point along (normalised by
/// the functions that take it; finite, not zero).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HyperarmNode {
    /// `p_t` (m).
    pub position: [f64; 3],
    /// `a_t`.
    pub direction: [f64; 3],
}

impl HyperarmNode {
    /// The core's node; a bad one is an error naming `target.position` or
    /// `target.direction`. No allocation when valid.
    pub(crate) fn node(&self) -> CResult<Node> {
        Node::new(Vector3::from(self.position), Vector3::from(self.direction))
            .map_err(|e| e.renamed("node.", "target.").into())
    }
}

impl From<&Node> for HyperarmNode {
    fn from(n: &Node) -> Self {
        HyperarmNode {
            position: n.position.into(),
            direction: n.direction.into(),
        }
    }
}

/// Copies `nodes` into the caller's buffer (`capacity` nodes) and stores
/// their number in `*count`; with `nodes` NULL and `capacity` 0 only the
/// count is stored.
///
/// # Safety
/// `out` is NULL or points to `capacity` writable nodes; `count` to a
/// writable `size_t`.
unsafe fn export_nodes(
    nodes: &[Node],
    out: *mut HyperarmNode,
    capacity: usize,
    count: *mut usize,
) -> CResult<()> {
    // SAFETY: as the function's contract.
    *unsafe { place(count, "count") }? = nodes.len();
    if out.is_null() && capacity == 0 {
        return Ok(());
    }
    if capacity < nodes.len() {
        return Err(Failure::new(
            HyperarmStatus::BufferLength,
            format!(
                "nodes: capacity {capacity} is too small for the {} nodes",
                nodes.len()
            ),
        ));
    }
    // SAFETY: as the function's contract.
    let buf = unsafe { ffi::output(out, capacity, "nodes", capacity, "nodes") }?;
    for (b, n) in buf.iter_mut().zip(nodes) {
        *b = n.into();
    }
    Ok(())
}

/// The paper's path (eqs. 25-27): the arc of eq. 27 (centre (0.35, -0.05,
/// 1.45) m, radius 0.3 m, 0 to 100 deg) in 101 nodes with `a_t` = world +x
/// at every node, the targets of the paper scenario. Stores the number of nodes (101) in
/// `*count` and, when `capacity` >= it, the nodes in `nodes`; call with
/// `nodes` NULL and `capacity` 0 to ask for the count.
///
/// # Errors
/// `HYPERARM_STATUS_BUFFER_LENGTH` for a capacity below the count (the
/// count is stored all the same); `HYPERARM_STATUS_NULL_POINTER`.
///
/// # Safety
/// `nodes` is NULL or points to `capacity` writable nodes; `count` to a
/// writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_paper_arc(
    nodes: *mut HyperarmNode,
    capacity: usize,
    count: *mut usize,
) -> HyperarmStatus {
    // SAFETY: as the function's contract.
    guard(|| unsafe { export_nodes(&hyperarm::paper_arc(), nodes, capacity, count) })
}
