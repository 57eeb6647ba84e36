"""One shape of a gallery, whatever it came from (a run's evaluation or a scored file)."""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["Entry"]


@dataclass
class Entry:
    """A shape listed in a gallery.

    Attributes
    ----------
    slug : str
        Safe, unique name of its page and assets (see :func:`gallery.names.slug`).
    title : str
        What people read: a file's name, or a shape's readable name (``Amber Lantern``,
        :func:`gallery.names.shape_name`, the same for the same genome). Shown as text,
        escaped.
    position : str
        Where it sits in its run or batch, in small print (``final set #2 · generation 5``,
        ``rank 3``).
    source : tuple
        How to make its mesh in a worker: ``("genome", space_name, genome, resolution)`` or
        ``("file", path)``.
    measures : dict of str to float
        Every score (NaN where a measure did not apply).
    reasons : dict of str to str
        Why a score is NaN.
    genome : dict or None
        The parameters, for shapes evolved from a genome.
    genome_kind : str or None
        ``"supershape"`` or ``"donut"``.
    generation : int or None
        The generation that made it (runs).
    final : bool
        In the run's final (Pareto) set.
    featured : bool
        Gets the multi-view strip and the turntable (see the builders' ``turntables``).
    rank : int or None
        Place in the ranking (scored files).
    printability : dict or None
        The :func:`aesthetics.printability` report, filled in by the render worker when
        not known already.
    reuse : dict
        Pictures and downloads already made (``thumb``, ``3mf``: source paths) to copy
        instead of making them again.
    download : bool
        Gets a 3MF download in the gallery (a run's final set, scored files).
    fingerprint : str or None
        A hash of the drawn surface, once meshed (see :func:`gallery.viewmesh.fingerprint`).
    same_as : str or None
        The slug of an earlier entry with the same surface (a near-duplicate genome).
    parents, children : list of str
        Slugs of the shapes this one was bred from, and of those bred from it (runs that
        recorded lineage).
    notes : list of str
        Repairs made when scoring a file, shown on its page.
    look : list of float or None
        A small grey copy of its picture (see :func:`gallery.render_jobs.look_of`), to
        find near-duplicates.
    fold_into : str or None
        The slug of the card it is folded behind (a near-duplicate shown there).
    folded : list of str
        Slugs of the near-duplicates folded behind this card.
    download_mm : float or None
        The longest side of its download, mm (a scored file keeps its own size).
    slicer : dict or None
        The slicer's ``slicer_*`` fields, when the shape's data has them (a scored file's
        record; see :mod:`gallery.cards`).
    """

    slug: str
    title: str
    source: tuple
    measures: dict = field(default_factory=dict)
    reasons: dict = field(default_factory=dict)
    genome: dict | None = None
    genome_kind: str | None = None
    generation: int | None = None
    final: bool = False
    featured: bool = False
    rank: int | None = None
    printability: dict | None = None
    reuse: dict = field(default_factory=dict)
    download: bool = False
    fingerprint: str | None = None
    same_as: str | None = None
    parents: list = field(default_factory=list)
    children: list = field(default_factory=list)
    notes: list = field(default_factory=list)
    position: str = ""
    look: list | None = None
    fold_into: str | None = None
    folded: list = field(default_factory=list)
    download_mm: float | None = None
    slicer: dict | None = None

    @property
    def resolution(self) -> int | None:
        """The mesh grid a genome is drawn at (None for files)."""
        return self.source[3] if self.source[0] == "genome" else None
