"""The run's lifecycle: "Finish" ends the server and says where the results are."""

from __future__ import annotations

import http.client
import threading

import pytest

from gielis.cli import main
from gielis.interactive.server import RatingServer

from .conftest import Raw


def _rate_all_and_finish(srv: RatingServer) -> dict:
    raw = Raw(srv.port)
    base = f"/{srv.token}/"
    _, state = raw.request("GET", base + "api/state")
    while not state["finished"]:
        for sh in state["shapes"]:
            if sh["valid"]:
                status, _ = raw.post(base + "api/rate", {"generation": state["generation"],
                                                         "shape": sh["idx"], "rating": 5})
                assert status == 200
        status, state = raw.post(base + "api/next", {"generation": state["generation"]})
        assert status == 200
    return state


@pytest.mark.slow
def test_finish_ends_the_server_and_the_page_says_where_the_results_are(tmp_path,
                                                                        small_config):
    d = tmp_path / "run"
    srv = RatingServer(d, small_config(pop=3, generations=1), workers=1)
    serving = threading.Thread(target=srv.serve_forever)
    serving.start()
    try:
        state = _rate_all_and_finish(srv)
        serving.join(timeout=60)
        assert not serving.is_alive()  # serve_forever returned by itself
    finally:
        if serving.is_alive():
            srv.stop()
    assert state["results"]["server_ends"] is True
    assert state["results"]["gallery"] == str((d / "gallery" / "index.html").resolve())
    assert (d / "gallery" / "index.html").is_file() and (d / "summary.json").is_file()
    with pytest.raises(OSError):  # nobody listens any more
        c = http.client.HTTPConnection("127.0.0.1", srv.port, timeout=5)
        c.request("GET", f"/{srv.token}/api/state")
        c.getresponse()


@pytest.mark.slow
def test_a_finished_run_says_it_is_finished_on_resume_and_on_ctrl_c(tmp_path, small_config,
                                                                     capsys, monkeypatch):
    d = tmp_path / "run"
    srv = RatingServer(d, small_config(pop=3, generations=1), workers=1).start()
    try:
        _rate_all_and_finish(srv)
    finally:
        srv.stop()
    # resumed when finished: nothing to serve, one line says so and where the results are
    assert main(["interactive", "--resume", str(d), "--workers", "1"]) == 0
    out = capsys.readouterr().out
    assert "already finished" in out and str(d / "gallery" / "index.html") in out
    assert "Open http" not in out

    # Ctrl-C after the run finished (during the moment the page is still served)
    def finished_then_ctrl_c(self):
        self.finished.set()
        self.stop()  # as serve_forever does on its way out
        raise KeyboardInterrupt

    monkeypatch.setattr(RatingServer, "serve_forever", finished_then_ctrl_c)
    assert main(["interactive", "--run", str(tmp_path / "other"), "--pop", "3",
                 "--generations", "1", "--workers", "1"]) == 0
    got = capsys.readouterr()
    assert "is finished" in got.out and "--resume" not in got.err
