"""gielis.interactive: interactive evolution, a person rating shapes (paper 000, Experiment 3).

:class:`Session` runs pymoo's NSGA-II as ask and tell with the person's 1-10 ratings as
the tell (beside measures such as the donut's number of faces), storing every rating in
the run folder the moment it is given; :func:`serve` shows it as a local web page,
:func:`run_terminal` in a terminal. :class:`TasteModel` learns the person's taste from
the measures, says how well it predicts, and can rate the shapes it is sure of.
"""

if not __name__.startswith("gielis."):  # the folder imported by its folder name: refuse
    # (said here, not imported from gielis: a package imports nothing above itself)
    raise ImportError(f"{__name__!r} is the folder of gielis.{__name__}: "
                      f"import gielis.{__name__} instead")

from .config import Objective, SessionConfig, parse_objectives
from .raters import MeasureRater
from .ratings import RatingStore
from .session import RatingError, Session
from .taste import TasteModel, load_taste, taste_features

__all__ = ["Session", "SessionConfig", "RatingError", "Objective", "parse_objectives",
           "MeasureRater", "RatingStore", "TasteModel", "load_taste", "taste_features"]
