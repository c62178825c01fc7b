"""The coefficients of trig::atan2's polynomial (crates/m16ib-core/src/math/trig.rs).

    python3 scripts/atan-coefficients.py      # needs mpmath (pip install mpmath)

1 + w*Q(w) interpolates f(w) = atan(sqrt w)/sqrt w at the 11 Chebyshev nodes of
[0, tan(pi/8)^2], in 60-digit arithmetic; prints Q's ten coefficients as the
nearest doubles and the largest relative error of the interpolant on a fine grid.
"""

import mpmath as mp

mp.mp.dps = 60
W = mp.tan(mp.pi / 8) ** 2
N = 10  # degree in w


def f(w):
    return mp.mpf(1) if w == 0 else mp.atan(mp.sqrt(w)) / mp.sqrt(w)


nodes = [W / 2 * (1 + mp.cos(mp.pi * (k + mp.mpf(1) / 2) / (N + 1))) for k in range(N + 1)]
c = mp.lu_solve(mp.matrix([[x**j for j in range(N + 1)] for x in nodes]), mp.matrix([f(x) for x in nodes]))
err = max(abs(sum(c[j] * x**j for j in range(N + 1)) - f(x)) / f(x) for x in [W * k / 4000 for k in range(4001)])
print(f"constant term {mp.nstr(c[0], 20)} (1 in double); largest relative error {mp.nstr(err, 3)}")
for j in range(1, N + 1):
    print(f"        {float(c[j])!r},")
