//! Payload identification from logged joint torques: what the arm carries, with
//! error bars.
//!
//! The robot model *without* the payload gives τ_model(θ, θ̇, θ̈); what the log's
//! torques have beyond it is the payload's, linear in its parameters π
//! ([`crate::dynamics::regressor`]), optionally with each joint's friction:
//!
//! ```text
//! Δτ_k = τ_meas,k − τ_model(θ_k, θ̇_k, θ̈_k) = Y_p(θ_k, θ̇_k, θ̈_k)·π  (+ B_i·θ̇_i + T_c,i·sign(θ̇_i) per joint)
//! ```
//!
//! Stacked over the samples, solved by least squares weighted per joint by the
//! inverse of its residual variance, in two passes (the first unweighted gives the
//! variances): W = diag(1/σ_i²), π̂ = (YᵀWY)⁻¹ YᵀW Δτ, its covariance
//! s²·(YᵀWY)⁻¹ with s² the weighted residual sum of squares over 6N − P degrees of
//! freedom. The standard deviations of the mass, the centre of mass and the inertia
//! about the centre of mass follow through the Jacobian of that change of variables.
//!
//! A motion that does not excite a parameter (the arm at rest excites no inertia)
//! makes YᵀWY singular: it is refused, naming the parameters of its null directions,
//! rather than answered with numbers that mean nothing. A result that no real body
//! has (m ≤ 0, an inertia not positive semi-definite, a triangle inequality of the
//! principal moments broken, by more than three standard deviations of the inertia and
//! m·(1 mm)²) is reported as such, never adjusted.

use nalgebra::{DMatrix, DVector, Matrix3, SMatrix, Vector3, Vector6};

use crate::dynamics::motor::sign;
use crate::dynamics::regressor::{payload_of_parameters, NP};
use crate::math::consts::{MAX_MASS, NJ};
use crate::math::error::{Error, Result};
use crate::model::inertia::{inertia_entries, physical_violations_within, Inertial};
use crate::model::robot::Robot;
use crate::timing::differentiate::{rates_on_stencils, SampledRates};

/// The payload parameters' names, in π's order.
pub const PARAMETER_NAMES: [&str; NP] =
    ["m", "m·c_x", "m·c_y", "m·c_z", "I_xx", "I_xy", "I_yy", "I_xz", "I_yz", "I_zz"];

/// A null direction of the normal matrix below this share of its largest eigenvalue
/// counts as not excited (a condition number of the regressor above 10⁶).
const UNEXCITED: f64 = 1e-12;

/// θ̇ and θ̈ of angles sampled at increasing times `t`, as identification derives them when a
/// log has no rates: fourth-order stencils ([`rates_on_stencils`] with 5 and 6 points). The
/// second-order ones' O(h²) error would bias the inertia: at 100 Hz on the default excitation
/// a point mass came out with 1e-4 kg·m², with these 1e-8.
pub fn identification_rates(q: &[Vector6<f64>], t: &[f64]) -> Result<SampledRates> {
    rates_on_stencils(q, t, 5, 6)
}

/// What to estimate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct IdentifySpec {
    /// Also each joint's viscous and Coulomb friction (joint side).
    pub friction: bool,
    /// The mass when it is known (kg): only the rest is estimated.
    pub known_mass: Option<f64>,
}

/// The estimate (SI; centre of mass and inertia in the flange frame F_7).
#[derive(Clone, Debug, PartialEq)]
pub struct PayloadEstimate {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass from O_7 (m).
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass (kg·m²).
    pub inertia: Matrix3<f64>,
    /// One standard deviation of the mass (0 when it was given).
    pub mass_std: f64,
    /// … of each coordinate of the centre of mass.
    pub com_std: Vector3<f64>,
    /// … of the inertia's entries, in the order IXX, IYY, IZZ, IXY, IXZ, IYZ.
    pub inertia_std: [f64; 6],
    /// π̂ (Pinocchio's order) and one standard deviation of each.
    pub parameters: [f64; NP],
    /// One standard deviation of each parameter (0 for a given mass).
    pub parameters_std: [f64; NP],
    /// With friction: per joint (viscous N·m·s/rad, Coulomb N·m) and their standard deviations.
    pub friction: Option<[[f64; 4]; NJ]>,
    /// √(λ_max/λ_min) of YᵀY, the stacked regressor's condition number.
    pub condition_number: f64,
    /// The residual's RMS per joint after the fit (N·m).
    pub residual_rms: [f64; NJ],
    /// Whether a real body has these parameters.
    pub physical: bool,
    /// The inequalities the estimate breaks (empty when physical).
    pub violations: Vec<String>,
    /// Samples used.
    pub samples: usize,
}

/// The row block of sample k: 6 × P (payload parameters, then friction), and Δτ_k.
fn rows(
    robot: &Robot,
    spec: &IdentifySpec,
    (q, qd, qdd, tau): (&Vector6<f64>, &Vector6<f64>, &Vector6<f64>, &Vector6<f64>),
) -> (DMatrix<f64>, Vector6<f64>) {
    let y = robot.payload_regressor(q, qd, qdd);
    let mut dtau = tau - robot.rnea(q, qd, qdd);
    let skip = usize::from(spec.known_mass.is_some());
    if let Some(m) = spec.known_mass {
        dtau -= y.column(0) * m;
    }
    let p = NP - skip + if spec.friction { 2 * NJ } else { 0 };
    let mut block = DMatrix::zeros(NJ, p);
    for k in skip..NP {
        block.column_mut(k - skip).copy_from(&y.column(k));
    }
    if spec.friction {
        for i in 0..NJ {
            block[(i, NP - skip + 2 * i)] = qd[i];
            block[(i, NP - skip + 2 * i + 1)] = sign(qd[i]);
        }
    }
    (block, dtau)
}

/// The names of the unknowns (payload parameters less a given mass, then friction).
fn unknown_names(spec: &IdentifySpec) -> Vec<String> {
    let skip = usize::from(spec.known_mass.is_some());
    let mut names: Vec<String> = PARAMETER_NAMES[skip..].iter().map(|s| s.to_string()).collect();
    if spec.friction {
        for i in 1..=NJ {
            names.push(format!("viscous friction {i}"));
            names.push(format!("Coulomb friction {i}"));
        }
    }
    names
}

/// Identifies the payload that `robot` (its model without the payload) carries along the
/// samples θ, θ̇, θ̈ and measured τ (see the module doc).
pub fn identify_payload(
    robot: &Robot,
    q: &[Vector6<f64>],
    qd: &[Vector6<f64>],
    qdd: &[Vector6<f64>],
    tau: &[Vector6<f64>],
    spec: &IdentifySpec,
) -> Result<PayloadEstimate> {
    let n = q.len();
    if qd.len() != n || qdd.len() != n || tau.len() != n {
        return Err(Error::invalid("log", format!("{n} samples"), "θ, θ̇, θ̈ and τ need one row each per sample"));
    }
    if let Some(m) = spec.known_mass {
        if !((1e-6..=MAX_MASS).contains(&m)) {
            return Err(Error::invalid("known-mass", m, format!("must be a mass in [1e-6, {MAX_MASS:e}] kg")));
        }
    }
    let names = unknown_names(spec);
    let p = names.len();
    if NJ * n < 2 * p {
        return Err(Error::invalid(
            "log",
            format!("{n} samples"),
            format!("too few for {p} unknowns: give at least {}", (2 * p).div_ceil(NJ)),
        ));
    }
    let blocks: Vec<(DMatrix<f64>, Vector6<f64>)> =
        (0..n).map(|k| rows(robot, spec, (&q[k], &qd[k], &qdd[k], &tau[k]))).collect();
    if let Some(k) =
        blocks.iter().position(|(b, d)| !(b.iter().all(|x| x.is_finite()) && d.iter().all(|x| x.is_finite())))
    {
        return Err(Error::invalid("log", format!("sample {k}"), "gives a torque or regressor that is not finite"));
    }
    let solve = |w: &[f64; NJ]| -> (DMatrix<f64>, DVector<f64>) {
        let (mut a, mut b) = (DMatrix::zeros(p, p), DVector::zeros(p));
        for (block, d) in &blocks {
            for i in 0..NJ {
                let row = block.row(i);
                a += w[i] * row.transpose() * row;
                b += w[i] * row.transpose() * d[i];
            }
        }
        (a, b)
    };
    // The normal matrix unweighted: its conditioning and null directions.
    let (a1, b1) = solve(&[1.0; NJ]);
    let eig = a1.clone().symmetric_eigen();
    let (lmax, lmin) = (eig.eigenvalues.max(), eig.eigenvalues.min());
    if lmax.is_nan() || lmax <= 0.0 {
        return Err(Error::invalid(
            "log",
            "the motion",
            "excites no payload parameter (the arm does not move, or the torques are all the model's)",
        ));
    }
    let null: Vec<usize> = (0..p).filter(|&j| eig.eigenvalues[j] <= UNEXCITED * lmax).collect();
    if !null.is_empty() {
        let mut weak: Vec<&str> = Vec::new();
        for &j in &null {
            let v = eig.eigenvectors.column(j);
            for (k, name) in names.iter().enumerate() {
                if v[k].abs() > 0.3 && !weak.contains(&name.as_str()) {
                    weak.push(name);
                }
            }
        }
        return Err(Error::invalid(
            "log",
            "the motion",
            format!(
                "does not excite {} (the regressor's condition number exceeds 1e6): move more joints, faster, in more directions",
                weak.join(", ")
            ),
        ));
    }
    let condition_number = (lmax / lmin).sqrt();
    let fit = |a: &DMatrix<f64>, b: &DVector<f64>| a.clone().cholesky().map(|c| c.solve(b));
    let x1 =
        fit(&a1, &b1).ok_or_else(|| Error::invalid("log", "the motion", "gives a singular least-squares problem"))?;
    let residuals = |x: &DVector<f64>| -> [f64; NJ] {
        let mut ss = [0.0; NJ];
        for (block, d) in &blocks {
            let r = d - block * x;
            for i in 0..NJ {
                ss[i] += r[i] * r[i];
            }
        }
        ss
    };
    // Second pass: each joint weighted by the inverse of its residual variance.
    let dof = (n as f64 - p as f64 / NJ as f64).max(1.0);
    let ss1 = residuals(&x1);
    let floor = ss1.iter().copied().fold(0.0, f64::max) / dof * 1e-12 + f64::MIN_POSITIVE;
    let w: [f64; NJ] = std::array::from_fn(|i| 1.0 / (ss1[i] / dof).max(floor));
    let (a2, b2) = solve(&w);
    let chol = a2
        .clone()
        .cholesky()
        .ok_or_else(|| Error::invalid("log", "the motion", "gives a singular weighted problem"))?;
    let x = chol.solve(&b2);
    let ss = residuals(&x);
    let weighted: f64 = (0..NJ).map(|i| w[i] * ss[i]).sum();
    let s2 = weighted / ((NJ * n) as f64 - p as f64).max(1.0);
    let cov = chol.inverse() * s2;

    // The ten parameters (with a given mass in front), their covariance.
    let skip = usize::from(spec.known_mass.is_some());
    let mut pi = SMatrix::<f64, NP, 1>::zeros();
    let mut cov_pi = SMatrix::<f64, NP, NP>::zeros();
    if let Some(m) = spec.known_mass {
        pi[0] = m;
    }
    for a in skip..NP {
        pi[a] = x[a - skip];
        for b in skip..NP {
            cov_pi[(a, b)] = cov[(a - skip, b - skip)];
        }
    }
    let (mass, com, inertia) = payload_of_parameters(&pi)
        .ok_or_else(|| Error::invalid("log", "the estimate", "has no mass (m = 0): the torques carry no payload"))?;
    // The Jacobian of (m, c, I_c) in π by central differences, for their standard deviations.
    let out = |pi: &SMatrix<f64, NP, 1>| -> SMatrix<f64, NP, 1> {
        let (m, c, i) =
            payload_of_parameters(pi).unwrap_or((f64::NAN, Vector3::repeat(f64::NAN), Matrix3::repeat(f64::NAN)));
        let mut v = SMatrix::<f64, NP, 1>::from_column_slice(&[m, c.x, c.y, c.z, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        v.fixed_rows_mut::<6>(4).copy_from_slice(&inertia_entries(&i));
        v
    };
    let mut jac = SMatrix::<f64, NP, NP>::zeros();
    for k in 0..NP {
        let h = 1e-6 * pi[k].abs().max(1e-6);
        let (mut up, mut down) = (pi, pi);
        up[k] += h;
        down[k] -= h;
        jac.set_column(k, &((out(&up) - out(&down)) / (2.0 * h)));
    }
    let cov_out = jac * cov_pi * jac.transpose();
    let sd = |k: usize| cov_out[(k, k)].max(0.0).sqrt();
    let friction = spec.friction.then(|| {
        std::array::from_fn(|i| {
            let (v, c) = (NP - skip + 2 * i, NP - skip + 2 * i + 1);
            [x[v], x[c], cov[(v, v)].max(0.0).sqrt(), cov[(c, c)].max(0.0).sqrt()]
        })
    });
    let inertia_std: [f64; 6] = [sd(4), sd(5), sd(6), sd(7), sd(8), sd(9)];
    let sigma = inertia_std.iter().copied().fold(0.0, f64::max);
    let violations = violations(mass, &com, &inertia, if sigma.is_finite() { sigma } else { 0.0 });
    Ok(PayloadEstimate {
        mass,
        com,
        inertia,
        mass_std: if skip == 1 { 0.0 } else { sd(0) },
        com_std: Vector3::new(sd(1), sd(2), sd(3)),
        inertia_std,
        parameters: std::array::from_fn(|k| pi[k]),
        parameters_std: std::array::from_fn(|k| cov_pi[(k, k)].max(0.0).sqrt()),
        friction,
        condition_number,
        residual_rms: std::array::from_fn(|i| (ss[i] / n as f64).sqrt()),
        physical: violations.is_empty(),
        violations,
        samples: n,
    })
}

/// The part of the physical checks' tolerance that does not come from the noise, per kilogram
/// of payload (m²): (1 mm)², the inertia of a point mass 1 mm from where the estimate puts
/// it. A point mass sits on the checks' boundary, and the rates derived from sampled angles
/// move its estimate by about 1e-8 kg·m² (fourth-order stencils at 100 Hz).
pub const POINT_MASS_RESOLUTION_M2: f64 = 1e-6;

/// The inequalities of a real body that (m, I_c) break: m > 0, and the checks of
/// [`physical_violations_within`] (positive semi-definite, the triangle inequalities) by
/// more than their tolerance, three standard deviations `sigma` of the inertia and
/// [`POINT_MASS_RESOLUTION_M2`]·m (an estimate within its error of a real body is one).
fn violations(mass: f64, com: &Vector3<f64>, inertia: &Matrix3<f64>, sigma: f64) -> Vec<String> {
    let mut v = Vec::new();
    if mass.is_nan() || mass <= 0.0 {
        v.push(format!("m > 0 (m = {mass:.6e} kg)"));
    }
    let body = Inertial { mass, rho: *com, inertia: *inertia };
    let broken = physical_violations_within("payload", &body, 3.0 * sigma + POINT_MASS_RESOLUTION_M2 * mass.abs());
    v.extend(broken.iter().filter(|x| x.rule != "mass ≥ 0").map(ToString::to_string));
    v
}

/// `STEM.payload.json`: the estimate for scripts, SI units, the centre of mass and the
/// inertia in F7 (the inertia about the centre of mass as IXX, IYY, IZZ, IXY, IXZ, IYZ, the
/// order of `--payload-inertia`), `std` one standard deviation of each. Fails, writing
/// nothing, on a figure that is not finite.
///
/// ```text
/// { "format": "m16ib-payload", "version": 1, "robot": …, "samples": …,
///   "mass_kg": …, "com_m": [x, y, z], "inertia_kgm2": [IXX, IYY, IZZ, IXY, IXZ, IYZ],
///   "std": { "mass_kg": …, "com_m": […], "inertia_kgm2": […] },
///   "parameters": […10], "parameters_std": […10],   π: m, m·c, I about O7 (I_xx, I_xy, I_yy, I_xz, I_yz, I_zz)
///   "condition_number": …, "residual_rms_nm": […6], "physical": true | false, "violations": […],
///   "friction": null | [ { "joint": 1, "viscous_nms_per_rad": …, "coulomb_nm": …,
///                          "viscous_std": …, "coulomb_std": … }, … ] }
/// ```
pub fn to_json_string(e: &PayloadEstimate, robot: &Robot) -> Result<String> {
    let i = &e.inertia;
    let figures: Vec<f64> = [e.mass, e.mass_std, e.condition_number]
        .into_iter()
        .chain(e.com.iter().copied())
        .chain(e.com_std.iter().copied())
        .chain(i.iter().copied())
        .chain(e.inertia_std)
        .chain(e.parameters)
        .chain(e.parameters_std)
        .chain(e.residual_rms)
        .collect();
    if figures.iter().any(|x| !x.is_finite()) {
        return Err(Error::invalid("payload", "the estimate", "is not finite; nothing is written"));
    }
    let friction = e.friction.map(|f| {
        f.iter()
            .enumerate()
            .map(|(j, v)| {
                serde_json::json!({ "joint": j + 1, "viscous_nms_per_rad": v[0], "coulomb_nm": v[1], "viscous_std": v[2], "coulomb_std": v[3] })
            })
            .collect::<Vec<_>>()
    });
    let doc = serde_json::json!({
        "format": "m16ib-payload",
        "version": 1,
        "robot": robot.names().robot,
        "samples": e.samples,
        "mass_kg": e.mass,
        "com_m": [e.com.x, e.com.y, e.com.z],
        "inertia_kgm2": inertia_entries(i),
        "std": {
            "mass_kg": e.mass_std,
            "com_m": [e.com_std.x, e.com_std.y, e.com_std.z],
            "inertia_kgm2": e.inertia_std,
        },
        "parameters": e.parameters,
        "parameters_std": e.parameters_std,
        "condition_number": e.condition_number,
        "residual_rms_nm": e.residual_rms,
        "physical": e.physical,
        "violations": e.violations,
        "friction": friction,
    });
    let mut text = serde_json::to_string_pretty(&doc)
        .map_err(|err| Error::invalid("payload", "JSON", format!("could not be encoded: {err}")))?;
    text.push('\n');
    Ok(text)
}
