"""The error rendering raises for faults a user can fix (missing library, unusable mesh)."""

from __future__ import annotations

from gielis.shapes.errors import GielisError

__all__ = ["RenderError"]


class RenderError(GielisError, RuntimeError):
    """Rendering cannot proceed; the message is one line saying what to do."""
