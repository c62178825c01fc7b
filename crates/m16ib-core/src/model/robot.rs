//! The immutable robot model: its kinematic chain (the report's DH rows or
//! a general chain read from a URDF, [`Kinematics`]), joint ranges and
//! speeds, link inertial data, the payload and the names of its frames.
//! Algorithms take a `&Robot` and keep no state in it (Pinocchio's
//! Model/Data split).

use nalgebra::{Vector3, Vector6};

use crate::math::consts::{NJ, NM};
use crate::math::error::{Error, Result};
use crate::math::pose::{is_proper, Pose};
use crate::model::bodies::Bodies;
use crate::model::chain::Kinematics;
use crate::model::dh::DhRow;
use crate::model::inertia::{physical_violations, InertiaViolation, Inertial, Payload};
use crate::model::opw::{OpwGeometry, OpwMismatch};

/// A six-joint serial arm with its dynamics data and a payload: the report's
/// DH chain or any chain of six revolute joints (see [`Kinematics`]).
/// Immutable: build one with a preset ([`Robot::m16ib`], [`crate::model::presets`]),
/// [`Robot::from_dh`], [`Robot::from_chain`] or [`Robot::from_urdf_str`], read
/// it through the accessors, and derive variants with [`Robot::with_payload`]
/// and [`Robot::with_point_mass`].
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    pub(crate) kin: Kinematics,
    pub(crate) q_min: [f64; NJ],
    pub(crate) q_max: [f64; NJ],
    pub(crate) qd_max: [f64; NJ],
    pub(crate) members: [Inertial; NM],
    pub(crate) gravity: Vector3<f64>,
    pub(crate) names: Names,
    /// Joints without a range of their own (URDF `continuous`).
    pub(crate) continuous: [bool; NJ],
    /// Links whose body has no inertial data (see [`Robot::check_dynamics`]).
    pub(crate) lacking_inertia: Vec<String>,
    /// The bodies as the fast recursions use them, derived from the above.
    pub(crate) bodies: Bodies,
    /// The geometry of the closed-form IK, for an arm of that family.
    pub(crate) opw: std::result::Result<OpwGeometry, OpwMismatch>,
}

/// The names of a robot's frames and joints, as a URDF spells them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Names {
    /// The robot's name.
    pub robot: String,
    /// The base link (the base frame).
    pub base: String,
    /// The links moved by joints 1 … 6.
    pub links: [String; NJ],
    /// The tip link, whose frame is F_7.
    pub tip: String,
    /// Joints 1 … 6.
    pub joints: [String; NJ],
}

impl Default for Names {
    /// ROS-Industrial's names (REP 199): `base_link`, `link_1` … `link_6`,
    /// `tool0`, `joint_1` … `joint_6`; the robot is called `robot`.
    fn default() -> Self {
        Names {
            robot: "robot".into(),
            base: "base_link".into(),
            links: std::array::from_fn(|i| format!("link_{}", i + 1)),
            tip: "tool0".into(),
            joints: std::array::from_fn(|i| format!("joint_{}", i + 1)),
        }
    }
}

/// The joint limits of a [`Robot`] (rad, rad/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Lower joint limits θ_min (rad).
    pub q_min: [f64; NJ],
    /// Upper joint limits θ_max (rad).
    pub q_max: [f64; NJ],
    /// Maximum joint speeds (rad/s).
    pub qd_max: [f64; NJ],
}

impl Robot {
    /// A robot from parts that are known to be valid (the presets', or
    /// checked by [`Robot::from_dh`] / [`Robot::from_chain`]), with the
    /// default [`Names`]. The one place the body constants are derived.
    pub(crate) fn assemble(
        kin: Kinematics,
        limits: JointLimits,
        members: [Inertial; NM],
        gravity: Vector3<f64>,
    ) -> Robot {
        let bodies = Bodies::new(&kin, &members, &gravity);
        let opw = OpwGeometry::derive(&kin);
        Robot {
            kin,
            q_min: limits.q_min,
            q_max: limits.q_max,
            qd_max: limits.qd_max,
            members,
            gravity,
            names: Names::default(),
            continuous: [false; NJ],
            lacking_inertia: Vec::new(),
            bodies,
            opw,
        }
    }

    /// Checks the limits, links, payload and gravity of [`Robot::from_dh`] and [`Robot::from_chain`].
    fn validate(limits: &JointLimits, links: &[Inertial; NJ], payload: &Payload, gravity: &Vector3<f64>) -> Result<()> {
        for (i, l) in links.iter().enumerate() {
            let (lo, hi, v) = (limits.q_min[i], limits.q_max[i], limits.qd_max[i]);
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(Error::invalid(
                    "joint range",
                    format!("joint {}: [{lo}, {hi}]", i + 1),
                    "needs finite θ_min < θ_max",
                ));
            }
            if v.is_nan() || v <= 0.0 {
                return Err(Error::invalid(
                    "joint speed",
                    format!("joint {}: {v}", i + 1),
                    "must be > 0 (+∞: no limit)",
                ));
            }
            Payload::new(l.mass, l.rho, l.inertia).map_err(|e| match e {
                Error::InvalidParameter { value, reason, .. } => {
                    Error::InvalidParameter { name: "link", value: format!("link {}: {value}", i + 1), reason }
                }
                other => other,
            })?;
        }
        Payload::new(payload.mass, payload.com, payload.inertia)?;
        if !gravity.iter().all(|x| x.is_finite()) {
            return Err(Error::invalid("gravity", format!("{:?}", gravity.as_slice()), "must be finite"));
        }
        Ok(())
    }

    /// Any six-joint arm in the report's DH convention: its DH rows, joint
    /// limits, links 1…6 (ρ_i and I_i in F_{i+1}), payload and gravity (base frame).
    /// Every number must be finite (a speed may be +∞: no limit), θ_min < θ_max,
    /// speeds > 0, masses ≥ 0, inertias symmetric; the error names the first offending value.
    pub fn from_dh(
        dh: [DhRow; NJ],
        limits: JointLimits,
        links: [Inertial; NJ],
        payload: Payload,
        gravity: Vector3<f64>,
    ) -> Result<Robot> {
        for (i, row) in dh.iter().enumerate() {
            if ![row.a, row.b, row.alpha].iter().all(|x| x.is_finite()) {
                return Err(Error::invalid("dh", format!("row {}: {row:?}", i + 1), "must be finite"));
            }
        }
        Self::validate(&limits, &links, &payload, &gravity)?;
        let mut members = [payload.inertial(); NM];
        members[..NJ].copy_from_slice(&links);
        Ok(Robot::assemble(Kinematics::Dh(dh), limits, members, gravity))
    }

    /// Any serial arm of six revolute joints in the form of [`Kinematics::Placements`]:
    /// F_1 at `base` in the base frame, F_{i+1} = F_i Rz(θ_i) M_i with M_i =
    /// `placements[i]`; links 1…6 with ρ_i and I_i in F_{i+1}; the payload in
    /// F_7. The checks of [`Robot::from_dh`], and every placement must be
    /// finite with an orthonormal rotation of determinant +1.
    pub fn from_chain(
        base: Pose,
        placements: [Pose; NJ],
        limits: JointLimits,
        links: [Inertial; NJ],
        payload: Payload,
        gravity: Vector3<f64>,
    ) -> Result<Robot> {
        for (k, p) in std::iter::once(&base).chain(&placements).enumerate() {
            if !is_proper(p) {
                let name = if k == 0 { "base placement".to_string() } else { format!("placement M_{k}") };
                return Err(Error::invalid(
                    "placement",
                    format!("{name}: {p}"),
                    "must be finite with an orthonormal rotation of determinant +1",
                ));
            }
        }
        Self::validate(&limits, &links, &payload, &gravity)?;
        let mut members = [payload.inertial(); NM];
        members[..NJ].copy_from_slice(&links);
        Ok(Robot::assemble(Kinematics::Placements { base, placements }, limits, members, gravity))
    }

    /// The same robot under other names (a preset's, or a URDF's).
    pub(crate) fn with_names(mut self, names: Names) -> Robot {
        self.names = names;
        self
    }

    /// The same robot with other names, `continuous` flags and links lacking
    /// inertial data (set by the URDF reader).
    pub(crate) fn with_description(
        mut self,
        names: Names,
        continuous: [bool; NJ],
        lacking_inertia: Vec<String>,
    ) -> Robot {
        self.names = names;
        self.continuous = continuous;
        self.lacking_inertia = lacking_inertia;
        self
    }

    /// The same robot carrying another payload.
    pub fn with_payload(&self, payload: Payload) -> Robot {
        let mut members = self.members;
        members[NJ] = payload.inertial();
        let mut robot = Robot::assemble(self.kin.clone(), self.limits(), members, self.gravity).with_description(
            self.names.clone(),
            self.continuous,
            self.lacking_inertia.clone(),
        );
        robot.bodies.spatial.armature = self.armature();
        robot
    }

    /// The same robot with rotor inertias `armature` (kg·m², each N²·J_m of a
    /// drive train reflected to its joint: [`crate::model::drives::Drives::armature`]),
    /// as Pinocchio's `model.armature`: τ = (M(θ) + diag(armature)) θ̈ + h(θ, θ̇)
    /// in [`Robot::rnea`], [`Robot::mass_matrix`] and [`Robot::forward_dynamics`]
    /// alike. Fails, naming the joint, for a negative or non-finite value.
    ///
    /// ```
    /// use m16ib_core::Robot;
    /// use nalgebra::Vector6;
    /// let plain = Robot::m16ib(2.0);
    /// let geared = plain.with_armature([1.0, 2.0, 0.0, 0.0, 0.0, 0.5]).unwrap();
    /// let q = Vector6::repeat(0.3);
    /// assert_eq!(geared.mass_matrix(&q)[(1, 1)], plain.mass_matrix(&q)[(1, 1)] + 2.0);
    /// ```
    pub fn with_armature(&self, armature: [f64; NJ]) -> Result<Robot> {
        if let Some(i) = armature.iter().position(|a| !(a.is_finite() && *a >= 0.0)) {
            return Err(Error::invalid(
                "armature",
                format!("joint {}: {}", i + 1, armature[i]),
                "must be finite and ≥ 0",
            ));
        }
        let mut robot = self.clone();
        robot.bodies.spatial.armature = armature;
        Ok(robot)
    }

    /// Each joint's rotor inertia N²·J_m (kg·m²; zero unless set by [`Robot::with_armature`]).
    pub fn armature(&self) -> [f64; NJ] {
        self.bodies.spatial.armature
    }

    /// The same robot with a point mass of `mass_kg` added at O_7 to the
    /// payload it carries ([`Payload::with_point_mass`]): what `--mass` does
    /// to a robot read from a file. Fails for a negative or non-finite mass.
    ///
    /// ```
    /// let robot = m16ib_core::Robot::m16ib(0.0).with_point_mass(2.0).unwrap();
    /// assert_eq!(robot, m16ib_core::Robot::m16ib(2.0));
    /// ```
    pub fn with_point_mass(&self, mass_kg: f64) -> Result<Robot> {
        Ok(self.with_payload(self.payload().with_point_mass(mass_kg)?))
    }

    /// The kinematic chain: DH rows or general placements.
    pub fn kinematics(&self) -> &Kinematics {
        &self.kin
    }

    /// DH rows of members 1…6, for a robot in the report's DH convention
    /// (`None` for a general chain such as one read from a URDF).
    pub fn dh(&self) -> Option<&[DhRow; NJ]> {
        match &self.kin {
            Kinematics::Dh(dh) => Some(dh),
            Kinematics::Placements { .. } => None,
        }
    }

    /// The names of the robot's frames and joints.
    pub fn names(&self) -> &Names {
        &self.names
    }

    /// Which joints are URDF `continuous` (their range is ±[`CONTINUOUS_RANGE`](crate::math::consts::CONTINUOUS_RANGE)).
    pub fn continuous(&self) -> &[bool; NJ] {
        &self.continuous
    }

    /// Checks that every moving body has inertial data, as the dynamics
    /// ([`Robot::rnea`], [`Robot::inverse_dynamics`], [`crate::jobs::lift::lift`])
    /// need. A robot read from a URDF whose moving links (with whatever is
    /// rigidly attached to them) have no `<inertial>` element fails, naming
    /// those links; FK, the Jacobian and IK work for it all the same. For such
    /// a robot `rnea` computes as if those links had no mass.
    pub fn check_dynamics(&self) -> Result<()> {
        if self.lacking_inertia.is_empty() {
            Ok(())
        } else {
            Err(Error::MissingInertia { robot: self.names.robot.clone(), links: self.lacking_inertia.clone() })
        }
    }

    /// Every member whose mass properties no real body has
    /// ([`physical_violations`]: mass ≥ 0, I symmetric positive semidefinite,
    /// the triangle inequalities, within 1e-6 · tr I): links 1…6 named as in
    /// [`Names::links`] (for a URDF robot, each moving link with whatever is
    /// rigidly attached to it, lumped), then the payload. Empty for a physical robot.
    pub fn inertia_violations(&self) -> Vec<InertiaViolation> {
        let name = |i: usize| if i < NJ { format!("link '{}'", self.names.links[i]) } else { "payload".to_string() };
        self.members.iter().enumerate().flat_map(|(i, m)| physical_violations(&name(i), m)).collect()
    }

    /// Joint ranges and speeds.
    pub fn limits(&self) -> JointLimits {
        JointLimits { q_min: self.q_min, q_max: self.q_max, qd_max: self.qd_max }
    }

    /// Lower joint limits θ_min (rad).
    pub fn q_min(&self) -> &[f64; NJ] {
        &self.q_min
    }

    /// Upper joint limits θ_max (rad).
    pub fn q_max(&self) -> &[f64; NJ] {
        &self.q_max
    }

    /// Maximum joint speeds (rad/s).
    pub fn qd_max(&self) -> &[f64; NJ] {
        &self.qd_max
    }

    /// Members 1…7: the six links, then the payload.
    pub fn members(&self) -> &[Inertial; NM] {
        &self.members
    }

    /// The payload (member 7).
    pub fn payload(&self) -> Payload {
        Payload::from_inertial(&self.members[NJ])
    }

    /// Gravity in the base frame (m/s²); it enters the recursion as the base
    /// acceleration c̈_0 = −g.
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// Robot plus payload mass (kg).
    pub fn total_mass(&self) -> f64 {
        self.members.iter().map(|m| m.mass).sum()
    }

    /// The bodies as the fast recursions use them ([`crate::model::bodies`]).
    pub(crate) fn bodies(&self) -> &Bodies {
        &self.bodies
    }

    /// The closed-form IK's geometry ([`crate::model::opw`]), or [`Error::NotOpw`]
    /// naming the condition the arm fails.
    pub fn opw(&self) -> Result<&OpwGeometry> {
        self.opw.as_ref().map_err(|m| Error::from(*m))
    }

    /// Mid-range θ̄ = (θ_min + θ_max)/2 of every joint (rad).
    pub fn q_mid(&self) -> [f64; NJ] {
        std::array::from_fn(|i| 0.5 * (self.q_min[i] + self.q_max[i]))
    }

    /// Checks that every joint of `q` lies within its range.
    pub fn check_range(&self, q: &Vector6<f64>) -> Result<()> {
        for i in 0..NJ {
            if !(self.q_min[i]..=self.q_max[i]).contains(&q[i]) {
                return Err(Error::JointOutOfRange {
                    joint: i + 1,
                    value: q[i],
                    min: self.q_min[i],
                    max: self.q_max[i],
                });
            }
        }
        Ok(())
    }
}
