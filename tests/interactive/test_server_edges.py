"""The rating server's edges a person reaches by clicking: a double or stale "Next", ratings
sent at the same time, a turntable index that names no shape, the page's content policy.

Each test starts its own server, so the tests hold in any order.
"""

from __future__ import annotations

import http.client
import threading

import pytest

from gielis.interactive import SessionConfig
from gielis.interactive.server import RatingServer

from .conftest import Raw, stored_ratings

#: A rating server each module (seconds of pictures): in make test-slow, and CI runs
#: these modules once more in a shuffled order (.ci/run).
pytestmark = pytest.mark.slow

POP = 3


@pytest.fixture(scope="module")
def served(tmp_path_factory):
    # one server for the module (starting one costs seconds of pictures): every test reads
    # the generation it finds and works from there, so they hold in any order
    d = tmp_path_factory.mktemp("edges") / "run"
    srv = RatingServer(d, SessionConfig(pop=POP, generations=12, seed=5), workers=2).start()
    yield srv, Raw(srv.port), f"/{srv.token}/"
    srv.stop()


def _generation(raw, base) -> int:
    status, state = raw.request("GET", base + "api/state")
    assert status == 200 and not state["finished"]
    return state["generation"]


def _rate_all(raw, base, generation, rating=6):
    for i in range(POP):
        status, answer = raw.post(base + "api/rate",
                                  {"generation": generation, "shape": i, "rating": rating})
        assert status == 200, answer


def test_a_double_next_advances_once(served):
    """Bug guarded: "Next" clicked twice (or a second tab's click) skipping a generation, or
    telling the same generation twice: the second request, naming the generation the page
    saw, must be refused as stale and leave the run on the next generation."""
    srv, raw, base = served
    g = _generation(raw, base)
    _rate_all(raw, base, g)
    logged = len(stored_ratings(srv.run_dir)[1])
    status, state = raw.post(base + "api/next", {"generation": g})
    assert status == 200 and state["generation"] == g + 1
    status, answer = raw.post(base + "api/next", {"generation": g})
    assert status == 409 and "reload" in answer["error"]
    status, state = raw.request("GET", base + "api/state")
    assert state["generation"] == g + 1 and state["to_rate"] == POP
    cur, log = stored_ratings(srv.run_dir)
    assert [r for r in cur if r[0] == g] == [(g, i, 6, "person") for i in range(POP)]
    assert len(log) == logged  # telling a generation adds no rating, twice or once


def test_a_stale_rating_is_refused_and_not_stored(served):
    """Bug guarded: a page left open on generation G rating a shape of generation G + 1 by its
    index (the same number names another shape now), or overwriting G's rating."""
    srv, raw, base = served
    g = _generation(raw, base)
    _rate_all(raw, base, g, rating=4)
    assert raw.post(base + "api/next", {"generation": g})[0] == 200
    before = stored_ratings(srv.run_dir)
    status, answer = raw.post(base + "api/rate", {"generation": g, "shape": 0, "rating": 9})
    assert status == 409, answer
    cur, log = stored_ratings(srv.run_dir)
    assert (cur, log) == before
    assert not [r for r in cur if r[0] == g + 1] and (g, 0, 4, "person") in cur


def test_a_next_with_one_shape_unrated_is_refused(served):
    """Bug guarded: "Next" taken once some shapes are rated (or all but one), the last
    shape's rating never asked for: refused (422) naming the shape that waits, the run on the
    same generation, nothing stored for it."""
    srv, raw, base = served
    g = _generation(raw, base)
    if raw.request("GET", base + "api/state")[1]["to_rate"] == 0:  # rated by another test
        assert raw.post(base + "api/next", {"generation": g})[0] == 200
        g += 1
    for i in range(POP - 1):
        assert raw.post(base + "api/rate", {"generation": g, "shape": i, "rating": 3})[0] == 200
    status, state = raw.request("GET", base + "api/state")
    unrated = [s["idx"] for s in state["shapes"] if s["rating"] is None]
    assert unrated == [POP - 1], state["shapes"]
    status, answer = raw.post(base + "api/next", {"generation": g})
    assert status == 422 and "wait for a rating" in answer["error"], answer
    assert answer["error"].endswith(str(POP))  # shapes are numbered from 1 on the page
    assert _generation(raw, base) == g
    assert not [r for r in stored_ratings(srv.run_dir)[0] if r[:2] == (g, POP - 1)]


def test_a_next_for_another_generation_is_refused(served):
    """Bug guarded: "Next" naming a generation other than the current one advancing anyway."""
    _, raw, base = served
    g = _generation(raw, base)
    _rate_all(raw, base, g)
    for other in (g + 1, g - 1, True, "1", None):
        status, _ = raw.post(base + "api/next", {"generation": other})
        assert status == 409, other
    assert _generation(raw, base) == g


def test_ratings_sent_at_once_are_all_stored(served):
    """Bug guarded: ratings arriving together (two tabs, a quick keyboard) interleaving on the
    store, losing one or crashing SQLite from several threads. Every rating arrives, the
    last rating of a shape is its current one, and every rating is in the log."""
    srv, raw, base = served
    g = _generation(raw, base)
    logged = len(stored_ratings(srv.run_dir)[1])
    ratings = [(k % POP, 1 + k % 10) for k in range(4 * POP)]
    answers = []
    barrier = threading.Barrier(len(ratings))

    def send(shape, rating):
        barrier.wait()
        answers.append(raw.post(base + "api/rate",
                                {"generation": g, "shape": shape, "rating": rating})[0])

    threads = [threading.Thread(target=send, args=r) for r in ratings]
    for t in threads:
        t.start()
    for t in threads:
        t.join(120)
    assert answers == [200] * len(ratings)
    cur, log = stored_ratings(srv.run_dir)
    new = log[logged:]
    assert sorted(new) == sorted((g, s, r, "person") for s, r in ratings)
    # each shape's current rating is the one logged last for it
    last = {s: (gg, s, r, src) for gg, s, r, src in new}
    assert [r for r in cur if r[0] == g] == [last[s] for s in range(POP)]


@pytest.mark.parametrize("which", [str(POP), "99", "9999", "-1", "1x", "", "0.5", "99999"])
def test_a_turntable_for_no_shape_is_refused(served, which):
    """Bug guarded: an index past the generation's shapes crashing the server (an IndexError
    as a 500 or a dropped connection) or rendering something; it is refused (4xx) with an
    error naming the shape."""
    srv, raw, base = served
    status, answer = raw.request("GET", base + f"turntable/{which}")
    assert 400 <= status < 500, (which, status, answer)
    assert "shape" in answer["error"]
    # the server still answers, and made no turntable for a shape that is not there (it
    # makes the generation's own shapes' turntables ahead, in the background)
    assert raw.request("GET", base + "api/state")[0] == 200
    made = {p.name for p in srv.run_dir.rglob("*turntable*.png")
            if not p.name.startswith(".")}  # not one being written (atomically, via a temp)
    assert made <= {f"{i:02d}-turntable.png" for i in range(POP)}, made


def test_the_page_has_a_content_security_policy(served):
    """Bug guarded: the page served without its Content-Security-Policy, or with one that lets
    scripts, pictures or requests come from other sites, or lets another site frame it."""
    srv, _, base = served
    c = http.client.HTTPConnection("127.0.0.1", srv.port, timeout=120)
    try:
        c.request("GET", base)
        r = c.getresponse()
        r.read()
    finally:
        c.close()
    assert r.status == 200
    policy = {}
    for part in (r.getheader("Content-Security-Policy") or "").split(";"):
        name, *sources = part.split()
        policy[name] = set(sources)
    assert policy.get("default-src") == {"'self'"}
    for directive in ("script-src", "img-src", "connect-src", "style-src"):
        sources = policy.get(directive, policy["default-src"])
        assert "'self'" in sources
        assert not {s for s in sources if s not in ("'self'", "'unsafe-inline'", "data:")}, \
            (directive, sources)
    assert "data:" not in policy.get("script-src", set())
    assert policy.get("frame-ancestors") == {"'none'"}
    assert r.getheader("X-Content-Type-Options") == "nosniff"
