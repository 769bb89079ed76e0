#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Arbitrary-precision Lorenz–Mie reference for the C++ series (include/media/mie/mie.h).

Computes Q_ext, Q_sca, Q_abs, Q_back and g of a homogeneous sphere with mpmath, independently of
the C++ code: its own Riccati–Bessel functions (ψ_n(x) by the downward ratio ψ_n/ψ_{n-1} from a
continued fraction started far past the last term, χ_n(x) upward, which is stable for the
dominant solution), D_n(mx) by downward recurrence, and the textbook coefficients of Bohren &
Huffman (1983, eq. 4.88)

    a_n = [(D_n(mx)/m + n/x) ψ_n − ψ_{n−1}] / [(D_n(mx)/m + n/x) ξ_n − ξ_{n−1}]
    b_n = [(m D_n(mx) + n/x) ψ_n − ψ_{n−1}] / [(m D_n(mx) + n/x) ξ_n − ξ_{n−1}]

with m = n − ik.  The working precision covers the formula's own cancellations (m → 1 loses
log10(1/|m−1|) digits, small x loses 2 log10(1/x) in b_n) with 30 digits to spare, and the series
runs until its terms fall below 1e-40 of the sums.  Every value is computed twice, the second time
with 20 more digits and 20 more terms, and must agree to 1e-25: the table is what the series
converges to, not what one precision happens to give.

    mie_reference.py --write FILE   regenerate the committed table (tests/mie_reference_data.h)
    mie_reference.py --check FILE   recompute the cheap rows and compare them with FILE
"""
import argparse
import math
import re
import sys

try:
    import mpmath
    from mpmath import mp, mpf, mpc
except ImportError:  # the ctest wrapper reports a skip (exit 77)
    print("mie_reference.py: python3-mpmath is not installed", file=sys.stderr)
    sys.exit(77)

# (n, k, x): the documented domain x ∈ [1e-12, 1e4], absorbing and not, m near 1, m < 1, large |m|.
CASES = [
    (1.5, 0.1, 2 * math.pi),  # the case of the defect: Q_back one term short
    (1.5, 0.1, 1e-12), (1.5, 0.1, 1e-3), (1.5, 0.1, 0.1), (1.5, 0.1, 1.0), (1.5, 0.1, 10.0),
    (1.33, 0.0, 1e-6), (1.33, 0.0, 0.5), (1.33, 0.0, 3.0), (1.33, 0.0, 8.0), (1.33, 0.0, 8.5),
    (1.33, 0.0, 30.0), (1.33, 1e-9, 100.0), (1.33, 0.0, 1000.0),
    (1.55, 0.0, 5.212823), (0.75, 0.0, 10.0), (0.75, 0.0, 0.7),
    (1.0 + 1e-6, 0.0, 1.0), (1.0 + 1e-6, 0.0, 50.0), (1.0 - 1e-4, 0.0, 20.0), (1.0, 1e-5, 5.0),
    (1.05, 0.0, 80.0), (1.2, 0.0, 4.0),
    (10.0, 10.0, 0.05), (10.0, 10.0, 2.0), (10.0, 10.0, 20.0), (3.0, 0.0, 1.5), (3.0, 0.0, 12.0),
    (0.2, 3.1, 0.3), (0.2, 3.1, 6.0), (2.0, 1.0, 0.01), (1.33, 0.0, 2.5e-2),
    (1.33, 1e-9, 1e4), (1.5, 0.1, 4000.0),
    # x at a zero of ψ_1 (4.4934…) and of ψ_20 (25.9556…), where the ratios ψ_n/ψ_{n−1} have poles.
    (1.33, 0.0, 4.493409457909064), (1.0 + 1e-9, 0.0, 25.955680785040137), (1.0000001, 0.0, 300.0),
]
# Rows the live check recomputes (each well under a second).
LIVE = [(1.5, 0.1, 2 * math.pi), (1.5, 0.1, 1e-3), (1.0 + 1e-6, 0.0, 1.0), (10.0, 10.0, 2.0), (0.2, 3.1, 0.3)]


def mie(n, k, x, extra_digits=0, extra_terms=0):
    lost = max(0.0, -math.log10(abs(complex(n, -k) - 1))) + 2 * max(0.0, -math.log10(x))
    mp.dps = int(40 + lost + extra_digits)
    x = mpf(x)
    m = mpc(n, -k)
    z = m * x
    # Terms: well past Wiscombe's N_stop; the loop below stops once they are negligible.
    n_max = int(float(x) + 12 * float(x) ** (1 / 3) + 60 + extra_terms)
    # D_n(z) and ψ_n(x)/ψ_{n−1}(x) downward, started where the continued fraction has converged.
    n_start = int(max(n_max, float(abs(z)), float(x)) + 20 * float(abs(z) + x) ** (1 / 3) + 100 + extra_terms)
    d = [mpc(0)] * (n_max + 2)
    dn = mpc(0)
    for i in range(n_start, 0, -1):
        dn = i / z - 1 / (dn + i / z)
        if i - 1 <= n_max + 1:
            d[i - 1] = dn
    ratio = [mpf(0)] * (n_max + 2)  # ratio[i] = ψ_i(x)/ψ_{i−1}(x)
    t = mpf(0)
    for i in range(n_start, 0, -1):
        t = 1 / ((2 * i + 1) / x - t)
        if i <= n_max + 1:
            ratio[i] = t
    psi = [mpmath.sin(x)]
    for i in range(1, n_max + 1):
        psi.append(psi[-1] * ratio[i])
    chi = [mpmath.cos(x), mpmath.cos(x) / x + mpmath.sin(x)]
    for i in range(2, n_max + 1):
        chi.append((2 * i - 1) / x * chi[-1] - chi[-2])
    a, b = [], []
    for i in range(1, n_max + 1):
        xi, xi1 = mpc(psi[i], chi[i]), mpc(psi[i - 1], chi[i - 1])
        A = d[i] / m + i / x
        B = d[i] * m + i / x
        a.append((A * psi[i] - psi[i - 1]) / (A * xi - xi1))
        b.append((B * psi[i] - psi[i - 1]) / (B * xi - xi1))
    s_ext = s_sca = s_g = mpf(0)
    s_back = mpc(0)
    for i in range(1, n_max + 1):
        an, bn = a[i - 1], b[i - 1]
        w = 2 * i + 1
        s_ext += w * (an + bn).real
        s_sca += w * (abs(an) ** 2 + abs(bn) ** 2)
        s_back += w * (-1) ** i * (an - bn)
        s_g += mpf(w) / (i * (i + 1)) * (an * mpmath.conj(bn)).real
        if i < n_max:
            s_g += mpf(i * (i + 2)) / (i + 1) * (an * mpmath.conj(a[i]) + bn * mpmath.conj(b[i])).real
    x2 = x * x
    q_ext, q_sca = 2 / x2 * s_ext, 2 / x2 * s_sca
    # Q_abs = Q_ext − Q_sca, exactly 0 without absorption (the difference is then rounding).
    q_abs = q_ext - q_sca if k > 0 else mpf(0)
    return {"q_ext": q_ext, "q_sca": q_sca, "q_abs": q_abs, "q_back": abs(s_back) ** 2 / x2,
            "g": 2 * s_g / s_sca, "tail": abs(a[-1]) + abs(b[-1])}


KEYS = ("q_ext", "q_sca", "q_abs", "q_back", "g")


def converged(n, k, x):
    r1 = mie(n, k, x)
    r2 = mie(n, k, x, extra_digits=20, extra_terms=20)
    for key in KEYS:
        scale = r2["q_ext"] if key == "q_abs" else r2[key]  # Q_abs: digits of Q_ext − Q_sca
        if abs(r1[key] - r2[key]) > mpf("1e-25") * abs(scale):
            raise RuntimeError(f"m = {n} - {k}i, x = {x}: {key} not converged ({r1[key]} vs {r2[key]})")
    if r1["tail"] > mpf("1e-40") * r1["q_sca"] * x * x:
        raise RuntimeError(f"m = {n} - {k}i, x = {x}: series tail {r1['tail']} not negligible")
    return r2


def row(n, k, x, r):
    vals = ", ".join(mpmath.nstr(r[key], 21, min_fixed=1, max_fixed=0) for key in KEYS)
    return f"    {{{n!r}, {k!r}, {x!r}, {vals}}},"


HEADER = """// Generated by tests/mie_reference.py --write (mpmath; see that script): Lorenz–Mie efficiencies
// and g of a homogeneous sphere, m = n − ik, to 21 significant digits (converged to 1e-25).
// Columns: n, k, x, Q_ext, Q_sca, Q_abs, Q_back, g.  Do not edit; regenerate.
#ifndef POLYVOL_TESTS_MIE_REFERENCE_DATA_H
#define POLYVOL_TESTS_MIE_REFERENCE_DATA_H

namespace mie_reference {

struct Row {
  double n, k, x, q_ext, q_sca, q_abs, q_back, g;
};

inline constexpr Row kRows[] = {
"""
FOOTER = """};

}  // namespace mie_reference

#endif  // POLYVOL_TESTS_MIE_REFERENCE_DATA_H
"""


def parse(path):
    mp.dps = 40  # read all 21 digits
    rows = {}
    for line in open(path, encoding="utf-8"):
        mt = re.match(r"\s*\{([^{}]*)\},\s*$", line)
        if mt:
            f = [s.strip() for s in mt.group(1).split(",")]
            rows[(float(f[0]), float(f[1]), float(f[2]))] = [mpf(v) for v in f[3:]]
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--write", metavar="FILE")
    g.add_argument("--check", metavar="FILE")
    a = ap.parse_args()
    if a.write:
        lines = [row(n, k, x, converged(n, k, x)) for (n, k, x) in CASES]
        with open(a.write, "w", encoding="utf-8") as f:
            f.write(HEADER + "\n".join(lines) + "\n" + FOOTER)
        return 0
    table = parse(a.check)
    bad = 0
    for (n, k, x) in LIVE:
        want = table.get((n, k, x))
        if want is None:
            print(f"mie_reference.py: m = {n} - {k}i, x = {x} missing from {a.check}", file=sys.stderr)
            bad += 1
            continue
        got = mie(n, k, x)
        for key, w in zip(KEYS, want):
            # The table holds 21 digits: a fresh computation must agree to the last of them.
            if abs(got[key] - w) > mpf("1e-19") * abs(w):
                print(f"mie_reference.py: m = {n} - {k}i, x = {x}: {key} = {mpmath.nstr(got[key], 21)}, "
                      f"table {mpmath.nstr(w, 21)}", file=sys.stderr)
                bad += 1
    print(f"mie_reference.py: {len(LIVE)} rows recomputed, {bad} mismatches")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
