"""The rating page: a small local web server (the standard library's) in front of a Session.

It listens on 127.0.0.1 only, and every request must start with the random token of the
address it prints (``http://127.0.0.1:PORT/TOKEN/``): a page elsewhere in the browser
cannot guess it, so it can neither read the run nor rate for the person. Routes, all under
``/TOKEN/``:

- ``GET  /``                 the page (``static/rate.html``)
- ``GET  api/state``         the current generation as JSON
- ``POST api/rate``          ``{"generation": G, "shape": I, "rating": 1-10}``
- ``POST api/next``          tell this generation, ask the next (or finish)
- ``GET  turntable/I``       shape I's turntable sprite (made on demand)
- ``GET  /favicon.ico`` (no token: browsers ask on their own) is answered with nothing
- ``GET  file/PATH``         a picture or gallery file of the run folder, never anything
  outside it (``..``, absolute paths, links out of the folder and other file types are
  refused)

Bad requests get a 4xx status and a JSON ``{"error": "..."}`` that says what was wrong;
nothing is stored for them. Every Session call runs on one thread, in order, so a rating
and "next generation" never interleave.
"""

from __future__ import annotations

import json
import secrets
import threading
from concurrent.futures import ThreadPoolExecutor
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from importlib.resources import files
from pathlib import Path
from urllib.parse import unquote, urlsplit

from gielis.shapes.errors import GielisError
from gielis.shapes.jsonfile import dumps

from .session import RatingError, Session, StaleGeneration

__all__ = ["RatingServer", "MAX_BODY", "page_state"]

#: The largest request body accepted (a rating is about 50 bytes).
MAX_BODY = 4096
#: File types served from the run folder (pictures and the gallery); the store never is.
SERVED_TYPES = {".png": "image/png", ".html": "text/html; charset=utf-8",
                ".css": "text/css; charset=utf-8", ".js": "text/javascript; charset=utf-8",
                ".svg": "image/svg+xml",
                ".stl": "model/stl", ".3mf": "model/3mf", ".csv": "text/csv; charset=utf-8",
                ".jpg": "image/jpeg", ".webp": "image/webp"}
_PAGE_CSP = ("default-src 'self'; img-src 'self' data:; style-src 'self' 'unsafe-inline'; "
             "script-src 'self' 'unsafe-inline'; connect-src 'self'; frame-ancestors 'none'; "
             "base-uri 'none'; form-action 'none'")


class _Refused(Exception):
    def __init__(self, status: HTTPStatus, message: str):
        super().__init__(message)
        self.status = status


def page_state(session: Session) -> dict:
    """Return what the page shows: the generation, each shape's picture and rating, the taste.

    Parameters
    ----------
    session : Session
        The running session.
    """
    got = session.current_ratings()
    predicted = session.predictions() if not session.finished else {}
    shapes = []
    for i, s in enumerate(session.shapes):
        r = got.get(i)
        shapes.append({"idx": i, "valid": s["valid"], "reason": s["reason"],
                       "thumb": f"file/pictures/g{session.generation:03d}/{i:02d}.png",
                       "turntable": f"turntable/{i}", "rating": r[0] if r else None,
                       "source": r[1] if r else None, "predicted": predicted.get(i),
                       "faces": s["measures"].get("faces")})
    rho = session.taste.spearman
    return {"generation": session.generation, "generations": session.config.generations,
            "finished": session.finished, "shapes": shapes,
            "to_rate": len(session.to_rate()),
            "objectives": [o.name for o in session.objectives],
            "genome": session.config.genome, "assist": session.config.assist,
            "taste": {"n": session.taste.n, "spearman": None if rho != rho else rho,
                      "history": session.ratings.taste_history()},
            "asked": session.asked(),
            "gallery": "file/gallery/index.html" if session.finished else None}


class RatingServer:
    """A Session served on ``127.0.0.1``; start it, read :attr:`url`, stop it.

    Parameters
    ----------
    run_dir : str or Path
        The run folder.
    config : SessionConfig, optional
        A new run's options.
    resume : bool
        Reopen the run in ``run_dir``.
    port : int
        0 picks a free port.
    workers : int
        Processes for the pictures.
    """

    def __init__(self, run_dir, config=None, *, resume: bool = False, port: int = 0,
                 workers: int = 2):
        self.token = secrets.token_urlsafe(24)
        # One thread owns the session (its SQLite connections) and runs every call in order.
        self._thread = ThreadPoolExecutor(1, thread_name_prefix="gielis-session")
        self.session: Session = self._thread.submit(
            Session, run_dir, config, resume=resume, workers=workers).result()
        self.run_dir = Path(run_dir).resolve()
        handler = type("Handler", (_Handler,), {"app": self})
        self.httpd = ThreadingHTTPServer(("127.0.0.1", int(port)), handler)
        self.httpd.daemon_threads = True
        self.port = self.httpd.server_address[1]
        self._serving: threading.Thread | None = None

    @property
    def url(self) -> str:
        """The page's address, token included."""
        return f"http://127.0.0.1:{self.port}/{self.token}/"

    def call(self, fn, *args, **kwargs):
        """Run ``fn`` on the session's thread and return its result (or raise its error).

        Parameters
        ----------
        fn : callable
            Usually a bound Session method.
        *args, **kwargs
            Its arguments.
        """
        return self._thread.submit(fn, *args, **kwargs).result()

    def start(self) -> RatingServer:
        """Serve in a background thread (for tests and benchmarks); returns self."""
        self._serving = threading.Thread(target=self.httpd.serve_forever, daemon=True)
        self._serving.start()
        return self

    def serve_forever(self) -> None:
        """Serve until Ctrl-C (KeyboardInterrupt propagates after a clean stop)."""
        try:
            self.httpd.serve_forever()
        finally:
            self.stop()

    def stop(self) -> None:
        """Stop serving, wait for the session's current step, close it."""
        if self._serving is not None:
            self.httpd.shutdown()
            self._serving = None
        self.httpd.server_close()
        if self.session is not None:
            self.call(self.session.close)
            self.session = None
        self._thread.shutdown()


class _Handler(BaseHTTPRequestHandler):
    app: RatingServer
    server_version = "gielis"
    sys_version = ""
    protocol_version = "HTTP/1.1"

    def log_message(self, format, *args):  # noqa: A002  (the standard library's name)
        pass  # the page is for one person; the terminal shows the address only

    # --- plumbing ---------------------------------------------------------------------
    def _send(self, status: int, body: bytes, ctype: str, extra: dict | None = None) -> None:
        self.send_response(status)
        self.send_header("Content-Type", ctype)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("X-Content-Type-Options", "nosniff")
        self.send_header("Referrer-Policy", "no-referrer")
        self.send_header("Cache-Control", "no-store")
        for k, v in (extra or {}).items():
            self.send_header(k, v)
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(body)

    def _json(self, status: int, doc) -> None:
        self._send(status, dumps(doc).encode(), "application/json")

    def _route(self) -> str:
        """Return the path after the token; refuse a missing or wrong token, foreign hosts."""
        host = (self.headers.get("Host") or "").rsplit(":", 1)[0]
        if host not in ("127.0.0.1", "localhost"):
            raise _Refused(HTTPStatus.FORBIDDEN, f"host {host!r} refused: open the address "
                           "gielis printed (127.0.0.1)")
        path = urlsplit(self.path).path
        token, sep, rest = path.lstrip("/").partition("/")
        if not secrets.compare_digest(token.encode(), self.app.token.encode()):
            raise _Refused(HTTPStatus.FORBIDDEN, "missing or wrong token: open the full "
                           "address gielis printed, token included")
        if not sep:
            raise _Refused(HTTPStatus.NOT_FOUND, "add a '/' after the token")
        return rest

    def _handle(self, method) -> None:
        try:
            method(self._route())
        except _Refused as e:
            self._drain()
            self._json(e.status, {"error": str(e)})
        except RatingError as e:
            self._json(HTTPStatus.CONFLICT if isinstance(e, StaleGeneration) else
                       HTTPStatus.UNPROCESSABLE_ENTITY, {"error": str(e)})
        except GielisError as e:
            self._json(HTTPStatus.INTERNAL_SERVER_ERROR, {"error": str(e)})
        except (BrokenPipeError, ConnectionResetError):
            pass  # the browser went away; nothing to answer

    def _drain(self) -> None:
        """Read a small unread body so the connection stays usable; close on a big one."""
        if getattr(self, "_body_read", False):
            return
        n = self.headers.get("Content-Length")
        if self.command == "POST" and n and n.isdigit() and int(n) <= MAX_BODY:
            self.rfile.read(int(n))
        elif self.command == "POST":
            self.close_connection = True

    def do_GET(self):  # noqa: N802  (the standard library's name)
        if urlsplit(self.path).path == "/favicon.ico":
            # Browsers ask for it on their own, without the token: answer nothing, serve nothing.
            self._send(HTTPStatus.NO_CONTENT, b"", "image/x-icon")
            return
        self._handle(self._get)

    def do_HEAD(self):  # noqa: N802
        self._handle(self._get)

    def do_POST(self):  # noqa: N802
        self._handle(self._post)

    # --- routes -----------------------------------------------------------------------
    def _get(self, rest: str) -> None:
        app = self.app
        if rest in ("", "index.html"):
            page = files("gielis.interactive").joinpath("static/rate.html").read_bytes()
            self._send(200, page, "text/html; charset=utf-8",
                       {"Content-Security-Policy": _PAGE_CSP})
        elif rest == "api/state":
            self._json(200, app.call(page_state, app.session))
        elif rest.startswith("turntable/"):
            self._turntable(rest.removeprefix("turntable/"))
        elif rest.startswith("file/"):
            self._file(rest.removeprefix("file/"))
        else:
            raise _Refused(HTTPStatus.NOT_FOUND, f"no such page: /{rest}")

    def _turntable(self, which: str) -> None:
        if not which.isdigit() or len(which) > 4:
            raise _Refused(HTTPStatus.NOT_FOUND, f"no shape {which!r}")
        path, pending = self.app.call(self.app.session.turntable, int(which))
        if pending is not None:
            err = pending.result()["error"]
            if err:
                raise _Refused(HTTPStatus.NOT_FOUND, f"no turntable for shape {which}: {err}")
        self._send(200, path.read_bytes(), "image/png")

    def _file(self, rel: str) -> None:
        rel = unquote(rel)
        parts = rel.split("/")
        if not rel or "\x00" in rel or rel.startswith(("/", "\\")) or ".." in parts \
                or "\\" in rel or ":" in parts[0]:
            raise _Refused(HTTPStatus.FORBIDDEN, f"refused path {rel!r}: only files inside "
                           "the run folder, by a relative path without '..'")
        root = self.app.run_dir
        path = (root / rel).resolve()
        if not path.is_relative_to(root):
            raise _Refused(HTTPStatus.FORBIDDEN, f"refused path {rel!r}: it leads outside "
                           "the run folder")
        ctype = SERVED_TYPES.get(path.suffix.lower())
        if ctype is None:
            raise _Refused(HTTPStatus.FORBIDDEN, f"refused path {rel!r}: only pictures and "
                           "gallery files are served")
        if not path.is_file():
            raise _Refused(HTTPStatus.NOT_FOUND, f"no file {rel!r} in the run folder")
        self._send(200, path.read_bytes(), ctype)

    def _body(self) -> dict:
        if "json" not in (self.headers.get("Content-Type") or ""):
            raise _Refused(HTTPStatus.UNSUPPORTED_MEDIA_TYPE,
                           "send the rating as JSON (Content-Type: application/json)")
        n = self.headers.get("Content-Length")
        if n is None or not n.isdigit():
            raise _Refused(HTTPStatus.LENGTH_REQUIRED, "a Content-Length header is required")
        if int(n) > MAX_BODY:
            raise _Refused(HTTPStatus.REQUEST_ENTITY_TOO_LARGE,
                           f"body of {n} bytes is too large (at most {MAX_BODY})")
        raw = self.rfile.read(int(n))
        self._body_read = True
        try:
            doc = json.loads(raw)
        except (ValueError, UnicodeDecodeError):
            raise _Refused(HTTPStatus.BAD_REQUEST, "the body is not JSON") from None
        if not isinstance(doc, dict):
            raise _Refused(HTTPStatus.BAD_REQUEST, "the body must be a JSON object")
        return doc

    def _post(self, rest: str) -> None:
        app = self.app
        if rest == "api/rate":
            doc = self._body()
            extra = set(doc) - {"generation", "shape", "rating"}
            if extra or "shape" not in doc or "rating" not in doc or "generation" not in doc:
                raise _Refused(HTTPStatus.BAD_REQUEST, "a rating is {\"generation\": G, "
                               "\"shape\": I, \"rating\": 1-10}" +
                               (f"; unknown keys {sorted(extra)}" if extra else ""))
            app.call(app.session.rate, doc["shape"], doc["rating"],
                     generation=doc["generation"])
            self._json(200, app.call(page_state, app.session))
        elif rest == "api/next":
            doc = self._body()
            if set(doc) - {"generation"} or "generation" not in doc:
                raise _Refused(HTTPStatus.BAD_REQUEST, "next takes {\"generation\": G}")
            app.call(_advance_from, app.session, doc["generation"])
            self._json(200, app.call(page_state, app.session))
        else:
            raise _Refused(HTTPStatus.NOT_FOUND, f"no such action: /{rest}")


def _advance_from(session: Session, generation) -> None:
    """Advance only if the page asking saw the current generation (a double click is one)."""
    if isinstance(generation, bool) or generation != session.generation:
        raise StaleGeneration(f"generation {generation!r} is not the current one "
                          f"({session.generation}): reload the page")
    session.advance()
