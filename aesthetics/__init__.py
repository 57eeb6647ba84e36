"""gielis.aesthetics: image- and geometry-based measures of 3D shapes, behind one ``score`` API.

Every measure is a plain function registered with its name, direction, range and needs
(:func:`measures`); :func:`score` runs a set of them on a mesh (rendering its views only
when a measure needs them) and returns a flat ``dict[str, float]``, NaN with a reason
where a measure does not apply. :func:`score_shape` is the one function every scoring
path calls (evolution, file scoring, interactive runs, galleries): ``score`` under a
frozen :class:`ScoringPolicy` (:data:`POLICY_CANDIDATE`, :data:`POLICY_FILE`) that holds
every choice of views, culling, blank views, failure isolation, print size and mesh.

``DEFAULT`` — the measures cheap enough to run on every candidate of an evolution (a few
ms given the views): view_complexity, mirror_symmetry, normal_hist, area_hist,
axis_symmetry, formula_symmetry, fitness_eq2_p000, fitness_eq5_p001,
radius_differential, print_checks, intricacy.
Opt-in (costlier or narrower): fitness_eq3_p000_log10 (-inf when n22 = n23), the
``*_print`` readings of the fitness, faces,
thinnest_wall, hist_noise, and the aliases paper_fitness (= eq. 2) and paper_fitness_power.
"""

if not __name__.startswith("gielis."):  # the folder imported by its folder name: refuse
    # (said here, not imported from gielis: a package imports nothing above itself)
    raise ImportError(f"{__name__!r} is the folder of gielis.{__name__}: "
                      f"import gielis.{__name__} instead")

from ._load import load_measure_modules
from .complexity import view_complexity
from .detail import intricacy
from .distribution import dfn, normalized_entropy
from .formula import (
    faces,
    fitness_eq2_p000,
    fitness_eq3_p000_log10,
    fitness_eq5_p001,
    paper_fitness,
    paper_fitness_power,
    radius_differential,
)
from .histograms import area_differences, area_hist, dihedral_angles, normal_hist
from .mirror import mirror_symmetry
from .policy import POLICY_CANDIDATE, POLICY_FILE, ScoringPolicy, score_shape, shape_mesh
from .printability import print_checks, printability, thinnest_wall
from .registry import Measure, NotApplicable, get, measures, output_index, register
from .registry import default_names as _default_names
from .scoring import Scores, render_views, score
from .symmetry import axis_symmetry, formula_symmetry

# Last, once every name above is bound: a measure module of another package may import
# them from gielis.aesthetics while the discovered modules load.
load_measure_modules()

#: Names of the default measure set (see the module docstring).
DEFAULT: tuple[str, ...] = _default_names()

__all__ = [
    "DEFAULT", "Measure", "NotApplicable", "POLICY_CANDIDATE", "POLICY_FILE", "Scores",
    "ScoringPolicy", "area_differences", "area_hist",
    "axis_symmetry", "dfn",
    "fitness_eq2_p000", "fitness_eq3_p000_log10", "fitness_eq5_p001", "dihedral_angles",
    "faces", "formula_symmetry", "get", "intricacy",
    "measures", "mirror_symmetry", "normal_hist", "normalized_entropy", "output_index",
    "paper_fitness",
    "paper_fitness_power", "print_checks", "printability", "radius_differential",
    "register", "render_views", "score", "score_shape", "shape_mesh", "thinnest_wall",
    "view_complexity",
]
