//! A robot from a URDF: any serial arm whose chain from a base link to a tip
//! link holds exactly six revolute or continuous joints.
//!
//! URDF composes, from a parent link frame P to its child link frame L,
//! L = P · O · R(u, q): the joint's `<origin>` O (xyz, then rpy as
//! Rz(yaw) Ry(pitch) Rx(roll)) and a rotation by the joint position q about
//! its unit `<axis>` u. The reader brings the chain to the form of
//! [`crate::Kinematics::Placements`], F_{i+1} = F_i Rz(θ_i) M_i, by turning each joint
//! frame with a constant rotation A_i that takes z onto u_i (the identity
//! when u_i = z): with P̂_i the placement of joint i's frame in link i−1
//! (the origins of any fixed joints between them folded in) and T_tip that of
//! the tip link in link 6,
//!
//! F_1 = P̂_1 A_1,   M_i = A_iᵀ P̂_{i+1} A_{i+1} (i < 6),   M_6 = A_6ᵀ T_tip,
//!
//! and θ_i is the URDF joint position (R(u, θ) = A Rz(θ) Aᵀ). F_7 is the tip
//! link's frame and the payload sits there.
//!
//! Bodies: link i carries everything rigidly attached to it: the links after
//! fixed joints, mid-chain or in side branches, and side branches behind
//! movable joints too, locked at their zero position. Their inertials (each
//! `<inertial>` frame with its full tensor, turned into the link frame) are
//! lumped by the parallel-axis theorem into one mass, centre of mass and
//! centroidal inertia, then expressed as the report's ρ_i (from O_i, in
//! F_{i+1}) and I_i (in F_{i+1} axes). Links attached to the base link stay
//! with the base, which does not move; links outside the base link's
//! subtree are ignored.
//!
//! Limits: `lower`/`upper` of a revolute joint are its range (an infinite
//! bound becomes ±[`CONTINUOUS_RANGE`]); a `continuous` joint gets
//! ±[`CONTINUOUS_RANGE`]; `velocity` is the speed limit, and 0, absent or
//! infinite means no limit (+∞). `effort` is not read.
//!
//! A link whose body has no `<inertial>` element at all loads for kinematics;
//! [`Robot::check_dynamics`] then names it. Anything else m16ib cannot use
//! gives [`Error::Urdf`] naming the link or joint and the problem: malformed
//! XML, an unknown base or tip link, no path between them, a chain of other
//! than six revolute/continuous joints, a prismatic (planar, floating,
//! spherical) joint in the chain, a non-finite number, a zero axis, a
//! negative mass, a revolute joint without lower < upper, a mass above
//! [`MAX_MASS`], an offset beyond [`MAX_LENGTH`], an inertia entry beyond
//! [`MAX_INERTIA`]. The XML itself is first checked, and cut down to the links and joints, by [`crate::io::xml_scan`]
//! (depth, size, characters, number lists).

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Rotation3, Translation3, Vector3};
use urdf_rs::JointType;

use crate::io::input::{read_bounded, MAX_URDF_BYTES};
use crate::io::xml_scan::scan_urdf_xml;
use crate::math::consts::{CONTINUOUS_RANGE, G, MAX_INERTIA, MAX_LENGTH, MAX_MASS, NJ};
use crate::math::error::{Error, Number, Result};
use crate::math::pose::Pose;
use crate::model::inertia::{lump, Inertial, Payload};
use crate::model::robot::{JointLimits, Names, Robot};

impl Robot {
    /// The robot described by the URDF text `xml`, from `base_link` (default:
    /// the file's root link) to `tip_link` (default: the leaf behind the most
    /// revolute/continuous joints; of several, `tool0`, else an error), carrying `payload`
    /// at the tip link's frame. Gravity is 9.81 m/s² along −z of the base link.
    ///
    /// ```
    /// use m16ib_core::{Payload, Robot};
    /// let xml = m16ib_core::io::urdf_export::to_urdf_string(&Robot::m16ib(0.0));
    /// let robot = Robot::from_urdf_str(&xml, None, None, Payload::point(2.0).unwrap()).unwrap();
    /// assert_eq!(robot.names().tip, "tool0");
    /// assert!((robot.total_mass() - 111.0).abs() < 1e-12);
    /// ```
    pub fn from_urdf_str(
        xml: &str,
        base_link: Option<&str>,
        tip_link: Option<&str>,
        payload: Payload,
    ) -> Result<Robot> {
        load(xml, base_link, tip_link, payload, None)
    }

    /// [`Robot::from_urdf_str`] of the file at `path`; errors name the file.
    pub fn from_urdf_file(
        path: impl AsRef<Path>,
        base_link: Option<&str>,
        tip_link: Option<&str>,
        payload: Payload,
    ) -> Result<Robot> {
        let path = path.as_ref();
        let file = Some(path.to_path_buf());
        let xml = read_bounded(path, MAX_URDF_BYTES).map_err(|e| match e {
            Error::Io { path, source, .. } => Error::Io { action: "read the URDF", path, source },
            Error::Parse { line, reason, .. } => {
                Error::Urdf { file: file.clone(), element: "XML".into(), problem: format!("line {line}: {reason}") }
            }
            Error::FileTooLarge { limit, .. } => Error::Urdf {
                file: file.clone(),
                element: "file".into(),
                problem: format!("larger than the {} accepted for a URDF", crate::math::error::bytes(limit)),
            },
            other => other,
        })?;
        load(&xml, base_link, tip_link, payload, file)
    }
}

/// The rigid transform of an `<origin>`: translation xyz, rotation Rz(y) Ry(p) Rx(r).
fn origin_pose(o: &urdf_rs::Pose) -> Pose {
    Pose::from_parts(
        Translation3::from(Vector3::from(o.xyz.0)),
        Rotation3::from_euler_angles(o.rpy[0], o.rpy[1], o.rpy[2]),
    )
}

/// A rotation A with A z = u (u a unit vector); the identity for u = z.
fn align_z(u: &Vector3<f64>) -> Rotation3<f64> {
    Rotation3::rotation_between(&Vector3::z(), u).unwrap_or_else(|| {
        // u = −z: half a turn about x.
        Rotation3::from_matrix_unchecked(Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0))
    })
}

fn rotation_pose(r: Rotation3<f64>) -> Pose {
    Pose::from_parts(Translation3::identity(), r)
}

/// The parsed file, indexed as a tree: links by name, the joint above each
/// link, the joints below it. Errors name the file.
struct Reader<'a> {
    file: Option<PathBuf>,
    urdf: &'a urdf_rs::Robot,
    link_index: HashMap<&'a str, usize>,
    parent_joint: HashMap<&'a str, usize>,
    child_joints: HashMap<&'a str, Vec<usize>>,
}

/// Where every link below the base sits: (link index, the body it belongs
/// to — 0 the base, k link k — and its placement in that body's link
/// frame), with the frames P̂_k and unit axes u_k of the six joints.
struct Placed {
    links: Vec<(usize, usize, Pose)>,
    joint_frame: [Pose; NJ],
    axis: [Vector3<f64>; NJ],
    tip: Pose,
}

impl<'a> Reader<'a> {
    fn err(&self, element: impl Into<String>, problem: impl Into<String>) -> Error {
        Error::Urdf { file: self.file.clone(), element: element.into(), problem: problem.into() }
    }

    fn joint_err(&self, j: usize, problem: impl Into<String>) -> Error {
        self.err(format!("joint '{}'", self.urdf.joints[j].name), problem)
    }

    /// Phase 1: index the tree. Refuses a link defined twice, a joint naming
    /// an undefined link, a link with two parents.
    fn index(urdf: &'a urdf_rs::Robot, file: Option<PathBuf>) -> Result<Reader<'a>> {
        let mut r = Reader {
            file,
            urdf,
            link_index: HashMap::new(),
            parent_joint: HashMap::new(),
            child_joints: HashMap::new(),
        };
        for (k, link) in urdf.links.iter().enumerate() {
            if r.link_index.insert(link.name.as_str(), k).is_some() {
                return Err(r.err(format!("link '{}'", link.name), "is defined twice"));
            }
        }
        for (j, joint) in urdf.joints.iter().enumerate() {
            for (role, name) in [("parent", &joint.parent.link), ("child", &joint.child.link)] {
                if !r.link_index.contains_key(name.as_str()) {
                    return Err(r.joint_err(j, format!("its {role} link '{name}' is not defined")));
                }
            }
            if let Some(&other) = r.parent_joint.get(joint.child.link.as_str()) {
                return Err(r.err(
                    format!("link '{}'", joint.child.link),
                    format!(
                        "is the child of two joints, '{}' and '{}': a URDF must be a tree",
                        urdf.joints[other].name, joint.name
                    ),
                ));
            }
            r.parent_joint.insert(joint.child.link.as_str(), j);
            r.child_joints.entry(joint.parent.link.as_str()).or_default().push(j);
        }
        Ok(r)
    }

    /// Every number of the file that m16ib reads must be finite, masses ≥ 0, axes non-zero.
    fn check_numbers(&self) -> Result<()> {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        for (j, joint) in self.urdf.joints.iter().enumerate() {
            if !finite(&joint.origin.xyz.0) || !finite(&joint.origin.rpy.0) {
                return Err(self.joint_err(
                    j,
                    format!("<origin> xyz {:?} rpy {:?} must be finite", joint.origin.xyz.0, joint.origin.rpy.0),
                ));
            }
            if joint.joint_type != JointType::Fixed {
                let u = Vector3::from(joint.axis.xyz.0);
                if !finite(u.as_slice()) || u.norm() == 0.0 {
                    return Err(self.joint_err(j, format!("<axis> {:?} must be finite and non-zero", u.as_slice())));
                }
            }
            if joint.origin.xyz.0.iter().any(|x| x.abs() > MAX_LENGTH) {
                return Err(self.joint_err(
                    j,
                    format!(
                        "<origin> xyz {:?}: each offset must lie within ±{} m",
                        joint.origin.xyz.0,
                        Number(MAX_LENGTH)
                    ),
                ));
            }
            let l = &joint.limit;
            if [l.lower, l.upper, l.velocity].iter().any(|x| x.is_nan()) || l.velocity < 0.0 {
                return Err(self.joint_err(
                    j,
                    format!(
                        "<limit> lower {} upper {} velocity {}: must be numbers, velocity ≥ 0",
                        l.lower, l.upper, l.velocity
                    ),
                ));
            }
        }
        for link in &self.urdf.links {
            let i = &link.inertial;
            let t = &i.inertia;
            let numbers = [i.mass.value, t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz];
            if !finite(&i.origin.xyz.0) || !finite(&i.origin.rpy.0) || !finite(&numbers) {
                return Err(self.err(
                    format!("link '{}'", link.name),
                    format!(
                        "<inertial> must be finite: origin xyz {:?} rpy {:?}, mass {}, inertia {:?}",
                        i.origin.xyz.0,
                        i.origin.rpy.0,
                        i.mass.value,
                        &numbers[1..]
                    ),
                ));
            }
            if i.mass.value < 0.0 {
                return Err(self.err(format!("link '{}'", link.name), format!("mass {} kg is negative", i.mass.value)));
            }
            let bounds = [
                (i.mass.value > MAX_MASS, format!("mass {} kg is above {} kg", Number(i.mass.value), Number(MAX_MASS))),
                (
                    i.origin.xyz.0.iter().any(|x| x.abs() > MAX_LENGTH),
                    format!("<inertial> origin {:?} lies beyond ±{} m", i.origin.xyz.0, Number(MAX_LENGTH)),
                ),
                (
                    numbers[1..].iter().any(|x| x.abs() > MAX_INERTIA),
                    format!("an <inertia> entry of {:?} lies beyond ±{} kg·m²", &numbers[1..], Number(MAX_INERTIA)),
                ),
            ];
            if let Some((_, problem)) = bounds.into_iter().find(|(out, _)| *out) {
                return Err(self.err(format!("link '{}'", link.name), problem));
            }
        }
        Ok(())
    }

    /// The link `name` given for `role` ("base", "tip"), or an error listing the file's links.
    fn find(&self, role: &str, name: &str) -> Result<String> {
        if self.link_index.contains_key(name) {
            Ok(name.to_string())
        } else {
            let all = quoted(&self.urdf.links.iter().map(|l| l.name.as_str()).collect::<Vec<_>>());
            Err(self.err(format!("{role} link '{name}'"), format!("not found; the file's links are {all}")))
        }
    }

    /// Phase 2a: the base link, given or the file's one root link.
    fn pick_base(&self, base_link: Option<&str>) -> Result<String> {
        if let Some(name) = base_link {
            return self.find("base", name);
        }
        let roots: Vec<&str> =
            self.urdf.links.iter().map(|l| l.name.as_str()).filter(|n| !self.parent_joint.contains_key(n)).collect();
        match roots.as_slice() {
            [one] => Ok(one.to_string()),
            [] => Err(self.err("chain", "no root link (every link is some joint's child): give the base link")),
            many => Err(self.err("chain", format!("several root links ({}): give the base link", quoted(many)))),
        }
    }

    fn is_movable(&self, j: usize) -> bool {
        matches!(self.urdf.joints[j].joint_type, JointType::Revolute | JointType::Continuous)
    }

    /// The joints from `base` down to `tip`, in order; `None` when `tip` is not below `base`.
    fn path(&self, base: &str, tip: &str) -> Result<Option<Vec<usize>>> {
        let mut joints = Vec::new();
        let mut link = tip;
        while link != base {
            let Some(&j) = self.parent_joint.get(link) else { return Ok(None) };
            if joints.len() > self.urdf.joints.len() {
                return Err(self.err(format!("link '{tip}'"), "its chain of parents forms a loop"));
            }
            joints.push(j);
            link = self.urdf.joints[j].parent.link.as_str();
        }
        joints.reverse();
        Ok(Some(joints))
    }

    /// Phase 2b: the tip link, given or the leaf below `base` behind the most
    /// movable joints (of several, ROS-Industrial's `tool0`, else an error).
    fn pick_tip(&self, base: &str, tip_link: Option<&str>) -> Result<String> {
        if let Some(name) = tip_link {
            return self.find("tip", name);
        }
        let mut best: (usize, Vec<&str>) = (0, Vec::new());
        for link in &self.urdf.links {
            let name = link.name.as_str();
            if self.child_joints.contains_key(name) {
                continue;
            }
            if let Some(p) = self.path(base, name)? {
                let n = p.iter().filter(|&&j| self.is_movable(j)).count();
                if n > best.0 || best.1.is_empty() {
                    best = (n, vec![name]);
                } else if n == best.0 {
                    best.1.push(name);
                }
            }
        }
        match best.1.as_slice() {
            [one] => Ok(one.to_string()),
            // ROS-Industrial's tool flange frame (REP 199) wins a tie.
            many if many.contains(&"tool0") => Ok("tool0".to_string()),
            many => Err(self.err(
                "chain",
                format!(
                    "several links could be the tip ({}, each behind {} joints): give the tip link",
                    quoted(many),
                    best.0
                ),
            )),
        }
    }

    /// Phase 3: walk the chain from `base` to `tip`: its six revolute or
    /// continuous joints (fixed ones are folded in; any other kind is refused).
    fn movable_joints(&self, base: &str, tip: &str) -> Result<Vec<usize>> {
        let chain = self.path(base, tip)?.ok_or_else(|| {
            self.err(
                "chain",
                format!("no path from the base link '{base}' to the tip link '{tip}': '{tip}' is not below '{base}'"),
            )
        })?;
        let mut movable = Vec::with_capacity(NJ);
        for &j in &chain {
            match self.urdf.joints[j].joint_type {
                JointType::Revolute | JointType::Continuous => movable.push(j),
                JointType::Fixed => {}
                ref other => {
                    return Err(self.joint_err(
                        j,
                        format!(
                            "is {}: m16ib's chain takes revolute and continuous joints (and fixed ones, folded in)",
                            format!("{other:?}").to_lowercase()
                        ),
                    ))
                }
            }
        }
        if movable.len() != NJ {
            let names =
                movable.iter().map(|&j| format!("'{}'", self.urdf.joints[j].name)).collect::<Vec<_>>().join(", ");
            return Err(self.err(
                "chain",
                format!(
                    "the chain from '{base}' to '{tip}' has {} revolute or continuous joints ({}); m16ib needs exactly {NJ}",
                    movable.len(),
                    if names.is_empty() { "none".to_string() } else { names }
                ),
            ));
        }
        Ok(movable)
    }

    /// Phase 4a: place every link below `base` in the frame of the body it
    /// belongs to (side joints locked at 0), and find the joint frames and axes.
    fn place(&self, base: &str, tip: &str, movable: &[usize]) -> Placed {
        let number: HashMap<usize, usize> = movable.iter().enumerate().map(|(k, &j)| (j, k + 1)).collect();
        let mut placed = Placed {
            links: Vec::new(),
            joint_frame: [Pose::identity(); NJ],
            axis: [Vector3::z(); NJ],
            tip: Pose::identity(),
        };
        let mut stack = vec![(self.link_index[base], 0usize, Pose::identity())];
        while let Some((link, body, t)) = stack.pop() {
            placed.links.push((link, body, t));
            for &j in self.child_joints.get(self.urdf.links[link].name.as_str()).map_or(&[][..], |v| v.as_slice()) {
                let joint = &self.urdf.joints[j];
                let t_joint = t * origin_pose(&joint.origin);
                let child = self.link_index[joint.child.link.as_str()];
                match number.get(&j) {
                    Some(&k) => {
                        placed.joint_frame[k - 1] = t_joint;
                        placed.axis[k - 1] = Vector3::from(joint.axis.xyz.0).normalize();
                        stack.push((child, k, Pose::identity()));
                    }
                    None => stack.push((child, body, t_joint)),
                }
            }
        }
        placed.tip =
            placed.links.iter().find(|p| self.urdf.links[p.0].name == tip).map_or_else(Pose::identity, |p| p.2);
        placed
    }

    /// Phase 5: lump the inertials of each body's links (in link k's frame),
    /// then ρ_k and I_k in F_{k+1} = L_k G_k; also the links of bodies
    /// without any `<inertial>` element.
    fn lump_bodies(
        &self,
        placed: &Placed,
        g: &[Pose; NJ],
        has_inertial: &HashSet<String>,
    ) -> ([Inertial; NJ], Vec<String>) {
        let mut lacking = Vec::new();
        let links = std::array::from_fn(|k| {
            let members: Vec<&(usize, usize, Pose)> = placed.links.iter().filter(|p| p.1 == k + 1).collect();
            if !members.iter().any(|p| has_inertial.contains(&self.urdf.links[p.0].name)) {
                lacking.extend(members.iter().map(|p| self.urdf.links[p.0].name.clone()));
            }
            let parts: Vec<Inertial> = members
                .iter()
                .map(|&&(l, _, t)| {
                    let i = &self.urdf.links[l].inertial;
                    let frame = t * origin_pose(&i.origin);
                    let n = &i.inertia;
                    let tensor = Matrix3::new(n.ixx, n.ixy, n.ixz, n.ixy, n.iyy, n.iyz, n.ixz, n.iyz, n.izz);
                    let r = frame.rotation.matrix();
                    Inertial { mass: i.mass.value, rho: frame.translation.vector, inertia: r * tensor * r.transpose() }
                })
                .collect();
            let body = lump(&parts);
            let r_g = g[k].rotation.matrix();
            Inertial { mass: body.mass, rho: r_g.tr_mul(&body.rho), inertia: r_g.transpose() * body.inertia * r_g }
        });
        (links, lacking)
    }

    /// Phase 6: the joint ranges and speeds of the six joints.
    fn limits(&self, movable: &[usize]) -> Result<JointLimits> {
        let joint = |k: usize| &self.urdf.joints[movable[k]];
        let continuous = |k: usize| joint(k).joint_type == JointType::Continuous;
        let limits = JointLimits {
            q_min: std::array::from_fn(|k| {
                if continuous(k) {
                    -CONTINUOUS_RANGE
                } else {
                    joint(k).limit.lower.max(-CONTINUOUS_RANGE)
                }
            }),
            q_max: std::array::from_fn(|k| {
                if continuous(k) {
                    CONTINUOUS_RANGE
                } else {
                    joint(k).limit.upper.min(CONTINUOUS_RANGE)
                }
            }),
            qd_max: std::array::from_fn(|k| {
                let v = joint(k).limit.velocity;
                if v > 0.0 && v.is_finite() {
                    v
                } else {
                    f64::INFINITY
                }
            }),
        };
        for (k, &j) in movable.iter().enumerate() {
            if limits.q_min[k].partial_cmp(&limits.q_max[k]) != Some(std::cmp::Ordering::Less) {
                let l = &self.urdf.joints[j].limit;
                return Err(self.joint_err(
                    j,
                    format!(
                        "a revolute joint needs <limit> lower < upper, got [{}, {}] (is <limit> missing? \
                         a joint without range is 'continuous')",
                        l.lower, l.upper
                    ),
                ));
            }
        }
        Ok(limits)
    }
}

/// Phase 4b: the chain form F_1 = P̂_1 A_1, M_k = A_kᵀ G_k with G_k =
/// P̂_{k+1} A_{k+1} (k < 6) and G_6 = T_tip, A_k turning z onto u_k.
/// Returns (F_1, \[M_k\], \[G_k\]).
fn chain_form(placed: &Placed) -> (Pose, [Pose; NJ], [Pose; NJ]) {
    let a: [Pose; NJ] = std::array::from_fn(|k| rotation_pose(align_z(&placed.axis[k])));
    let base_pose = placed.joint_frame[0] * a[0];
    let g: [Pose; NJ] =
        std::array::from_fn(|k| if k + 1 < NJ { placed.joint_frame[k + 1] * a[k + 1] } else { placed.tip });
    let placements: [Pose; NJ] = std::array::from_fn(|k| a[k].inverse() * g[k]);
    (base_pose, placements, g)
}

/// The parsed file and the links that have an `<inertial>` element.
fn parse(xml: &str, file: &Option<PathBuf>) -> Result<(urdf_rs::Robot, HashSet<String>)> {
    let xml_err = |problem: String| Error::Urdf { file: file.clone(), element: "XML".into(), problem };
    if xml.trim().is_empty() {
        return Err(xml_err("malformed XML: the file is empty".into()));
    }
    // One link or joint at a time, each read by urdf-rs from a document of its own under
    // the file's root tag (its name and URDF version).
    let read = |line: usize, doc: String| {
        urdf_rs::read_from_string(&doc).map_err(|e| xml_err(format!("line {line}: not a valid URDF: {e}")))
    };
    let mut urdf: Option<urdf_rs::Robot> = None;
    let scanned = scan_urdf_xml(xml, file, |line, root, element| {
        let one = read(line, format!("{root}{element}</robot>"))?;
        let all = urdf.get_or_insert_with(|| urdf_rs::Robot {
            name: one.name.clone(),
            version: one.version.clone(),
            links: Vec::new(),
            joints: Vec::new(),
            materials: Vec::new(),
        });
        all.links.extend(one.links);
        all.joints.extend(one.joints);
        Ok(())
    })?;
    let urdf = match urdf {
        Some(u) => u,
        None => read(1, format!("{}</robot>", scanned.root))?,
    };
    Ok((urdf, scanned.has_inertial))
}

/// The reader's phases, in order.
fn load(
    xml: &str,
    base_link: Option<&str>,
    tip_link: Option<&str>,
    payload: Payload,
    file: Option<PathBuf>,
) -> Result<Robot> {
    let (urdf, has_inertial) = parse(xml, &file)?;
    let r = Reader::index(&urdf, file)?;
    r.check_numbers()?;
    let base = r.pick_base(base_link)?;
    let tip = r.pick_tip(&base, tip_link)?;
    let movable = r.movable_joints(&base, &tip)?;
    let placed = r.place(&base, &tip, &movable);
    let (base_pose, placements, g) = chain_form(&placed);
    let (links, lacking) = r.lump_bodies(&placed, &g, &has_inertial);
    let limits = r.limits(&movable)?;
    let joint = |k: usize| &urdf.joints[movable[k]];
    let names = Names {
        robot: urdf.name.clone(),
        base: base.clone(),
        links: std::array::from_fn(|k| joint(k).child.link.clone()),
        tip: tip.clone(),
        joints: std::array::from_fn(|k| joint(k).name.clone()),
    };
    let continuous = std::array::from_fn(|k| joint(k).joint_type == JointType::Continuous);
    let robot = Robot::from_chain(base_pose, placements, limits, links, payload, Vector3::new(0.0, 0.0, -G))?;
    Ok(robot.with_description(names, continuous, lacking))
}

/// 'a', 'b', 'c' (the first 10 names, then how many more).
fn quoted(names: &[&str]) -> String {
    let mut s = names.iter().take(10).map(|n| format!("'{n}'")).collect::<Vec<_>>().join(", ");
    if names.len() > 10 {
        s += &format!(" and {} more", names.len() - 10);
    }
    s
}
