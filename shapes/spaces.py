"""Parameter spaces: the genes evolution may change, their bounds and how to sample them."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .donut import DONUT_GENES, Donut
from .errors import ParameterError
from .jsonfile import dumps, loads
from .supershape import GENES, Supershape

__all__ = ["Gene", "ParameterSpace", "RANGE_PRESETS", "supershape_space", "donut_space", "space",
           "genome_key"]

#: Paper 001's five number ranges {0-20} ... {0-240}.
RANGE_PRESETS = ("0-20", "0-40", "0-60", "0-120", "0-240")


@dataclass(frozen=True)
class Gene:
    """One gene: closed bounds, and whether it is a whole number or has ``decimals`` places."""

    name: str
    low: float
    high: float
    integer: bool = False
    decimals: int | None = None

    def quantize(self, x):
        """Clip ``x`` to the bounds and round it to the gene's grid (whole or ``decimals``)."""
        x = np.clip(np.asarray(x, dtype=np.float64), self.low, self.high)
        if self.integer:
            return np.round(x)
        if self.decimals is not None:
            return np.clip(np.round(x, self.decimals), self.low, self.high)
        return x


@dataclass(frozen=True)
class ParameterSpace:
    """A box of genes mapped to a shape class (``supershape`` or ``donut``).

    Examples
    --------
    >>> sp = space("0-60")
    >>> g = sp.sample(np.random.default_rng(3))
    >>> sp.contains(g) and g["m1"] == int(g["m1"])
    True
    """

    kind: str
    genes: tuple[Gene, ...]
    label: str = ""
    fixed: tuple[tuple[str, object], ...] = ()

    @property
    def names(self) -> tuple[str, ...]:
        """The gene names, in genome order."""
        return tuple(g.name for g in self.genes)

    @property
    def lower(self) -> np.ndarray:
        """The genes' lower bounds."""
        return np.array([g.low for g in self.genes], dtype=np.float64)

    @property
    def upper(self) -> np.ndarray:
        """The genes' upper bounds."""
        return np.array([g.high for g in self.genes], dtype=np.float64)

    @property
    def integer_mask(self) -> np.ndarray:
        """True for the whole-number genes."""
        return np.array([g.integer for g in self.genes])

    def __len__(self) -> int:
        return len(self.genes)

    def quantize(self, x: np.ndarray) -> np.ndarray:
        """Clip to bounds and round whole-number / one-decimal genes; works on (n, d) arrays."""
        x = np.atleast_2d(np.asarray(x, dtype=np.float64))
        out = np.column_stack([g.quantize(x[:, i]) for i, g in enumerate(self.genes)])
        return out

    def sample_array(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` uniform samples as an (n, d) array, quantized like the papers' tables."""
        u = rng.random((n, len(self.genes)))
        lo, hi = self.lower, self.upper
        x = lo + u * (hi - lo)
        # Whole-number genes: uniform over the integers low..high inclusive.
        im = self.integer_mask
        x[:, im] = np.floor(lo[im] + u[:, im] * (hi[im] - lo[im] + 1))
        return self.quantize(np.minimum(x, hi))

    def sample(self, rng: np.random.Generator | int | None = None) -> dict[str, float]:
        """One random genome as a dict (seeded: the same seed gives the same genome)."""
        rng = np.random.default_rng(rng)
        return self.to_genome(self.sample_array(rng, 1)[0])

    def to_genome(self, x) -> dict[str, float]:
        """Return the genome (a dict, genes in order) for a vector of gene values."""
        x = np.asarray(x, dtype=np.float64).ravel()
        if x.size != len(self.genes):
            raise ParameterError(f"expected {len(self.genes)} genes, got {x.size}")
        return {g.name: (int(v) if g.integer else float(v))
                for g, v in zip(self.genes, x, strict=True)}

    def to_array(self, genome: dict) -> np.ndarray:
        """Return a genome's gene values as a vector, in this space's order."""
        return np.array([float(genome[n]) for n in self.names], dtype=np.float64)

    def contains(self, genome: dict) -> bool:
        """Tell whether every gene of ``genome`` lies within its bounds."""
        x = self.to_array(genome)
        return bool(np.all(x >= self.lower) and np.all(x <= self.upper))

    def shape(self, genome: dict):
        """Return the shape object (``Supershape`` or ``Donut``) for a genome of this space."""
        params = dict(self.fixed)
        params.update(genome)
        return (Supershape if self.kind == "supershape" else Donut).from_dict(params)

    # --- JSON round trip ------------------------------------------------------------
    def to_dict(self) -> dict:
        """Return the space as plain data (see :meth:`from_dict`)."""
        return {"kind": self.kind, "label": self.label,
                "genes": [g.__dict__.copy() for g in self.genes],
                "fixed": dict(self.fixed)}

    def to_json(self) -> str:
        """Return the space as JSON text (see :meth:`from_json`)."""
        return dumps(self.to_dict(), indent=2)

    @classmethod
    def from_dict(cls, d: dict) -> ParameterSpace:
        """Rebuild a space from :meth:`to_dict`'s data."""
        return cls(kind=d["kind"], label=d.get("label", ""),
                   genes=tuple(Gene(**g) for g in d["genes"]),
                   fixed=tuple(sorted(d.get("fixed", {}).items())))

    @classmethod
    def from_json(cls, s: str) -> ParameterSpace:
        """Rebuild a space from :meth:`to_json`'s text."""
        return cls.from_dict(loads(s))


def _parse_range(name: str) -> float:
    try:
        lo, hi = name.split("-")
        lo, hi = float(lo), float(hi)
    except ValueError:
        raise ParameterError(f"range {name!r} is malformed: use one of "
                             f"{', '.join(RANGE_PRESETS)} (or LOW-HIGH like 0-80)") from None
    if lo != 0 or not hi > 0 or not np.isfinite(hi):
        raise ParameterError(f"range {name!r} is out of range: it must read 0-HIGH with HIGH > 0")
    return hi


def supershape_space(range_name: str = "0-60") -> ParameterSpace:
    """Return the papers' 8-gene space over one of paper 001's number ranges.

    m1, m2 are whole numbers in 0..HIGH; n12, n13, n22, n23 lie in [0, HIGH] and
    n11, n21 in [0.1, HIGH] (n1 = 0 divides by zero), all with one decimal as in
    paper 001's Tables I-V.
    """
    hi = _parse_range(range_name)
    genes = []
    for name in GENES:
        if name.startswith("m"):
            genes.append(Gene(name, 0.0, float(np.floor(hi)), integer=True))
        elif name in ("n11", "n21"):
            genes.append(Gene(name, 0.1, hi, decimals=1))
        else:
            genes.append(Gene(name, 0.0, hi, decimals=1))
    return ParameterSpace("supershape", tuple(genes), label=range_name)


def donut_space() -> ParameterSpace:
    """Return the space of the donut's 13 evolved genes (paper 000, Experiment 3).

    The wrap flags are fixed: u_wrap = v_wrap = True.

    Paper 000 gives no bounds, so these are our choice: m in 0..20 whole, n1 in
    [0.1, 20], n2, n3 in [0, 20], tube offset t in [1, 4], whole twist c in 0..3 (so the
    torus stays closed), U and V in 8..96 whole, radius R in [0.5, 2].
    """
    genes = []
    for name in DONUT_GENES[:8]:
        if name.startswith("m"):
            genes.append(Gene(name, 0.0, 20.0, integer=True))
        elif name in ("n11", "n21"):
            genes.append(Gene(name, 0.1, 20.0, decimals=1))
        else:
            genes.append(Gene(name, 0.0, 20.0, decimals=1))
    genes += [Gene("t", 1.0, 4.0, decimals=2), Gene("c", 0.0, 3.0, integer=True),
              Gene("U", 8.0, 96.0, integer=True), Gene("V", 8.0, 96.0, integer=True),
              Gene("R", 0.5, 2.0, decimals=2)]
    return ParameterSpace("donut", tuple(genes), label="donut",
                          fixed=(("u_wrap", True), ("v_wrap", True)))


def space(name: str = "0-60") -> ParameterSpace:
    """Return a space by name: a range preset (``0-20`` ... ``0-240``) or ``donut``."""
    if name == "donut":
        return donut_space()
    return supershape_space(name)


def genome_key(genome: dict) -> str:
    """Return a stable text key for a genome: its genes in order, 12 significant digits.

    The one key used wherever genomes are compared or cached (the run store, the
    evaluation cache, the gallery).

    Examples
    --------
    >>> genome_key({"m1": 4, "n11": 0.30000000000000004})
    'm1=4,n11=0.3'
    """
    return ",".join(f"{k}={float(v):.12g}" for k, v in genome.items())
