"""Offscreen multi-view rendering of triangle meshes (OSMesa by default).

Importing this package chooses the OpenGL platform (``PYOPENGL_PLATFORM=osmesa`` unless
already set) before anything imports OpenGL, so import ``render`` before ``pyrender``.
"""

from .backend import WORKER_ENV, configure_environment, worker_environment

configure_environment()

from .errors import RenderError  # noqa: E402
from .framing import framing  # noqa: E402
from .pictures import contact_sheet, save_png, sheet, turntable  # noqa: E402
from .renderer import CHANNELS, PICTURE_MARGIN, PROJECTIONS, Renderer, get_renderer  # noqa: E402
from .viewpoints import VIEWPOINT_SETS, register_viewpoints, viewpoints  # noqa: E402
from .viewset import ViewSet  # noqa: E402

__all__ = [
    "CHANNELS",
    "PICTURE_MARGIN",
    "PROJECTIONS",
    "RenderError",
    "Renderer",
    "VIEWPOINT_SETS",
    "WORKER_ENV",
    "ViewSet",
    "contact_sheet",
    "framing",
    "get_renderer",
    "register_viewpoints",
    "save_png",
    "sheet",
    "turntable",
    "viewpoints",
    "worker_environment",
]
