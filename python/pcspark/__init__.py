"""pcspark: electric sparking between pantograph and catenary.

The physics runs in the Rust core (``pcspark._core``); this package gives it a numpy/polars face.
Equation numbers refer to the seed paper, "Study on electric spark discharge between pantograph
and catenary in electrified railway". SI units throughout; ``speed_kmh`` only at the user boundary.
"""

from __future__ import annotations

from . import _core
from . import dynamics, wear
from .acceptance import AssessmentLimits, assessment
from .arc import ArcModel, ArcResult
from .dynamics import DynamicsResult, StaticResult, simulate, simulate_many, static_analysis
from .errors import ConfigError, ParameterError, PcsparkError, ShapeError, SimulationError
from .grid import GridRun, run_grid
from .materials import WireMaterial, strip_materials, strip_resistivity, wire_material, wire_materials
from .series import read_record, read_series
from .spark import (
    SparkRateResult,
    SpotCounts,
    VoltageMargin,
    contact_resistance,
    detachment_time,
    spark_rate,
    spot_temperature,
    voltage_margin,
)

__version__ = _core.__version__

__all__ = [
    "AssessmentLimits",
    "assessment",
    "read_record",
    "ArcModel",
    "ArcResult",
    "ConfigError",
    "GridRun",
    "DynamicsResult",
    "StaticResult",
    "dynamics",
    "simulate",
    "simulate_many",
    "static_analysis",
    "ParameterError",
    "PcsparkError",
    "ShapeError",
    "SimulationError",
    "SparkRateResult",
    "SpotCounts",
    "VoltageMargin",
    "WireMaterial",
    "contact_resistance",
    "detachment_time",
    "read_series",
    "run_grid",
    "spark_rate",
    "spot_temperature",
    "strip_resistivity",
    "strip_materials",
    "voltage_margin",
    "wire_material",
    "wire_materials",
    "wear",
    "__version__",
]
