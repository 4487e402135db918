"""Reference for ``moon_lander``: Meditch's (1964) soft landing with least fuel.

h' = v,  v' = -g + T / m,  m' = -T / E,  0 <= T <= T_max,  (h, v, m)(0) = (10, -2, 1),
h(tf) = 0, v(tf) = 0, tf free;  max m(tf).  g = 1.5, E = 10, T_max = 3 (normalised units).

Meditch proved the optimal thrust is off then full (one switch, at t_s). Both arcs integrate
in closed form: free fall to t_s, then with k = T_max / E and m = m_s - k s (s = t - t_s):

    v = v_s - g s - E ln(1 - k s / m_s),
    h = h_s + v_s s - g s^2 / 2 + E (m_s / k) ((1 - k s / m_s) ln(1 - k s / m_s) + k s / m_s),

so h(tf) = v(tf) = 0 are two equations in t_s and the burn time, solved here by Newton
(scipy.optimize.fsolve) to rounding; m(tf) = 1 - k * burn. Nothing comes from judo.

    python benchmarks/references/moon_lander.py
"""

from __future__ import annotations

import math

from scipy.optimize import fsolve

G, E, T_MAX, H0, V0, M0 = 1.5, 10.0, 3.0, 10.0, -2.0, 1.0


def landing(unknowns):  # noqa: ANN001, ANN201
    ts, burn = unknowns
    hs, vs, ms = H0 + V0 * ts - G * ts**2 / 2, V0 - G * ts, M0
    k = T_MAX / E
    r = 1 - k * burn / ms
    v = vs - G * burn - E * math.log(r)
    h = hs + vs * burn - G * burn**2 / 2 + E * (ms / k) * (r * math.log(r) + k * burn / ms)
    return [h, v]


if __name__ == "__main__":
    ts, burn = fsolve(landing, [1.0, 1.5], xtol=1e-15)
    print(f"residuals {landing([ts, burn])}")
    print(f"switch t_s = {ts:.15f}, tf = {ts + burn:.15f}")
    print(f"m(tf) = {M0 - T_MAX / E * burn:.15f}")
