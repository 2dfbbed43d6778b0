"""The standard normal quantile function, the same bits as ``scipy.special.ndtri``.

The camera's noise table is ``ndtri`` at 65 536 points.  Importing ``scipy.special`` costs
about a quarter of a second per job (its array-API machinery), more than the whole table is
worth; this is Cephes' ``ndtri`` (S. L. Moshier), the algorithm SciPy ships, with the same
coefficients and the same order of operations, compiled with numba without ``fastmath`` so
that nothing is reassociated or fused.  The tests compare it with SciPy's at every point of
the table and beyond (``tests/unit/test_camera_fast.py``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# Central region |y - 1/2| <= 1/2 - exp(-2): x / sqrt(2 pi) = w + w^3 P0(w^2) / Q0(w^2).
_P0 = np.array([-5.99633501014107895267e1, 9.80010754185999661536e1,
                -5.66762857469070293439e1, 1.39312609387279679503e1,
                -1.23916583867381258016e0])
_Q0 = np.array([1.95448858338141759834e0, 4.67627912898881538453e0,
                8.63602421390890590575e1, -2.25462687854119370527e2,
                2.00260212380060660359e2, -8.20372256168333339912e1,
                1.59056225126211695515e1, -1.18331621121330003142e0])
# Tails, z = sqrt(-2 log y) in [2, 8): x = z - log(z)/z - (1/z) P1(1/z) / Q1(1/z).
_P1 = np.array([4.05544892305962419923e0, 3.15251094599893866154e1,
                5.71628192246421288162e1, 4.40805073893200834700e1,
                1.46849561928858024014e1, 2.18663306850790267539e0,
                -1.40256079171354495875e-1, -3.50424626827848203418e-2,
                -8.57456785154685413611e-4])
_Q1 = np.array([1.57799883256466749731e1, 4.53907635128879210584e1,
                4.13172038254672030440e1, 1.50425385692907503408e1,
                2.50464946208309415979e0, -1.42182922854787788574e-1,
                -3.80806407691578277194e-2, -9.33259480895457427372e-4])
# Far tails, z in [8, 64).
_P2 = np.array([3.23774891776946035970e0, 6.91522889068984211695e0,
                3.93881025292474443415e0, 1.33303460815807542389e0,
                2.01485389549179081538e-1, 1.23716634817820021358e-2,
                3.01581553508235416007e-4, 2.65806974686737550832e-6,
                6.23974539184983293730e-9])
_Q2 = np.array([6.02427039364742014255e0, 3.67983563856160859403e0,
                1.37702099489081330271e0, 2.16236993594496635890e-1,
                1.34204006088543189037e-2, 3.28014464682127739104e-4,
                2.89247864745380683936e-6, 6.79019408009981274425e-9])
_EXP_M2 = 0.13533528323661269189  # exp(-2)
_S2PI = 2.50662827463100050242  # sqrt(2 pi)


@njit(cache=True)
def _polevl(x, coef):  # pragma: no cover - compiled
    ans = coef[0]
    for i in range(1, coef.size):
        ans = ans * x + coef[i]
    return ans


@njit(cache=True)
def _p1evl(x, coef):  # pragma: no cover - compiled; leading coefficient 1
    ans = x + coef[0]
    for i in range(1, coef.size):
        ans = ans * x + coef[i]
    return ans


@njit(cache=True)
def _ndtri(p, p0, q0, p1, q1, p2, q2, out):  # pragma: no cover - compiled
    for k in range(p.size):
        y0 = p[k]
        if y0 == 0.0:
            out[k] = -np.inf
            continue
        if y0 == 1.0:
            out[k] = np.inf
            continue
        if not 0.0 < y0 < 1.0:
            out[k] = np.nan
            continue
        negate = True
        y = y0
        if y > 1.0 - _EXP_M2:
            y = 1.0 - y
            negate = False
        if y > _EXP_M2:
            y = y - 0.5
            y2 = y * y
            x = y + y * (y2 * _polevl(y2, p0) / _p1evl(y2, q0))
            out[k] = x * _S2PI
            continue
        x = math.sqrt(-2.0 * math.log(y))
        x0 = x - math.log(x) / x
        z = 1.0 / x
        if x < 8.0:
            x1 = z * _polevl(z, p1) / _p1evl(z, q1)
        else:
            x1 = z * _polevl(z, p2) / _p1evl(z, q2)
        x = x0 - x1
        out[k] = -x if negate else x


def ndtri(p: np.ndarray) -> np.ndarray:
    """x with Phi(x) = p, elementwise (float64); -inf at 0, inf at 1, nan outside [0, 1]."""
    p = np.ascontiguousarray(p, dtype=np.float64)
    out = np.empty_like(p)
    _ndtri(p.ravel(), _P0, _Q0, _P1, _Q1, _P2, _Q2, out.ravel())
    return out
