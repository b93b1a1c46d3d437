"""Reading contact-force / current time series from CSV or Parquet."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import polars as pl

from .errors import ConfigError, ShapeError

FORCE_COLUMNS = ("force_n", "force", "contact_force_n", "contact_force")
CURRENT_COLUMNS = ("current_a", "current", "current_rms_a")
TIME_COLUMNS = ("time_s", "time", "t", "t_s")


def _pick(frame: pl.DataFrame, wanted: str | None, candidates: tuple[str, ...], what: str, path) -> str:
    names = frame.columns
    if wanted is not None:
        if wanted not in names:
            raise ConfigError(f"{path}: column '{wanted}' ({what}) is missing; columns: {', '.join(names)}")
        return wanted
    for c in candidates:
        if c in names:
            return c
    raise ConfigError(
        f"{path}: no {what} column; expected one of {', '.join(candidates)}; columns: {', '.join(names)}"
    )


def read_series(
    path: str | Path,
    *,
    force_column: str | None = None,
    current_column: str | None = None,
    time_column: str | None = None,
) -> pl.DataFrame:
    """Read a contact-force and current series from a CSV or Parquet file.

    Parameters
    ----------
    path : str or pathlib.Path
        A ``.csv`` (``#`` comment lines allowed) or ``.parquet`` file.
    force_column : str, optional
        Name of the force column, N (default: the first of ``force_n``, ``force``,
        ``contact_force_n``, ``contact_force``).
    current_column : str, optional
        Name of the current column, A (default: ``current_a``, ``current`` or ``current_rms_a``).
    time_column : str, optional
        Name of the time column, s, strictly increasing (default: ``time_s``, ``time``, ``t``
        or ``t_s``).

    Returns
    -------
    polars.DataFrame
        Columns ``time_s``, ``force_n`` and ``current_a`` (float64, finite).

    Raises
    ------
    ConfigError
        A missing or unreadable file, a missing column, non-numeric or non-finite values, or
        times that do not increase, naming the file, column and row.
    """
    path, frame = _read_frame(path)
    columns = {
        "time_s": _pick(frame, time_column, TIME_COLUMNS, "time", path),
        "force_n": _pick(frame, force_column, FORCE_COLUMNS, "force", path),
        "current_a": _pick(frame, current_column, CURRENT_COLUMNS, "current", path),
    }
    out = pl.DataFrame({name: _numeric(frame, column, path) for name, column in columns.items()})
    _strictly_increasing(out["time_s"].to_numpy(), columns["time_s"], path)
    return out


def _read_frame(path) -> tuple[Path, pl.DataFrame]:
    """A CSV (``#`` comments allowed) or Parquet file as a table with at least one row."""
    if not isinstance(path, (str, Path)):
        raise ShapeError(f"path must be a file path, got {type(path).__name__}")
    path = Path(path)
    if not path.is_file():
        reason = "is not a file" if path.exists() else "does not exist"
        raise ConfigError(f"input file '{path}' {reason}")
    suffix = path.suffix.lower()
    if suffix not in (".parquet", ".pq", ".csv", ".txt"):
        raise ConfigError(f"input file '{path}': unknown format '{suffix}' (use .csv or .parquet)")
    try:
        if suffix in (".parquet", ".pq"):
            frame = pl.read_parquet(path)
        else:
            frame = pl.read_csv(path, comment_prefix="#")
    except (pl.exceptions.PolarsError, OSError, ValueError) as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise ConfigError(f"input file '{path}' could not be read: {first}") from None
    if frame.height == 0:
        raise ConfigError(f"input file '{path}' has no rows")
    return path, frame


#: Largest step of a record over its median step: a longer one is a gap in the record.
RECORD_GAP_RATIO = 1.5

#: Optional columns of an inspection record and their units.
RECORD_OPTIONAL = {"current_a": "A", "speed_kmh": "km/h", "gap_m": "m"}


def read_record(path: str | Path) -> pl.DataFrame:
    """Read an inspection car's record (or a simulated run written as one) from CSV or Parquet.

    Parameters
    ----------
    path : str or pathlib.Path
        Columns ``time_s`` (s, strictly increasing at a uniform step), ``x_m`` (contact position
        along the line, m), ``force_n`` (contact force, N; 0 or less is a contact loss);
        optional ``current_a`` (A), ``speed_kmh`` (km/h), ``gap_m`` (head to wire, m) or
        ``contact_loss`` (a boolean or 0/1 flag, which sets the force of its rows to 0).

    Returns
    -------
    polars.DataFrame
        ``time_s``, ``x_m``, ``force_n`` and those optional columns present (float64, finite).

    Raises
    ------
    ConfigError
        A missing column, a non-numeric or non-finite value, a time that does not increase (a
        duplicate or unsorted row) or a gap (a step over 1.5 × the median step), naming the
        file, the column and the row (1-based data row).
    """
    path, frame = _read_frame(path)
    for name in ("time_s", "x_m", "force_n"):
        if name not in frame.columns:
            raise ConfigError(f"{path}: column '{name}' is missing; columns: {', '.join(frame.columns)}")
    names = ["time_s", "x_m", "force_n", *(c for c in RECORD_OPTIONAL if c in frame.columns)]
    out = pl.DataFrame({name: _numeric(frame, name, path) for name in names})
    t = out["time_s"].to_numpy()
    _strictly_increasing(t, "time_s", path)
    if t.size < 2:
        raise ConfigError(f"{path}: a record needs at least two rows, found {t.size}")
    steps = np.diff(t)
    gap = np.flatnonzero(steps > RECORD_GAP_RATIO * np.median(steps))
    if gap.size:
        k = int(gap[0]) + 1
        raise ConfigError(
            f"{path}: column 'time_s' has a gap at row {k + 1}: {t[k]} s after {t[k - 1]} s, a step of "
            f"{steps[k - 1]:.6g} s against the record's {np.median(steps):.6g} s (at most {RECORD_GAP_RATIO} times it)"
        )
    for name in ("current_a", "speed_kmh"):
        if name in out.columns and (out[name] < 0.0).any():
            k = int(np.flatnonzero((out[name] < 0.0).to_numpy())[0])
            raise ConfigError(f"{path}: column '{name}' row {k + 1} = {out[name][k]} {RECORD_OPTIONAL[name]} is out of range: allowed [0, inf)")
    if "contact_loss" in frame.columns:
        lost = _numeric(frame.with_columns(pl.col("contact_loss").cast(pl.Float64, strict=False)), "contact_loss", path) != 0.0
        out = out.with_columns(force_n=pl.when(pl.Series(lost)).then(0.0).otherwise(pl.col("force_n")))
    return out


def _numeric(frame: pl.DataFrame, column: str, path) -> np.ndarray:
    """A numeric column as finite float64; text, booleans, nulls, NaN and inf are errors naming
    the column and the first offending row (1-based data row, header not counted)."""
    values = frame[column]
    if values.dtype == pl.String and _first_non_numeric(values) is None:
        values = values.cast(pl.Float64, strict=False)  # numbers read as text: "nan", "inf"
    if values.dtype == pl.Boolean or not values.dtype.is_numeric():
        bad = _first_non_numeric(values)
        raise ConfigError(
            f"{path}: column '{column}' must be numeric, found {values.dtype}"
            + (f" (row {bad + 1}: {values[bad]!r})" if bad is not None else "")
        )
    if values.null_count():
        row = int(np.flatnonzero(values.is_null().to_numpy())[0])
        raise ConfigError(f"{path}: column '{column}' row {row + 1} is empty")
    arr = values.cast(pl.Float64).to_numpy()
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        raise ConfigError(f"{path}: column '{column}' row {bad[0] + 1} = {arr[bad[0]]} is not finite")
    return arr


def _first_non_numeric(values: pl.Series) -> int | None:
    if values.dtype != pl.String:
        return None
    parsed = values.cast(pl.Float64, strict=False)
    bad = np.flatnonzero((parsed.is_null() & values.is_not_null()).to_numpy())
    return int(bad[0]) if bad.size else None


def _strictly_increasing(t: np.ndarray, column: str, path) -> None:
    steps = np.diff(t)
    bad = np.flatnonzero(~(steps > 0))
    if bad.size:
        k = int(bad[0]) + 1
        raise ConfigError(
            f"{path}: column '{column}' must increase strictly: row {k + 1} has {t[k]} after {t[k - 1]}"
        )


__all__ = ["read_record", "read_series"]
