"""Shared test settings: OSMesa for every test process, hypothesis profiles, the skip count
(``--no-skips`` fails a run with any skip) and a seeded shuffle (``--shuffle=SEED``)."""

import os
import random
import tempfile

os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")
# gielis keeps derived listings in the user's cache folder: the tests keep theirs apart
os.environ["XDG_CACHE_HOME"] = tempfile.mkdtemp(prefix="gielis-test-cache-")

import pytest  # noqa: E402
from hypothesis import HealthCheck, settings  # noqa: E402

settings.register_profile("default", deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("default")


def pytest_addoption(parser):
    parser.addoption("--no-skips", action="store_true",
                     help="fail the run if any test skips (make test installs every test's "
                          "requirements, so a skip there is a test that did not run)")
    parser.addoption("--shuffle", type=int, default=None, metavar="SEED",
                     help="run the tests in an order shuffled with SEED (order independence)")


def pytest_collection_modifyitems(config, items):
    seed = config.getoption("--shuffle")
    if seed is not None:
        random.Random(seed).shuffle(items)


def pytest_report_header(config):
    seed = config.getoption("--shuffle")
    return None if seed is None else f"tests shuffled with seed {seed}"


def _skipped(config) -> list:
    tr = config.pluginmanager.get_plugin("terminalreporter")
    return [] if tr is None else tr.stats.get("skipped", [])


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    skipped = _skipped(config)
    terminalreporter.write_line(f"skipped: {len(skipped)}")
    if skipped and config.getoption("--no-skips"):
        terminalreporter.write_line(
            "--no-skips: a test skipped where make test installs its requirements; "
            "the run fails (each reason is in the short test summary)", red=True)


@pytest.hookimpl(trylast=True)
def pytest_sessionfinish(session, exitstatus):
    if session.config.getoption("--no-skips") and _skipped(session.config) and exitstatus == 0:
        session.exitstatus = pytest.ExitCode.TESTS_FAILED
