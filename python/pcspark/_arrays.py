"""numpy normalisation at the Python boundary: float64, contiguous, 1-D, with named errors."""

from __future__ import annotations

import math

import numpy as np

from . import _core
from .errors import ParameterError, ShapeError


#: Elements of one broadcast result (each argument is copied to a float64 array of this size).
MAX_BROADCAST = 50_000_000


def _float64(name: str, values) -> np.ndarray:
    """``values`` as float64: numbers only (no bools, strings, complex or None)."""
    try:
        raw = np.asarray(values)
    except (TypeError, ValueError) as exc:
        raise ShapeError(f"{name} must be numeric: {exc}") from None
    if raw.dtype.kind not in "iufO":
        raise ShapeError(f"{name} must be real numbers, got dtype {raw.dtype} ({type(values).__name__})")
    try:
        return np.asarray(raw, dtype=np.float64)
    except (TypeError, ValueError, OverflowError) as exc:
        raise ShapeError(f"{name} must be real numbers: {exc}") from None


def series(name: str, values) -> np.ndarray:
    """``values`` as a contiguous 1-D float64 array; ``ShapeError`` names ``name`` otherwise."""
    arr = np.ascontiguousarray(_float64(name, values))
    if arr.ndim != 1:
        raise ShapeError(f"{name} must be one-dimensional, got shape {arr.shape}")
    return arr


def finite_series(name: str, values, unit: str = "-") -> np.ndarray:
    """:func:`series` whose every value is finite; ``ParameterError`` names the first that is not."""
    arr = series(name, values)
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        k = int(bad[0])
        raise ParameterError(f"{name}[{k}] = {arr[k]} {unit} is not finite: allowed finite values in {unit}")
    return arr


def per_step(name: str, values, steps: int, unit: str) -> np.ndarray:
    """A finite, non-negative scalar or one value per step as ``steps`` values (a current, A)."""
    if np.ndim(values) == 0:
        arr = np.full(steps, real(name, values, unit))
    else:
        arr = finite_series(name, values, unit)
        if arr.size not in (1, steps):
            raise ShapeError(f"{name} has {arr.size} values: give one or one per step ({steps})")
        arr = np.broadcast_to(arr, (steps,)).copy()
    bad = np.flatnonzero(~(np.isfinite(arr) & (arr >= 0.0)))
    if bad.size:
        k = int(bad[0])
        raise ParameterError(f"{name}[{k}] = {arr[k]} {unit} is out of range: allowed [0, inf) {unit}")
    return arr


def broadcast(**named) -> tuple[tuple[int, ...], dict[str, np.ndarray]]:
    """Broadcast every argument against the others; return the shape and flat float64 arrays."""
    arrays = {name: _float64(name, values) for name, values in named.items()}
    try:
        shaped = np.broadcast_arrays(*arrays.values())
    except ValueError as exc:
        shapes = ", ".join(f"{k}{v.shape}" for k, v in arrays.items())
        raise ShapeError(f"arguments do not broadcast together: {shapes}") from exc
    shape = shaped[0].shape
    size = math.prod(shape)
    if size > MAX_BROADCAST:
        raise ParameterError(
            f"the arguments broadcast to shape {shape} = {size} elements: allowed [0, {MAX_BROADCAST}] (size limit)"
        )
    flat = {k: np.ascontiguousarray(v.ravel()) for k, v in zip(arrays, shaped)}
    return shape, flat


U64_MAX = 2**64 - 1


def real(name: str, value, unit: str = "-") -> float:
    """``value`` as a float: a real number (not a bool, string or container), else ``ShapeError``.
    Range checks stay with the core, which knows the allowed range."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ShapeError(f"{name} must be a real number in {unit}, got {type(value).__name__} {value!r:.60}")
    try:
        return float(value)
    except OverflowError:
        raise ParameterError(f"{name} = {value:.3e} {unit} is out of range: beyond the float64 range") from None


def positive(name: str, value, unit: str) -> float:
    """A finite, strictly positive real number (checked here where Python derives a quantity
    from it, e.g. ω = 2π f, so that the message names what the user wrote)."""
    v = real(name, value, unit)
    if not (math.isfinite(v) and v > 0):
        raise ParameterError(f"{name} = {v} {unit} is out of range: allowed (0, inf) {unit}")
    return v


def integer(name: str, value, lo: int = 0, hi: int = U64_MAX) -> int:
    """``value`` as an int in ``[lo, hi]`` (a count, an index, a seed), checked before any
    conversion to a fixed-width integer; bools and floats are ``ShapeError``s."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ShapeError(f"{name} must be an integer, got {type(value).__name__} {value!r:.60}")
    v = int(value)
    if not lo <= v <= hi:
        raise ParameterError(f"{name} = {v} - is out of range: allowed integers [{lo}, {hi}] -")
    return v


def text(name: str, value) -> str:
    """``value`` must be a string."""
    if not isinstance(value, str):
        raise ShapeError(f"{name} must be a string, got {type(value).__name__} {value!r:.60}")
    return value


def limit(name: str) -> int:
    """A size limit of the core (``pcspark_core::limits``) as an int."""
    return int(_core.LIMITS[name])


def finite_result(what: str, value, **inputs):
    """``value`` (a number, array or tuple of them) must be finite; otherwise the error lists the
    inputs it came from, by the names the user wrote."""
    if all(np.isfinite(np.asarray(v, dtype=np.float64)).all() for v in (value if isinstance(value, tuple) else (value,))):
        return value
    given = ", ".join(f"{k} = {v!r:.160}" for k, v in inputs.items())
    raise ParameterError(f"the {what} is not finite for {given}: allowed inputs that keep it finite")
