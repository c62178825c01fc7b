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
//! one linear inequality in x per pair. K_i is the interval they leave. Its
//! ends are found without forming the pairs, by Newton's method on the convex
//! gap max_j L_j(x) − min_k H_k(x) (`feasible_x`); the tests check them
//! against the pairwise scan.
//!
//! The constraints hold at the grid points; in between, s̈ is constant and
//! ṡ² linear in s, and the limits are met up to the variation of the path's
//! coefficients over one interval (a discretisation error O(Δ)).

use crate::math::error::{Error, Result};

/// One constraint row: lo ≤ a·u + b·x ≤ hi, and what it limits (for reports).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Constraint {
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

/// Bands per step of the scans over a point's bands (an AVX2 register of four
/// f64, [`avx2`]): each point's bands are padded to a multiple of it with
/// bands that bound nothing.
const LANES: usize = 4;

/// The band that bounds nothing (β, lo, hi): padding, and rows that bound no u.
const FREE: (f64, f64, f64) = (0.0, f64::NEG_INFINITY, f64::INFINITY);

/// The greater of a and b (a when they are equal or either is NaN: as `_mm256_max_pd(b, a)`).
#[inline(always)]
fn max(a: f64, b: f64) -> f64 {
    if b > a {
        b
    } else {
        a
    }
}

/// The lesser of a and b (a when they are equal or either is NaN).
#[inline(always)]
fn min(a: f64, b: f64) -> f64 {
    if b < a {
        b
    } else {
        a
    }
}

/// One grid point's bands in structure-of-arrays form: band r is
/// lo_r + β_r·x ≤ u ≤ hi_r + β_r·x (lo may be −∞, hi +∞), the bounds one
/// row puts on u at a given x (every bound on u is a line in x; the two of a
/// row share β). The three slices have one length, a multiple of [`LANES`],
/// so that each scan runs [`LANES`] bands side by side.
#[derive(Clone, Copy, Debug)]
struct Bands<'a> {
    beta: &'a [f64],
    lo: &'a [f64],
    hi: &'a [f64],
}

impl Bands<'_> {
    fn len(&self) -> usize {
        self.beta.len()
    }

    /// Band r as (β, lo, hi).
    fn get(&self, r: usize) -> (f64, f64, f64) {
        (self.beta[r], self.lo[r], self.hi[r])
    }

    /// Each band as (β, lo, hi).
    #[inline(always)]
    fn iter(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        let n = self.beta.len();
        let (beta, lo, hi) = (&self.beta[..n], &self.lo[..n], &self.hi[..n]);
        (0..n).map(move |r| (beta[r], lo[r], hi[r]))
    }

    /// At a finite x: the greatest lower bound on u and the least upper bound
    /// (−∞, +∞ where no band has one). `SIMD`: by [`avx2`] (only in code
    /// compiled for AVX2, [`topp_ra`]'s dispatch), the same values.
    #[inline(always)]
    fn bounds_at<const SIMD: bool>(&self, x: f64) -> (f64, f64) {
        #[cfg(target_arch = "x86_64")]
        if SIMD {
            // SAFETY: SIMD is set only in code compiled for AVX2, run where the processor has it.
            return unsafe { avx2::bounds_at(self, x) };
        }
        let (mut l, mut h) = (f64::NEG_INFINITY, f64::INFINITY);
        for (b, lo, hi) in self.iter() {
            let v = b * x;
            l = max(l, lo + v);
            h = min(h, hi + v);
        }
        (l, h)
    }

    /// The slopes of the lines that attain the bounds `fl` and `gh` of
    /// [`Bands::bounds_at`] at x, ties broken towards the slope seen when moving
    /// in `dir` (the greatest dir·β of a lower bound, the least of an upper
    /// one): φ's one-sided slope there is their difference.
    #[inline(always)]
    fn slopes_at<const SIMD: bool>(&self, x: f64, (fl, gh): (f64, f64), dir: f64) -> (f64, f64) {
        #[cfg(target_arch = "x86_64")]
        if SIMD {
            // SAFETY: as in `bounds_at`.
            return unsafe { avx2::slopes_at(self, x, (fl, gh), dir) };
        }
        let (mut kl, mut kh) = (f64::NEG_INFINITY, f64::INFINITY);
        for (b, lo, hi) in self.iter() {
            let (v, key) = (b * x, dir * b);
            // Selects, not branches (which lines attain the bounds is not predictable).
            kl = max(kl, if lo + v == fl { key } else { f64::NEG_INFINITY });
            kh = min(kh, if hi + v == gh { key } else { f64::INFINITY });
        }
        // dir = ±1: the slopes back from their keys exactly.
        (dir * kl, dir * kh)
    }
}

/// [`Bands::bounds_at`] and [`Bands::slopes_at`] four bands at a time, with
/// the same arithmetic (a product and a sum per bound, no fused multiply–add)
/// and so the same values: maxima and minima are exact, whatever their order.
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{max, min, Bands, LANES};
    use std::arch::x86_64::*;

    /// The greatest and least of a register's four lanes.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn reduce(l: __m256d, h: __m256d) -> (f64, f64) {
        let (mut a, mut b) = ([0.0; LANES], [0.0; LANES]);
        // SAFETY: two arrays of four f64 (unaligned stores).
        unsafe {
            _mm256_storeu_pd(a.as_mut_ptr(), l);
            _mm256_storeu_pd(b.as_mut_ptr(), h);
        }
        (max(max(a[0], a[1]), max(a[2], a[3])), min(min(b[0], b[1]), min(b[2], b[3])))
    }

    /// Loads of band k … k + 3 (k + 3 < bands.len(), which is a multiple of four).
    #[target_feature(enable = "avx2")]
    #[inline]
    unsafe fn load(b: &Bands, k: usize) -> (__m256d, __m256d, __m256d) {
        // SAFETY: the caller keeps k + 3 within the three slices of one length.
        unsafe {
            (
                _mm256_loadu_pd(b.beta.as_ptr().add(k)),
                _mm256_loadu_pd(b.lo.as_ptr().add(k)),
                _mm256_loadu_pd(b.hi.as_ptr().add(k)),
            )
        }
    }

    /// [`Bands::bounds_at`].
    #[target_feature(enable = "avx2")]
    #[inline]
    pub(super) fn bounds_at(b: &Bands, x: f64) -> (f64, f64) {
        debug_assert!(b.len() % LANES == 0 && b.lo.len() == b.len() && b.hi.len() == b.len());
        let xv = _mm256_set1_pd(x);
        let (mut l, mut h) = (_mm256_set1_pd(f64::NEG_INFINITY), _mm256_set1_pd(f64::INFINITY));
        for k in (0..b.len() / LANES).map(|k| k * LANES) {
            // SAFETY: k + 3 < len.
            let (beta, lo, hi) = unsafe { load(b, k) };
            let v = _mm256_mul_pd(beta, xv);
            // max_pd(a, b) is a > b ? a : b: the scalar `max(l, a)` is `max_pd(a, l)`.
            l = _mm256_max_pd(_mm256_add_pd(lo, v), l);
            h = _mm256_min_pd(_mm256_add_pd(hi, v), h);
        }
        reduce(l, h)
    }

    /// [`Bands::slopes_at`].
    #[target_feature(enable = "avx2")]
    #[inline]
    pub(super) fn slopes_at(b: &Bands, x: f64, (fl, gh): (f64, f64), dir: f64) -> (f64, f64) {
        debug_assert!(b.len() % LANES == 0 && b.lo.len() == b.len() && b.hi.len() == b.len());
        let (xv, dv, flv, ghv) = (_mm256_set1_pd(x), _mm256_set1_pd(dir), _mm256_set1_pd(fl), _mm256_set1_pd(gh));
        let (ninf, inf) = (_mm256_set1_pd(f64::NEG_INFINITY), _mm256_set1_pd(f64::INFINITY));
        let (mut kl, mut kh) = (ninf, inf);
        for k in (0..b.len() / LANES).map(|k| k * LANES) {
            // SAFETY: k + 3 < len.
            let (beta, lo, hi) = unsafe { load(b, k) };
            let (v, key) = (_mm256_mul_pd(beta, xv), _mm256_mul_pd(dv, beta));
            let on_l = _mm256_cmp_pd::<_CMP_EQ_OQ>(_mm256_add_pd(lo, v), flv);
            let on_h = _mm256_cmp_pd::<_CMP_EQ_OQ>(_mm256_add_pd(hi, v), ghv);
            kl = _mm256_max_pd(_mm256_blendv_pd(ninf, key, on_l), kl);
            kh = _mm256_min_pd(_mm256_blendv_pd(inf, key, on_h), kh);
        }
        let (kl, kh) = reduce(kl, kh);
        (dir * kl, dir * kh)
    }
}

/// One grid point in [`Constraints`].
#[derive(Clone, Copy, Debug)]
struct Point {
    /// The rows given so far (each in its own band, those that bound no u left free).
    rows: usize,
    /// How many of them bound u.
    bands: usize,
    /// x̄: the largest x the speed bounds allow, and what bounds it.
    x_max: f64,
    x_max_tag: u32,
    /// The range of x its rows without u leave, and what bounds it above.
    x_range: (f64, f64),
    x_range_tag: u32,
}

/// The constraints at every grid point, point after point, each row kept as
/// the band lo + βx ≤ u ≤ hi + βx it puts on u (rows without u as a range of
/// x). Every point has the same bands: row r of each point in band r (free
/// when the row bounds no u), then one slot for the band x + 2Δ_i u ∈
/// K_{i+1} (lo = k̲_{i+1}/2Δ_i, hi = k̄_{i+1}/2Δ_i, β = −1/2Δ_i), which the
/// backward pass of [`topp_ra`] writes and the forward pass reads, then free
/// bands up to a multiple of four. They are kept in one array, a point's
/// β, lo and hi each contiguous. Built by
/// [`Constraints::next_point`], then [`Constraints::push`] and
/// [`Constraints::bound_x`] for that point.
#[derive(Clone, Debug, Default)]
pub struct Constraints {
    /// Rows per point at most.
    rows: usize,
    /// Bands per point: the rows, the slot, padding.
    width: usize,
    /// Point i's β, lo and hi: data[3wi..3wi + w], then the next w, then the next (w = width).
    data: Vec<f64>,
    /// Each band's tag (u32::MAX for free bands and the slot).
    tags: Vec<u32>,
    points: Vec<Point>,
}

impl Constraints {
    /// Room for `points` grid points of at most `rows` rows each.
    pub fn with_capacity(points: usize, rows: usize) -> Self {
        let width = (rows + 1).div_ceil(LANES) * LANES;
        Constraints {
            rows,
            width,
            data: Vec::with_capacity(3 * points * width),
            tags: Vec::with_capacity(points * width),
            points: Vec::with_capacity(points),
        }
    }

    /// Starts the next grid point: no rows yet (every band free), x̄ = +∞.
    pub fn next_point(&mut self) {
        let w = self.width;
        for v in [FREE.0, FREE.1, FREE.2] {
            self.data.extend(std::iter::repeat_n(v, w));
        }
        self.tags.extend(std::iter::repeat_n(u32::MAX, w));
        self.points.push(Point {
            rows: 0,
            bands: 0,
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
        self.points.iter().all(|p| p.bands == 0 && p.x_max == f64::INFINITY && p.x_range.1 == f64::INFINITY)
    }

    /// Adds a row to the current point (its band left free when both bounds are infinite).
    ///
    /// # Panics
    /// Before [`Constraints::next_point`], or past the `rows` of [`Constraints::with_capacity`].
    #[inline(always)]
    pub fn push(&mut self, r: Constraint) {
        self.push_with_inverse(r, 1.0 / r.a);
    }

    /// [`Constraints::push`] with `inv_a` = 1/`r.a` given: the inverses of
    /// several rows computed together take a few SIMD divisions instead of
    /// one division each.
    #[inline(always)]
    pub fn push_with_inverse(&mut self, r: Constraint, inv_a: f64) {
        let (rows, w) = (self.rows, self.width);
        let i = self.points.len().wrapping_sub(1);
        let Some(p) = self.points.last_mut() else {
            panic!("Constraints::push before next_point");
        };
        assert!(p.rows < rows, "Constraints::push: more than the {rows} rows per point of with_capacity");
        let k = p.rows;
        p.rows += 1;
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
        p.bands += 1;
        // (lo − b x)/a and (hi − b x)/a; which is the lower bound depends on the sign of a,
        // found by comparing them (the sign is as likely one way as the other: no branch on it).
        let (u_lo, u_hi) = (r.lo * inv_a, r.hi * inv_a);
        let (l, h) = if r.lo <= r.hi { (u_lo.min(u_hi), u_lo.max(u_hi)) } else { (u_lo.max(u_hi), u_lo.min(u_hi)) }; // lo > hi: empty
        self.set(i, k, (-r.b * inv_a, l, h));
        self.tags[i * w + k] = r.tag;
    }

    /// Writes band k of point i.
    #[inline(always)]
    fn set(&mut self, i: usize, k: usize, (beta, lo, hi): (f64, f64, f64)) {
        let at = 3 * i * self.width + k;
        (self.data[at], self.data[at + self.width], self.data[at + 2 * self.width]) = (beta, lo, hi);
    }

    /// Point i's bands.
    fn bands(&self, i: usize) -> Bands<'_> {
        let w = self.width;
        let (beta, rest) = self.data[3 * i * w..3 * (i + 1) * w].split_at(w);
        let (lo, hi) = rest.split_at(w);
        Bands { beta, lo, hi }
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
        // (Free bands, slack and width infinite, never pass the test.)
        let tags = &self.tags[i * self.width..(i + 1) * self.width];
        for ((beta, lo, hi), &tag) in self.bands(i).iter().zip(tags).take(p.rows) {
            let v = beta * x;
            consider((hi + v - u).min(u - (lo + v)), (hi - lo).max(1e-300), tag);
        }
        (best.0 / best.1, best.2)
    }

    /// Writes point i's band x + 2Δ u ∈ [next.0, next.1] into its slot (i below
    /// the last point); returns its bands and the range of x its speed bound and
    /// rows without u leave.
    fn with_next(&mut self, i: usize, delta: f64, next: (f64, f64)) -> (Bands<'_>, (f64, f64)) {
        let p = self.points[i];
        let k = 1.0 / (2.0 * delta);
        self.set(i, self.rows, (-k, next.0 * k, next.1 * k));
        (self.bands(i), (p.x_range.0, p.x_range.1.min(p.x_max)))
    }
}

/// True when the row bounds u: a ≠ 0 and not negligible beside b (else it
/// bounds x alone).
fn bounds_u(r: &Constraint) -> bool {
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
#[inline(always)]
fn feasible_x<const SIMD: bool>(bands: Bands, xr: (f64, f64)) -> (f64, f64) {
    const EMPTY: (f64, f64) = (1.0, 0.0);
    if xr.0.is_nan() || xr.1.is_nan() || xr.0 > xr.1 {
        return EMPTY;
    }
    let cap = 4 * bands.len() + 4;
    match (edge::<SIMD>(bands, xr.1, -1.0, cap), edge::<SIMD>(bands, xr.0, 1.0, cap)) {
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
#[inline(always)]
fn edge<const SIMD: bool>(bands: Bands, start: f64, dir: f64, cap: usize) -> Edge {
    let mut x = start;
    if x == f64::INFINITY {
        // From +∞: the lines that dominate there, the greatest slope among the finite
        // lower bounds and the least among the upper ones (ties by the offset).
        let (mut l, mut h) = (None::<(f64, f64)>, None::<(f64, f64)>);
        for r in 0..bands.len() {
            let (beta, lo, hi) = bands.get(r);
            if lo.is_finite() && l.is_none_or(|l| (beta, lo) > l) {
                l = Some((beta, lo));
            }
            if hi.is_finite() && h.is_none_or(|h| (beta, hi) < h) {
                h = Some((beta, hi));
            }
        }
        let (Some(l), Some(h)) = (l, h) else {
            return Edge::At(x); // φ = −∞: every x is feasible
        };
        let c = l.0 - h.0;
        if c < 0.0 || (c == 0.0 && l.1 <= h.1) {
            return Edge::At(x); // φ ≤ 0 far out: unbounded
        }
        if c == 0.0 {
            return Edge::Empty; // φ non-increasing and positive at +∞: positive everywhere
        }
        x = (h.1 - l.1) / c;
    }
    if !x.is_finite() {
        return Edge::GaveUp;
    }
    for _ in 0..cap {
        let (fl, gh) = bands.bounds_at::<SIMD>(x);
        if fl <= gh {
            return Edge::At(x); // (also where no band bounds u on one side: φ = −∞)
        }
        // φ = fl − gh > 0: its one-sided slope in the direction of travel, from the
        // active lines (ties broken towards that direction).
        let (sl, sh) = bands.slopes_at::<SIMD>(x, (fl, gh), dir);
        if dir * (sl - sh) >= 0.0 {
            return Edge::Empty; // φ > 0 here and not falling in the direction of travel
        }
        // The crossing of the two active lines: the root of φ's tangent.
        let next = x + (gh - fl) / (sl - sh);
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
fn feasible_x_pairwise(bands: Bands, xr: (f64, f64)) -> (f64, f64) {
    // x ≤ up.0 / up.1 and x ≥ down.0 / down.1, denominators positive.
    let (mut up, mut down) = ((xr.1, 1.0), (xr.0, 1.0));
    let all = || (0..bands.len()).map(|r| bands.get(r));
    for (l_beta, l_lo, _) in all().filter(|b| b.1.is_finite()) {
        for (h_beta, _, h_hi) in all().filter(|b| b.2.is_finite()) {
            // l_lo + l_beta x ≤ h_hi + h_beta x
            let (c, d) = (l_beta - h_beta, h_hi - l_lo);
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
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2, checked just above.
        return unsafe { topp_ra_avx2(s, constraints) };
    }
    topp_ra_with::<false>(s, constraints)
}

/// # Safety
/// The processor must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn topp_ra_avx2(s: &[f64], constraints: &mut Constraints) -> Result<Profile> {
    topp_ra_with::<true>(s, constraints)
}

/// [`topp_ra`], its scans over the bands by [`avx2`] when `SIMD` (only in code
/// compiled for AVX2).
#[inline(always)]
fn topp_ra_with<const SIMD: bool>(s: &[f64], constraints: &mut Constraints) -> Result<Profile> {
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
        let xr = feasible_x::<SIMD>(bands, xr);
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
        let (lo, hi) = bands.bounds_at::<SIMD>(xi);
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
    use super::{feasible_x, feasible_x_pairwise, Bands, FREE, LANES};

    /// Bands (β, lo, hi) in the padded structure-of-arrays form of [`Bands`].
    struct Soa(Vec<f64>, Vec<f64>, Vec<f64>);

    impl Soa {
        fn new(bands: &[(f64, f64, f64)]) -> Soa {
            let mut soa = Soa(vec![], vec![], vec![]);
            for &(beta, lo, hi) in
                bands.iter().chain(std::iter::repeat_n(&FREE, bands.len().next_multiple_of(LANES) - bands.len()))
            {
                soa.0.push(beta);
                soa.1.push(lo);
                soa.2.push(hi);
            }
            soa
        }

        fn view(&self) -> Bands<'_> {
            Bands { beta: &self.0, lo: &self.1, hi: &self.2 }
        }
    }

    /// Newton's edges agree with the pairwise scan on random sets of bounds, and
    /// the AVX2 scans give the scalar ones' edges exactly:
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
        #[cfg(target_arch = "x86_64")]
        let simd = std::arch::is_x86_feature_detected!("avx2");
        #[cfg(not(target_arch = "x86_64"))]
        let simd = false;
        if !simd {
            eprintln!("no AVX2 here: only the scalar scans are checked");
        }
        for case in 0..20_000 {
            let (nl, nu) = (1 + case % 13, 1 + (case / 13) % 13);
            let mut line = |scale: f64| {
                let beta = if case % 7 == 0 { (4.0 * next()).round() } else { scale * next() };
                (10.0 * next() + scale, beta)
            };
            let mut bands: Vec<(f64, f64, f64)> = Vec::new();
            for _ in 0..nl {
                let (lo, beta) = line(-3.0);
                bands.push((beta, lo, f64::INFINITY));
            }
            for _ in 0..nu {
                let (hi, beta) = line(3.0);
                bands.push((beta, f64::NEG_INFINITY, hi));
            }
            if case % 11 == 0 {
                // A repeated line: the set may shrink to a point.
                bands.push((bands[0].0, f64::NEG_INFINITY, bands[0].1));
            }
            if case % 4 == 0 {
                // Two-sided bands, as the rows of accelerations and torques give.
                let (lo, beta) = line(-2.0);
                bands.push((beta, lo, lo + 8.0 * next().abs()));
            }
            let xr = (
                if case % 5 == 0 { 2.0 * next().abs() } else { 0.0 },
                if case % 3 == 0 { f64::INFINITY } else { 20.0 * next().abs() },
            );
            let soa = Soa::new(&bands);
            let (a, b) = (feasible_x::<false>(soa.view(), xr), feasible_x_pairwise(soa.view(), xr));
            if simd {
                // The AVX2 scans: the same edges, bit for bit (up to the sign of a zero).
                assert_eq!(feasible_x::<true>(soa.view(), xr), a, "case {case}: AVX2 against scalar");
            }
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
        let feasible = |bands: &[(f64, f64, f64)], x: f64| {
            let (lo, hi) = bands
                .iter()
                .fold((f64::NEG_INFINITY, f64::INFINITY), |(lo, hi), b| (lo.max(b.1 + b.0 * x), hi.min(b.2 + b.0 * x)));
            lo <= hi
        };
        for case in 0..200 {
            let c = case as f64;
            let bands = [
                (-1.0 - 0.01 * c, 1.0, 3.0 + 0.02 * c),
                (0.5, -2.0 - 0.03 * c, 0.5 + 0.01 * c),
                (-0.25, f64::NEG_INFINITY, 2.0 - 0.005 * c),
            ];
            let (lo, hi) = feasible_x_pairwise(Soa::new(&bands).view(), (0.0, 100.0));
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
