"""Parameter spaces: the genes evolution may change, their bounds and how to sample them."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .donut import DONUT_GENES, Donut
from .errors import ParameterError
from .jsonfile import dumps, loads
from .supershape import GENES, Supershape

__all__ = ["Gene", "ParameterSpace", "RANGE_PRESETS", "supershape_space", "donut_space", "space",
           "genome_key", "EXPONENT_LOW", "EXPONENTS", "below_exponent_bound"]

#: Paper 001's five number ranges {0-20} ... {0-240}.
RANGE_PRESETS = ("0-20", "0-40", "0-60", "0-120", "0-240")

#: Lowest value of every exponent gene (n11 ... n23). Paper 001 §II.A: "for n_i and m ∈
#: R⁺", and its Tables I-V go down to 0.2. At n = 0 the formula changes kind: a factor
#: |cos|^0 or |sin|^0 is 1 even where the cosine or sine is 0 (0⁰ = 1), so with m1 = 0 and
#: n13 = 0 the radius is 2^(-1/n11) everywhere instead of 1 (with n11 = 0.1 a 1024:1
#: needle), and n1 = 0 divides by zero. 0.1 is the smallest positive value of the tables'
#: one-decimal grid, so every exponent the grid can hold is in R⁺.
EXPONENT_LOW = 0.1
#: The exponent genes of a supershape (and of the donut's two profiles).
EXPONENTS = ("n11", "n12", "n13", "n21", "n22", "n23")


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

    m1, m2 are whole numbers in 0..HIGH; the six exponents n11 ... n23 lie in
    [:data:`EXPONENT_LOW`, HIGH] (0.1: paper 001 takes n in R⁺; see the constant), all with
    one decimal as in paper 001's Tables I-V.
    """
    hi = _parse_range(range_name)
    if hi < EXPONENT_LOW:
        raise ParameterError(f"range {range_name!r} is out of range: HIGH must be >= "
                             f"{EXPONENT_LOW} (the exponents' lower bound)")
    genes = []
    for name in GENES:
        if name.startswith("m"):
            genes.append(Gene(name, 0.0, float(np.floor(hi)), integer=True))
        else:
            genes.append(Gene(name, EXPONENT_LOW, hi, decimals=1))
    return ParameterSpace("supershape", tuple(genes), label=range_name)


def donut_space() -> ParameterSpace:
    """Return the space of the donut's 13 evolved genes (paper 000, Experiment 3).

    The wrap flags are fixed: u_wrap = v_wrap = True.

    Paper 000 gives no bounds, so these are our choice: m in 0..20 whole, the exponents
    in [:data:`EXPONENT_LOW`, 20] (as the supershape's), tube offset t in [1, 4], whole twist
    c in 0..3 (so the torus stays closed), U and V in 8..96 whole, radius R in [0.5, 2].
    """
    genes = []
    for name in DONUT_GENES[:8]:
        if name.startswith("m"):
            genes.append(Gene(name, 0.0, 20.0, integer=True))
        else:
            genes.append(Gene(name, EXPONENT_LOW, 20.0, decimals=1))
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


def below_exponent_bound(genomes, where: str, then: str = "shown as stored") -> str | None:
    """One line naming the exponent genes below :data:`EXPONENT_LOW` in ``genomes``, or None.

    Runs written before the exponents were bounded away from 0 hold genomes with n = 0;
    they still load and draw as stored, and this line says so where they are read.

    Parameters
    ----------
    genomes : iterable of dict
        Stored genomes (genes missing from one are skipped).
    where : str
        What holds them (a run folder), for the message.
    then : str
        What is done with them, the message's end.

    Examples
    --------
    >>> line = below_exponent_bound([{"m1": 0, "n13": 0.0}, {"n13": 0.0, "n22": 0}], "run/")
    >>> line.startswith("run/: n13 < 0.1 in 2 genomes, n22 < 0.1 in 1 (")
    True
    >>> below_exponent_bound([{"n13": 0.2}], "run/") is None
    True
    """
    counts: dict[str, int] = {}
    for g in genomes:
        for name in EXPONENTS:
            v = g.get(name)
            if v is not None and float(v) < EXPONENT_LOW:
                counts[name] = counts.get(name, 0) + 1
    if not counts:
        return None
    parts = [f"{n} < {EXPONENT_LOW:g} in {k} genome{'s' if k != 1 else ''}" if i == 0
             else f"{n} < {EXPONENT_LOW:g} in {k}" for i, (n, k) in enumerate(counts.items())]
    return (f"{where}: {', '.join(parts)} (written before exponents were bounded at "
            f"{EXPONENT_LOW:g}; 0**0 = 1 makes such shapes needles or spheroids): {then}")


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
