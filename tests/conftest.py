"""Shared test settings: OSMesa for every test process, hypothesis profiles."""

import os

os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")

from hypothesis import HealthCheck, settings  # noqa: E402

settings.register_profile("default", deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("default")
