"""Studies: many cases of the chain (dynamics, grid current, spark rate), run resumably on this
machine or on a Dask cluster, and the paper's tables.

One module per part: :mod:`.store` (the resumable case store, :class:`Study`), :mod:`.tables`
(the paper's material, current and contact-resistance tables for a given force series),
:mod:`.paper` (the paper's published numbers, the one place they are written); the chain
(issue 8): :mod:`.schema` (case and study-file schema), :mod:`.chain` (one case: dynamics →
current → spark kernel, arcs, location map, dynamics cache), :mod:`.run` (:func:`run_study`),
:mod:`.reproduce` and :mod:`.report` (`pcspark reproduce`, `pcspark demo`).
"""

from __future__ import annotations

from .store import ProgressBar, StoreWarning, Study, case_key
from .paper import PAPER_STATE_CURRENTS_A
from .tables import (
    contact_resistance_grid,
    current_table,
    fig20_comparison,
    fig20_summary,
    infer_state_rates,
    kernel_consistency,
    material_table,
    paper_inconsistency,
    rescale_force,
    table7_materials,
    threshold_force_n,
)
from .chain import dynamics_key, run_case
from .run import run_study

__all__ = [
    "Study",
    "case_key",
    "ProgressBar",
    "StoreWarning",
    "material_table",
    "table7_materials",
    "current_table",
    "contact_resistance_grid",
    "fig20_comparison",
    "fig20_summary",
    "infer_state_rates",
    "rescale_force",
    "kernel_consistency",
    "threshold_force_n",
    "paper_inconsistency",
    "PAPER_STATE_CURRENTS_A",
    "dynamics_key",
    "run_case",
    "run_study",
]
