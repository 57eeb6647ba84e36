"""gallery: static HTML galleries of runs and of scored files.

:func:`build_run_gallery` writes one for a ``gielis evolve`` run folder,
:func:`build_scores_gallery` one for a ``gielis score --json`` output (or its records).
The site opens from disk with no server: ``index.html`` (thumbnails, a sortable and
filterable table, objective-pair plots linking to the shapes), a page per shape under
``shapes/`` (multi-view strip, draggable turntable, measures explained, parameters,
printability, STL and 3MF downloads), and every picture and file beside them.
"""

if not __name__.startswith("gielis."):  # the folder imported by its folder name: refuse
    # (said here, not imported from gielis: a package imports nothing above itself)
    raise ImportError(f"{__name__!r} is the folder of gielis.{__name__}: "
                      f"import gielis.{__name__} instead")

from .build import BuildReport, GalleryExists, build_run_gallery, build_scores_gallery

__all__ = ["BuildReport", "GalleryExists", "build_run_gallery", "build_scores_gallery"]
