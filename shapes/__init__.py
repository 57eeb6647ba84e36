"""gielis.shapes: the bottom floor — superformula shapes, parameter spaces, presets, mesh I/O.

The shapes (:class:`Supershape`, :class:`Donut`), their parameter spaces and the papers'
presets, loading and validating user meshes, and printable export. It imports only numpy,
trimesh and small format libraries; every other gielis package may import it, it imports
none of them.
"""

from .atomic import atomic_path, atomic_write
from .donut import DONUT_GENES, Donut
from .errors import GielisError, InvalidShape, MeshError, ParameterError
from .io import EXPORTERS, export_mesh, load_mesh, scale_for_print
from .presets import PRESETS, preset, presets
from .printsize import PRINT_SIZE_MM, UNITS, format_size, print_scale
from .spaces import (
    RANGE_PRESETS,
    Gene,
    ParameterSpace,
    donut_space,
    genome_key,
    space,
    supershape_space,
)
from .superformula import superformula
from .supershape import GENES, Supershape

__all__ = [
    "GielisError", "InvalidShape", "MeshError", "ParameterError",
    "superformula", "Supershape", "GENES", "Donut", "DONUT_GENES",
    "Gene", "ParameterSpace", "genome_key", "RANGE_PRESETS", "space", "supershape_space",
    "donut_space",
    "PRESETS", "preset", "presets",
    "load_mesh", "export_mesh", "scale_for_print", "EXPORTERS", "atomic_write", "atomic_path",
    "PRINT_SIZE_MM", "UNITS", "print_scale", "format_size",
]
