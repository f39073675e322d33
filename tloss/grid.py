"""TLOSS grids: ``start:stop:step`` (stop included) or a comma list, in percent, exact decimals.

Points are computed as ``start + i*step`` in ``decimal.Decimal`` (never by accumulating floats),
so ``0:0.3:0.1`` is exactly 0, 0.1, 0.2, 0.3.
"""
from __future__ import annotations

from decimal import Decimal, InvalidOperation

from .errors import InputError

MAX_POINTS = 100_000


def fmt(d: Decimal) -> str:
    """Canonical text of a grid value: '10', '0.5', '12.25' (no exponent, no trailing zeros)."""
    s = format(d.normalize(), "f")
    return "0" if s in ("-0", "") else s


def _num(text: str, what: str) -> Decimal:
    try:
        d = Decimal(text.strip())
    except InvalidOperation:
        raise InputError(f"--tloss: {what} {text.strip()!r} is not a number") from None
    if not d.is_finite():
        raise InputError(f"--tloss: {what} {text.strip()!r} is not a finite number")
    return d


def parse_grid(spec: str) -> list[Decimal]:
    """The sorted, de-duplicated TLOSS values (percent) of a grid spec. Raises InputError."""
    spec = (spec or "").strip()
    if not spec:
        raise InputError("--tloss: empty TLOSS grid")
    if ":" in spec:
        parts = spec.split(":")
        if len(parts) not in (2, 3):
            raise InputError(f"--tloss: {spec!r} is not start:stop:step")
        start = _num(parts[0], "start")
        stop = _num(parts[1], "stop")
        step = _num(parts[2], "step") if len(parts) == 3 else Decimal(1)
        if step <= 0:
            raise InputError(f"--tloss: step must be > 0 in {spec!r}")
        if stop < start:
            raise InputError(f"--tloss: stop {fmt(stop)} is below start {fmt(start)}")
        n = int((stop - start) / step) + 1
        if n > MAX_POINTS:
            raise InputError(f"--tloss: {spec!r} has {n} points (at most {MAX_POINTS})")
        values = [start + i * step for i in range(n)]
    else:
        values = [_num(p, "value") for p in spec.split(",") if p.strip()]
        if not values:
            raise InputError("--tloss: empty TLOSS grid")
    for v in values:
        if v < 0 or v >= 100:
            raise InputError(f"--tloss: {fmt(v)} % is outside [0, 100)")
    out = sorted(set(v.normalize() for v in values))
    return out
