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

/// The constraints at every grid point, point after point: the rows of one
/// array (point i's are `rows(i)`) and each point's speed bound x̄_i. Built
/// by [`Constraints::next_point`], then [`Constraints::push`] and
/// [`Constraints::bound_x`] for that point.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Constraints {
    rows: Vec<Row>,
    /// Point i's rows are rows[start[i]..start[i + 1]] (the last point's run to the end).
    start: Vec<usize>,
    x_max: Vec<f64>,
    x_max_tag: Vec<u32>,
}

impl Constraints {
    /// Room for `points` grid points of about `rows` rows each.
    pub fn with_capacity(points: usize, rows: usize) -> Self {
        Constraints {
            rows: Vec::with_capacity(points * rows),
            start: Vec::with_capacity(points),
            x_max: Vec::with_capacity(points),
            x_max_tag: Vec::with_capacity(points),
        }
    }

    /// Starts the next grid point: no rows yet, x̄ = +∞.
    pub fn next_point(&mut self) {
        self.start.push(self.rows.len());
        self.x_max.push(f64::INFINITY);
        self.x_max_tag.push(u32::MAX);
    }

    /// The number of grid points.
    pub fn points(&self) -> usize {
        self.start.len()
    }

    /// Adds a row to the current point (ignored when both bounds are infinite),
    /// scaled by 1/|a| when it bounds u (the same constraint, with a = ±1: the
    /// passes then need no division per row).
    pub fn push(&mut self, row: Row) {
        assert!(!self.start.is_empty(), "Constraints::push before next_point");
        if row.lo.is_finite() || row.hi.is_finite() {
            let scale = if bounds_u(&row) { 1.0 / row.a.abs() } else { 1.0 };
            self.rows.push(Row {
                a: row.a * scale,
                b: row.b * scale,
                lo: row.lo * scale,
                hi: row.hi * scale,
                tag: row.tag,
            });
        }
    }

    /// Lowers the current point's x̄ to `x` if that is lower.
    pub fn bound_x(&mut self, x: f64, tag: u32) {
        let (Some(m), Some(t)) = (self.x_max.last_mut(), self.x_max_tag.last_mut()) else {
            panic!("Constraints::bound_x before next_point");
        };
        if x < *m {
            (*m, *t) = (x, tag);
        }
    }

    /// Point i's rows.
    pub fn rows(&self, i: usize) -> &[Row] {
        let end = self.start.get(i + 1).copied().unwrap_or(self.rows.len());
        &self.rows[self.start[i]..end]
    }

    /// Point i's x̄ (+∞ for none) and what bounds it.
    pub fn x_max(&self, i: usize) -> (f64, u32) {
        (self.x_max[i], self.x_max_tag[i])
    }

    /// x̄ of every point.
    pub fn x_maxes(&self) -> &[f64] {
        &self.x_max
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

/// Bounds on u, each α + β·x.
#[derive(Clone, Copy, Default)]
struct Lin {
    alpha: f64,
    beta: f64,
}

/// Where one point's bounds on u lie in [`Lines`], and the range of x its
/// rows without u leave.
#[derive(Clone, Copy)]
struct Span {
    lower: usize,
    n_lower: usize,
    upper: usize,
    n_upper: usize,
    x_range: (f64, f64),
}

/// The bounds every point's rows put on u, as lines in x, built once for both
/// passes. Each point's lower and upper lines are followed by one slot for the
/// bound x + 2Δ_i u ∈ K_{i+1} (upper: only when k̄_{i+1} is finite), which the
/// backward pass fills and the forward pass reads.
struct Lines {
    lower: Vec<Lin>,
    upper: Vec<Lin>,
    span: Vec<Span>,
}

impl Lines {
    fn new(c: &Constraints) -> Lines {
        let n = c.points();
        let mut lines = Lines {
            lower: Vec::with_capacity(c.rows.len() + n),
            upper: Vec::with_capacity(c.rows.len() + n),
            span: Vec::with_capacity(n),
        };
        for i in 0..n {
            let (lower, upper) = (lines.lower.len(), lines.upper.len());
            let mut x_range: (f64, f64) = (0.0, c.x_max[i]);
            for r in c.rows(i) {
                if !bounds_u(r) {
                    // lo ≤ b x ≤ hi: a bound on x alone.
                    if r.b > 0.0 {
                        x_range.0 = x_range.0.max(r.lo / r.b);
                        x_range.1 = x_range.1.min(r.hi / r.b);
                    } else if r.b < 0.0 {
                        x_range.0 = x_range.0.max(r.hi / r.b);
                        x_range.1 = x_range.1.min(r.lo / r.b);
                    } else if r.lo > 0.0 || r.hi < 0.0 {
                        x_range = (1.0, 0.0); // 0 ∉ [lo, hi]: infeasible
                    }
                    continue;
                }
                // (lo − b x)/a and (hi − b x)/a; which is the lower bound depends on the sign of a.
                let (l, h) = if r.a > 0.0 { (r.lo, r.hi) } else { (r.hi, r.lo) };
                let inv = if r.a.abs() == 1.0 { r.a } else { 1.0 / r.a };
                let beta = -r.b * inv;
                if l.is_finite() {
                    lines.lower.push(Lin { alpha: l * inv, beta });
                }
                if h.is_finite() {
                    lines.upper.push(Lin { alpha: h * inv, beta });
                }
            }
            let (n_lower, n_upper) = (lines.lower.len() - lower, lines.upper.len() - upper);
            lines.lower.push(Lin::default());
            lines.upper.push(Lin::default());
            lines.span.push(Span { lower, n_lower, upper, n_upper, x_range });
        }
        lines
    }

    /// Writes point i's bound x + 2Δ u ∈ [next.0, next.1] into its slots; returns
    /// its lower and upper lines and the x-range of its other rows.
    fn with_next(&mut self, i: usize, delta: f64, next: (f64, f64)) -> (&[Lin], &[Lin], (f64, f64)) {
        let sp = self.span[i];
        let k = 1.0 / (2.0 * delta);
        self.lower[sp.lower + sp.n_lower] = Lin { alpha: next.0 * k, beta: -k };
        let mut n_upper = sp.n_upper;
        if next.1.is_finite() {
            self.upper[sp.upper + n_upper] = Lin { alpha: next.1 * k, beta: -k };
            n_upper += 1;
        }
        (&self.lower[sp.lower..=sp.lower + sp.n_lower], &self.upper[sp.upper..sp.upper + n_upper], sp.x_range)
    }
}

/// The interval of x for which some u meets every bound (empty: lo > hi).
///
/// φ(x) = max_j L_j(x) − min_k H_k(x) is convex and piecewise linear, and x is
/// feasible exactly when φ(x) ≤ 0, so the feasible x form an interval. Each end
/// is found by Newton's method on φ from outside the interval ([`edge`]): from
/// x̄ of the speed bounds downwards and from x̲ upwards. A tangent of a convex
/// function lies below it, so no step overshoots the edge, and each step lands
/// on a crossing of two lines: a few steps over the m lines instead of the m²
/// pairs of the direct formulation ([`feasible_x_pairwise`], kept as the
/// tests' reference and as the fallback).
fn feasible_x(lower: &[Lin], upper: &[Lin], xr: (f64, f64)) -> (f64, f64) {
    const EMPTY: (f64, f64) = (1.0, 0.0);
    if xr.0.is_nan() || xr.1.is_nan() || xr.0 > xr.1 {
        return EMPTY;
    }
    let cap = 2 * (lower.len() + upper.len()) + 4;
    match (edge(lower, upper, xr.1, -1.0, cap), edge(lower, upper, xr.0, 1.0, cap)) {
        (Edge::At(hi), Edge::At(lo)) if lo <= hi => (lo.max(xr.0), hi.min(xr.1)),
        (Edge::Empty, _) | (_, Edge::Empty) => EMPTY,
        _ => feasible_x_pairwise(lower, upper, xr),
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
fn edge(lower: &[Lin], upper: &[Lin], start: f64, dir: f64, cap: usize) -> Edge {
    if lower.is_empty() || upper.is_empty() {
        return Edge::At(start); // φ = −∞: every x is feasible
    }
    let mut x = start;
    if x == f64::INFINITY {
        // From +∞: the lines that dominate there, the greatest slope among the lower
        // bounds and the least among the upper ones (ties by the offset).
        let key = |c: &&Lin| (c.beta, c.alpha);
        let by = |a: &&Lin, b: &&Lin| key(a).partial_cmp(&key(b)).unwrap_or(std::cmp::Ordering::Equal);
        let (Some(l), Some(h)) = (lower.iter().max_by(by), upper.iter().min_by(by)) else {
            return Edge::GaveUp;
        };
        let c = l.beta - h.beta;
        if c < 0.0 || (c == 0.0 && l.alpha <= h.alpha) {
            return Edge::At(x); // φ ≤ 0 far out: unbounded
        }
        if c == 0.0 {
            return Edge::Empty; // φ non-increasing and positive at +∞: positive everywhere
        }
        x = (h.alpha - l.alpha) / c;
    }
    if !x.is_finite() {
        return Edge::GaveUp;
    }
    for _ in 0..cap {
        // The active lines at x: the greatest lower bound and the least upper bound,
        // ties broken towards the slope seen when moving in `dir`.
        let (mut fl, mut l) = (f64::NEG_INFINITY, lower[0]);
        for c in lower {
            let v = c.alpha + c.beta * x;
            if v > fl || (v == fl && dir * c.beta > dir * l.beta) {
                (fl, l) = (v, *c);
            }
        }
        let (mut gh, mut h) = (f64::INFINITY, upper[0]);
        for c in upper {
            let v = c.alpha + c.beta * x;
            if v < gh || (v == gh && dir * c.beta < dir * h.beta) {
                (gh, h) = (v, *c);
            }
        }
        if fl <= gh {
            return Edge::At(x);
        }
        if dir * (l.beta - h.beta) >= 0.0 {
            return Edge::Empty; // φ > 0 here and not falling in the direction of travel
        }
        // The crossing of the two active lines: the root of φ's tangent.
        let next = (h.alpha - l.alpha) / (l.beta - h.beta);
        if next.is_nan() || dir * (next - x) <= 0.0 {
            return Edge::At(x); // no progress: φ(x) > 0 by rounding only
        }
        x = next;
    }
    Edge::GaveUp
}

/// [`feasible_x`] by the direct formulation: one inequality c x ≤ d per pair of
/// a lower and an upper bound; the tightest bound d/c on each side is found by
/// comparing fractions crosswise (d c′ < d′ c for positive denominators), so
/// that one division per side is left instead of one per pair.
fn feasible_x_pairwise(lower: &[Lin], upper: &[Lin], xr: (f64, f64)) -> (f64, f64) {
    // x ≤ up.0 / up.1 and x ≥ down.0 / down.1, denominators positive.
    let (mut up, mut down) = ((xr.1, 1.0), (xr.0, 1.0));
    for l in lower {
        for h in upper {
            // l.alpha + l.beta x ≤ h.alpha + h.beta x
            let (c, d) = (l.beta - h.beta, h.alpha - l.alpha);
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
/// with `constraints` at each s_i. Fails with the grid index where no
/// motion from rest can meet the constraints.
pub fn topp_ra(s: &[f64], constraints: &Constraints) -> Result<Profile> {
    let n = s.len();
    if n < 2
        || constraints.points() != n
        || s.windows(2).any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
    {
        return Err(Error::invalid("grid", format!("{n} points"), "needs ≥ 2 increasing points and one stage each"));
    }
    // Backward pass: K_N = {0} ∩ Ω_N, then K_i from K_{i+1}.
    let mut k = vec![(0.0, 0.0); n];
    let mut lines = Lines::new(constraints);
    if constraints.x_max[n - 1] < 0.0 {
        return Err(Error::invalid("grid", n - 1, "no state at rest meets the constraints at the end of the path"));
    }
    for i in (0..n - 1).rev() {
        let (lower, upper, xr) = lines.with_next(i, s[i + 1] - s[i], k[i + 1]);
        let xr = feasible_x(lower, upper, xr);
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
        let (lower, upper, _) = lines.with_next(i, delta, k[i + 1]);
        let xi = x[i];
        let lo = lower.iter().map(|l| l.alpha + l.beta * xi).fold(f64::NEG_INFINITY, f64::max);
        let hi = upper.iter().map(|h| h.alpha + h.beta * xi).fold(f64::INFINITY, f64::min);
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
    use super::{feasible_x, feasible_x_pairwise, Lin};

    /// Newton's edges agree with the pairwise scan on random sets of bounds:
    /// feasible and empty, bounded and unbounded, with parallel and repeated lines.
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
                Lin { alpha: 10.0 * next() + scale, beta }
            };
            let lower: Vec<Lin> = (0..nl).map(|_| line(-3.0)).collect();
            let mut upper: Vec<Lin> = (0..nu).map(|_| line(3.0)).collect();
            if case % 11 == 0 {
                upper.push(lower[0]); // a repeated line: the set may shrink to a point
            }
            let xr = (
                if case % 5 == 0 { 2.0 * next().abs() } else { 0.0 },
                if case % 3 == 0 { f64::INFINITY } else { 20.0 * next().abs() },
            );
            let (a, b) = (feasible_x(&lower, &upper, xr), feasible_x_pairwise(&lower, &upper, xr));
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
}
