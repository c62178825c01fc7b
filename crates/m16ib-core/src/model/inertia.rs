//! Mass properties of rigid bodies: one body's [`Inertial`] data, the
//! [`Payload`] carried at the flange, the parallel-axis shift of an inertia
//! tensor and the lumping of rigidly joined parts into one body. The URDF
//! reader, the robot's body constants (`crate::model::bodies`, from which the
//! spatial inertias of the mass matrix and the forward dynamics are made) and
//! the payload arithmetic all use these two functions. (The recursions' own
//! change of origin of a spatial inertia, `spatial::Xform::rigid_to_parent`,
//! is the 6-D transform Xᵀ I X of a body already about a joint origin.)

use nalgebra::{Matrix3, Vector3};

use crate::math::consts::{MAX_INERTIA, MAX_LENGTH, MAX_MASS};
use crate::math::error::{Error, Number, Result};

/// Rigid-body data of one member: mass, centre of mass and centroidal inertia.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertial {
    /// Mass m_i (kg).
    pub mass: f64,
    /// ρ_i: from O_i to the centre of mass C_i, expressed in F_{i+1} (m).
    /// (For [`lump`]'s parts: the centre of mass in their common frame.)
    pub rho: Vector3<f64>,
    /// I_i: inertia about C_i in F_{i+1} axes (kg·m²).
    pub inertia: Matrix3<f64>,
}

impl Inertial {
    /// A body of no mass.
    pub fn zero() -> Inertial {
        Inertial { mass: 0.0, rho: Vector3::zeros(), inertia: Matrix3::zeros() }
    }
}

/// The inertia about a point P of a body with centroidal inertia `i_c` and
/// mass `m`, where `d` runs from P to the centre of mass (parallel-axis
/// theorem): I_P = I_C + m (|d|² 1 − d dᵀ). The sign of `d` does not matter.
pub fn parallel_axis(i_c: &Matrix3<f64>, m: f64, d: &Vector3<f64>) -> Matrix3<f64> {
    i_c + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * m
}

/// The names of a symmetric inertia's six entries, in the order of `--payload-inertia`, the
/// payload file and every printed inertia: IXX, IYY, IZZ, IXY, IXZ, IYZ (the tensor's entries).
pub const INERTIA_ENTRIES: [&str; 6] = ["IXX", "IYY", "IZZ", "IXY", "IXZ", "IYZ"];

/// The six entries of `i` in [`INERTIA_ENTRIES`]' order.
pub fn inertia_entries(i: &Matrix3<f64>) -> [f64; 6] {
    [i[(0, 0)], i[(1, 1)], i[(2, 2)], i[(0, 1)], i[(0, 2)], i[(1, 2)]]
}

/// The symmetric tensor of six entries in [`INERTIA_ENTRIES`]' order.
pub fn inertia_of_entries([ixx, iyy, izz, ixy, ixz, iyz]: [f64; 6]) -> Matrix3<f64> {
    Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
}

/// One rigid body from parts whose mass, centre of mass (`rho`) and
/// centroidal inertia are all in one frame: the total mass, its centre of
/// mass and its centroidal inertia Σ [`parallel_axis`](I_j, m_j, c_j − c).
/// No mass gives a zero body at the origin.
pub fn lump(parts: &[Inertial]) -> Inertial {
    let mass: f64 = parts.iter().map(|p| p.mass).sum();
    let rho =
        if mass > 0.0 { parts.iter().map(|p| p.rho * p.mass).sum::<Vector3<f64>>() / mass } else { Vector3::zeros() };
    let inertia = parts.iter().map(|p| parallel_axis(&p.inertia, p.mass, &(p.rho - rho))).sum();
    Inertial { mass, rho, inertia }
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
    ///
    /// Bounds (physics'; [`crate::math::consts`]): 0 ≤ mass ≤ [`MAX_MASS`] (1000 t),
    /// |com| ≤ [`MAX_LENGTH`] (1 km) per component, the inertia symmetric,
    /// positive semi-definite (no principal moment below −1e-12 of the largest
    /// entry) and its entries within ±[`MAX_INERTIA`].
    pub fn new(mass_kg: f64, com: Vector3<f64>, inertia: Matrix3<f64>) -> Result<Self> {
        if !(0.0..=MAX_MASS).contains(&mass_kg) {
            return Err(Error::invalid(
                "mass",
                Number(mass_kg),
                format!("must be a number in [0, {}] kg", Number(MAX_MASS)),
            ));
        }
        if !com.iter().all(|x| x.abs() <= MAX_LENGTH) {
            return Err(Error::invalid(
                "payload centre of mass",
                format!("{:?}", com.as_slice()),
                format!("must be finite, each component within ±{} m", Number(MAX_LENGTH)),
            ));
        }
        let bad = |why: String| Error::invalid("payload inertia", format!("{:?}", inertia.as_slice()), why);
        if !inertia.iter().all(|x| x.abs() <= MAX_INERTIA) || (inertia - inertia.transpose()).amax() > 1e-12 {
            return Err(bad(format!("must be a symmetric matrix, entries within ±{} kg·m²", Number(MAX_INERTIA))));
        }
        let smallest = inertia.symmetric_eigenvalues().min();
        if smallest < -(1e-12 * inertia.amax() + INERTIA_FLOOR * mass_kg) {
            return Err(bad(format!(
                "must be positive semi-definite (an inertia tensor): its smallest principal moment is {} kg·m²",
                Number(smallest)
            )));
        }
        Ok(Payload { mass: mass_kg, com, inertia })
    }

    /// This payload with a point mass of `mass_kg` added at O_7 (one rigid body:
    /// the combined centre of mass and inertia, by [`lump`]).
    pub fn with_point_mass(&self, mass_kg: f64) -> Result<Self> {
        self.with_body(&Payload::point(mass_kg)?)
    }

    /// This payload and `other` rigidly joined (both in F_7): one body by [`lump`].
    pub fn with_body(&self, other: &Payload) -> Result<Self> {
        let body = lump(&[self.inertial(), other.inertial()]);
        Payload::new(body.mass, body.rho, body.inertia)
    }

    /// The payload as member 7's [`Inertial`] (ρ_7 = the centre of mass from O_7, in F_7).
    pub fn inertial(&self) -> Inertial {
        Inertial { mass: self.mass, rho: self.com, inertia: self.inertia }
    }

    /// The payload of member 7's data.
    pub fn from_inertial(i: &Inertial) -> Payload {
        Payload { mass: i.mass, com: i.rho, inertia: i.inertia }
    }
}

/// The relative tolerance of [`physical_violations`]: a tensor passes a check
/// that it misses by at most `PHYSICAL_TOLERANCE` · tr(I). 1e-6 covers inertias
/// printed to six significant digits (each entry then off by ≤ 5e-7 of itself,
/// and |I_jk| ≤ tr I), as URDF exporters print them, for a rod or a plate whose
/// triangle inequality holds with equality.
pub const PHYSICAL_TOLERANCE: f64 = 1e-6;

/// The absolute part of the inertia checks' tolerance, per kilogram of the body (m²): an
/// inertia within `INERTIA_FLOOR` · m kg·m² of a real one passes (for 1 kg, the inertia of
/// a point 1 µm off its place). It covers the rounding of an inertia computed from other
/// parameters, such as an identified point mass's (about 1e-16 kg·m² either side of zero),
/// which a relative tolerance alone would refuse.
pub const INERTIA_FLOOR: f64 = 1e-12;

/// One way a body's mass properties cannot be those of a real body.
#[derive(Clone, Debug, PartialEq)]
pub struct InertiaViolation {
    /// The body: `link 'link_2'`, `payload`.
    pub body: String,
    /// The rule broken: `mass ≥ 0`, `symmetric`, `positive semidefinite`,
    /// `I_xx + I_yy ≥ I_zz` (and its permutations, in the given axes), or
    /// `I_1 + I_2 ≥ I_3` (the principal moments I_1 ≤ I_2 ≤ I_3).
    pub rule: String,
    /// The numbers (kg, kg·m²) and the tolerance.
    pub detail: String,
}

impl std::fmt::Display for InertiaViolation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: inertia violates {}: {}", self.body, self.rule, self.detail)
    }
}

/// Every check a real rigid body passes that `body` (named `name` in the
/// messages) fails: mass m ≥ 0; I symmetric; I positive semidefinite (its
/// smallest eigenvalue ≥ −ε); the triangle inequalities I_xx + I_yy ≥ I_zz
/// and permutations in the given axes, and the same for the principal
/// moments (MuJoCo's compiler check), where I_a + I_b − I_c = 2∫c² dm ≥ 0.
/// ε = [`PHYSICAL_TOLERANCE`] · |tr(I)| + [`INERTIA_FLOOR`] · |m|. Empty for a valid body; a zero tensor
/// (a point mass) is valid.
///
/// ```
/// use m16ib_core::model::inertia::{physical_violations, Inertial};
/// use nalgebra::{Matrix3, Vector3};
/// let rod = Inertial { mass: 1.0, rho: Vector3::zeros(), inertia: Matrix3::from_diagonal(&Vector3::new(0.1, 0.1, 0.0)) };
/// assert!(physical_violations("rod", &rod).is_empty());
/// let bad = Inertial { inertia: Matrix3::from_diagonal(&Vector3::new(0.1, 0.2, 0.5)), ..rod };
/// assert_eq!(physical_violations("bad", &bad)[0].rule, "I_xx + I_yy ≥ I_zz");
/// ```
pub fn physical_violations(name: &str, body: &Inertial) -> Vec<InertiaViolation> {
    physical_violations_within(name, body, 0.0)
}

/// [`physical_violations`] with `extra` kg·m² added to the tolerance ε: for an estimate, the
/// inequalities it breaks by more than its uncertainty.
pub fn physical_violations_within(name: &str, body: &Inertial, extra: f64) -> Vec<InertiaViolation> {
    // Six significant digits, shortest form (0.3, not 3.0000000000000004e-1).
    let g = |x: f64| format!("{:.5e}", x).parse::<f64>().map_or_else(|_| x.to_string(), |r| r.to_string());
    let mut out = Vec::new();
    let mut fail = |rule: &str, detail: String| {
        out.push(InertiaViolation { body: name.to_string(), rule: rule.to_string(), detail })
    };
    if body.mass.is_nan() || body.mass < 0.0 {
        fail("mass ≥ 0", format!("m = {} kg", body.mass));
    }
    let i = &body.inertia;
    if !i.iter().all(|x| x.is_finite()) {
        fail("finite", format!("I = {:?} kg·m²", i.as_slice()));
        return out;
    }
    let eps = PHYSICAL_TOLERANCE * i.trace().abs() + INERTIA_FLOOR * body.mass.abs() + extra.max(0.0);
    let asym = (i - i.transpose()).amax();
    if asym > eps {
        fail("symmetric", format!("|I − Iᵀ| = {} kg·m² > tolerance {}", g(asym), g(eps)));
        return out;
    }
    let sym = (i + i.transpose()) * 0.5;
    let mut ev: Vec<f64> = sym.symmetric_eigenvalues().iter().copied().collect();
    ev.sort_by(f64::total_cmp);
    if ev[0] < -eps {
        fail("positive semidefinite", format!("smallest eigenvalue {} kg·m² < −{}", g(ev[0]), g(eps)));
    }
    let axes = ["xx", "yy", "zz"];
    let mut in_axes = false;
    for (a, b, c) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)] {
        let (ia, ib, ic) = (sym[(a, a)], sym[(b, b)], sym[(c, c)]);
        if ia + ib < ic - eps {
            let (na, nb, nc) = (axes[a], axes[b], axes[c]);
            in_axes = true;
            fail(
                &format!("I_{na} + I_{nb} ≥ I_{nc}"),
                format!("{} + {} = {} < {} kg·m² (tolerance {})", g(ia), g(ib), g(ia + ib), g(ic), g(eps)),
            );
        }
    }
    if ev[0] + ev[1] < ev[2] - eps && !in_axes {
        fail(
            "I_1 + I_2 ≥ I_3",
            format!(
                "principal moments {} + {} = {} < {} kg·m² (tolerance {})",
                g(ev[0]),
                g(ev[1]),
                g(ev[0] + ev[1]),
                g(ev[2]),
                g(eps)
            ),
        );
    }
    out
}
