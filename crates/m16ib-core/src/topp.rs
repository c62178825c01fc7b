//! Time-optimal path parameterisation by reachability analysis (TOPP-RA):
//! Pham and Pham, "A new approach to time-optimal path parameterization based
//! on reachability analysis", IEEE Trans. Robotics 34(3), 2018.
//!
//! On a grid 0 = s_0 < … < s_N = 1 of the path parameter, stage i has the
//! unknowns x_i = ṡ²(s_i) and u_i = s̈, constant on [s_i, s_{i+1}], so that
//! x_{i+1} = x_i + 2Δ_i u_i (Δ_i = s_{i+1} − s_i). Every constraint is linear
//! in (u, x) at each grid point (collocation, the paper's §III-B):
//!
//! ```text
//! lo_r ≤ a_r·u + b_r·x ≤ hi_r      (rows r of stage i: accelerations, torques)
//! 0 ≤ x ≤ x̄_i                       (speed bounds)
//! ```
//!
//! - Backward pass (§IV, Algorithm 1): the controllable sets K_N = {0} (the
//!   path ends at rest) and K_i = {x feasible at i : ∃u feasible at i with
//!   x + 2Δ_i u ∈ K_{i+1}}, intervals [k̲_i, k̄_i].
//! - Forward pass: x_0 = 0 (the path starts at rest; it must lie in K_0), then
//!   greedily the largest u_i that keeps x_{i+1} in K_{i+1}.
//!
//! Each step is a linear program in two variables, solved exactly without an
//! LP solver: for a given x the feasible u form the interval [max_j L_j(x),
//! min_k H_k(x)] of the lower and upper bounds the rows put on u (each linear
//! in x), so x is feasible exactly when L_j(x) ≤ H_k(x) for every pair (j, k):
//! one linear inequality in x per pair. K_i is the interval they leave.
//!
//! The constraints hold at the grid points; in between, s̈ is constant and
//! ṡ² linear in s, and the limits are met up to the variation of the path's
//! coefficients over one interval (a discretisation error O(Δ)).

use crate::error::{Error, Result};

/// One constraint row: lo ≤ a·u + b·x ≤ hi, and what it limits (for reports).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Row {
    /// Coefficient of u = s̈.
    pub a: f64,
    /// Coefficient of x = ṡ².
    pub b: f64,
    /// Lower bound (may be −∞).
    pub lo: f64,
    /// Upper bound (may be +∞).
    pub hi: f64,
    /// What the row limits, for the caller (e.g. joint and quantity, packed).
    pub tag: u32,
}

/// The bounds one row puts on u at a given x: lo + β·x ≤ u ≤ hi + β·x (lo may
/// be −∞, hi +∞). Every bound on u is a line in x; the two of a row share β.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Band {
    beta: f64,
    lo: f64,
    hi: f64,
    tag: u32,
}

impl Band {
    /// Its lower and upper bound on u at x.
    #[inline(always)]
    fn at(&self, x: f64) -> (f64, f64) {
        let v = self.beta * x;
        (self.lo + v, self.hi + v)
    }
}

/// One grid point in [`Constraints`].
#[derive(Clone, Copy, Debug)]
struct Point {
    /// Its bands are bands[start..start + len], then one slot (see [`Constraints`]).
    start: usize,
    len: usize,
    /// x̄: the largest x the speed bounds allow, and what bounds it.
    x_max: f64,
    x_max_tag: u32,
    /// The range of x its rows without u leave, and what bounds it above.
    x_range: (f64, f64),
    x_range_tag: u32,
}

/// The constraints at every grid point, point after point, each row kept as
/// the band lo + βx ≤ u ≤ hi + βx it puts on u (rows without u as a range of x), in one array.
/// Each point's bands are followed by one slot for the band x + 2Δ_i u ∈
/// K_{i+1} (lo = k̲_{i+1}/2Δ_i, hi = k̄_{i+1}/2Δ_i, β = −1/2Δ_i), which the
/// backward pass of [`topp_ra`] writes and the forward pass reads. Built by
/// [`Constraints::next_point`], then [`Constraints::push`] and
/// [`Constraints::bound_x`] for that point.
#[derive(Clone, Debug, Default)]
pub struct Constraints {
    bands: Vec<Band>,
    points: Vec<Point>,
}

impl Constraints {
    /// Room for `points` grid points of about `rows` rows each.
    pub fn with_capacity(points: usize, rows: usize) -> Self {
        Constraints { bands: Vec::with_capacity(points * (rows + 1)), points: Vec::with_capacity(points) }
    }

    /// Starts the next grid point: no rows yet, x̄ = +∞.
    pub fn next_point(&mut self) {
        if !self.points.is_empty() {
            self.bands.push(Band::default()); // the previous point's slot
        }
        self.points.push(Point {
            start: self.bands.len(),
            len: 0,
            x_max: f64::INFINITY,
            x_max_tag: u32::MAX,
            x_range: (0.0, f64::INFINITY),
            x_range_tag: u32::MAX,
        });
    }

    /// The number of grid points.
    pub fn points(&self) -> usize {
        self.points.len()
    }

    /// True when no point's rows or speed bounds put an upper bound on u or x.
    pub fn is_unbounded(&self) -> bool {
        self.points.iter().all(|p| p.len == 0 && p.x_max == f64::INFINITY && p.x_range.1 == f64::INFINITY)
    }

    /// Adds a row to the current point (ignored when both bounds are infinite).
    #[inline(always)]
    pub fn push(&mut self, r: Row) {
        let Some(p) = self.points.last_mut() else {
            panic!("Constraints::push before next_point");
        };
        if !(r.lo.is_finite() || r.hi.is_finite()) {
            return;
        }
        if !bounds_u(&r) {
            // lo ≤ b x ≤ hi: a bound on x alone.
            let (lo, hi) = if r.b > 0.0 {
                (r.lo / r.b, r.hi / r.b)
            } else if r.b < 0.0 {
                (r.hi / r.b, r.lo / r.b)
            } else if r.lo > 0.0 || r.hi < 0.0 {
                (1.0, 0.0) // 0 ∉ [lo, hi]: infeasible
            } else {
                (f64::NEG_INFINITY, f64::INFINITY)
            };
            p.x_range.0 = p.x_range.0.max(lo);
            if hi < p.x_range.1 {
                (p.x_range.1, p.x_range_tag) = (hi, r.tag);
            }
            return;
        }
        // (lo − b x)/a and (hi − b x)/a; which is the lower bound depends on the sign of a.
        let (l, h) = if r.a > 0.0 { (r.lo, r.hi) } else { (r.hi, r.lo) };
        let inv = 1.0 / r.a;
        self.bands.push(Band { beta: -r.b * inv, lo: l * inv, hi: h * inv, tag: r.tag });
        p.len += 1;
    }

    /// Lowers the current point's x̄ to `x` if that is lower.
    pub fn bound_x(&mut self, x: f64, tag: u32) {
        let Some(p) = self.points.last_mut() else {
            panic!("Constraints::bound_x before next_point");
        };
        if x < p.x_max {
            (p.x_max, p.x_max_tag) = (x, tag);
        }
    }

    /// Point i's x̄ (+∞ for none) and what bounds it.
    pub fn x_max(&self, i: usize) -> (f64, u32) {
        (self.points[i].x_max, self.points[i].x_max_tag)
    }

    /// x̄ of every point.
    pub fn x_maxes(&self) -> Vec<f64> {
        self.points.iter().map(|p| p.x_max).collect()
    }

    /// The constraint with the least slack at point i for (u, x), relative to the
    /// width of what it allows (0: active), and its tag: the speed bound, the rows
    /// without u and each row's band.
    pub fn tightest(&self, i: usize, u: f64, x: f64) -> (f64, u32) {
        let p = &self.points[i];
        // The least slack / width, compared crosswise (widths > 0): one division in all.
        let mut best = (f64::INFINITY, 1.0, u32::MAX);
        let mut consider = |slack: f64, width: f64, tag: u32| {
            if slack * best.1 < best.0 * width {
                best = (slack, width, tag);
            }
        };
        if p.x_max.is_finite() && p.x_max > 0.0 {
            consider(p.x_max - x, p.x_max, p.x_max_tag);
        }
        if p.x_range.1.is_finite() && p.x_range.1 > 0.0 {
            consider(p.x_range.1 - x, p.x_range.1, p.x_range_tag);
        }
        for b in &self.bands[p.start..p.start + p.len] {
            let (lo, hi) = b.at(x);
            consider((hi - u).min(u - lo), (b.hi - b.lo).max(1e-300), b.tag);
        }
        (best.0 / best.1, best.2)
    }

    /// Writes point i's band x + 2Δ u ∈ [next.0, next.1] into its slot (i below
    /// the last point); returns its bands and the range of x its speed bound and
    /// rows without u leave.
    fn with_next(&mut self, i: usize, delta: f64, next: (f64, f64)) -> (&[Band], (f64, f64)) {
        let p = self.points[i];
        let k = 1.0 / (2.0 * delta);
        self.bands[p.start + p.len] = Band { beta: -k, lo: next.0 * k, hi: next.1 * k, tag: u32::MAX };
        (&self.bands[p.start..=p.start + p.len], (p.x_range.0, p.x_range.1.min(p.x_max)))
    }
}

/// True when the row bounds u: a ≠ 0 and not negligible beside b (else it
/// bounds x alone).
fn bounds_u(r: &Row) -> bool {
    r.a != 0.0 && r.a.abs() > 1e-12 * r.b.abs()
}

/// The time-optimal profile on the grid.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Profile {
    /// The grid s_0 … s_N.
    pub s: Vec<f64>,
    /// x_i = ṡ²(s_i).
    pub x: Vec<f64>,
    /// u_i = s̈ on [s_i, s_{i+1}] (N values).
    pub u: Vec<f64>,
    /// The controllable sets [k̲_i, k̄_i].
    pub controllable: Vec<(f64, f64)>,
    /// t_i, the time at s_i (t_0 = 0).
    pub t: Vec<f64>,
}

impl Profile {
    /// The duration t_N.
    pub fn duration(&self) -> f64 {
        self.t.last().copied().unwrap_or(0.0)
    }
}

/// The interval of x for which some u meets every band (empty: lo > hi).
///
/// φ(x) = max_j L_j(x) − min_k H_k(x) over the bands' lower bounds L_j and
/// upper bounds H_k is convex and piecewise linear, and x is feasible exactly
/// when φ(x) ≤ 0, so the feasible x form an interval. Each end is found by
/// Newton's method on φ from outside the interval ([`edge`]): from x̄ of the
/// speed bounds downwards and from x̲ upwards. A tangent of a convex function
/// lies below it, so no step overshoots the edge, and each step lands on a
/// crossing of two lines: a few steps over the m bands instead of the m² pairs
/// of the direct formulation ([`feasible_x_pairwise`], kept as the tests'
/// reference and as the fallback). Infinite bounds (one-sided rows) never bind.
fn feasible_x(bands: &[Band], xr: (f64, f64)) -> (f64, f64) {
    const EMPTY: (f64, f64) = (1.0, 0.0);
    if xr.0.is_nan() || xr.1.is_nan() || xr.0 > xr.1 {
        return EMPTY;
    }
    let cap = 4 * bands.len() + 4;
    match (edge(bands, xr.1, -1.0, cap), edge(bands, xr.0, 1.0, cap)) {
        (Edge::At(hi), Edge::At(lo)) if lo <= hi => (lo.max(xr.0), hi.min(xr.1)),
        (Edge::Empty, _) | (_, Edge::Empty) => EMPTY,
        _ => feasible_x_pairwise(bands, xr),
    }
}

/// What [`edge`] found.
#[derive(Debug, PartialEq)]
enum Edge {
    /// The end of the feasible interval.
    At(f64),
    /// No x is feasible.
    Empty,
    /// No answer within the step budget (degenerate rounding): use the pairwise scan.
    GaveUp,
}

/// The end of {x : φ(x) ≤ 0} reached from `start` moving in `dir` (−1: down
/// from an upper bound, possibly +∞; +1: up from a lower bound), by Newton
/// steps on φ with its one-sided slope in the direction of travel.
fn edge(bands: &[Band], start: f64, dir: f64, cap: usize) -> Edge {
    let finite_lo = bands.iter().filter(|b| b.lo.is_finite());
    let finite_hi = bands.iter().filter(|b| b.hi.is_finite());
    if finite_lo.clone().next().is_none() || finite_hi.clone().next().is_none() {
        return Edge::At(start); // φ = −∞: every x is feasible
    }
    let mut x = start;
    if x == f64::INFINITY {
        // From +∞: the lines that dominate there, the greatest slope among the lower
        // bounds and the least among the upper ones (ties by the offset).
        let by = |key: fn(&Band) -> (f64, f64)| {
            move |a: &&Band, b: &&Band| key(a).partial_cmp(&key(b)).unwrap_or(std::cmp::Ordering::Equal)
        };
        let (Some(l), Some(h)) = (finite_lo.max_by(by(|b| (b.beta, b.lo))), finite_hi.min_by(by(|b| (b.beta, b.hi))))
        else {
            return Edge::GaveUp;
        };
        let c = l.beta - h.beta;
        if c < 0.0 || (c == 0.0 && l.lo <= h.hi) {
            return Edge::At(x); // φ ≤ 0 far out: unbounded
        }
        if c == 0.0 {
            return Edge::Empty; // φ non-increasing and positive at +∞: positive everywhere
        }
        x = (h.hi - l.lo) / c;
    }
    if !x.is_finite() {
        return Edge::GaveUp;
    }
    for _ in 0..cap {
        // The active lines at x: the greatest lower bound and the least upper bound,
        // ties broken towards the slope seen when moving in `dir`.
        let (mut fl, mut l) = (f64::NEG_INFINITY, (0.0, 0.0));
        let (mut gh, mut h) = (f64::INFINITY, (0.0, 0.0));
        for b in bands {
            let (lo, hi) = b.at(x);
            if lo > fl || (lo == fl && dir * b.beta > dir * l.1) {
                (fl, l) = (lo, (b.lo, b.beta));
            }
            if hi < gh || (hi == gh && dir * b.beta < dir * h.1) {
                (gh, h) = (hi, (b.hi, b.beta));
            }
        }
        if fl <= gh {
            return Edge::At(x);
        }
        if dir * (l.1 - h.1) >= 0.0 {
            return Edge::Empty; // φ > 0 here and not falling in the direction of travel
        }
        // The crossing of the two active lines: the root of φ's tangent.
        let next = (h.0 - l.0) / (l.1 - h.1);
        if next.is_nan() || dir * (next - x) <= 0.0 {
            return Edge::At(x); // no progress: φ(x) > 0 by rounding only
        }
        x = next;
    }
    Edge::GaveUp
}

/// [`feasible_x`] by the direct formulation: one inequality c x ≤ d per pair of
/// a lower and an upper bound (finite ones); the tightest bound d/c on each side
/// is found by comparing fractions crosswise (d c′ < d′ c for positive
/// denominators), so that one division per side is left instead of one per pair.
fn feasible_x_pairwise(bands: &[Band], xr: (f64, f64)) -> (f64, f64) {
    // x ≤ up.0 / up.1 and x ≥ down.0 / down.1, denominators positive.
    let (mut up, mut down) = ((xr.1, 1.0), (xr.0, 1.0));
    for l in bands.iter().filter(|b| b.lo.is_finite()) {
        for h in bands.iter().filter(|b| b.hi.is_finite()) {
            // l.lo + l.beta x ≤ h.hi + h.beta x
            let (c, d) = (l.beta - h.beta, h.hi - l.lo);
            if c > 0.0 {
                if d * up.1 < up.0 * c {
                    up = (d, c);
                }
            } else if c < 0.0 {
                if d * down.1 < down.0 * c {
                    down = (-d, -c);
                }
            } else if d < 0.0 {
                return (1.0, 0.0);
            }
        }
    }
    (down.0 / down.1, up.0 / up.1)
}

/// The time-optimal profile over grid `s` (N + 1 points, increasing, from 0 to 1)
/// with `constraints` at each s_i (whose slots for the bounds by K_{i+1} it
/// fills; the rows are left as they are). Fails with the grid index where no
/// motion from rest can meet the constraints.
pub fn topp_ra(s: &[f64], constraints: &mut Constraints) -> Result<Profile> {
    let n = s.len();
    if n < 2
        || constraints.points() != n
        || s.windows(2).any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
    {
        return Err(Error::invalid("grid", format!("{n} points"), "needs ≥ 2 increasing points and one stage each"));
    }
    // Backward pass: K_N = {0} ∩ Ω_N, then K_i from K_{i+1}.
    let mut k = vec![(0.0, 0.0); n];
    if constraints.points[n - 1].x_max < 0.0 {
        return Err(Error::invalid("grid", n - 1, "no state at rest meets the constraints at the end of the path"));
    }
    for i in (0..n - 1).rev() {
        let (bands, xr) = constraints.with_next(i, s[i + 1] - s[i], k[i + 1]);
        let xr = feasible_x(bands, xr);
        if xr.0.is_nan() || xr.1.is_nan() || xr.0 > xr.1 {
            return Err(Error::invalid(
                "grid",
                i,
                format!("at s = {:.6} no motion can meet the constraints and still stop at the end of the path", s[i]),
            ));
        }
        k[i] = (xr.0.max(0.0), xr.1);
    }
    if k[0].0 > 0.0 {
        return Err(Error::invalid("grid", 0, "the path cannot start at rest under these constraints"));
    }
    // Forward pass: the greatest u keeping x_{i+1} in K_{i+1} (the lines as the backward pass left them).
    let mut x = vec![0.0; n];
    let mut u = vec![0.0; n - 1];
    for i in 0..n - 1 {
        let delta = s[i + 1] - s[i];
        let (bands, _) = constraints.with_next(i, delta, k[i + 1]);
        let xi = x[i];
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for b in bands {
            let (l, h) = b.at(xi);
            (lo, hi) = (lo.max(l), hi.min(h));
        }
        let ui = if hi.is_finite() { hi.max(lo) } else { lo };
        // Rounding may leave x_{i+1} a hair outside K_{i+1}: clamp.
        let next = (xi + 2.0 * delta * ui).clamp(k[i + 1].0, k[i + 1].1).max(0.0);
        u[i] = (next - xi) / (2.0 * delta);
        x[i + 1] = next;
    }
    // Times: s̈ constant on each interval, Δt = 2Δ / (ṡ_i + ṡ_{i+1}).
    let mut t = vec![0.0; n];
    for i in 0..n - 1 {
        let v = x[i].sqrt() + x[i + 1].sqrt();
        if v <= 0.0 {
            return Err(Error::invalid(
                "grid",
                i,
                format!("the path speed is zero on both ends of [{:.6}, {:.6}]: the motion stalls", s[i], s[i + 1]),
            ));
        }
        t[i + 1] = t[i] + 2.0 * (s[i + 1] - s[i]) / v;
    }
    Ok(Profile { s: s.to_vec(), x, u, controllable: k, t })
}

#[cfg(test)]
mod tests {
    use super::{feasible_x, feasible_x_pairwise, Band};

    /// Newton's edges agree with the pairwise scan on random sets of bounds:
    /// feasible and empty, bounded and unbounded, with parallel and repeated
    /// lines, one-sided bands (independent lower and upper lines) and two-sided ones.
    #[test]
    fn newton_edges_agree_with_the_pairwise_scan() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move || {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let (mut empty, mut bounded, mut unbounded) = (0, 0, 0);
        for case in 0..20_000 {
            let (nl, nu) = (1 + case % 13, 1 + (case / 13) % 13);
            let mut line = |scale: f64| {
                let beta = if case % 7 == 0 { (4.0 * next()).round() } else { scale * next() };
                (10.0 * next() + scale, beta)
            };
            let mut bands: Vec<Band> = Vec::new();
            for _ in 0..nl {
                let (lo, beta) = line(-3.0);
                bands.push(Band { beta, lo, hi: f64::INFINITY, tag: 0 });
            }
            for _ in 0..nu {
                let (hi, beta) = line(3.0);
                bands.push(Band { beta, lo: f64::NEG_INFINITY, hi, tag: 0 });
            }
            if case % 11 == 0 {
                // A repeated line: the set may shrink to a point.
                bands.push(Band { beta: bands[0].beta, lo: f64::NEG_INFINITY, hi: bands[0].lo, tag: 0 });
            }
            if case % 4 == 0 {
                // Two-sided bands, as the rows of accelerations and torques give.
                let (lo, beta) = line(-2.0);
                bands.push(Band { beta, lo, hi: lo + 8.0 * next().abs(), tag: 0 });
            }
            let xr = (
                if case % 5 == 0 { 2.0 * next().abs() } else { 0.0 },
                if case % 3 == 0 { f64::INFINITY } else { 20.0 * next().abs() },
            );
            let (a, b) = (feasible_x(&bands, xr), feasible_x_pairwise(&bands, xr));
            let tol = |x: f64, y: f64| x == y || (x - y).abs() <= 1e-12 * (1.0 + x.abs().max(y.abs()));
            if b.0 > b.1 {
                empty += 1;
                assert!(a.0 > a.1 || tol(a.0, a.1), "case {case}: pairwise empty {b:?}, Newton {a:?}");
            } else {
                if b.1.is_finite() {
                    bounded += 1
                } else {
                    unbounded += 1
                }
                assert!(tol(a.0, b.0) && tol(a.1, b.1), "case {case}: pairwise {b:?}, Newton {a:?}");
            }
        }
        assert!(empty > 1000 && bounded > 1000 && unbounded > 100, "cases {empty} {bounded} {unbounded}");
    }

    /// The pairwise scan itself against a brute-force sweep of x: every x it
    /// calls feasible has a u, and x just outside has none.
    #[test]
    fn the_pairwise_scan_is_the_feasible_set() {
        let feasible = |bands: &[Band], x: f64| {
            let (lo, hi) = bands.iter().fold((f64::NEG_INFINITY, f64::INFINITY), |(lo, hi), b| {
                let (l, h) = b.at(x);
                (lo.max(l), hi.min(h))
            });
            lo <= hi
        };
        for case in 0..200 {
            let c = case as f64;
            let bands = [
                Band { beta: -1.0 - 0.01 * c, lo: 1.0, hi: 3.0 + 0.02 * c, tag: 0 },
                Band { beta: 0.5, lo: -2.0 - 0.03 * c, hi: 0.5 + 0.01 * c, tag: 0 },
                Band { beta: -0.25, lo: f64::NEG_INFINITY, hi: 2.0 - 0.005 * c, tag: 0 },
            ];
            let (lo, hi) = feasible_x_pairwise(&bands, (0.0, 100.0));
            assert!(lo <= hi, "case {case}: empty");
            let w = 1e-9 * (hi - lo);
            for x in [lo + w, 0.5 * (lo + hi), hi - w] {
                assert!(feasible(&bands, x), "case {case}: x = {x} in [{lo}, {hi}] infeasible");
            }
            assert!(hi >= 100.0 || !feasible(&bands, hi + 1e-6), "case {case}: beyond {hi} still feasible");
            assert!(lo <= 0.0 || !feasible(&bands, lo - 1e-6), "case {case}: below {lo} still feasible");
        }
    }
}
