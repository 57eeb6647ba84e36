"""Imports every measure module so its ``@register`` decorators run."""

from . import (  # noqa: F401
    complexity,
    detail,
    formula,
    histograms,
    likeness,
    mirror,
    printability,
    symmetry,
)
