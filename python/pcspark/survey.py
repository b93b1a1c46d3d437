"""A surveyed contact-wire geometry (an inspection car's record) added to the designed shape.

A catenary file's ``[survey]`` table names a CSV file with the columns ``x_m`` (along track from
the first support, increasing), ``height_m`` (deviation of the contact-wire height from the
design, upward positive) and optionally ``stagger_m`` (deviation of the stagger from the
design), all in metres. A relative path is resolved against the catenary file's folder. The
heights become the measured height table of eq. 17's irregularity (``irregularity.profile_m``,
which shifts the running surface the pantograph sees); the staggers are added to the designed
stagger at the supports (``catenary.stagger_profile_m``), where the registration arms hold the
wire laterally.
"""

from __future__ import annotations

import math
from pathlib import Path

import polars as pl

from .errors import ConfigError

#: Largest deviations a survey may give, m: the bounds of the tables they become
#: (``irregularity.profile_m`` ±0.1 m, ``catenary.stagger_profile_m`` ±1 m in the core), checked
#: here so that an error names the survey's file, column and row.
LIMITS_M = {"height_m": 0.1, "stagger_m": 1.0}

#: Largest survey file read, bytes (a 100 km line sampled every 0.1 m is about 30 MB).
MAX_SURVEY_BYTES = 200_000_000


def apply_survey(data: dict, base: Path) -> dict:
    """Replace the ``[survey]`` table of a parsed catenary file by the tables it stands for.

    Parameters
    ----------
    data : dict
        The parsed TOML tables (not changed).
    base : pathlib.Path
        Folder against which a relative ``survey.file`` is resolved.

    Returns
    -------
    dict
        A copy of ``data`` without ``survey``, with ``irregularity.profile_m`` and, when the file has a
        ``stagger_m`` column, ``catenary.stagger_profile_m``.

    Raises
    ------
    ConfigError
        A survey table with other keys than ``file``, an unreadable file, missing columns, x not
        increasing or values not finite, or a height table given twice.
    """
    data = dict(data)
    survey = data.pop("survey")
    if not isinstance(survey, dict) or set(survey) != {"file"} or not isinstance(survey["file"], str):
        raise ConfigError('survey: takes one key, file = "PATH.csv" (columns x_m, height_m[, stagger_m])')
    path = Path(survey["file"])
    if not path.is_absolute():
        path = base / path
    table = _read(path)
    if not isinstance(data.get("irregularity", {}), dict):
        raise ConfigError("irregularity: expected a table (the survey's heights go into it)")
    irregularity = data["irregularity"] = dict(data.get("irregularity", {}))
    if "profile_m" in irregularity:
        raise ConfigError(f"survey.file = {survey['file']!r}: irregularity.profile_m gives the heights too; give one of them")
    x = table["x_m"].to_list()
    irregularity["profile_m"] = [[a, b] for a, b in zip(x, table["height_m"].to_list())]
    if "stagger_m" in table.columns:
        if not isinstance(data.get("catenary"), dict):
            raise ConfigError("catenary: missing table (the survey's stagger goes into it)")
        catenary = data["catenary"] = dict(data["catenary"])
        catenary["stagger_profile_m"] = [[a, b] for a, b in zip(x, table["stagger_m"].to_list())]
    return data


def _read(path: Path) -> pl.DataFrame:
    """The survey table, float64, checked: columns present, values finite, x increasing."""
    name = f"survey.file = '{path}'"
    try:
        size = path.stat().st_size
    except OSError as exc:
        raise ConfigError(f"{name} cannot be read: {exc.strerror or exc}") from None
    if size > MAX_SURVEY_BYTES:
        raise ConfigError(f"{name}: {size} bytes, more than the limit of {MAX_SURVEY_BYTES}")
    try:
        table = pl.read_csv(path)
    except (OSError, pl.exceptions.PolarsError) as exc:
        raise ConfigError(f"{name} cannot be read as CSV: {exc}") from None
    missing = {"x_m", "height_m"} - set(table.columns)
    if missing:
        raise ConfigError(f"{name}: missing column(s) {', '.join(sorted(missing))} (x_m, height_m[, stagger_m])")
    columns = [c for c in ("x_m", "height_m", "stagger_m") if c in table.columns]
    try:
        table = table.select(pl.col(c).cast(pl.Float64, strict=True) for c in columns)
    except pl.exceptions.PolarsError:
        raise ConfigError(f"{name}: columns {', '.join(columns)} must be numbers (m)") from None
    if table.height < 2:
        raise ConfigError(f"{name}: {table.height} row(s), need at least 2")
    for c in columns:
        bad = [i for i, v in enumerate(table[c].to_list()) if v is None or not math.isfinite(v)]
        if bad:
            raise ConfigError(f"{name}: {c} at row {bad[0]} is not a finite number")
    x = table["x_m"].to_list()
    for i in range(1, len(x)):
        if x[i] <= x[i - 1]:
            raise ConfigError(f"{name}: x_m must increase, row {i} has {x[i]} m after {x[i - 1]} m")
    for c, limit in LIMITS_M.items():
        if c in table.columns:
            bad = [i for i, v in enumerate(table[c].to_list()) if abs(v) > limit]
            if bad:
                raise ConfigError(f"{name}: {c} at row {bad[0]} = {table[c][bad[0]]} m is out of range: allowed [-{limit:g}, {limit:g}] m")
    return table
