"""Shared test settings: OSMesa for every test process, hypothesis profiles."""

import os
import tempfile

os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")
# gielis keeps derived listings in the user's cache folder: the tests keep theirs apart
os.environ["XDG_CACHE_HOME"] = tempfile.mkdtemp(prefix="gielis-test-cache-")

from hypothesis import HealthCheck, settings  # noqa: E402

settings.register_profile("default", deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("default")
