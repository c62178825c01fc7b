//! sin and cos of an angle together, without branches, so that the six
//! joints' (or several states') angles are computed side by side in SIMD
//! registers in the hot loops (RNEA, FK); and atan2 without a library call,
//! of which the closed-form IK takes twenty per pose side by side (`atan2_n`).
//!
//! Cody–Waite reduction r = (x − k·P1) − k·P23 with k = round(2x/π), P1 the
//! first 33 bits of π/2 (k·P1 is exact for |k| < 2²⁰) and P23 the rest, then
//! the Taylor series of sin and cos on |r| ≤ π/4 to degree 17 and 18
//! (truncation below 1e-19) by Estrin's scheme, and the quadrant of k. The
//! result is within a few ulp of `f64::sin_cos` (tested to 4e-16); |x| ≥ 1e5
//! and non-finite x fall back to it.

use std::f64::consts::FRAC_2_PI;

const P1: f64 = 1.570_796_326_734_125_6; // π/2, first 33 bits
const P2: f64 = 6.077_100_506_303_966e-11; // next 33 bits
const MAGIC: f64 = 6_755_399_441_055_744.0; // 1.5·2⁵²
const P3: f64 = 2.022_266_248_795_950_6e-21; // the rest
/// P2 + P3 in one double: for |k| < 2¹⁷ (|x| < 1e5) k·P23 is off by under 1e-21.
const P23: f64 = P2 + P3;

/// (sin x, cos x).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= KERNEL_LIMIT {
        return x.sin_cos();
    }
    kernel(x)
}

/// sin and cos of six angles at once; the branch-free kernel vectorises.
#[inline(always)]
pub fn sin_cos6(x: &[f64; 6]) -> ([f64; 6], [f64; 6]) {
    let (mut s, mut c) = kernel_n(x);
    if !x.iter().all(|x| x.abs() < KERNEL_LIMIT) {
        for i in 0..6 {
            (s[i], c[i]) = x[i].sin_cos();
        }
    }
    (s, c)
}

/// |x| below which [`kernel`] is accurate.
pub const KERNEL_LIMIT: f64 = 1e5;

/// The reduction and series for |x| < [`KERNEL_LIMIT`], without branches.
#[inline(always)]
pub fn kernel(x: f64) -> (f64, f64) {
    let (s, c) = kernel_n(&[x]);
    (s[0], c[0])
}

/// [`kernel`] of `N` angles, each step on all of them at once (so that the
/// steps compile to SIMD instructions, `N` lanes wide), the same operations
/// per angle as one [`kernel`].
#[inline(always)]
pub fn kernel_n<const N: usize>(x: &[f64; N]) -> ([f64; N], [f64; N]) {
    kernel_n_with::<N, false>(x)
}

/// [`sin_cos6`] with every a·b + c of [`kernel_n_with`] fused: for code
/// compiled with the `fma` target feature only (elsewhere `f64::mul_add` is a
/// library call). Its own bits, within a few ulp of `f64::sin_cos` as well (tested).
#[inline(always)]
pub fn sin_cos6_fused(x: &[f64; 6]) -> ([f64; 6], [f64; 6]) {
    let (mut s, mut c) = kernel_n_with::<6, true>(x);
    if !x.iter().all(|x| x.abs() < KERNEL_LIMIT) {
        for i in 0..6 {
            (s[i], c[i]) = x[i].sin_cos();
        }
    }
    (s, c)
}

/// [`kernel_n`], with `FUSED` each a·b + c one fused multiply–add (rounded
/// once; a shorter chain of dependent operations): only for code compiled with
/// the `fma` target feature.
#[inline(always)]
pub fn kernel_n_with<const N: usize, const FUSED: bool>(x: &[f64; N]) -> ([f64; N], [f64; N]) {
    let each = |f: &dyn Fn(usize) -> f64| -> [f64; N] { std::array::from_fn(f) };
    let fma = |a: f64, b: f64, c: f64| if FUSED { a.mul_add(b, c) } else { a * b + c };
    // k = round(2x/π) by the 1.5·2⁵² trick (no libm `round` on baseline x86-64);
    // the low bits of the shifted value are k mod 4.
    let shifted = each(&|i| fma(x[i], FRAC_2_PI, MAGIC));
    let k = each(&|i| shifted[i] - MAGIC);
    let r = each(&|i| if FUSED { fma(-k[i], P23, fma(-k[i], P1, x[i])) } else { (x[i] - k[i] * P1) - k[i] * P23 });
    let r2 = each(&|i| r[i] * r[i]);
    // Taylor coefficients (−1)ⁿ/(2n+1)! and (−1)ⁿ/(2n)!, summed by Estrin's
    // scheme in r², r⁴, r⁸ (a shorter chain of dependent operations than Horner's).
    let r4 = each(&|i| r2[i] * r2[i]);
    let r8 = each(&|i| r2[i] * r2[i] * (r2[i] * r2[i]));
    const S: [f64; 8] = [
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5040.0,
        1.0 / 362_880.0,
        -1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
        -1.0 / 1_307_674_368_000.0,
        1.0 / 355_687_428_096_000.0,
    ];
    const C: [f64; 9] = [
        -0.5,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
        1.0 / 479_001_600.0,
        -1.0 / 87_178_291_200.0,
        1.0 / 20_922_789_888_000.0,
        -1.0 / 6_402_373_705_728_000.0,
    ];
    let s = each(&|i| {
        let (r2, r4, r8) = (r2[i], r4[i], r8[i]);
        let lo = fma(r4, fma(S[3], r2, S[2]), fma(S[1], r2, S[0]));
        let hi = fma(r4, fma(S[7], r2, S[6]), fma(S[5], r2, S[4]));
        let p = fma(r8, hi, lo);
        fma(r[i] * r2, p, r[i])
    });
    let c = each(&|i| {
        let (r2, r4, r8) = (r2[i], r4[i], r8[i]);
        let lo = fma(r4, fma(C[3], r2, C[2]), fma(C[1], r2, C[0]));
        let hi = fma(r8, C[8], fma(r4, fma(C[7], r2, C[6]), fma(C[5], r2, C[4])));
        let q = fma(r8, hi, lo);
        fma(r2, q, 1.0)
    });
    // Quadrant n mod 4 with bit masks: swap for odd n, flip the sign of sin
    // for n ∈ {2, 3} and of cos for n ∈ {1, 2}.
    let quadrant = |i: usize| -> (f64, f64) {
        let n = shifted[i].to_bits();
        let swap = 0u64.wrapping_sub(n & 1);
        let (sb, cb) = (s[i].to_bits(), c[i].to_bits());
        let a = (sb & !swap) | (cb & swap);
        let b = (cb & !swap) | (sb & swap);
        let sign_s = (n & 2) << 62;
        let sign_c = (n.wrapping_add(1) & 2) << 62;
        (f64::from_bits(a ^ sign_s), f64::from_bits(b ^ sign_c))
    };
    (each(&|i| quadrant(i).0), each(&|i| quadrant(i).1))
}

/// tan(π/8): above it, atan(t) = π/4 + atan((t − 1)/(t + 1)).
const TAN_PI_8: f64 = 0.414_213_562_373_095_03;
/// π/4, π/2 and π, each as the nearest double and the rest.
const PI_4: (f64, f64) = (std::f64::consts::FRAC_PI_4, 3.061_616_997_868_383e-17);
const PI_2: (f64, f64) = (std::f64::consts::FRAC_PI_2, 6.123_233_995_736_766e-17);
const PI: (f64, f64) = (std::f64::consts::PI, 1.224_646_799_147_353_2e-16);

/// atan2(y, x) in (−π, π], within 2 ulp of `f64::atan2` (tested), without a
/// library call or a data-dependent branch for finite arguments.
///
/// With a = min(|x|, |y|) and b = max(|x|, |y|): t = a/b ∈ [0, 1]; above
/// tan(π/8), atan t = π/4 + atan z with z = (a − b)/(a + b), so |z| ≤ tan(π/8)
/// and one division serves both cases. atan z = z + z·w·Q(w), w = z², where
/// 1 + w·Q(w) is the degree-10 interpolant of atan(√w)/√w at the Chebyshev
/// nodes of [0, tan²(π/8)] (coefficients from `scripts/atan-coefficients.py`, in 60-digit arithmetic,
/// largest relative error 3.5e-17), summed by Estrin's scheme. Then π/2 − r
/// when |y| > |x|, π − r when x < 0, and the sign of y. Both zero, a
/// non-finite or a huge (≥ 1e300) argument: `f64::atan2`'s conventions.
#[inline(always)]
pub fn atan2(y: f64, x: f64) -> f64 {
    atan2_n(&[y], &[x])[0]
}

/// [`atan2`] of `N` pairs, each step on all of them at once (so that the
/// steps compile to SIMD instructions, `N` lanes wide; the selections are
/// blends), the same operations per pair as one [`atan2`]: the same bits.
#[inline(always)]
pub fn atan2_n<const N: usize>(y: &[f64; N], x: &[f64; N]) -> [f64; N] {
    let each = |f: &dyn Fn(usize) -> f64| -> [f64; N] { std::array::from_fn(f) };
    let (ax, ay) = (each(&|i| x[i].abs()), each(&|i| y[i].abs()));
    let a = each(&|i| if ay[i] > ax[i] { ax[i] } else { ay[i] });
    let b = each(&|i| if ay[i] > ax[i] { ay[i] } else { ax[i] });
    let reduced = |i: usize| a[i] > TAN_PI_8 * b[i];
    let z = each(&|i| if reduced(i) { a[i] - b[i] } else { a[i] } / if reduced(i) { a[i] + b[i] } else { b[i] });
    const Q: [f64; 10] = [
        -0.3333333333332844,
        0.1999999999885511,
        -0.14285714180976467,
        0.11111106180455946,
        -0.09090773074808414,
        0.07689953496306857,
        -0.06640233930429408,
        0.056883492268090106,
        -0.04348052215716462,
        0.021135373157693246,
    ];
    let r = each(&|i| {
        let (z, w) = (z[i], z[i] * z[i]);
        let (w2, w4) = (w * w, w * w * (w * w));
        let q = (Q[0] + Q[1] * w)
            + w2 * (Q[2] + Q[3] * w)
            + w4 * ((Q[4] + Q[5] * w) + w2 * (Q[6] + Q[7] * w) + w4 * (Q[8] + Q[9] * w));
        let p = z + z * (w * q);
        // r = atan(a/b) ∈ [0, π/4].
        let (k, k_lo) = if reduced(i) { PI_4 } else { (0.0, 0.0) };
        let r = k + (p + k_lo);
        let r = if ay[i] > ax[i] { (PI_2.0 - r) + PI_2.1 } else { r };
        let r = if x[i] < 0.0 { (PI.0 - r) + PI.1 } else { r };
        r.copysign(y[i])
    });
    // One test per pair for a NaN, an infinity, a huge argument or both zero (the sum
    // of two values below 1e300 cannot overflow): those take `f64::atan2`.
    let mut r = r;
    for i in 0..N {
        let sum = ax[i] + ay[i];
        if sum.is_nan() || sum >= 1e300 || sum == 0.0 {
            r[i] = y[i].atan2(x[i]);
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    #[test]
    fn agrees_with_libm_to_a_few_ulp() {
        let mut worst = 0.0_f64;
        let mut x = -50.0;
        while x < 50.0 {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
            x += 0.000_37;
        }
        assert!(worst < 4e-16, "worst error {worst:e}");
        for x in [0.0, -0.0, 1e-300, std::f64::consts::FRAC_PI_4, 1e5, -1e6, 3e7] {
            let ((s, c), (s0, c0)) = (sin_cos(x), x.sin_cos());
            assert!((s - s0).abs() < 4e-16 && (c - c0).abs() < 4e-16, "x = {x}");
        }
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
        let x = [0.1, -2.0, 3.5, 1e6, -7.0, 40.0];
        let (s6, c6) = super::sin_cos6(&x);
        for i in 0..6 {
            assert!((s6[i] - x[i].sin()).abs() < 4e-16 && (c6[i] - x[i].cos()).abs() < 4e-16);
        }
        let y = [0.1, -2.0, 3.5, -1e4, -7.0, 40.0];
        let (s6, c6) = super::sin_cos6(&y);
        for i in 0..6 {
            assert_eq!((s6[i], c6[i]), sin_cos(y[i]));
        }
    }
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn the_fused_kernel_agrees_with_libm_to_a_few_ulp() {
        if !std::arch::is_x86_feature_detected!("fma") {
            eprintln!("skipped: this processor has no FMA");
            return;
        }
        #[target_feature(enable = "fma")]
        unsafe fn fused(x: &[f64; 6]) -> ([f64; 6], [f64; 6]) {
            super::sin_cos6_fused(x)
        }
        let (mut worst, mut differ) = (0.0_f64, 0);
        let mut x = -50.0;
        while x < 50.0 {
            let xs: [f64; 6] = std::array::from_fn(|i| x + i as f64 * 0.000_061);
            // SAFETY: the processor has FMA, checked above.
            let (s, c) = unsafe { fused(&xs) };
            let plain = super::sin_cos6(&xs);
            for i in 0..6 {
                let (s0, c0) = xs[i].sin_cos();
                worst = worst.max((s[i] - s0).abs()).max((c[i] - c0).abs());
                differ += usize::from(s[i] != plain.0[i] || c[i] != plain.1[i]);
            }
            x += 0.000_37;
        }
        assert!(worst < 4e-16, "worst error {worst:e}");
        // The multiply–adds are fused indeed: some results round otherwise than the plain kernel's.
        assert!(differ > 0, "the fused kernel gave the plain kernel's bits everywhere");
    }

    #[test]
    fn atan2_n_gives_each_lane_the_bits_of_atan2() {
        use super::{atan2, atan2_n};
        let special = [0.0, -0.0, 1e-310, 1e300, f64::INFINITY, f64::NEG_INFINITY, f64::NAN, 0.414_213_562_373_095];
        let mut k = 0;
        for &y0 in &special {
            for j in 0..20 {
                let y: [f64; 20] = std::array::from_fn(|i| if i == j { y0 } else { ((k + 3 * i) as f64 * 0.71).sin() });
                let x: [f64; 20] =
                    std::array::from_fn(
                        |i| if i == 19 - j { special[(i + k) % 8] } else { ((k + 5 * i) as f64).cos() },
                    );
                let lanes = atan2_n(&y, &x);
                for i in 0..20 {
                    assert_eq!(lanes[i].to_bits(), atan2(y[i], x[i]).to_bits(), "atan2({}, {})", y[i], x[i]);
                }
                k += 1;
            }
        }
    }

    #[test]
    fn atan2_agrees_with_libm_to_2_ulp() {
        use super::atan2;
        let ulp = |v: f64| f64::from_bits(v.abs().to_bits() + 1) - v.abs();
        let mut worst = 0.0_f64;
        // A deterministic scan of every direction and many magnitudes (a small LCG).
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..2_000_000 {
            let (u, v, e) = (next(), next(), next());
            let (x, y) = ((2.0 * u - 1.0) * 10f64.powf(8.0 * e - 4.0), (2.0 * v - 1.0) * 10f64.powf(8.0 * e - 4.0));
            let (ours, theirs) = (atan2(y, x), y.atan2(x));
            worst = worst.max((ours - theirs).abs() / ulp(theirs).max(f64::MIN_POSITIVE));
        }
        assert!(worst <= 2.0, "worst error {worst} ulp");
        // Axes, diagonals, the reduction's switch point, signed zeros, tiny and huge and non-finite arguments.
        let t = super::TAN_PI_8;
        let special = [0.0, -0.0, 1.0, -1.0, t, -t, 1e-310, -1e-310, 1e300, -1e300, f64::INFINITY, -f64::INFINITY];
        for &y in &special {
            for &x in &special {
                let (ours, theirs) = (atan2(y, x), y.atan2(x));
                assert!(
                    ours.to_bits() == theirs.to_bits() || (ours - theirs).abs() <= 2.0 * ulp(theirs),
                    "atan2({y:e}, {x:e}) = {ours:e}, libm {theirs:e}"
                );
            }
        }
        assert!(atan2(f64::NAN, 1.0).is_nan() && atan2(1.0, f64::NAN).is_nan());
    }
}
