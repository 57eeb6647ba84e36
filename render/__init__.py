"""Offscreen multi-view rendering of triangle meshes (OSMesa by default).

Importing this package chooses the OpenGL platform (``PYOPENGL_PLATFORM=osmesa`` unless
already set) before anything imports OpenGL, so import ``render`` before ``pyrender``.
"""

if not __name__.startswith("gielis."):  # the folder imported by its folder name: refuse
    # (said here, not imported from gielis: a package imports nothing above itself)
    raise ImportError(f"{__name__!r} is the folder of gielis.{__name__}: "
                      f"import gielis.{__name__} instead")

from .backend import WORKER_ENV, configure_environment, worker_environment

configure_environment()

from .errors import RenderError  # noqa: E402
from .framing import framing  # noqa: E402
from .pictures import contact_sheet, save_png, sheet, turntable  # noqa: E402
from .renderer import CHANNELS, PICTURE_MARGIN, PROJECTIONS, Renderer, get_renderer  # noqa: E402
from .viewpoints import (  # noqa: E402
    DEFAULT_VIEWS,
    DISTINCT_12,
    VIEWPOINT_SETS,
    azimuth_elevation,
    from_azimuth_elevation,
    register_viewpoints,
    view_captions,
    viewpoints,
)
from .viewset import ViewSet  # noqa: E402

__all__ = [
    "CHANNELS",
    "DEFAULT_VIEWS",
    "DISTINCT_12",
    "PICTURE_MARGIN",
    "PROJECTIONS",
    "RenderError",
    "Renderer",
    "VIEWPOINT_SETS",
    "WORKER_ENV",
    "ViewSet",
    "azimuth_elevation",
    "contact_sheet",
    "framing",
    "from_azimuth_elevation",
    "get_renderer",
    "register_viewpoints",
    "save_png",
    "sheet",
    "turntable",
    "view_captions",
    "viewpoints",
    "worker_environment",
]
