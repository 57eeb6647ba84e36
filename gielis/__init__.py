"""gielis: Gielis superformula shapes, meshes and printable export."""
from .errors import GielisError, InvalidShape, MeshError, ParameterError
from .superformula import superformula
from .supershape import GENES, Supershape

__all__ = ["GielisError", "InvalidShape", "MeshError", "ParameterError", "superformula",
           "Supershape", "GENES"]
__version__ = "0.1.0"
