"""Numbers as the inputs hold them, and as the pages show them."""

import math


def num(v):
    """A JSON number, null, "inf" or "-inf" (as esv writes them) -> float (nan for null and any
    other text)."""
    if v is None:
        return math.nan
    if isinstance(v, str):
        return {"inf": math.inf, "-inf": -math.inf}.get(v, math.nan)
    return float(v)


def cell(s):
    """A CSV cell -> float (nan for an empty or non-numeric cell)."""
    try:
        return float(s) if s not in (None, "") else math.nan
    except ValueError:
        return math.nan


def fmt(v, digits=4):
    """The run and falsify pages: — for a missing value, ∞ and −∞, scientific notation outside
    [1e-3, 1e5)."""
    v = num(v) if not isinstance(v, float) else v
    if math.isnan(v):
        return "—"
    if math.isinf(v):
        return "∞" if v > 0 else "−∞"
    if v == 0:
        return "0"
    a = abs(v)
    if 1e-3 <= a < 1e5:
        return f"{v:.{digits}g}"
    return f"{v:.{digits - 1}e}"


def fmt_g(v, digits=4):
    """The map page, MAPS.md and TIGHTNESS.md: %g, and - for a missing or non-finite value."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    return f"{v:.{digits}g}"


def column(rows, name):
    """One column of CSV rows as floats (nan where a cell is missing or not a number)."""
    out = []
    for r in rows:
        try:
            out.append(float(r[name]))
        except (KeyError, ValueError, TypeError):
            out.append(math.nan)
    return out
