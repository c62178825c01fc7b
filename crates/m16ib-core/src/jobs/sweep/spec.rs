//! The sweep's grid: the three axes (a list `a,b,c` or a range `start:stop:step`), the time
//! axis's `min`, the settings every point shares, and the grid's description for messages.

use crate::jobs::lift::LiftSpec;
use crate::jobs::limits::Limits;
use crate::math::error::{Error, Number, Result};
use crate::model::drives::Drives;

/// Most grid points of one sweep (about 300 bytes of CSV each).
pub const MAX_SWEEP_POINTS: usize = 1_000_000;

/// The values of one grid axis, in order.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis(pub Vec<f64>);

impl Axis {
    /// Parses a SPEC for the parameter `name`: a list `a,b,c` (at least one finite number), or a
    /// range `start:stop:step` (step ≠ 0 pointing from start to stop): start + k·step for
    /// k = 0, 1, … up to stop, which is included when it falls on the grid (within 1e-9 step).
    /// Each value is computed as the decimal it stands for (`0.1:0.3:0.1` gives the f64s of
    /// 0.1, 0.2 and 0.3, as if typed), so a row's point is `m16ib lift`'s for the same text.
    ///
    /// ```
    /// use m16ib_core::jobs::sweep::Axis;
    /// assert_eq!(Axis::parse("mass", "0.1:0.3:0.1").unwrap().0, [0.1, 0.2, 0.3]);
    /// assert_eq!(Axis::parse("mass", "1,2.5").unwrap().0, [1.0, 2.5]);
    /// assert_eq!(Axis::parse("time", "10:5:-2.5").unwrap().0, [10.0, 7.5, 5.0]);
    /// assert!(Axis::parse("mass", "1:2:0").is_err());
    /// ```
    pub fn parse(name: &'static str, spec: &str) -> Result<Axis> {
        let bad = |why: String| Error::invalid(name, spec, why);
        let number = |s: &str| -> Result<f64> {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| bad(format!("'{s}' is not a finite number")))
        };
        let parts: Vec<&str> = spec.split(':').collect();
        let values = match parts.as_slice() {
            [_] => spec.split(',').map(number).collect::<Result<Vec<f64>>>()?,
            [a, b, c] => {
                let (start, stop, step) = (number(a)?, number(b)?, number(c)?);
                if step == 0.0 || (stop - start) * step < 0.0 {
                    return Err(bad("the step must be nonzero and point from start to stop".into()));
                }
                let steps = ((stop - start) / step * (1.0 + 1e-12) + 1e-9).floor();
                if steps >= MAX_SWEEP_POINTS as f64 {
                    return Err(bad(format!("gives more than {MAX_SWEEP_POINTS} values")));
                }
                let decimal = Decimal::of(&[a, c]);
                (0..=steps as usize)
                    .map(|k| decimal.map_or(start + k as f64 * step, |d| d.value(start, step, k)))
                    .collect()
            }
            _ => return Err(bad("expected a list a,b,c or a range start:stop:step".into())),
        };
        Ok(Axis(values))
    }
}

/// A range whose start and step are decimals of at most 15 places: start + k·step computed in
/// whole units of the last place, divided once (so 0.1 + 2·0.1 is the f64 of 0.3).
#[derive(Clone, Copy)]
struct Decimal {
    scale: f64,
}

impl Decimal {
    fn of(texts: &[&str]) -> Option<Decimal> {
        let mut places = 0;
        for t in texts {
            let t = t.trim();
            if t.contains(['e', 'E']) {
                return None;
            }
            places = places.max(t.split_once('.').map_or(0, |(_, f)| f.len()));
        }
        (places <= 15).then(|| Decimal { scale: 10f64.powi(places as i32) })
    }

    fn value(self, start: f64, step: f64, k: usize) -> f64 {
        let (a, s) = ((start * self.scale).round(), (step * self.scale).round());
        if (a + k as f64 * s).abs() < 2f64.powi(53) {
            (a + k as f64 * s) / self.scale
        } else {
            start + k as f64 * step
        }
    }
}

/// The time axis: durations (s), or the shortest feasible one at each point (`--time min`).
#[derive(Clone, Debug, PartialEq)]
pub enum Times {
    /// The durations T to sweep.
    Fixed(Axis),
    /// The shortest T of [`shortest_lift`](crate::jobs::min_time::shortest_lift), with the sample count of the lift template.
    Min,
}

impl Times {
    /// `min`, or an [`Axis`] SPEC of durations.
    pub fn parse(spec: &str) -> Result<Times> {
        if spec.trim() == "min" {
            Ok(Times::Min)
        } else {
            Axis::parse("time", spec).map(Times::Fixed)
        }
    }

    fn len(&self) -> usize {
        match self {
            Times::Fixed(a) => a.0.len(),
            Times::Min => 1,
        }
    }
}

/// Everything a sweep needs besides the robots.
#[derive(Clone, Debug)]
pub struct SweepSpec {
    /// Payload masses (kg): one robot per value carries it.
    pub mass: Axis,
    /// Heights H (m).
    pub height: Axis,
    /// Durations T (s), or `min`.
    pub time: Times,
    /// The lift of every point (start, direction, orientation, dt, q0, IK, rates); its height
    /// and duration are the grid's (with [`Times::Min`] its duration is the search's first
    /// guess and with `dt` sets the sample count, as in `m16ib lift --time min`).
    pub lift: LiftSpec,
    /// The limits every point is judged against.
    pub limits: Limits,
    /// The drives, if any.
    pub drives: Option<Drives>,
    /// Seconds holding the final pose, for the motors' RMS torque over the cycle.
    pub dwell: f64,
    /// Threads (0: every core).
    pub threads: usize,
}

impl SweepSpec {
    /// Grid points: |mass| · |height| · |time|.
    pub fn points(&self) -> usize {
        self.mass.0.len() * self.height.0.len() * self.time.len()
    }

    /// Grid point `index` as (mass index, height, duration; `None` for `min`).
    pub fn point(&self, index: usize) -> (usize, f64, Option<f64>) {
        let nt = self.time.len();
        let nh = self.height.0.len();
        let (m, h, t) = (index / (nh * nt), (index / nt) % nh, index % nt);
        let time = match &self.time {
            Times::Fixed(a) => Some(a.0[t]),
            Times::Min => None,
        };
        (m, self.height.0[h], time)
    }

    /// Refuses, naming the parameter, an empty or too large grid, and heights and durations
    /// the lift refuses at every mass ([`crate::timing::path::LinePath::validate`]).
    pub fn validate(&self) -> Result<()> {
        for (name, n) in [("mass", self.mass.0.len()), ("height", self.height.0.len()), ("time", self.time.len())] {
            if n == 0 {
                return Err(Error::invalid(name, "", "needs at least one value"));
            }
        }
        let n = self.mass.0.len().saturating_mul(self.height.0.len()).saturating_mul(self.time.len());
        if n > MAX_SWEEP_POINTS {
            return Err(Error::invalid(
                "mass",
                n,
                format!("× height × time gives more than {MAX_SWEEP_POINTS} points"),
            ));
        }
        let durations = match &self.time {
            Times::Fixed(a) => a.0.clone(),
            Times::Min => vec![self.lift.path.duration],
        };
        for &h in &self.height.0 {
            for &t in &durations {
                let mut path = self.lift.path;
                (path.height, path.duration) = (h, t);
                path.validate()?;
            }
        }
        Ok(())
    }
}

/// A sweep's points as text for messages: `3 masses × 2 heights × 4 times = 24 points`.
pub fn describe(spec: &SweepSpec) -> String {
    let plural = |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
    let times = match &spec.time {
        Times::Fixed(a) => plural(a.0.len(), "time", "times"),
        Times::Min => "the shortest time".to_string(),
    };
    format!(
        "{} × {} × {times} = {} (dt {} s)",
        plural(spec.mass.0.len(), "mass", "masses"),
        plural(spec.height.0.len(), "height", "heights"),
        plural(spec.points(), "point", "points"),
        Number(spec.lift.path.dt)
    )
}
