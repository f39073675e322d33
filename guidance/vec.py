"""Plain-Python 3-vector helpers on tuples (faster than numpy for 3-vectors).  Shared by the guidance code,
the plant and guidance/p64.  Vectors are tuples (x, y, z) of floats; matrices are tuples of three row tuples.
"""
from __future__ import annotations

from math import atan2, cos, sin, sqrt, pi

ZERO = (0.0, 0.0, 0.0)
UNITX = (1.0, 0.0, 0.0)
UNITY = (0.0, 1.0, 0.0)
UNITZ = (0.0, 0.0, 1.0)
TWO_PI = 2.0 * pi


def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def scale(k, a):
    return (k * a[0], k * a[1], k * a[2])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a):
    return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


def unit(a):
    """Unit vector; raises ZeroDivisionError on a zero vector (callers map this to the LGC overflow)."""
    n = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])
    return (a[0] / n, a[1] / n, a[2] / n)


def mxv(m, v):
    """Matrix (rows) times vector."""
    return (dot(m[0], v), dot(m[1], v), dot(m[2], v))


def vxm(v, m):
    """Vector times matrix = transpose(m) times v."""
    return (v[0] * m[0][0] + v[1] * m[1][0] + v[2] * m[2][0],
            v[0] * m[0][1] + v[1] * m[1][1] + v[2] * m[2][1],
            v[0] * m[0][2] + v[1] * m[1][2] + v[2] * m[2][2])


def wrap_pi(a):
    """Angle wrapped to [-pi, pi): the LGC's modular (ones'-complement) angle subtraction result."""
    return (a + pi) % TWO_PI - pi


def sm_to_nb(cdu):
    """SM -> navigation-base matrix (rows = body X, Y, Z in SM) from gimbal angles (OGA, IGA, MGA) in rad.

    R = Rx(OGA) Rz(MGA) Ry(IGA), passive rotations (guidance_math.md 0.3; models FLESHPOT / *SMNB* /
    CDU*NBSM of the listings).
    """
    o, i, m = cdu
    co, so, ci, si, cm, sm = cos(o), sin(o), cos(i), sin(i), cos(m), sin(m)
    x = (cm * ci, sm, -cm * si)
    y = (-co * sm * ci + so * si, co * cm, co * sm * si + so * ci)
    z = (so * sm * ci + co * si, -so * cm, -so * sm * si + co * ci)
    return (x, y, z)


def nb_to_cdu(x, y, z):
    """Gimbal angles (OGA, IGA, MGA) from body axes in SM (inverse of sm_to_nb, exact, no limits)."""
    mga = atan2(x[1], sqrt(max(0.0, 1.0 - x[1] * x[1])))
    iga = atan2(-x[2], x[0])
    oga = atan2(-z[1], y[1])
    return (oga, iga, mga)
