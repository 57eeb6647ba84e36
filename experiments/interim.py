"""The print-scale reading of the papers' fitness, for installs that do not have it yet.

The papers leave the units of V̄ and σ open. At the print scale the shape is scaled so its
longest side is :data:`gielis.shapes.printsize.PRINT_SIZE_MM`, V̄ is then in mm³ and σ in mm.
When the aesthetics registry has the equations by name with their print variants
(``fitness_eq5_p001_print`` ...), :mod:`gielis.experiments.readings` uses those; until
then this module registers one measure, ``paper_fitness_print_interim``, computing the
same formulas from the mesh the evolution scores (V̄ its enclosed volume, σ the standard
deviations of its vertices, both scaled to the print size). It is registered only when the
named print variants are missing, so it never shadows them.
"""

from __future__ import annotations

from collections.abc import Mapping

import gielis.aesthetics as aesthetics
import numpy as np
import trimesh
from gielis.shapes.printsize import PRINT_SIZE_MM

__all__ = ["INTERIM", "paper_fitness_print_interim"]

#: The measure's name and its outputs (eq. 5 as printed, eq. 2, eq. 3 power as log10).
INTERIM = "paper_fitness_print_interim"
OUTPUTS = ("eq5_p001_print_interim", "eq2_p000_print_interim", "eq3_p000_log10_print_interim")
_CONSTANT = 200000.0


def paper_fitness_print_interim(mesh: trimesh.Trimesh,
                                genome: Mapping[str, float]) -> dict[str, float]:
    """Paper 001 eq. 5 (as printed), paper 000 eq. 2 and eq. 3 at the print scale.

    With s = 60 mm / the mesh's longest side, D = (200000 − V̄·s³) + s·(σx + σy + σz):
    eq. 2 = D / (m1 + m2 + 1); eq. 5 = D·|n22 − n23| / (m1 + m2 + 1);
    eq. 3 = log10(D^|n22 − n23| / (m1 + m2 + 1)) (NaN when D <= 0). All higher-is-fitter
    and unbounded. From papers 000 and 001; the print-scale reading of their units is ours.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        The shape as evolution meshes it (closed).
    genome : mapping
        Its genes (m1, m2, n22, n23 are read).

    Returns
    -------
    dict
        The three outputs of :data:`OUTPUTS`.

    Examples
    --------
    >>> ball = trimesh.creation.icosphere(4)   # a 60 mm ball: V̄ ≈ 113000 mm³
    >>> g = dict(m1=0, m2=0, n22=1.0, n23=3.0)
    >>> f = paper_fitness_print_interim(ball, g)
    >>> 80000 < f["eq2_p000_print_interim"] < 100000
    True
    """
    if not mesh.is_watertight:
        raise aesthetics.NotApplicable("the mesh is not watertight: V̄ is undefined")
    v = np.asarray(mesh.vertices, dtype=np.float64)
    s = PRINT_SIZE_MM / float(np.ptp(v, axis=0).max())
    d = (_CONSTANT - abs(float(mesh.volume)) * s ** 3) + s * float(v.std(axis=0).sum())
    den = float(genome["m1"]) + float(genome["m2"]) + 1.0
    k = abs(float(genome["n22"]) - float(genome["n23"]))
    if d > 0 and k > 0:
        power = k * np.log10(d) - np.log10(den)
    else:
        power = float("nan") if d <= 0 else float("-inf")
    return {OUTPUTS[0]: d * k / den, OUTPUTS[1]: d / den, OUTPUTS[2]: float(power)}


def _register() -> None:
    known = {o for m in aesthetics.measures().values() for o in m.outputs}
    if "fitness_eq5_p001_print" in known or INTERIM in aesthetics.measures():
        return
    aesthetics.register(INTERIM, direction="maximize", range=(-np.inf, np.inf),
                        needs=("mesh", "genome"), outputs=OUTPUTS)(paper_fitness_print_interim)


_register()
