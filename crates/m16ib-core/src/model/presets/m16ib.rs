//! The FANUC M-16iB (Arc Mate 120iB), the robot of the report "Project 3:
//! Inverse dynamics with the Fanuc Arc Mate M16iB" (Janvier & Bracher).
//! Every number of the built-in model lives in this file, with its source:
//!
//! | what | value | source |
//! |---|---|---|
//! | DH rows, T_i = Rz(θ_i) Tz(b_i) Tx(a_i) Rx(α_i) | a = [0.15, 0.77, 0.10, 0, 0, 0] m, b = [0.525, 0, 0, 0.74, 0, 0.10] m, α = [−90°, 0, 90°, −90°, 90°, 0] | the report's Annex A, `david_hartenberg.m` |
//! | joint ranges | ±170°, ±125°, ±230°, ±200°, ±140°, ±450° | `david_hartenberg.m` (`alpha_min`/`alpha_max`) |
//! | joint speeds | 165, 165, 175, 350, 340, 520 °/s | FANUC manual B-81765EN (M-16iB/20), as ROS-Industrial's `fanuc_m16ib_support` gives them |
//! | masses | 39, 27, 25, 15, 2.5, 0.5 kg (109 kg) | `Inertia.m` |
//! | ρ_i (O_i → C_i, in F_{i+1}) | see [`LINKS`] | `david_hartenberg.m` (`rho`) |
//! | I_i (about C_i, F_{i+1} axes, diagonal) | see [`LINKS`] | `Inertia.m` |
//! | gravity | 9.81 m/s² along −z of the base | the report |
//! | rated payload | 20 kg | the M-16iB/20's data sheet (the "/20") |
//! | the report's task | flange from (−0.2, 0.6, 0.38) m, orientation Q_f of eq. (1) | the report, "Path development"; Annex `Tp3.m` |
//! | IK start guess t0 | [`REPORT_Q0`] | Annex `Tp3.m` (see `docs/annex-defects.md` §7) |
//!
//! Frame and joint names are ROS-Industrial's (`base_link`, `link_1` …
//! `link_6`, `tool0`, `joint_1` … `joint_6`), though its URDF places the
//! zero positions and axis signs differently from this DH model.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Matrix3, Vector3};

use super::Preset;
use crate::math::consts::{G, NJ, NM};
use crate::model::chain::Kinematics;
use crate::model::dh::{exact_twist, DhRow};
use crate::model::inertia::{Inertial, Payload};
use crate::model::robot::{JointLimits, Names, Robot};
use crate::model::structure::{self, Code};

/// The name of this preset (`--robot m16ib`).
pub const NAME: &str = "m16ib";

/// DH rows (a_i, b_i, α_i) of `david_hartenberg.m`.
pub const DH: [DhRow; NJ] = [
    DhRow { a: 0.15, b: 0.525, alpha: -FRAC_PI_2 },
    DhRow { a: 0.77, b: 0.0, alpha: 0.0 },
    DhRow { a: 0.10, b: 0.0, alpha: FRAC_PI_2 },
    DhRow { a: 0.0, b: 0.74, alpha: -FRAC_PI_2 },
    DhRow { a: 0.0, b: 0.0, alpha: FRAC_PI_2 },
    DhRow { a: 0.0, b: 0.10, alpha: 0.0 },
];

/// Joint ranges ±θ (degrees), `david_hartenberg.m`.
pub const RANGE_DEG: [f64; NJ] = [170.0, 125.0, 230.0, 200.0, 140.0, 450.0];

/// Maximum joint speeds (°/s), FANUC manual B-81765EN.
pub const SPEED_DEG_S: [f64; NJ] = [165.0, 165.0, 175.0, 350.0, 340.0, 520.0];

/// Links 1…6: (mass kg, ρ_i m in F_{i+1}, diagonal of I_i kg·m² in F_{i+1}), `Inertia.m` and `david_hartenberg.m`.
pub const LINKS: [(f64, [f64; 3], [f64; 3]); NJ] = [
    (39.0, [0.07, -0.26, 0.0], [3.1, 3.0, 3.0]),
    (27.0, [0.35, 0.0, 0.0], [0.3, 2.9, 3.0]),
    (25.0, [0.05, 0.0, 0.02], [1.1, 1.1, 1.1]),
    (15.0, [0.0, -0.35, 0.0], [3.0, 0.3, 3.0]),
    (2.5, [0.0, 0.0, 0.0], [0.8, 0.8, 0.1]),
    (0.5, [0.0, 0.0, 0.05], [0.2, 0.2, 0.1]),
];

/// The M-16iB/20's rated payload (kg).
pub const RATED_PAYLOAD_KG: f64 = 20.0;

/// The Annex's start guess t0 (`Tp3.m`), which leads to the report's joint
/// branch (`docs/annex-defects.md` §7).
pub const REPORT_Q0: [f64; NJ] = [1.951302704, -0.901889446, -2.209582814, -2.760929807, 1.598761828, -3.130403303];

/// The report's start point of the flange, (−0.2, 0.6, 0.38) m in the base frame.
pub fn report_start() -> Vector3<f64> {
    Vector3::new(-0.2, 0.6, 0.38)
}

/// The report's constant flange orientation Q_f, eq. (1).
pub fn report_orientation() -> Matrix3<f64> {
    Matrix3::new(0.0, -1.0, 0.0, 0.0, 0.0, 1.0, -1.0, 0.0, 0.0)
}

/// The structure of bodies 1–5 ([`crate::model::structure`]) that the fast
/// recursions are compiled for (the RNEA, [`crate::dynamics::rnea_fast`], all of
/// it; the mass matrix and the forward dynamics, [`crate::dynamics::crba`] and
/// [`crate::dynamics::aba`], the placements' part): derived at compile time from
/// [`DH`] and [`LINKS`], as [`crate::model::bodies::Bodies`] derives it from
/// the built robot. Twists −90°, 0, 90°, −90°, 90°; p = (a, 0, b); with I_i
/// diagonal, I_O's off-diagonal products are −m ρ_j ρ_k.
pub(crate) const STRUCTURE: [Code; 5] = {
    let mut codes = [0; 5];
    let mut i = 0;
    while i < 5 {
        let (m, [x, y, z], _) = LINKS[i];
        let p = [DH[i].a, 0.0, DH[i].b];
        codes[i] =
            structure::code(exact_twist(DH[i].alpha), p, [m * x, m * y, m * z], [m * x * y, m * x * z, m * y * z]);
        i += 1;
    }
    codes
};

/// Body 6 as the fast recursion is compiled for it: the twist and p = (0, 0, b)
/// of its DH row; any mρ and I_O (they hold the payload's, whatever it is).
pub(crate) const BODY6: Code = structure::code(exact_twist(DH[5].alpha), [DH[5].a, 0.0, DH[5].b], [1.0; 3], [1.0; 3]);

/// The placement codes ([`structure::placement`]) of B = 1 and M_1 … M_5: the
/// structure of the transforms ^iX_λ(i), i = 1…6, that the mass matrix and the
/// forward dynamics are compiled for.
pub(crate) const TRANSFORMS: [Code; NJ] = {
    let p = structure::placement_parts(STRUCTURE);
    [0, p[0], p[1], p[2], p[3], p[4]]
};

/// The registry entry ([`super::all`]).
pub fn preset() -> Preset {
    Preset {
        name: NAME,
        title: "FANUC M-16iB",
        rated_payload_kg: RATED_PAYLOAD_KG,
        robot: Robot::m16ib_with_payload,
        lift_start: report_start(),
        lift_orientation: report_orientation(),
        lift_q0: REPORT_Q0,
    }
}

impl Robot {
    /// The FANUC M-16iB of the report's Annex A (the numbers and their
    /// sources: [`crate::model::presets::m16ib`]) carrying a point mass of
    /// `payload_kg` at the flange (the report: 2 kg).
    ///
    /// # Panics
    ///
    /// When `payload_kg` is negative or not finite, with a message naming
    /// `payload_kg`. The fallible route is
    /// `Robot::m16ib_with_payload(Payload::point(kg)?)`.
    ///
    /// ```
    /// let robot = m16ib_core::Robot::m16ib(2.0);
    /// assert_eq!(robot.total_mass(), 111.0);
    /// ```
    pub fn m16ib(payload_kg: f64) -> Robot {
        match Payload::point(payload_kg) {
            Ok(p) => Self::m16ib_with_payload(p),
            Err(_) => panic!("Robot::m16ib: payload_kg = {payload_kg} must be a finite mass ≥ 0 kg"),
        }
    }

    /// The M-16iB with any [`Payload`] (at O_7, in F_7).
    pub fn m16ib_with_payload(payload: Payload) -> Robot {
        let link = |(mass, rho, i): (f64, [f64; 3], [f64; 3])| Inertial {
            mass,
            rho: Vector3::from(rho),
            inertia: Matrix3::from_diagonal(&Vector3::from(i)),
        };
        let mut members = [payload.inertial(); NM];
        for (m, l) in members.iter_mut().zip(LINKS) {
            *m = link(l);
        }
        let limits = JointLimits {
            q_min: RANGE_DEG.map(|d| -d.to_radians()),
            q_max: RANGE_DEG.map(f64::to_radians),
            qd_max: SPEED_DEG_S.map(f64::to_radians),
        };
        Robot::assemble(Kinematics::Dh(DH), limits, members, Vector3::new(0.0, 0.0, -G))
            .with_names(Names { robot: NAME.into(), ..Names::default() })
    }
}
