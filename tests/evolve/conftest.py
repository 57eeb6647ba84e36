import pytest

from gielis.evolve import Callback, RunConfig

#: Objectives that need no rendering, so runs are quick.
FORMULA = ("formula_symmetry", "radius_differential")


@pytest.fixture
def quick_config():
    def make(**kw):
        # require=(): without nsga2's default print constraint, so no candidate is meshed
        base = dict(algorithm="nsga2", objectives=FORMULA, pop=12, generations=4, seed=5,
                    workers=1, resolution=24, range="0-60", require=())
        base.update(kw)
        return RunConfig(**base)
    return make


class StopAfter(Callback):
    """Interrupts a run (as Ctrl-C would) after ``n`` generations of this call."""

    def __init__(self, n):
        self.n = n

    def notify(self, run):
        self.n -= 1
        if self.n == 0:
            raise KeyboardInterrupt


@pytest.fixture
def stop_after():
    return StopAfter


@pytest.fixture
def table():
    return _table


def _table(run_dir):
    """The store's evaluations without timings: what must repeat exactly."""
    from gielis.evolve.store import RunStore

    with RunStore(run_dir / "run.sqlite") as st:
        rows = st.evaluations()
    return [(r["generation"], r["idx"], r["key"], r["valid"], r["objectives"],
             tuple(sorted(r["measures"].items()))) for r in rows]
