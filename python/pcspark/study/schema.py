"""The case and study-file schema of `pcspark study`.

A *case* is one run of the chain — dynamics → contact force F(k), x(k); grid or given current
I(k); spark kernel → η, arcs, location map — described by a flat dict of the keys in
:data:`CASE_KEYS` (every key optional, defaults there). A *study file* (TOML) has a ``[base]``
case and either a ``[vary]`` table of lists (cartesian product) or a ``[[case]]`` list of
partial cases merged onto the base; ``[sampling]`` expands to cases through
``pcspark.study.sampling.plan``.

Every error names the key path as written (``vary.material[1]``, ``case[2].speed_kmh``).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

from ..errors import ConfigError
from .limits import check_case_count
from .sampling import plan

try:
    import tomllib
except ImportError:  # Python 3.10
    import tomli as tomllib  # type: ignore[no-redef]

_NUMBER = (int, float)


@dataclass(frozen=True)
class Key:
    """One case key: accepted Python types, default, whether it changes the dynamics run, and
    what it means (with its unit)."""

    types: tuple
    default: Any
    dynamics: bool
    doc: str


#: Every case key. ``dynamics=True`` keys enter the dynamics cache key; the others only change
#: the current or the spark kernel, so cases differing only in them reuse one dynamics run.
CASE_KEYS: dict[str, Key] = {
    "label": Key((str,), "", False, "free text naming the case (not used by the chain)"),
    "catenary": Key((str,), "en50318_2002", True, "shipped catenary name or TOML file"),
    "speed_kmh": Key(_NUMBER, 300.0, True, "train speed, km/h"),
    "pantograph_offsets_m": Key((list,), None, True, "pantograph offsets behind the leading one, m (default: the catenary file's)"),
    "pantograph": Key((int,), 0, False, "index of the pantograph whose force drives the spark kernel"),
    "irregularity_amplitude_m": Key(_NUMBER, 0.0, True, "eq. 17 amplitude A, m"),
    "irregularity_wavelength_m": Key(_NUMBER, None, True, "eq. 17 wavelength λ, m (default: the span length)"),
    "irregularity_profile": Key((str,), None, True, "measured height table (CSV x_m, dz_m), added to eq. 17"),
    "wind": Key((str, dict), "off", True, "'off', a Table 4 condition ('W1'..'W6') or a table of WindConditions fields"),
    "wind_seed": Key((int,), 0, True, "seed of the turbulent wind field"),
    "dynamics_overrides": Key((dict,), None, True, "nested overrides of the catenary TOML (e.g. {simulation = {dt_s = 0.002}})"),
    "current": Key((int, float, str), 300.0, False, "A constant (A), 'grid:Tn', 'grid-series:Tn' or a CSV/Parquet file with time_s, current_a"),
    "current_kind": Key((str,), "rms", False, "grid-series: 'rms' (envelope) or 'instantaneous' (|50 Hz waveform|)"),
    "grid_config": Key((str,), None, False, "vehicle–grid TOML for grid currents (default: the shipped T1–T10 example)"),
    "series_fit": Key((str,), "cycle", False, "lengths differ: 'cycle' the shorter series to the longer, or 'cut' both to the shorter"),
    "material": Key((str,), "paper", False, "contact-wire material (pcspark materials)"),
    "strip": Key((str,), "metal-impregnated-carbon", False, "strip material"),
    "hardness_basis": Key((str,), None, False, "which hardness an alloy's H is (pcspark.materials.HARDNESS_BASES; default: the library's)"),
    "hardness_pa": Key(_NUMBER, None, False, "override of the material's hardness H, Pa (eq. 7)"),
    "rho_strip_ohm_m": Key(_NUMBER, None, False, "override of ρ1, Ω·m"),
    "rho_wire_ohm_m": Key(_NUMBER, None, False, "override of ρ2, Ω·m"),
    "boiling_k": Key(_NUMBER, None, False, "override of the boiling point θG, K"),
    "mu": Key(_NUMBER, 0.85, False, "eq. 7 coefficient μ"),
    "lorenz": Key(_NUMBER, 2.54e-8, False, "Lorenz number L, V²/K² (eq. 6)"),
    "theta0_k": Key(_NUMBER, 293.15, False, "bulk temperature θ0, K"),
    "spots_mean": Key(_NUMBER, 11.5, False, "mean of the a-spot count n ~ N(mean, 1) in [3, 20] (eq. 15)"),
    "force_std_n": Key(_NUMBER, None, False, "kernel consistency: rescale the force about its mean to this σ, N"),
    "repetitions": Key((int,), 20, False, "Monte Carlo repetitions"),
    "seed": Key((int,), 1, False, "random seed"),
    "location_bins": Key((int,), 60, False, "bins of the spark location map per span"),
    "line_map_bin_m": Key(_NUMBER, 5.0, False, "bin width of the line map along the line (pcspark study --line-map), m"),
    "min_arc_s": Key(_NUMBER, 0.005, False, "shortest arc counted in NQ, s (EN 50317; see docs/reproduction.md)"),
    "arc": Key((dict,), None, False, "arc-model parameters: pcspark.ArcModel keywords (e.g. {step_s = 1e-5, voltage_model = 'static'})"),
    "friction_coefficient": Key(_NUMBER, 0.22, False, "friction coefficient μ_f of strip on wire (He et al. 1998: 0.20–0.24 for Cu on Cu–C), docs/wear.md"),
    "arc_wire_fraction": Key(_NUMBER, 0.5, False, "share of the arc's heat taken up by the contact wire (an assumption), docs/wear.md"),
    "wire_wear": Key((dict,), None, False, "contact-wire wear-law coefficients {k_friction, k_joule, k_arc}, mm²·m/J (user input: none is public)"),
    "strip_wear": Key((dict,), None, False, "strip wear-law coefficients {k_friction, k_joule, k_arc}, mm/J (user input: none is public)"),
}

CURRENT_KINDS = ("rms", "instantaneous")
SERIES_FITS = ("cycle", "cut")
STUDY_KEYS = ("base", "vary", "case", "sampling")


def _type_name(types: tuple) -> str:
    names = {int: "integer", float: "number", str: "string", list: "array", dict: "table"}
    return " or ".join(names[t] for t in types if not (t is int and float in types))


def _check_type(path: str, value, key: Key) -> None:
    ok = isinstance(value, key.types) and not isinstance(value, bool)
    if not ok:
        raise ConfigError(f"{path}: expected {_type_name(key.types)}, got {type(value).__name__} {value!r}")
    if isinstance(value, float) and not math.isfinite(value):
        raise ConfigError(f"{path} = {value}: must be finite")


def _check_range(path: str, name: str, value) -> None:
    positive = ("speed_kmh", "irregularity_wavelength_m", "force_std_n", "repetitions", "location_bins", "line_map_bin_m")
    non_negative = ("seed", "wind_seed", "pantograph", "min_arc_s", "hardness_pa", "rho_strip_ohm_m", "rho_wire_ohm_m", "boiling_k", "mu", "lorenz", "theta0_k", "spots_mean")
    if name in positive and not value > 0:
        raise ConfigError(f"{path} = {value!r}: allowed (0, inf)")
    if name in non_negative and value < 0:
        raise ConfigError(f"{path} = {value!r}: allowed [0, inf)")
    if name == "irregularity_amplitude_m" and not abs(value) <= 0.1:
        raise ConfigError(f"{path} = {value!r} m: allowed [-0.1, 0.1] m")


def _check_names(path: str, name: str, value) -> None:
    from ..materials import strip_resistivity, wire_material

    try:
        if name == "material":
            wire_material(value)
        elif name == "strip":
            strip_resistivity(value)
    except ValueError as exc:
        raise ConfigError(f"{path} = {value!r}: {exc}") from None
    if name == "hardness_basis":
        from .. import materials

        if value not in materials.HARDNESS_BASES:
            raise ConfigError(f"{path} = {value!r}: allowed {', '.join(materials.HARDNESS_BASES)}")
    if name == "arc":
        from ..arc import ArcModel

        try:
            ArcModel(**value)
        except (ValueError, TypeError) as exc:
            raise ConfigError(f"{path}: {exc}") from None
    if name in ("wire_wear", "strip_wear"):
        from ..wear import WearCoefficients

        try:
            WearCoefficients.of(value, name)
        except (ValueError, TypeError) as exc:
            raise ConfigError(f"{path}: {exc}") from None
    if name == "friction_coefficient" and not 0.0 <= value <= 2.0:
        raise ConfigError(f"{path} = {value!r}: allowed [0, 2]")
    if name == "arc_wire_fraction" and not 0.0 <= value <= 1.0:
        raise ConfigError(f"{path} = {value!r}: allowed [0, 1]")
    if name == "current_kind" and value not in CURRENT_KINDS:
        raise ConfigError(f"{path} = {value!r}: allowed {', '.join(CURRENT_KINDS)}")
    if name == "series_fit" and value not in SERIES_FITS:
        raise ConfigError(f"{path} = {value!r}: allowed {', '.join(SERIES_FITS)}")
    if name == "catenary":
        from ..dynamics import example_names

        if value not in example_names() and not Path(value).is_file():
            raise ConfigError(f"{path} = {value!r}: neither a shipped catenary ({', '.join(example_names())}) nor a file")
    if name == "wind" and isinstance(value, str) and value != "off":
        from ..wind import TABLE_4

        if value not in TABLE_4:
            raise ConfigError(f"{path} = {value!r}: allowed 'off', {', '.join(TABLE_4)} or a table")


def grid_states(grid_config: str | None) -> list[str]:
    """Operating-state names of a vehicle–grid configuration (default: the shipped example)."""
    from ..grid import _config_text

    data = tomllib.loads(_config_text(grid_config))
    return [s["name"] for s in data.get("driver", {}).get("states", [])]


def _check_current(path: str, case: Mapping) -> None:
    value = case.get("current", CASE_KEYS["current"].default)
    if not isinstance(value, str):
        if value < 0:
            raise ConfigError(f"{path} = {value!r} A: allowed [0, inf) A")
        return
    kind, _, state = value.partition(":")
    if kind in ("grid", "grid-series") and state:
        known = grid_states(case.get("grid_config"))
        if state not in known:
            raise ConfigError(f"{path} = {value!r}: unknown state {state!r}; known: {', '.join(known)}")
    elif not Path(value).is_file():
        raise ConfigError(f"{path} = {value!r}: neither a number, 'grid:STATE', 'grid-series:STATE' nor a file")


def validate_case(case: Mapping, path: str = "case") -> dict:
    """Check one case (unknown key, type, range, material/strip/state/catenary names); returns
    it as a plain dict (no defaults filled, so the case key is what the user wrote)."""
    if not isinstance(case, Mapping):
        raise ConfigError(f"{path}: expected a table, got {type(case).__name__}")
    for name, value in case.items():
        if name not in CASE_KEYS:
            raise ConfigError(f"{path}.{name}: unknown key; known: {', '.join(CASE_KEYS)}")
        key = CASE_KEYS[name]
        _check_type(f"{path}.{name}", value, key)
        if isinstance(value, _NUMBER):
            _check_range(f"{path}.{name}", name, value)
        _check_names(f"{path}.{name}", name, value)
    if "current" in case or "grid_config" in case:
        _check_current(f"{path}.current", case)
    return dict(case)


def _vary_cases(base: dict, vary: Mapping) -> list[dict]:
    for name, values in vary.items():
        if name not in CASE_KEYS:
            raise ConfigError(f"vary.{name}: unknown key; known: {', '.join(CASE_KEYS)}")
        if not isinstance(values, list):
            raise ConfigError(f"vary.{name}: expected an array of values, got {type(values).__name__}")
        if not values:
            raise ConfigError(f"vary.{name}: empty list")
        for i, v in enumerate(values):
            _check_item(f"vary.{name}[{i}]", name, v, base)
    names = list(vary)
    check_case_count("vary", math.prod(len(vary[n]) for n in names))
    return [{**base, **dict(zip(names, combo))} for combo in itertools.product(*(vary[n] for n in names))]


def _check_item(path: str, name: str, value, base: dict) -> None:
    try:
        validate_case({**base, name: value}, "x")
    except ConfigError as exc:
        raise ConfigError(str(exc).replace(f"x.{name}", path, 1)) from None


def study_cases(study: Mapping, plan_dir: Path | None = None) -> list[dict]:
    """The cases of a study (a parsed study file): base × vary, base ← each [[case]], or the
    [sampling] plan (written to / read back from ``plan_dir/plan.json``, the study's output
    directory, where `pcspark sensitivity DIR` finds it). Every distinct catenary with its
    ``dynamics_overrides`` is checked as the dynamics would read it, before any case runs."""
    cases = _study_cases(study, plan_dir)
    _check_dynamics_overrides(cases, study.get("base", {}))
    return cases


def _check_dynamics_overrides(cases: list[dict], base: Mapping) -> None:
    """Each distinct (catenary, ``dynamics_overrides``) of the cases read by the core's
    configuration check; an error names the key path of the study file."""
    import json

    from .. import _core
    from ..dynamics import config_text
    from ..errors import PcsparkError

    seen = set()
    for i, case in enumerate(cases):
        overrides = case.get("dynamics_overrides")
        if not overrides:
            continue
        catenary = case.get("catenary", CASE_KEYS["catenary"].default)
        key = (catenary, json.dumps(overrides, sort_keys=True, default=repr))
        if key in seen:
            continue
        seen.add(key)
        path = "base.dynamics_overrides" if overrides == base.get("dynamics_overrides") else f"dynamics_overrides of case {i}"
        try:
            _core.dynamics_check_config(config_text(catenary, overrides))
        except PcsparkError as exc:
            raise ConfigError(f"{path}: {exc}") from None


def _study_cases(study: Mapping, plan_dir: Path | None) -> list[dict]:
    for name in study:
        if name not in STUDY_KEYS:
            raise ConfigError(f"{name}: unknown key of a study file; known: {', '.join(STUDY_KEYS)}")
    base = validate_case(study.get("base", {}), "base")
    present = [k for k in ("vary", "case", "sampling") if k in study]
    if len(present) > 1:
        raise ConfigError(f"{' and '.join(present)}: a study has one of [vary], [[case]] or [sampling]")
    if "vary" in study:
        if not isinstance(study["vary"], Mapping):
            raise ConfigError("vary: expected a table of arrays")
        return _vary_cases(base, study["vary"])
    if "case" in study:
        cases = study["case"]
        if not isinstance(cases, list) or not cases:
            raise ConfigError("case: expected a non-empty array of tables ([[case]])")
        check_case_count("case", len(cases))
        return [validate_case({**base, **validate_case(c, f"case[{i}]")}, f"case[{i}]") for i, c in enumerate(cases)]
    if "sampling" in study:
        return _sampling_cases(study["sampling"], base, plan_dir or Path.cwd())
    return [base]


def _sampling_cases(sampling, base: dict, directory: Path) -> list[dict]:
    return [validate_case(c, f"sampling[{i}]") for i, c in enumerate(plan(sampling, base, directory))]


def load_study(source, plan_dir: Path | None = None) -> tuple[list[dict], Path]:
    """Cases of a study given as a TOML path or an already parsed mapping, and the directory
    relative file names are read from (the study file's). ``plan_dir``: where a [sampling] plan
    is kept (the study's output directory)."""
    if isinstance(source, Mapping):
        return study_cases(source, plan_dir or Path.cwd()), Path.cwd()
    path = Path(source)
    try:
        study = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read the study file: {exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: invalid TOML: {exc}") from None
    return study_cases(_relative_to(study, path.parent), plan_dir or path.parent), path.parent


_FILE_KEYS = ("catenary", "irregularity_profile", "grid_config", "current")


def _resolved(value, directory: Path):
    """A relative file name that exists next to the study file, made absolute."""
    if isinstance(value, str) and not Path(value).is_absolute() and (directory / value).is_file():
        return str((directory / value).resolve())
    return value


def _relative_to(study: dict, directory: Path) -> dict:
    """The study with relative file names of [base], [vary] and [[case]] read from ``directory``
    (the study file's) where such a file exists."""
    def fix(case):
        return {k: _resolved(v, directory) if k in _FILE_KEYS else v for k, v in case.items()} if isinstance(case, dict) else case

    out = dict(study)
    if isinstance(study.get("base"), dict):
        out["base"] = fix(study["base"])
    if isinstance(study.get("vary"), dict):
        out["vary"] = {k: [_resolved(x, directory) for x in v] if k in _FILE_KEYS and isinstance(v, list) else v for k, v in study["vary"].items()}
    if isinstance(study.get("case"), list):
        out["case"] = [fix(c) for c in study["case"]]
    return out


def with_defaults(case: Mapping) -> dict:
    """The case with every missing key at its default."""
    return {name: case.get(name, key.default) for name, key in CASE_KEYS.items()}


__all__ = ["CASE_KEYS", "Key", "validate_case", "study_cases", "load_study", "with_defaults", "grid_states"]
