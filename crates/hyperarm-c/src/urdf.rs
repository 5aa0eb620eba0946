//! A hyperarm arm read back from a URDF document: the chain `hyperarm urdf`
//! writes (and hand-written ones of the same kinematics).
//!
//! The rules, checked at the zero pose:
//! - only `revolute` and `fixed` joints, one serial chain from the root
//!   link; the revolute joints, an even number, taken two by two as the
//!   universal joints;
//! - fixed joints before the first revolute joint place the base (with
//!   the first joint's origin); no rotation between consecutive revolute
//!   joints (no twist) and no offset within a universal joint;
//! - in the base frame, universal joint j (1-based in its segment) turns
//!   about +y (pitch) then +x (yaw) for odd j and +x then +y for even j;
//! - a segment starts at a universal joint without `<mimic>` (its active
//!   joint); every other joint of the segment mimics the active joint of
//!   the same kind with multiplier 1 and offset 0 (eq. 1);
//! - the link from one joint centre to the next runs along +z, all links
//!   of a segment equally long; the last link ends at the link
//!   `end_effector` (or the single leaf) reached by fixed joints along +z;
//! - the limits of a segment are, per kind, the intersection of those of
//!   its joints.
//!
//! A violation is an error naming the joint and the rule.

use crate::arm::HyperarmArm;
use crate::ffi;
use crate::status::{guard, CResult, Failure, HyperarmStatus};
use hyperarm::frame::{rot_x, rot_y, rot_z};
use hyperarm::nalgebra::{Matrix3, Vector3};
use hyperarm::{Arm, Frame, JointLimits, Segment};
use std::collections::HashMap;
use std::ffi::{c_char, CStr};

/// Tolerance of the geometric checks (rad; m relative to max(1, length)).
const TOL: f64 = 1e-9;

/// One `<joint>`.
struct Joint<'a> {
    name: &'a str,
    kind: &'a str,
    parent: &'a str,
    child: &'a str,
    origin: Frame,
    axis: Vector3<f64>,
    limit: [f64; 2],
    mimic: Option<(&'a str, f64, f64)>,
}

/// The document's source (a file name or "URDF text") for the messages.
struct Reader<'a> {
    source: &'a str,
}

impl<'a> Reader<'a> {
    fn fail(&self, msg: impl std::fmt::Display) -> Failure {
        Failure::new(HyperarmStatus::Urdf, format!("{}: {msg}", self.source))
    }

    fn numbers<const K: usize>(
        &self,
        text: Option<&str>,
        what: &str,
        default: [f64; K],
    ) -> CResult<[f64; K]> {
        let Some(text) = text else {
            return Ok(default);
        };
        let bad = || self.fail(format!("{what}: expected {K} finite numbers, got {text:?}"));
        let vals: Vec<f64> = text
            .split_whitespace()
            .map(|p| p.parse::<f64>().map_err(|_| bad()))
            .collect::<CResult<_>>()?;
        let arr: [f64; K] = vals.try_into().map_err(|_| bad())?;
        if arr.iter().any(|v| !v.is_finite()) {
            return Err(bad());
        }
        Ok(arr)
    }

    fn joint(&self, el: roxmltree::Node<'a, 'a>) -> CResult<Joint<'a>> {
        let name = el
            .attribute("name")
            .ok_or_else(|| self.fail("a <joint> has no name"))?;
        let what = format!("joint {name:?}");
        let kind = el
            .attribute("type")
            .ok_or_else(|| self.fail(format!("{what} has no type")))?;
        let child_el = |tag: &str| el.children().find(|c| c.has_tag_name(tag));
        let end = |tag: &str| {
            child_el(tag)
                .and_then(|c| c.attribute("link"))
                .ok_or_else(|| self.fail(format!("{what} has no <{tag} link=...>")))
        };
        let (parent, child) = (end("parent")?, end("child")?);
        let o = child_el("origin");
        let xyz = self.numbers(
            o.and_then(|o| o.attribute("xyz")),
            &format!("{what} <origin xyz>"),
            [0.0; 3],
        )?;
        let rpy = self.numbers(
            o.and_then(|o| o.attribute("rpy")),
            &format!("{what} <origin rpy>"),
            [0.0; 3],
        )?;
        let origin = Frame::new(rpy_rotation(rpy), Vector3::from(xyz));
        let mut j = Joint {
            name,
            kind,
            parent,
            child,
            origin,
            axis: Vector3::x(),
            limit: [0.0; 2],
            mimic: None,
        };
        if kind == "revolute" {
            self.revolute(el, &what, &mut j)?;
        }
        Ok(j)
    }

    fn revolute(&self, el: roxmltree::Node<'a, 'a>, what: &str, j: &mut Joint<'a>) -> CResult<()> {
        let child_el = |tag: &str| el.children().find(|c| c.has_tag_name(tag));
        let axis = self.numbers(
            child_el("axis").and_then(|a| a.attribute("xyz")),
            &format!("{what} <axis xyz>"),
            [1.0, 0.0, 0.0],
        )?;
        let axis = Vector3::from(axis);
        if axis.norm() < 1e-12 {
            return Err(self.fail(format!("{what}: <axis xyz> is the zero vector")));
        }
        j.axis = axis.normalize();
        let lim = child_el("limit").ok_or_else(|| {
            self.fail(format!("{what} is revolute but has no <limit lower upper>"))
        })?;
        for (k, attr) in ["lower", "upper"].into_iter().enumerate() {
            let text = lim
                .attribute(attr)
                .ok_or_else(|| self.fail(format!("{what}: <limit> needs {attr} (rad)")))?;
            j.limit[k] =
                self.numbers::<1>(Some(text), &format!("{what} <limit {attr}>"), [0.0])?[0];
        }
        if j.limit[0] > j.limit[1] {
            return Err(self.fail(format!(
                "{what}: <limit> lower {} is above upper {} (rad)",
                j.limit[0], j.limit[1]
            )));
        }
        if let Some(m) = child_el("mimic") {
            let target = m
                .attribute("joint")
                .ok_or_else(|| self.fail(format!("{what}: <mimic> has no joint")))?;
            let mult = self.numbers::<1>(
                m.attribute("multiplier"),
                &format!("{what} <mimic multiplier>"),
                [1.0],
            )?[0];
            let off = self.numbers::<1>(
                m.attribute("offset"),
                &format!("{what} <mimic offset>"),
                [0.0],
            )?[0];
            j.mimic = Some((target, mult, off));
        }
        Ok(())
    }
}

/// URDF's `rpy`: `Rz(yaw) Ry(pitch) Rx(roll)`.
fn rpy_rotation([roll, pitch, yaw]: [f64; 3]) -> Matrix3<f64> {
    if roll == 0.0 && pitch == 0.0 && yaw == 0.0 {
        return Matrix3::identity();
    }
    rot_z(yaw) * rot_y(pitch) * rot_x(roll)
}

/// The joints of the chain in order from the root link, and the joints
/// after the last revolute one up to the end link.
struct Chain<'a> {
    joints: Vec<Joint<'a>>,
    /// Index in `joints` of every revolute joint.
    revolute: Vec<usize>,
}

impl<'a> Reader<'a> {
    fn chain(&self, doc: &'a roxmltree::Document<'a>) -> CResult<Chain<'a>> {
        let root = doc.root_element();
        if !root.has_tag_name("robot") {
            return Err(self.fail(format!(
                "root element is <{}>, a URDF has <robot>",
                root.tag_name().name()
            )));
        }
        let links: Vec<&str> = root
            .children()
            .filter(|c| c.has_tag_name("link"))
            .map(|c| {
                c.attribute("name")
                    .ok_or_else(|| self.fail("a <link> has no name"))
            })
            .collect::<CResult<_>>()?;
        let mut by_parent: HashMap<&str, Vec<Joint<'a>>> = HashMap::new();
        let mut children = std::collections::HashSet::new();
        for el in root.children().filter(|c| c.has_tag_name("joint")) {
            let j = self.joint(el)?;
            if !matches!(j.kind, "revolute" | "fixed") {
                return Err(self.fail(format!(
                    "joint {:?} is {}: a hyperarm URDF has only revolute joints (one per \
                     universal-joint axis) and fixed joints",
                    j.name, j.kind
                )));
            }
            for l in [j.parent, j.child] {
                if !links.contains(&l) {
                    return Err(self.fail(format!("joint {:?}: link {l:?} is not defined", j.name)));
                }
            }
            if !children.insert(j.child) {
                return Err(self.fail(format!("link {:?} is the child of two joints", j.child)));
            }
            by_parent.entry(j.parent).or_default().push(j);
        }
        let roots: Vec<&str> = links
            .iter()
            .copied()
            .filter(|l| !children.contains(l))
            .collect();
        let [root_link] = roots[..] else {
            return Err(self.fail(format!(
                "has {} root links {roots:?}: a hyperarm URDF is one serial chain",
                roots.len()
            )));
        };
        self.walk(root_link, by_parent, links.len())
    }

    fn walk(
        &self,
        root: &'a str,
        mut by_parent: HashMap<&'a str, Vec<Joint<'a>>>,
        links: usize,
    ) -> CResult<Chain<'a>> {
        let mut joints = Vec::new();
        let mut link = root;
        while let Some(mut next) = by_parent.remove(link) {
            if next.len() > 1 {
                let names: Vec<&str> = next.iter().map(|j| j.name).collect();
                return Err(self.fail(format!(
                    "link {link:?} has {} child joints {names:?}: a hyperarm URDF is one serial chain",
                    next.len()
                )));
            }
            let Some(j) = next.pop() else { break };
            link = j.child;
            joints.push(j);
        }
        if joints.len() + 1 != links {
            return Err(self.fail("the joints do not connect every link in one chain"));
        }
        let revolute: Vec<usize> = (0..joints.len())
            .filter(|&k| joints[k].kind == "revolute")
            .collect();
        if revolute.is_empty() {
            return Err(self.fail("has no revolute joint"));
        }
        if !revolute.len().is_multiple_of(2) {
            return Err(self.fail(format!(
                "has {} revolute joints: a universal joint has two axes, so a hyperarm URDF \
                 has an even number of them",
                revolute.len()
            )));
        }
        Ok(Chain { joints, revolute })
    }
}

/// The product of the origins of `joints`.
fn product(joints: &[Joint<'_>]) -> Frame {
    joints
        .iter()
        .fold(Frame::identity(), |t, j| t.compose(&j.origin))
}

fn close(a: &Vector3<f64>, b: &Vector3<f64>, scale: f64) -> bool {
    (a - b).amax() <= TOL * scale.max(1.0)
}

/// The segments read so far and the one being read.
struct Segments<'a> {
    done: Vec<Segment>,
    /// The active joint names (pitch, yaw) and the current segment.
    active: [&'a str; 2],
    current: Option<Segment>,
}

impl<'a> Reader<'a> {
    /// Checks universal joint `j` (0-based in its segment) of axes `a` then
    /// `b`, `gap` from `a`'s frame to `b`'s, the active joints of its
    /// segment being `active` (pitch, yaw).
    fn pair(
        &self,
        j: usize,
        a: &Joint<'a>,
        b: &Joint<'a>,
        gap: &Frame,
        active: [&str; 2],
    ) -> CResult<()> {
        let (pitch, yaw) = (Vector3::y(), Vector3::x());
        let want = if j.is_multiple_of(2) {
            [pitch, yaw]
        } else {
            [yaw, pitch]
        };
        let kinds = if j.is_multiple_of(2) {
            ["pitch", "yaw"]
        } else {
            ["yaw", "pitch"]
        };
        if (gap.rotation - Matrix3::identity()).amax() > TOL || gap.translation.amax() > TOL {
            return Err(self.fail(format!(
                "joints {:?} and {:?} are one universal joint: the second must have the first's \
                 frame (no offset, no rotation)",
                a.name, b.name
            )));
        }
        for (k, jt) in [a, b].into_iter().enumerate() {
            if !close(&jt.axis, &want[k], 1.0) {
                return Err(self.fail(format!(
                    "joint {:?} turns about ({:.6}, {:.6}, {:.6}): axis {} of universal joint {} of \
                     its segment turns about +{} ({}) in the base frame",
                    jt.name, jt.axis[0], jt.axis[1], jt.axis[2], k + 1, j + 1,
                    if kinds[k] == "pitch" { "y" } else { "x" }, kinds[k]
                )));
            }
        }
        match (a.mimic, b.mimic) {
            (None, None) if j == 0 => Ok(()),
            (Some(_), Some(_)) if j > 0 => {
                for (jt, k) in [(a, kinds[0]), (b, kinds[1])] {
                    let want = active[usize::from(k == "yaw")];
                    if jt.mimic != Some((want, 1.0, 0.0)) {
                        return Err(self.fail(format!(
                            "joint {:?} must mimic {want:?}, the active {k} joint of its segment, \
                             with multiplier 1 and offset 0 (eq. 1)",
                            jt.name
                        )));
                    }
                }
                Ok(())
            }
            _ => Err(self.fail(format!(
                "joints {:?} and {:?}: a universal joint is either its segment's active joint (no \
                 <mimic>, the first of the arm among them) or follows it on both axes (eq. 1)",
                a.name, b.name
            ))),
        }
    }
}

impl<'a> Segments<'a> {
    fn link(&mut self, r: &Reader<'_>, after: &str, length: f64) -> CResult<()> {
        let s = self.current.as_mut().ok_or_else(|| r.fail("no segment"))?;
        if s.link_length.is_nan() {
            s.link_length = length;
        } else if (s.link_length - length).abs() > TOL * length.max(1.0) {
            return Err(r.fail(format!(
                "the link after joint {after:?} is {length} m long, the segment's others \
                 {} m: all links of a segment are equally long",
                s.link_length
            )));
        }
        Ok(())
    }
}

/// The link length of a joint-to-joint transform: `(0, 0, L)`, `L > 0`, no
/// rotation.
fn link_length(r: &Reader<'_>, t: &Frame, after: &str) -> CResult<f64> {
    let l = t.translation[2];
    let straight = (t.rotation - Matrix3::identity()).amax() <= TOL
        && t.translation[0].abs() <= TOL * l.abs().max(1.0)
        && t.translation[1].abs() <= TOL * l.abs().max(1.0);
    if !straight || l <= 0.0 {
        return Err(r.fail(format!(
            "the link after joint {after:?} goes to ({}, {}, {}) m with a rotation: a link runs \
             along +z of its joint, without twist",
            t.translation[0], t.translation[1], t.translation[2]
        )));
    }
    Ok(l)
}

/// Reads an arm from a URDF document; `source` names it in the messages.
///
/// # Errors
/// A failure with status `HYPERARM_STATUS_URDF` whose message starts with
/// `source` and names the joint and the rule.
pub(crate) fn arm_from_urdf(text: &str, source: &str) -> CResult<Arm> {
    let r = Reader { source };
    let doc = roxmltree::Document::parse(text)
        .map_err(|e| r.fail(format!("not well-formed XML ({e})")))?;
    let chain = r.chain(&doc)?;
    let (js, rev) = (&chain.joints, &chain.revolute);
    let base = product(&js[..rev[0]]).compose(&js[rev[0]].origin);
    let mut segs = Segments {
        done: Vec::new(),
        active: ["", ""],
        current: None,
    };
    let mut j_in_seg = 0;
    for p in 0..rev.len() / 2 {
        let (ia, ib) = (rev[2 * p], rev[2 * p + 1]);
        let (a, b) = (&js[ia], &js[ib]);
        if p > 0 {
            let t = product(&js[rev[2 * p - 1] + 1..ia]).compose(&a.origin);
            let l = link_length(&r, &t, js[rev[2 * p - 1]].name)?;
            segs.link(&r, js[rev[2 * p - 1]].name, l)?;
        }
        let gap = product(&js[ia + 1..ib]).compose(&b.origin);
        let starts = p == 0 || (a.mimic.is_none() && b.mimic.is_none());
        let j = if starts { 0 } else { j_in_seg + 1 };
        r.pair(j, a, b, &gap, segs.active)?;
        j_in_seg = j;
        if starts {
            segs.done.extend(segs.current.take());
            segs.active = [a.name, b.name];
            segs.current = Some(Segment {
                subsegments: 0,
                link_length: f64::NAN,
                limits: JointLimits::symmetric(f64::INFINITY),
            });
        }
        let s = segs.current.as_mut().ok_or_else(|| r.fail("no segment"))?;
        s.subsegments += 1;
        let kinds = if j_in_seg.is_multiple_of(2) {
            [0, 1]
        } else {
            [1, 0]
        };
        for (jt, k) in [(a, kinds[0]), (b, kinds[1])] {
            s.limits.lower[k] = s.limits.lower[k].max(jt.limit[0]);
            s.limits.upper[k] = s.limits.upper[k].min(jt.limit[1]);
        }
    }
    let last = rev[rev.len() - 1];
    let end = &js[last + 1..];
    if end.is_empty() {
        return Err(r.fail(format!(
            "cannot find the end of the last link after joint {:?}: add a fixed joint to a link \
             named 'end_effector' at the end of the last link",
            js[last].name
        )));
    }
    let l = link_length(&r, &product(end), js[last].name)?;
    segs.link(&r, js[last].name, l)?;
    segs.done.extend(segs.current.take());
    Arm::new(segs.done, base).map_err(|e| r.fail(e))
}

/// A NUL-terminated UTF-8 string argument.
///
/// # Safety
/// `p` is NULL or a NUL-terminated string.
unsafe fn text_arg<'a>(p: *const c_char, name: &str) -> CResult<&'a str> {
    if p.is_null() {
        return Err(Failure::null(name));
    }
    // SAFETY: as the function's contract.
    unsafe { CStr::from_ptr(p) }.to_str().map_err(|e| {
        Failure::invalid(
            name,
            format!("bytes that are not UTF-8 ({e})"),
            "UTF-8 text",
        )
    })
}

/// Reads an arm from the URDF file at `path` (the file `hyperarm urdf`
/// writes, or one of the same kinematics, rules in docs/c-api.md): its
/// segments, link lengths, joint limits and base pose. Stores a new handle
/// in `*out`.
///
/// # Errors
/// `HYPERARM_STATUS_IO` for a file that cannot be read;
/// `HYPERARM_STATUS_URDF` for a document that is not well-formed or not a
/// hyperarm chain, the message starting with `path` and naming the joint
/// and the rule; `HYPERARM_STATUS_NULL_POINTER`.
///
/// # Safety
/// `path` is a NUL-terminated UTF-8 string; `out` points to a writable
/// pointer.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_arm_from_urdf_file(
    path: *const c_char,
    out: *mut *mut HyperarmArm,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: as the function's contract.
        let path = unsafe { text_arg(path, "path") }?;
        let text = std::fs::read_to_string(path)
            .map_err(|e| Failure::new(HyperarmStatus::Io, format!("{path}: cannot read ({e})")))?;
        let arm = arm_from_urdf(&text, path)?;
        // SAFETY: as the function's contract.
        unsafe { ffi::give(out, HyperarmArm { arm }, "out") }
    })
}

/// `hyperarm_arm_from_urdf_file` from the document's text (NUL-terminated
/// UTF-8); the messages start with "URDF text".
///
/// # Safety
/// `text` is a NUL-terminated string; `out` points to a writable pointer.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_arm_from_urdf_text(
    text: *const c_char,
    out: *mut *mut HyperarmArm,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: as the function's contract.
        let text = unsafe { text_arg(text, "text") }?;
        let arm = arm_from_urdf(text, "URDF text")?;
        // SAFETY: as the function's contract.
        unsafe { ffi::give(out, HyperarmArm { arm }, "out") }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A universal joint: two revolute joints from `parent`, the first at
    /// `z` along the parent link, pitch then yaw (`odd`) or yaw then pitch.
    fn joint_pair(s: usize, j: usize, parent: &str, z: f64, limits: [f64; 2]) -> (String, String) {
        let (kinds, axes) = if j % 2 == 1 {
            (["pitch", "yaw"], ["0 1 0", "1 0 0"])
        } else {
            (["yaw", "pitch"], ["1 0 0", "0 1 0"])
        };
        let (cross, link) = (format!("s{s}_j{j}_cross"), format!("s{s}_link{j}"));
        let mut text = String::new();
        for (k, (kind, child)) in kinds.iter().zip([&cross, &link]).enumerate() {
            let from = if k == 0 {
                parent.to_string()
            } else {
                cross.clone()
            };
            let mimic = if j > 1 {
                format!("<mimic joint=\"s{s}_j1_{kind}\" multiplier=\"1\" offset=\"0\"/>")
            } else {
                String::new()
            };
            let lim = if *kind == "pitch" {
                limits[0]
            } else {
                limits[1]
            };
            text += &format!(
                "<joint name=\"s{s}_j{j}_{kind}\" type=\"revolute\"><parent link=\"{from}\"/>\
                 <child link=\"{child}\"/><origin xyz=\"0 0 {}\"/><axis xyz=\"{}\"/>\
                 <limit lower=\"{}\" upper=\"{lim}\"/>{mimic}</joint><link name=\"{child}\"/>",
                if k == 0 { z } else { 0.0 },
                axes[k],
                -lim
            );
        }
        (text, link)
    }

    /// Segments of (n, L, [pitch limit, yaw limit]) on a base at `base`.
    fn urdf(segments: &[(usize, f64, [f64; 2])], base: &str) -> String {
        let mut text = format!(
            "<robot name=\"t\"><link name=\"base_link\"/><joint name=\"base_joint\" type=\"fixed\">\
             <parent link=\"base_link\"/><child link=\"base\"/><origin {base}/></joint><link name=\"base\"/>"
        );
        let (mut parent, mut z) = ("base".to_string(), 0.0);
        for (i, &(n, l, lim)) in segments.iter().enumerate() {
            for j in 1..=n {
                let (t, link) = joint_pair(i + 1, j, &parent, z, lim);
                text += &t;
                parent = link;
                z = l;
            }
        }
        text += &format!(
            "<joint name=\"end_effector_joint\" type=\"fixed\"><parent link=\"{parent}\"/>\
             <child link=\"end_effector\"/><origin xyz=\"0 0 {z}\"/></joint>\
             <link name=\"end_effector\"/></robot>"
        );
        text
    }

    #[test]
    fn a_hyperarm_chain_reads_back_as_its_arm() {
        let segs = [(3, 0.07, [0.2, 0.25]), (2, 0.05, [0.3, 0.1])];
        let arm = arm_from_urdf(
            &urdf(&segs, "xyz=\"0.1 -0.2 0.3\" rpy=\"0 0 0.5\""),
            "t.urdf",
        )
        .unwrap_or_else(|e| panic!("{}", e.message));
        assert_eq!(arm.segment_count(), 2);
        for (s, &(n, l, lim)) in arm.segments().iter().zip(&segs) {
            assert_eq!((s.subsegments, s.link_length), (n, l));
            assert_eq!(s.limits.upper, lim);
            assert_eq!(s.limits.lower, [-lim[0], -lim[1]]);
        }
        let b = arm.base();
        assert_eq!(b.translation, Vector3::new(0.1, -0.2, 0.3));
        assert!((b.rotation - rot_z(0.5)).amax() < 1e-15);
    }

    #[test]
    fn what_is_not_a_hyperarm_chain_is_refused_by_rule() {
        let good = urdf(&[(2, 0.1, [0.2, 0.2])], "xyz=\"0 0 0\"");
        let cases = [
            (
                good.replace(
                    "<origin xyz=\"0 0 0.1\"/><axis xyz=\"1 0 0\"/>",
                    "<origin xyz=\"0 0 0.2\"/><axis xyz=\"1 0 0\"/>",
                ),
                "all links of a segment are equally long",
            ),
            (
                good.replace(
                    "<child link=\"s1_link2\"/><origin xyz=\"0 0 0\"",
                    "<child link=\"s1_link2\"/><origin xyz=\"0.01 0 0\"",
                ),
                "one universal joint",
            ),
            (
                good.replace(
                    "<link name=\"end_effector\"/>",
                    "<link name=\"end_effector\"/><link name=\"loose\"/>",
                ),
                "root links",
            ),
            (
                good.replace(
                    " type=\"fixed\"><parent link=\"s1_link2\"",
                    " type=\"fixed\"><parent link=\"s1_link1\"",
                ),
                "child joints",
            ),
        ];
        for (text, says) in cases {
            assert_ne!(text, good, "{says}: the edit changed nothing");
            let e = arm_from_urdf(&text, "t.urdf").expect_err(says);
            assert_eq!(e.status, HyperarmStatus::Urdf);
            assert!(
                e.message.starts_with("t.urdf: ") && e.message.contains(says),
                "{says}: {}",
                e.message
            );
        }
    }
}
