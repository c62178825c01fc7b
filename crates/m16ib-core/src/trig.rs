//! sin and cos of an angle together, without branches, so that the six
//! joints' (or several states') angles are computed side by side in SIMD
//! registers in the hot loops (RNEA, FK).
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
    let each = |f: &dyn Fn(usize) -> f64| -> [f64; N] { std::array::from_fn(f) };
    // k = round(2x/π) by the 1.5·2⁵² trick (no libm `round` on baseline x86-64);
    // the low bits of the shifted value are k mod 4.
    let shifted = each(&|i| x[i] * FRAC_2_PI + MAGIC);
    let k = each(&|i| shifted[i] - MAGIC);
    let r = each(&|i| (x[i] - k[i] * P1) - k[i] * P23);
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
        let p = (S[0] + S[1] * r2) + r4 * (S[2] + S[3] * r2) + r8 * ((S[4] + S[5] * r2) + r4 * (S[6] + S[7] * r2));
        r[i] + r[i] * r2 * p
    });
    let c = each(&|i| {
        let (r2, r4, r8) = (r2[i], r4[i], r8[i]);
        let q = (C[0] + C[1] * r2)
            + r4 * (C[2] + C[3] * r2)
            + r8 * ((C[4] + C[5] * r2) + r4 * (C[6] + C[7] * r2) + r8 * C[8]);
        1.0 + r2 * q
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
}
