//! The immutable robot model: its kinematic chain (the report's DH rows or
//! a general chain read from a URDF, [`Kinematics`]), joint ranges and
//! speeds, link inertial data, the payload and the names of its frames.
//! Algorithms take a `&Robot` and keep no state in it (Pinocchio's
//! Model/Data split).

use nalgebra::{Matrix3, Vector3};

use crate::dh::DhRow;
use crate::error::{Error, Result};
use crate::fk::Pose;
use crate::kinematics::Kinematics;
use crate::rnea_fast::DhDynamics;

/// Number of joints.
pub const NJ: usize = 6;
/// Number of members in the dynamics: six links and the payload (member 7).
pub const NM: usize = NJ + 1;

/// Rigid-body data of one member: mass, centre of mass and centroidal inertia.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertial {
    /// Mass m_i (kg).
    pub mass: f64,
    /// ρ_i: from O_i to the centre of mass C_i, expressed in F_{i+1} (m).
    pub rho: Vector3<f64>,
    /// I_i: inertia about C_i in F_{i+1} axes (kg·m²).
    pub inertia: Matrix3<f64>,
}

/// The payload carried at the flange: the report's member 7.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Payload {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass from O_7, in F_7 (m). The report's block: zero.
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass, in F_7 axes (kg·m²). The report's block: zero.
    pub inertia: Matrix3<f64>,
}

impl Payload {
    /// A point mass at O_7, as in the report. Fails for a negative or non-finite mass.
    pub fn point(mass_kg: f64) -> Result<Self> {
        Self::new(mass_kg, Vector3::zeros(), Matrix3::zeros())
    }

    /// A payload with a centre-of-mass offset and an inertia (both in F_7).
    pub fn new(mass_kg: f64, com: Vector3<f64>, inertia: Matrix3<f64>) -> Result<Self> {
        if !mass_kg.is_finite() || mass_kg < 0.0 {
            return Err(Error::invalid("mass", mass_kg, "must be a finite number ≥ 0 kg"));
        }
        if !com.iter().all(|x| x.is_finite()) {
            return Err(Error::invalid("payload centre of mass", format!("{:?}", com.as_slice()), "must be finite"));
        }
        if !inertia.iter().all(|x| x.is_finite()) || (inertia - inertia.transpose()).amax() > 1e-12 {
            return Err(Error::invalid(
                "payload inertia",
                format!("{:?}", inertia.as_slice()),
                "must be a finite symmetric matrix",
            ));
        }
        Ok(Payload { mass: mass_kg, com, inertia })
    }

    /// This payload with a point mass of `mass_kg` added at O_7 (one rigid body:
    /// the combined centre of mass and inertia, by the parallel-axis theorem).
    pub fn with_point_mass(&self, mass_kg: f64) -> Result<Self> {
        let point = Payload::point(mass_kg)?;
        let (mass, com, inertia) =
            crate::urdf::lump(&[(self.mass, self.com, self.inertia), (point.mass, point.com, point.inertia)]);
        Payload::new(mass, com, inertia)
    }

    fn inertial(&self) -> Inertial {
        Inertial { mass: self.mass, rho: self.com, inertia: self.inertia }
    }
}

/// A six-joint serial arm with its dynamics data and a payload: the report's
/// DH chain or any chain of six revolute joints (see [`Kinematics`]).
/// Immutable: build one with [`Robot::m16ib`], [`Robot::from_dh`],
/// [`Robot::from_chain`] or [`Robot::from_urdf_str`], read it through the
/// accessors, and derive variants with [`Robot::with_payload`].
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
    /// The constants of the fast recursion, derived from the above.
    pub(crate) fast: DhDynamics,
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
    /// ROS-Industrial's names: `base_link`, `link_1` … `link_6`, `tool0`, `joint_1` … `joint_6`.
    fn default() -> Self {
        Names {
            robot: "m16ib".into(),
            base: "base_link".into(),
            links: std::array::from_fn(|i| format!("link_{}", i + 1)),
            tip: "tool0".into(),
            joints: std::array::from_fn(|i| format!("joint_{}", i + 1)),
        }
    }
}

/// The range given to a `continuous` joint: two turns either way, wide
/// enough never to bind, finite so that the IK's mid-range θ̄ and weights
/// 1/(θ_max − θ_min)² stay defined.
pub const CONTINUOUS_RANGE: f64 = 4.0 * std::f64::consts::PI;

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

/// Standard gravity (m/s²), the report's 9.81.
pub const G: f64 = 9.81;

impl Robot {
    /// The FANUC M-16iB of the report's Annex A carrying a point mass of
    /// `payload_kg` at the flange (the report: 2 kg).
    ///
    /// - DH rows from `david_hartenberg.m`: a = [0.15, 0.77, 0.10, 0, 0, 0] m,
    ///   b = [0.525, 0, 0, 0.74, 0, 0.10] m, α = [−90°, 0, 90°, −90°, 90°, 0].
    /// - Joint ranges ±170°, ±125°, ±230°, ±200°, ±140°, ±450° (`alpha_min`/`alpha_max`).
    /// - Joint speeds 165, 165, 175, 350, 340, 520 °/s (FANUC manual B-81765EN).
    /// - Masses [39, 27, 25, 15, 2.5, 0.5] kg, ρ_i (`david_hartenberg.m`) and
    ///   I_i (`Inertia.m`) in F_{i+1}.
    /// - Gravity 9.81 m/s² along −z of the base.
    ///
    /// `payload_kg` must be finite and ≥ 0; [`Robot::m16ib_with_payload`]
    /// checks it and takes an offset and inertia too.
    ///
    /// ```
    /// let robot = m16ib_core::Robot::m16ib(2.0);
    /// assert_eq!(robot.total_mass(), 111.0);
    /// ```
    pub fn m16ib(payload_kg: f64) -> Robot {
        debug_assert!(payload_kg.is_finite() && payload_kg >= 0.0, "payload_kg = {payload_kg}");
        Self::m16ib_with_payload(Payload { mass: payload_kg, com: Vector3::zeros(), inertia: Matrix3::zeros() })
    }

    /// The M-16iB with any [`Payload`].
    pub fn m16ib_with_payload(payload: Payload) -> Robot {
        Self::m16ib_parts(payload)
    }

    fn m16ib_parts(payload: Payload) -> Robot {
        use std::f64::consts::FRAC_PI_2;
        let dh = |a, b, alpha| DhRow { a, b, alpha };
        let range_deg = [170.0, 125.0, 230.0, 200.0, 140.0, 450.0_f64];
        let speed_deg = [165.0, 165.0, 175.0, 350.0, 340.0, 520.0_f64];
        let link = |mass, rho: [f64; 3], i: [f64; 3]| Inertial {
            mass,
            rho: Vector3::from(rho),
            inertia: Matrix3::from_diagonal(&Vector3::from(i)),
        };
        Robot::assemble(
            Kinematics::Dh([
                dh(0.15, 0.525, -FRAC_PI_2),
                dh(0.77, 0.0, 0.0),
                dh(0.10, 0.0, FRAC_PI_2),
                dh(0.0, 0.74, -FRAC_PI_2),
                dh(0.0, 0.0, FRAC_PI_2),
                dh(0.0, 0.10, 0.0),
            ]),
            JointLimits {
                q_min: range_deg.map(|d: f64| -d.to_radians()),
                q_max: range_deg.map(|d: f64| d.to_radians()),
                qd_max: speed_deg.map(|d: f64| d.to_radians()),
            },
            [
                link(39.0, [0.07, -0.26, 0.0], [3.1, 3.0, 3.0]),
                link(27.0, [0.35, 0.0, 0.0], [0.3, 2.9, 3.0]),
                link(25.0, [0.05, 0.0, 0.02], [1.1, 1.1, 1.1]),
                link(15.0, [0.0, -0.35, 0.0], [3.0, 0.3, 3.0]),
                link(2.5, [0.0, 0.0, 0.0], [0.8, 0.8, 0.1]),
                link(0.5, [0.0, 0.0, 0.05], [0.2, 0.2, 0.1]),
                payload.inertial(),
            ],
            Vector3::new(0.0, 0.0, -G),
        )
    }

    fn assemble(kin: Kinematics, limits: JointLimits, members: [Inertial; NM], gravity: Vector3<f64>) -> Robot {
        let fast = DhDynamics::from_parts(&kin, &members, &gravity);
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
            fast,
        }
    }

    /// Checks the limits, links, payload and gravity of [`Robot::from_dh`] and [`Robot::from_chain`].
    fn validate(limits: &JointLimits, links: &[Inertial; NJ], payload: &Payload, gravity: &Vector3<f64>) -> Result<()> {
        for i in 0..NJ {
            let (lo, hi, v) = (limits.q_min[i], limits.q_max[i], limits.qd_max[i]);
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(Error::invalid(
                    "joint range",
                    format!("joint {}: [{lo}, {hi}]", i + 1),
                    "needs finite θ_min < θ_max",
                ));
            }
            if !(v > 0.0) {
                return Err(Error::invalid(
                    "joint speed",
                    format!("joint {}: {v}", i + 1),
                    "must be > 0 (+∞: no limit)",
                ));
            }
            let l = &links[i];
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

    /// Any serial arm of six revolute joints in the form of [`Kinematics::Chain`]:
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
            let r = p.rotation.matrix();
            let finite = r.iter().chain(p.translation.vector.iter()).all(|x| x.is_finite());
            if !finite
                || (r.transpose() * r - Matrix3::identity()).amax() > 1e-9
                || (r.determinant() - 1.0).abs() > 1e-9
            {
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
        Ok(Robot::assemble(Kinematics::Chain { base, placements }, limits, members, gravity))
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
        Robot::assemble(self.kin.clone(), self.limits(), members, self.gravity).with_description(
            self.names.clone(),
            self.continuous,
            self.lacking_inertia.clone(),
        )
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
            Kinematics::Chain { .. } => None,
        }
    }

    /// The names of the robot's frames and joints.
    pub fn names(&self) -> &Names {
        &self.names
    }

    /// Which joints are URDF `continuous` (their range is ±[`CONTINUOUS_RANGE`]).
    pub fn continuous(&self) -> &[bool; NJ] {
        &self.continuous
    }

    /// Checks that every moving body has inertial data, as the dynamics
    /// ([`Robot::rnea`], [`Robot::inverse_dynamics`], [`crate::lift::lift`])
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
        let p = self.members[NJ];
        Payload { mass: p.mass, com: p.rho, inertia: p.inertia }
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

    /// Mid-range θ̄ = (θ_min + θ_max)/2 of every joint (rad).
    pub fn q_mid(&self) -> [f64; NJ] {
        std::array::from_fn(|i| 0.5 * (self.q_min[i] + self.q_max[i]))
    }

    /// Checks that every joint of `q` lies within its range.
    pub fn check_range(&self, q: &nalgebra::Vector6<f64>) -> Result<()> {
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
