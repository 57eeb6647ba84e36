"""Named shapes: paper 001's 25 evolved parameter sets and four classic supershapes."""

from __future__ import annotations

from .errors import ParameterError
from .supershape import GENES, Supershape

__all__ = ["PRESETS", "preset", "presets"]

# Paper 001, Tables I-V, as printed: (m1, m2, n11, n12, n13, n21, n22, n23) per run.
_PAPER001 = {
    20: [(5, 11, 7.1, 8.3, 6.1, 12.8, 4.9, 17.5), (14, 17, 10.6, 1.2, 15.2, 8.9, 15.7, 1.6),
         (5, 3, 4.2, 9.5, 0.2, 16.0, 1.5, 12.0), (11, 9, 19.9, 11.5, 11.2, 12.0, 18.7, 15.7),
         (2, 8, 0.5, 6.7, 6.8, 18.3, 10.0, 2.3)],
    40: [(2, 29, 36.2, 8.1, 13.1, 2.4, 6.1, 38.0), (36, 19, 22.8, 38.5, 38.2, 29.7, 15.8, 29.2),
         (30, 15, 22.4, 11.3, 19.5, 4.5, 37.5, 16.5), (19, 33, 15.2, 15.7, 11.3, 28.9, 27.1, 5.0),
         (27, 29, 35.0, 7.3, 17.4, 37.5, 5.0, 29.9)],
    60: [(52, 43, 40.0, 57.7, 25.6, 21.6, 35.9, 7.5), (38, 6, 53.2, 58.3, 15.3, 59.9, 15.7, 14.9),
         (18, 28, 38.1, 55.3, 1.2, 27.5, 50.0, 50.9), (7, 6, 30.9, 27.0, 24.5, 4.6, 24.5, 7.0),
         (47, 11, 35.4, 17.2, 11.8, 28.6, 22.0, 5.1)],
    120: [(23, 44, 79.8, 50.4, 83.2, 14.3, 57.2, 70.5),
          (25, 4, 111.2, 98.2, 56.6, 67.1, 93.4, 91.3),
          (53, 120, 24.2, 44.4, 21.5, 63.6, 0.3, 90.2),
          (61, 113, 107.8, 26.1, 47.2, 90.5, 93.7, 59.4),
          (119, 6, 33.2, 37.1, 83.4, 28.9, 96.5, 6.2)],
    240: [(49, 182, 22.6, 140.1, 24.0, 63.2, 76.0, 53.6),
          (177, 176, 106.7, 2.7, 16.5, 145.7, 220.3, 130.0),
          (110, 189, 34.7, 62.8, 63.8, 6.5, 36.4, 69.2),
          (189, 217, 109.8, 155.9, 27.7, 176.0, 77.1, 88.6),
          (46, 67, 117.2, 214.1, 97.6, 40.2, 105.6, 157.8)],
}
_TABLE = {20: "I", 40: "II", 60: "III", 120: "IV", 240: "V"}


def _from_table(row) -> dict[str, float]:
    m1, m2, n11, n12, n13, n21, n22, n23 = row
    return dict(m1=m1, n11=n11, n12=n12, n13=n13, m2=m2, n21=n21, n22=n22, n23=n23)


#: name -> (genome in GENES order as a dict, one-line description)
PRESETS: dict[str, tuple[dict[str, float], str]] = {
    "sphere": (dict(m1=0, n11=1, n12=1, n13=1, m2=0, n21=1, n22=1, n23=1),
               "unit sphere (m = 0 gives r = 1)"),
    "star": (dict(m1=6, n11=5, n12=10, n13=10, m2=4, n21=10, n22=10, n23=10),
             "six-pointed star (Preen & Bull)"),
    "cube": (dict(m1=4, n11=10, n12=10, n13=10, m2=4, n21=10, n22=10, n23=10),
             "rounded cube (Preen & Bull)"),
    "heart": (dict(m1=3, n11=1.5, n12=12, n13=3, m2=0, n21=3, n22=0, n23=0),
              "heart-shaped extrusion (Preen & Bull)"),
}
_NOTES = {(20, 3): "; printed in the paper (its Fig. 2)",
          (20, 5): "; long and thin, failed to print in the paper"}
for _hi, _rows in _PAPER001.items():
    for _k, _row in enumerate(_rows, start=1):
        PRESETS[f"range{_hi}-run{_k}"] = (
            _from_table(_row),
            f"paper 001 Table {_TABLE[_hi]}, range 0-{_hi}, run {_k}{_NOTES.get((_hi, _k), '')}",
        )


def preset(name: str) -> Supershape:
    """Return the named preset as a :class:`Supershape`.

    Examples
    --------
    >>> preset("range20-run3").m1
    5.0
    """
    try:
        genome, _ = PRESETS[name]
    except KeyError:
        raise ParameterError(f"unknown preset {name!r}; run 'gielis presets' to list them") \
            from None
    return Supershape(**{g: genome[g] for g in GENES})


def presets() -> dict[str, str]:
    """Preset names with their one-line descriptions."""
    return {k: d for k, (_, d) in PRESETS.items()}
