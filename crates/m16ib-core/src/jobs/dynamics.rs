//! The `dynamics` job: the inverse dynamics of any sampled trajectory. Read
//! the joint angles θ_k (a `.trj` or a CSV), get θ̇ and θ̈ from the samples
//! (or take them from the file), run the Newton–Euler recursions
//! (eqs. 2–17) at every sample.

use std::path::Path;

use crate::io::csv::{read_csv, TIME_TOLERANCE};
use crate::io::trj::read_trj;
use crate::kinematics::rates::{finite_difference_rates, RateMethod};
use crate::math::choice::Choice;
use crate::math::consts::{JOB_BYTES_PER_SAMPLE, MAX_JOB_BYTES};
use crate::math::error::{self, Error, Number, Result};
use crate::model::robot::Robot;
use crate::timing::differentiate::{central_difference_rates, is_uniform, rates_on_times};
use crate::timing::trajectory::Trajectory;

/// Where θ̇ and θ̈ come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SampleRates {
    /// Second-order central differences, one-sided at the ends
    /// ([`central_difference_rates`]; on uneven samples [`rates_on_times`]); needs ≥ 4 samples.
    #[default]
    Central,
    /// The report's backward differences θ̇_k = (θ_k − θ_{k−1})/dt, θ̇_0 = 0 (first order, lagging dt/2).
    Backward,
    /// Backward differences and the causal 4-tap moving average the report plots (lagging 2 dt).
    BackwardFiltered,
    /// The qd and qdd columns of the input (a CSV written by `lift`).
    Given,
}

impl Choice for SampleRates {
    const ALL: &'static [SampleRates] =
        &[SampleRates::Central, SampleRates::Backward, SampleRates::BackwardFiltered, SampleRates::Given];

    /// `file` for [`SampleRates::Given`]: the rates of the input file.
    fn name(self) -> &'static str {
        match self {
            SampleRates::Central => "central",
            SampleRates::Backward => "backward",
            SampleRates::BackwardFiltered => "backward-filtered",
            SampleRates::Given => "file",
        }
    }

    fn about(self) -> &'static str {
        match self {
            SampleRates::Central => "Second-order central differences, second-order one-sided at both ends",
            SampleRates::Backward => "Backward differences (the report's Annex), first order",
            SampleRates::BackwardFiltered => {
                "Backward differences and a 4-tap moving average (as the report plots them)"
            }
            SampleRates::Given => "The qd and qdd columns of the input CSV",
        }
    }
}

/// The trajectory in `path`: a CSV ([`read_csv`]) when the name ends in
/// `.csv` (any case), else a `.trj` ([`read_trj`]) with t_k = k·dT.
pub fn read_trajectory(path: &Path) -> Result<Trajectory> {
    let is_csv = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    if is_csv {
        read_csv(path)
    } else {
        read_trj(path).map(|f| f.to_trajectory())
    }
}

/// θ̇, θ̈ and τ of `input` (which needs t, dt and q; qd and qdd only for
/// [`SampleRates::Given`]). The result keeps the input's t, dt and q.
pub fn dynamics(robot: &Robot, input: &Trajectory, rates: SampleRates) -> Result<Trajectory> {
    let n = input.q.len();
    if n == 0 || input.t.len() != n {
        return Err(Error::invalid(
            "trajectory",
            format!("{n} angles, {} times", input.t.len()),
            "needs ≥ 1 sample and one t per sample",
        ));
    }
    if !(input.dt.is_finite() && input.dt > 0.0) {
        return Err(Error::invalid("dt", Number(input.dt), "must be a finite sample period > 0 s"));
    }
    let bytes = n as u64 * JOB_BYTES_PER_SAMPLE;
    if bytes > MAX_JOB_BYTES {
        return Err(Error::invalid(
            "trajectory",
            format!("{n} samples"),
            format!(
                "would need about {} of memory; at most {} ({} samples) are allowed",
                error::bytes(bytes),
                error::bytes(MAX_JOB_BYTES),
                MAX_JOB_BYTES / JOB_BYTES_PER_SAMPLE
            ),
        ));
    }
    // Every value of the input finite and within the bounds of `consts`.
    if let Some(o) = input.first_out_of_bounds() {
        return Err(Error::invalid("trajectory", format!("sample {}", o.sample), o.to_string()));
    }
    let uniform = is_uniform(&input.t, input.dt, TIME_TOLERANCE);
    if !uniform && matches!(rates, SampleRates::Backward | SampleRates::BackwardFiltered) {
        return Err(Error::invalid(
            "rates",
            rates.name(),
            "needs uniform samples; these are uneven (a recorded stream): use `central`, or resample them",
        ));
    }
    let (qd, qdd) = match rates {
        SampleRates::Central if !uniform => rates_on_times(&input.q, &input.t)?,
        SampleRates::Central => central_difference_rates(&input.q, input.dt)?,
        SampleRates::Backward => finite_difference_rates(&input.q, input.dt, RateMethod::FiniteDifference),
        SampleRates::BackwardFiltered => {
            finite_difference_rates(&input.q, input.dt, RateMethod::FiniteDifferenceFiltered)
        }
        SampleRates::Given => {
            if input.qd.len() != n || input.qdd.len() != n {
                return Err(Error::invalid(
                    "rates",
                    "file",
                    "the input has no qd and qdd (a CSV written by `lift` has them, as does a plan with \
                     velocities and accelerations; a recorded or resampled stream does not)",
                ));
            }
            (input.qd.clone(), input.qdd.clone())
        }
    };
    let mut out = Trajectory { dt: input.dt, t: input.t.clone(), q: input.q.clone(), qd, qdd, ..Default::default() };
    if rates != SampleRates::Given {
        out.check_bounds("the joint rates from the samples", || {
            format!(
                "dT = {} s is too small for the steps between the samples (or the angles jump there)",
                Number(input.dt)
            )
        })?;
    }
    out.tau = (0..n).map(|k| robot.rnea(&out.q[k], &out.qd[k], &out.qdd[k])).collect();
    out.check_bounds("the torques", || "the trajectory asks for more than the model can compute".to_string())?;
    Ok(out)
}
