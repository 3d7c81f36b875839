"""Branch-free ``sin``, ``cos`` and ``exp`` in plain C arithmetic, which gcc vectorises.

A loop that calls glibc's scalar ``sin`` cannot be vectorised; one that calls these inline
functions can, because they are only additions, multiplications, ``floor``-free rounding
(the ``1.5 * 2^52`` trick), comparisons and selects. They serve the population kernels of
:mod:`oscillators.population` under ``math="simd"``.

Method
------
``sin``: ``k = round(x / pi)``, ``r = x - 2k pi/2`` by a three-part Cody-Waite reduction
(``pi/2`` split into 33 + 33 + 53 bits, so the first two products are exact for
``|2k| < 2^20``), ``sin x = (-1)^k sin r`` with the Taylor polynomial of ``sin r`` to
``r^23`` on ``|r| <= pi/2`` (truncation below 1e-20). ``cos``: the same with
``k = round(x/pi + 1/2)`` and ``r = x - (2k - 1) pi/2``, ``cos x = (-1)^k sin r``. One
polynomial per call (computing both a sine and a cosine polynomial with a quadrant select
measured 2.8x slower).
``exp``: ``k = round(x / ln 2)``, ``r = x - k ln 2`` (two parts, 40 + 53 bits), the Taylor
polynomial of ``exp r`` to ``r^13`` on ``|r| <= ln(2)/2`` (truncation 4e-18), scaled by
``2^k`` in two exact power-of-two factors (so subnormal results round once); ``inf`` above
709.78, 0 below -745.13, NaN propagates. The constants are computed here from ``pi`` and
``ln 2`` to 300 bits by integer arithmetic, and the Taylor coefficients are ``1/n!``.

Error bound (stated, tested in ``tests/oscillators/test_simd_math.py`` against glibc's
correctly-rounded-within-1-ulp libm): over ``|x| <= SIN_RANGE`` (``2^20 pi/2``, 1.6e6 rad)
``|sin - libm| <= 4.5e-16`` and ``|cos - libm| <= 4.5e-16`` (absolute, two units in the
last place of 1; measured at most 2.2e-16); over ``-745 <= x <= 709`` the relative error
of ``exp`` is at most ``4.5e-16`` (two units in the last place). Beyond ``SIN_RANGE`` the
reduction is no longer exact and the absolute error grows like ``|x| 1e-16``.
"""

from __future__ import annotations

from fractions import Fraction

__all__ = ["EXP_REL_ERROR", "SIN_ABS_ERROR", "SIN_RANGE", "c_source"]

#: ``|x|`` up to which ``sin``/``cos`` keep their stated bound (rad): ``2^20 pi / 2``.
SIN_RANGE = 2.0**20 * 1.5707963267948966
#: Stated absolute error bound of ``sin`` and ``cos`` over ``|x| <= SIN_RANGE``.
SIN_ABS_ERROR = 4.5e-16
#: Stated relative error bound of ``exp`` over ``[-745, 709]`` (normal results).
EXP_REL_ERROR = 4.5e-16

_BITS = 300


def _atan_inv(n: int, scale: int) -> int:
    """``atan(1/n) * scale`` by its Taylor series, in integers."""
    total, term, k, sign = 0, scale // n, 1, 1
    n2 = n * n
    while term:
        total += sign * (term // k)
        term //= n2
        k += 2
        sign = -sign
    return total


def _pi() -> Fraction:
    one = 1 << (_BITS + 20)
    # Machin: pi = 16 atan(1/5) - 4 atan(1/239)
    return Fraction(16 * _atan_inv(5, one) - 4 * _atan_inv(239, one), one)


def _ln2() -> Fraction:
    one = 1 << (_BITS + 20)
    # ln 2 = sum_{k >= 1} 1 / (k 2^k)
    total, k = 0, 1
    while (one >> k) // k:
        total += (one >> k) // k
        k += 1
    return Fraction(total, one)


def _chop(value: Fraction, bits: int) -> float:
    """``value`` truncated to ``bits`` significant bits (exactly representable)."""
    if value == 0:
        return 0.0
    e = 0
    v = abs(value)
    while v >= 1:
        v /= 2
        e += 1
    while v < Fraction(1, 2):
        v *= 2
        e -= 1
    m = int(v * (1 << bits))
    out = Fraction(m, 1 << bits) * Fraction(2) ** e
    f = float(out)
    assert Fraction(f) == out
    return f if value > 0 else -f


def _split(value: Fraction, parts: tuple[int, ...]) -> list[float]:
    out = []
    rest = value
    for bits in parts:
        c = _chop(rest, bits) if bits < 53 else float(rest)
        out.append(c)
        rest -= Fraction(c)
    return out


def _hex(v: float) -> str:
    return float.hex(v)


def _taylor(start: int, stop: int, sign_start: int) -> list[float]:
    """``(-1)^i / n!`` for n = start, start + 2, ..., as doubles (nearest)."""
    out, sign = [], sign_start
    for n in range(start, stop + 1, 2):
        fact = 1
        for k in range(2, n + 1):
            fact *= k
        out.append(float(Fraction(sign, fact)))
        sign = -sign
    return out


def c_source() -> str:
    """C source of ``ls_sin``, ``ls_cos``, ``ls_exp``, ``ls_fmin``, ``ls_fmax`` (static inline)."""
    pi, ln2 = _pi(), _ln2()
    p1, p2, p3 = _split(pi / 2, (33, 33, 53))
    l1, l2 = _split(ln2, (40, 53))
    one_over_pi = float(1 / pi)
    log2e = float(1 / ln2)
    s = _taylor(3, 23, -1)  # sin: r + r^3 (-1/3! + r^2 (1/5! ...))
    e = [float(Fraction(1, _fact(n))) for n in range(2, 14)]

    def horner(coeffs: list[float], var: str) -> str:
        expr = _hex(coeffs[-1])
        for a in reversed(coeffs[:-1]):
            expr = f"LS_FMA({var}, {expr}, {_hex(a)})"
        return expr

    return f"""
/* loco-cosim SIMD math (oscillators/simd_math.py): branch-free, vectorisable. */
#define LS_MAGIC 0x1.8p52
#ifdef __FMA__
#define LS_FMA(a, b, c) __builtin_fma((a), (b), (c))
#else
#define LS_FMA(a, b, c) ((a) * (b) + (c))
#endif
/* C99 fmin/fmax (a NaN argument yields the other one); "x < y ? x : y" is one minpd */
static inline __attribute__((always_inline)) double ls_fmin(double x, double y) {{
  double r = x < y ? x : y;
  return y != y ? x : r;
}}
static inline __attribute__((always_inline)) double ls_fmax(double x, double y) {{
  double r = x > y ? x : y;
  return y != y ? x : r;
}}
/* sin r on |r| <= pi/2 (Taylor to r^23) */
static inline __attribute__((always_inline)) double ls_sinpoly(double r) {{
  double r2 = r * r;
  return r + r * r2 * {horner(s, "r2")};
}}
/* x - m pi/2 for an integer m (|m| < 2^20: the first two products are exact) */
static inline __attribute__((always_inline)) double ls_sub_halfpi(double x, double m) {{
  return ((x - m * {_hex(p1)}) - m * {_hex(p2)}) - m * {_hex(p3)};
}}
/* (-1)^k for an integer-valued k, by arithmetic only (k - 2 round(k / 2) is -1, 0 or 1):
   no integer-typed condition, which gcc 12 failed to vectorise inside large loops */
static inline __attribute__((always_inline)) double ls_parity_sign(double k) {{
  double h = k * 0.5;
  return 1.0 - 2.0 * fabs(k - 2.0 * ((h + LS_MAGIC) - LS_MAGIC));
}}
/* sin x = (-1)^k sin(x - k pi), k = round(x / pi) */
static inline __attribute__((always_inline)) double ls_sin(double x) {{
  double k = (x * {_hex(one_over_pi)} + LS_MAGIC) - LS_MAGIC;
  return ls_parity_sign(k) * ls_sinpoly(ls_sub_halfpi(x, 2.0 * k));
}}
/* cos x = (-1)^k sin(x - (k - 1/2) pi), k = round(x / pi + 1/2) */
static inline __attribute__((always_inline)) double ls_cos(double x) {{
  double k = (x * {_hex(one_over_pi)} + 0.5 + LS_MAGIC) - LS_MAGIC;
  return ls_parity_sign(k) * ls_sinpoly(ls_sub_halfpi(x, 2.0 * k - 1.0));
}}
static inline __attribute__((always_inline)) double ls_exp(double x) {{
  double xc = x < -746.0 ? -746.0 : (x > 710.0 ? 710.0 : x);
  double t = xc * {_hex(log2e)} + LS_MAGIC;
  double k = t - LS_MAGIC;
  double r = (xc - k * {_hex(l1)}) - k * {_hex(l2)};
  double p = 1.0 + r + r * r * {horner(e, "r")};
  /* 2^k as two exact factors 2^h 2^(k - h), h = floor(k / 2); built from the exponent bits */
  double h = (k * 0.5 + LS_MAGIC) - LS_MAGIC;
  h = h > k * 0.5 ? h - 1.0 : h;
  /* integer h and k - h from the bits of (value + 1.5 2^52); no double -> int conversion */
  double th = h + LS_MAGIC, tk = (k - h) + LS_MAGIC;
  long long ih, ik;
  __builtin_memcpy(&ih, &th, 8);
  __builtin_memcpy(&ik, &tk, 8);
  ih = (ih - 0x4338000000000000LL + 1023) << 52;
  ik = (ik - 0x4338000000000000LL + 1023) << 52;
  double sa, sb;
  __builtin_memcpy(&sa, &ih, 8);
  __builtin_memcpy(&sb, &ik, 8);
  double y = (p * sa) * sb;
  y = x > 0x1.62e42fefa39efp+9 ? __builtin_inf() : y;
  y = x < -0x1.74910d52d3051p+9 ? 0.0 : y;
  return x == x ? y : x;
}}
"""


def _fact(n: int) -> int:
    out = 1
    for k in range(2, n + 1):
        out *= k
    return out
