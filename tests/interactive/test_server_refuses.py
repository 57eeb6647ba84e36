"""The rating server refuses what it must: no token, a wrong one, bad ratings, paths out of
the run folder, huge bodies; and nothing of a refused request is stored."""

from __future__ import annotations

import os

import pytest

from gielis.interactive.server import MAX_BODY, RatingServer

from .conftest import Raw, stored_ratings

#: A rating server each module (seconds of pictures): in make test-slow, and CI runs
#: these modules once more in a shuffled order (.ci/run).
pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def served(tmp_path_factory):
    from gielis.interactive import SessionConfig

    d = tmp_path_factory.mktemp("served") / "run"
    srv = RatingServer(d, SessionConfig(pop=3, generations=2, seed=2), workers=2).start()
    outside = d.parent / "secret.png"
    outside.write_bytes(b"\x89PNG not for the page")
    os.symlink(outside, d / "pictures" / "link.png")
    yield srv, Raw(srv.port), f"/{srv.token}/"
    srv.stop()


def _nothing_stored(srv):
    cur, log = stored_ratings(srv.run_dir)
    assert cur == [] and log == []


def test_listens_on_loopback_only(served):
    srv, _, _ = served
    assert srv.httpd.server_address[0] == "127.0.0.1"


@pytest.mark.parametrize("path", ["/", "/api/state", "/nottoken/api/state",
                                  "/x/file/pictures/g001/00.png"])
def test_missing_or_wrong_token_is_refused(served, path):
    srv, raw, _ = served
    status, doc = raw.request("GET", path)
    assert status == 403 and "token" in doc["error"]
    status, doc = raw.post(path.rstrip("/") + "/api/rate",
                           {"generation": 1, "shape": 0, "rating": 5})
    assert status == 403
    _nothing_stored(srv)


def test_token_with_one_letter_changed_is_refused(served):
    srv, raw, base = served
    t = srv.token
    wrong = ("A" if t[0] != "A" else "B") + t[1:]
    status, _ = raw.request("GET", f"/{wrong}/api/state")
    assert status == 403
    status, _ = raw.request("GET", base + "api/state")
    assert status == 200


def test_foreign_host_header_is_refused(served):
    _, raw, base = served
    status, doc = raw.request("GET", base + "api/state", headers={"Host": "evil.example:80"})
    assert status == 403 and "host" in doc["error"]


@pytest.mark.parametrize("doc", [
    {"generation": 1, "shape": 0, "rating": 11},
    {"generation": 1, "shape": 0, "rating": 0},
    {"generation": 1, "shape": 0, "rating": -3},
    {"generation": 1, "shape": 0, "rating": 5.5},
    {"generation": 1, "shape": 0, "rating": "7"},
    {"generation": 1, "shape": 0, "rating": True},
    {"generation": 1, "shape": 0, "rating": None},
    {"generation": 1, "shape": 0, "rating": float("nan")},
    {"generation": 1, "shape": 3, "rating": 5},
    {"generation": 1, "shape": -1, "rating": 5},
    {"generation": 1, "shape": "0", "rating": 5},
    {"generation": 1, "shape": 1e9, "rating": 5},
    {"generation": 2, "shape": 0, "rating": 5},
    {"generation": "1", "shape": 0, "rating": 5},
    {"shape": 0, "rating": 5},
    {"generation": 1, "shape": 0},
    {"generation": 1, "shape": 0, "rating": 5, "source": "model"},
])
def test_bad_ratings_are_refused_and_not_stored(served, doc):
    srv, raw, base = served
    status, answer = raw.post(base + "api/rate", doc)
    assert 400 <= status < 500, (doc, status, answer)
    assert answer["error"]
    _nothing_stored(srv)


@pytest.mark.parametrize("body", [b"not json", b"{\"generation\": 1,", b"[1, 0, 5]", b"5",
                                  b"\xff\xfe\x00", b""])
def test_junk_bodies_are_refused(served, body):
    srv, raw, base = served
    status, answer = raw.post(base + "api/rate", body)
    assert status == 400 and answer["error"]
    _nothing_stored(srv)


def test_huge_body_and_missing_length_are_refused(served):
    srv, raw, base = served
    huge = b'{"generation": 1, "shape": 0, "rating": 5, "x": "' + b"a" * (2 * MAX_BODY) + b'"}'
    status, answer = raw.post(base + "api/rate", huge)
    assert status == 413 and "large" in answer["error"]
    status, answer = raw.request("POST", base + "api/rate", None,
                                 {"Content-Type": "application/json"})
    assert status == 411
    status, answer = raw.request("POST", base + "api/rate", b'{"generation": 1}',
                                 {"Content-Type": "text/plain"})
    assert status == 415
    _nothing_stored(srv)


@pytest.mark.parametrize("path", [
    "file/../config.json", "file/%2e%2e/config.json", "file/pictures/../../secret.png",
    "file/pictures/%2E%2E/%2E%2E/secret.png", "file//etc/passwd", "file/%2Fetc%2Fpasswd",
    "file/..%2F..%2Fsecret.png", "file/run.sqlite", "file/config.json",
    "file/pictures/link.png", "file/C:/Windows/win.ini", "file/pictures\\..\\..\\secret.png",
])
def test_nothing_outside_the_run_folder_is_served(served, path):
    _, raw, base = served
    status, answer = raw.request("GET", base + path)
    assert status in (403, 404), (path, status)
    assert b"not for the page" not in (answer if isinstance(answer, bytes) else b"")


def test_pictures_of_the_generation_are_served(served):
    _, raw, base = served
    status, state = raw.request("GET", base + "api/state")
    assert status == 200 and len(state["shapes"]) == 3
    status, png = raw.request("GET", base + state["shapes"][0]["thumb"])
    assert status == 200 and png[:4] == b"\x89PNG"
    status, page = raw.request("GET", base)
    assert status == 200 and b"Next generation" in page


def test_next_before_every_shape_is_rated_is_refused(served):
    srv, raw, base = served
    status, answer = raw.post(base + "api/next", {"generation": 1})
    assert status == 422 and "wait for a rating" in answer["error"]
    assert raw.request("GET", base + "api/state")[1]["generation"] == 1
    _nothing_stored(srv)


def test_a_good_rating_is_stored_at_once(tmp_path):
    """The control: the same route does store a well-formed rating. On a server of its own:
    on the shared one, a rating stored there would make the refusals above (which assert
    nothing is stored, and that "next" waits for ratings) depend on the order they run in."""
    from gielis.interactive import SessionConfig

    srv = RatingServer(tmp_path / "run", SessionConfig(pop=3, generations=2, seed=2),
                       workers=2).start()
    try:
        _good_rating_is_stored(srv, Raw(srv.port), f"/{srv.token}/")
    finally:
        srv.stop()


def _good_rating_is_stored(srv, raw, base):
    status, state = raw.post(base + "api/rate", {"generation": 1, "shape": 1, "rating": 7})
    assert status == 200 and state["shapes"][1]["rating"] == 7
    cur, log = stored_ratings(srv.run_dir)
    assert cur == [(1, 1, 7, "person")] and log == [(1, 1, 7, "person")]
