//! The immutable robot model: DH chain, joint ranges and speeds, link
//! inertial data and the payload. Algorithms take a `&Robot` and keep no
//! state in it (Pinocchio's Model/Data split).

use nalgebra::{Matrix3, Vector3};

use crate::dh::DhRow;
use crate::error::{Error, Result};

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

    fn inertial(&self) -> Inertial {
        Inertial { mass: self.mass, rho: self.com, inertia: self.inertia }
    }
}

/// A six-joint serial arm in the report's DH convention, with its dynamics
/// data and a payload. Build one with [`Robot::m16ib`].
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// DH rows of members 1…6.
    pub dh: [DhRow; NJ],
    /// Lower joint limits θ_min (rad).
    pub q_min: [f64; NJ],
    /// Upper joint limits θ_max (rad).
    pub q_max: [f64; NJ],
    /// Maximum joint speeds (rad/s).
    pub qd_max: [f64; NJ],
    /// Members 1…7: the six links, then the payload.
    pub members: [Inertial; NM],
    /// Gravity in the base frame (m/s²); it enters the recursion as the base
    /// acceleration c̈_0 = −g.
    pub gravity: Vector3<f64>,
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
        use std::f64::consts::FRAC_PI_2;
        let dh = |a, b, alpha| DhRow { a, b, alpha };
        let range_deg = [170.0, 125.0, 230.0, 200.0, 140.0, 450.0_f64];
        let speed_deg = [165.0, 165.0, 175.0, 350.0, 340.0, 520.0_f64];
        let link = |mass, rho: [f64; 3], i: [f64; 3]| Inertial {
            mass,
            rho: Vector3::from(rho),
            inertia: Matrix3::from_diagonal(&Vector3::from(i)),
        };
        Robot {
            dh: [
                dh(0.15, 0.525, -FRAC_PI_2),
                dh(0.77, 0.0, 0.0),
                dh(0.10, 0.0, FRAC_PI_2),
                dh(0.0, 0.74, -FRAC_PI_2),
                dh(0.0, 0.0, FRAC_PI_2),
                dh(0.0, 0.10, 0.0),
            ],
            q_min: range_deg.map(|d: f64| -d.to_radians()),
            q_max: range_deg.map(|d: f64| d.to_radians()),
            qd_max: speed_deg.map(|d: f64| d.to_radians()),
            members: [
                link(39.0, [0.07, -0.26, 0.0], [3.1, 3.0, 3.0]),
                link(27.0, [0.35, 0.0, 0.0], [0.3, 2.9, 3.0]),
                link(25.0, [0.05, 0.0, 0.02], [1.1, 1.1, 1.1]),
                link(15.0, [0.0, -0.35, 0.0], [3.0, 0.3, 3.0]),
                link(2.5, [0.0, 0.0, 0.0], [0.8, 0.8, 0.1]),
                link(0.5, [0.0, 0.0, 0.05], [0.2, 0.2, 0.1]),
                payload.inertial(),
            ],
            gravity: Vector3::new(0.0, 0.0, -G),
        }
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
