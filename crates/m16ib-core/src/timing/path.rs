//! The report's Cartesian path ("Path development"; Annex `Tp3.m`): a
//! straight line at constant orientation Q_f,
//!
//! p(t) = p_0 + H s(t) d,   s(t) = t/T − sin(2πt/T)/(2π),
//!
//! so the speed ṡ = (1 − cos(2πt/T))/T and the acceleration
//! s̈ = 2π sin(2πt/T)/T² both start and end at zero.

use nalgebra::{Matrix3, Vector3, Vector6};
use std::f64::consts::TAU;

use crate::math::consts::{JOB_BYTES_PER_SAMPLE, MAX_DURATION, MAX_JOB_BYTES, MAX_LENGTH, MAX_PATH_SPEED, MAX_POINTS};
use crate::math::error::{bytes as bytes_text, Error, Number, Result};
use crate::math::pose::{check_pose, pose, Pose};
use crate::model::presets;

/// A straight line at constant orientation with the report's s(t) profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinePath {
    /// Start point p_0 of F_7's origin, base frame (m). The report: (−0.2, 0.6, 0.38).
    pub start: Vector3<f64>,
    /// Constant orientation Q_f of F_7 in the base frame. The report's eq. (1).
    pub orientation: Matrix3<f64>,
    /// Unit direction d of the motion, base frame. The report: +z.
    pub direction: Vector3<f64>,
    /// Distance H travelled (m). The report: 0.2.
    pub height: f64,
    /// Duration T (s). The report: 10.
    pub duration: f64,
    /// Sample period dt (s); T/dt must be a whole number. The report: 0.04.
    pub dt: f64,
}

impl Default for LinePath {
    /// The report's lift: 0.2 m up from (−0.2, 0.6, 0.38) m in 10 s, sampled
    /// every 0.04 s (start and orientation: the default preset's task,
    /// [`presets::Preset::lift_start`]).
    fn default() -> Self {
        let preset = presets::default_preset();
        LinePath {
            start: preset.lift_start,
            orientation: preset.lift_orientation,
            direction: Vector3::z(),
            height: 0.2,
            duration: 10.0,
            dt: 0.04,
        }
    }
}

/// The pose of F_7 and its twist and twist rate (rows ω then v, base frame) at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathSample {
    /// Time t (s).
    pub t: f64,
    /// Desired pose of F_7.
    pub pose: Pose,
    /// ẋ = [ω; ṗ].
    pub xd: Vector6<f64>,
    /// ẍ = [ω̇; p̈].
    pub xdd: Vector6<f64>,
}

impl LinePath {
    /// Checks every field; names the offending parameter.
    pub fn validate(&self) -> Result<()> {
        if !self.start.iter().all(|x| x.abs() <= MAX_LENGTH) {
            return Err(Error::invalid(
                "start",
                format!("{:?}", self.start.as_slice()),
                format!("must be finite, each coordinate within ±{} m", Number(MAX_LENGTH)),
            ));
        }
        check_pose(&pose(self.orientation, self.start)).map_err(|_| {
            Error::invalid("orientation", format!("{:?}", self.orientation.as_slice()), "must be a rotation matrix")
        })?;
        let n = self.direction.norm();
        if !n.is_finite() || (n - 1.0).abs() > 1e-9 {
            return Err(Error::invalid(
                "direction",
                format!("{:?}", self.direction.as_slice()),
                "must be a unit vector",
            ));
        }
        if !(0.0..=MAX_LENGTH).contains(&self.height) {
            return Err(Error::invalid(
                "height",
                Number(self.height),
                format!("must be a distance in [0, {}] m", Number(MAX_LENGTH)),
            ));
        }
        if !(self.duration > 0.0 && self.duration <= MAX_DURATION) {
            return Err(Error::invalid(
                "time",
                Number(self.duration),
                format!("must be a duration in (0, {}] s", Number(MAX_DURATION)),
            ));
        }
        let peak_speed = 2.0 * self.height / self.duration;
        if peak_speed > MAX_PATH_SPEED {
            return Err(Error::invalid(
                "time",
                Number(self.duration),
                format!(
                    "height = {} m in time = {} s peaks at 2·height/time = {} m/s, beyond {} m/s: \
                     choose a longer time or a shorter height",
                    Number(self.height),
                    Number(self.duration),
                    Number(peak_speed),
                    Number(MAX_PATH_SPEED)
                ),
            ));
        }
        if !self.dt.is_finite() || self.dt <= 0.0 || self.dt >= self.duration {
            return Err(Error::invalid(
                "dt",
                Number(self.dt),
                format!("must lie in (0, time) = (0, {}) s", Number(self.duration)),
            ));
        }
        let steps = self.duration / self.dt;
        let (time, dt) = (Number(self.duration), Number(self.dt));
        if steps > MAX_POINTS as f64 {
            return Err(Error::invalid(
                "dt",
                dt,
                format!(
                    "time = {time} s at dt = {dt} s gives {} samples; at most {MAX_POINTS} are allowed",
                    Number(steps.round())
                ),
            ));
        }
        let bytes = (steps + 1.0) * JOB_BYTES_PER_SAMPLE as f64;
        if bytes > MAX_JOB_BYTES as f64 {
            return Err(Error::invalid(
                "dt",
                dt,
                format!(
                    "time = {time} s at dt = {dt} s gives {:.0} samples, which need about {} of memory; \
                     at most {} ({} samples) are allowed: choose a larger dt or a shorter time",
                    steps + 1.0,
                    bytes_text(bytes as u64),
                    bytes_text(MAX_JOB_BYTES),
                    MAX_JOB_BYTES / JOB_BYTES_PER_SAMPLE
                ),
            ));
        }
        if (steps - steps.round()).abs() > 1e-9 * steps {
            return Err(Error::invalid(
                "dt",
                dt,
                format!("must divide time = {time} s into whole steps (it gives {steps:.4})"),
            ));
        }
        Ok(())
    }

    /// The unit vector along `v`, the direction of motion as a user gives it
    /// (any length): scaled by its largest component before it is
    /// normalised, so that neither a tiny nor a huge vector overflows. Fails,
    /// quoting `v`, for a zero or non-finite vector.
    ///
    /// ```
    /// let d = m16ib_core::timing::path::LinePath::unit_direction([0.0, 1e200, 1e200]).unwrap();
    /// assert!((d.norm() - 1.0).abs() < 1e-15 && (d.y - d.z).abs() < 1e-15);
    /// ```
    pub fn unit_direction(v: [f64; 3]) -> Result<Vector3<f64>> {
        let v = Vector3::from(v);
        let scale = v.amax();
        if !v.iter().all(|x| x.is_finite()) || scale == 0.0 {
            return Err(Error::invalid(
                "direction",
                format!("{:?}", v.as_slice()),
                "must be a finite vector other than zero",
            ));
        }
        Ok((v / scale).normalize())
    }

    /// Number of samples, T/dt + 1 (251 for the report).
    pub fn len(&self) -> usize {
        (self.duration / self.dt).round() as usize + 1
    }

    /// Never empty: a valid path has at least two samples.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Time of sample k: t_k = k·dt.
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.dt
    }

    /// s(t), ṡ(t), s̈(t).
    pub fn profile(&self, t: f64) -> (f64, f64, f64) {
        let tt = self.duration;
        let (sn, cs) = (TAU * t / tt).sin_cos();
        (t / tt - sn / TAU, (1.0 - cs) / tt, TAU * sn / (tt * tt))
    }

    /// The desired pose, twist and twist rate at time t.
    pub fn sample(&self, t: f64) -> PathSample {
        let (s, sd, sdd) = self.profile(t);
        let d = self.direction * self.height;
        let mut xd = Vector6::zeros();
        let mut xdd = Vector6::zeros();
        xd.fixed_rows_mut::<3>(3).copy_from(&(d * sd));
        xdd.fixed_rows_mut::<3>(3).copy_from(&(d * sdd));
        PathSample { t, pose: pose(self.orientation, self.start + d * s), xd, xdd }
    }
}
