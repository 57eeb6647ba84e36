"""gielis.papers: the papers' experiments rerun with their stated settings, measured.

- :func:`run_range_sweep`: paper 001's parameter-range study (Tables I-V).
- :func:`run_single_objective`: paper 000's Experiment 1 (eq. 2 and eq. 3).
- :func:`run_moea_settings`: paper 000's Experiment 2 (crossover × mutation settings).
- :func:`run_unit_scale`: paper 001's units swept (the coordinates times k before V̄).
- :func:`run_interactive_sim`: paper 000's Experiment 3 (interactive evolution), with a
  measure standing in for the person, with and without the learned taste's assist.

Each writes ``report.md`` (tables, PNG plots, conclusions) and ``gallery.html`` into its
folder and keeps every run in its own run folder under ``runs/``, so it resumes after a
kill and never redoes a finished run.
"""

if not __name__.startswith("gielis."):  # the folder imported by its folder name: refuse
    # (said here, not imported from gielis: a package imports nothing above itself)
    raise ImportError(f"{__name__!r} is the folder of gielis.{__name__}: "
                      f"import gielis.{__name__} instead")

from .interactive_sim import InteractiveSettings, run_interactive_sim
from .moea_settings import MoeaSettings, run_moea_settings
from .print_outcomes import run_print_outcomes
from .range_sweep import SweepSettings, run_range_sweep
from .single_objective import SingleSettings, run_single_objective
from .unit_scale import UnitScaleSettings, run_unit_scale

__all__ = ["MoeaSettings", "run_moea_settings", "SweepSettings", "run_range_sweep",
           "SingleSettings", "run_single_objective", "InteractiveSettings",
           "run_interactive_sim", "UnitScaleSettings", "run_unit_scale", "run_print_outcomes"]
