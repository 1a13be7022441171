"""The live server: the view's page and its scene over a websocket, on 127.0.0.1 only.

meshcat's own server listens on every interface for its web page; this one binds its one
socket to the loopback address. It runs a tornado event loop in a background thread:
``GET /`` is the page (with the legend), ``GET /viewer/main.min.js`` the packaged viewer, and
``/ws`` a websocket that sends every recorded command when a browser connects and every new
one as it is drawn.
"""

from __future__ import annotations

import asyncio
import threading
from collections.abc import Callable

from ..exceptions import ViewServerError
from ._html import page, viewer_script_path
from ._window import RecordingWindow

HOST = "127.0.0.1"
DEFAULT_PORT = 7000
PORT_ATTEMPTS = 100
MAX_PORT = 65535


def check_port(port: object, option: str = "port") -> None:
    """Refuse a port that is not a whole number 0 .. 65535 (0: any free port).

    Raises:
        ViewServerError: The port is out of range or not a whole number.
    """
    if port is None:
        return
    if isinstance(port, bool) or not isinstance(port, int) or not 0 <= port <= MAX_PORT:
        raise ViewServerError(
            port,  # type: ignore[arg-type]
            f"{option} must be a whole number 0 .. {MAX_PORT} (0: any free port), got {port!r}",
        )


class ViewServer:
    """Serves one view. Start with :meth:`start`, stop with :meth:`stop`.

    Attributes:
        url: ``http://127.0.0.1:<port>/`` once started.
        port: The port.
    """

    def __init__(self, window: RecordingWindow, title: str, legend_html: Callable[[], str]):
        self.window = window
        self.title = title
        self.legend_html = legend_html
        self.url: str | None = None
        self.port: int | None = None
        self._thread: threading.Thread | None = None
        self._loop: asyncio.AbstractEventLoop | None = None
        self._server = None
        self._sockets: set = set()

    def page(self) -> str:
        """The live page."""
        return page(self.title, self.legend_html(), None, "/viewer/main.min.js", websocket=True)

    def start(self, port: int | None = None) -> str:
        """Bind to 127.0.0.1 and serve in a background thread.

        The port is the given one (0: any free one), or the first free one from 7000.

        Returns:
            The URL.

        Raises:
            ViewServerError: The port is out of range or taken, or no port is free.
        """
        import tornado.httpserver
        import tornado.netutil

        check_port(port)

        if port is not None:
            candidates: list[int] | range = [port]
        else:
            candidates = range(DEFAULT_PORT, DEFAULT_PORT + PORT_ATTEMPTS)
        sockets = None
        last = ""
        for candidate in candidates:
            try:
                sockets = tornado.netutil.bind_sockets(candidate, address=HOST)
                break
            except OSError as exc:
                last = str(exc)
        if sockets is None:
            first = port if port is not None else DEFAULT_PORT
            raise ViewServerError(first, last or "no free port")
        self.port = sockets[0].getsockname()[1]
        self.url = f"http://{HOST}:{self.port}/"
        ready = threading.Event()

        def run() -> None:
            loop = asyncio.new_event_loop()
            asyncio.set_event_loop(loop)
            self._loop = loop
            server = tornado.httpserver.HTTPServer(self._application())
            server.add_sockets(sockets)
            self._server = server
            ready.set()
            try:
                loop.run_forever()
            finally:
                server.stop()
                for ws in list(self._sockets):
                    ws.close()
                loop.run_until_complete(asyncio.sleep(0))
                loop.close()

        self._thread = threading.Thread(target=run, name="urdf-accuracy-view", daemon=True)
        self._thread.start()
        ready.wait(10)
        self.window.listeners.append(self._broadcast)
        return self.url

    @property
    def bound_address(self) -> tuple[str, int]:
        """The address the server's socket is bound to."""
        sockets = list(self._server._sockets.values())
        return sockets[0].getsockname()[:2]

    def _broadcast(self, data: bytes) -> None:
        loop = self._loop
        if loop is None or loop.is_closed():
            return
        for ws in list(self._sockets):
            loop.call_soon_threadsafe(ws.write_message, data, True)

    def stop(self) -> None:
        """Stop serving and join the thread."""
        if self._broadcast in self.window.listeners:
            self.window.listeners.remove(self._broadcast)
        if self._loop is not None and not self._loop.is_closed():
            self._loop.call_soon_threadsafe(self._loop.stop)
        if self._thread is not None:
            self._thread.join(10)
        self._thread = None

    def _application(self):
        import tornado.web
        import tornado.websocket

        server = self

        class PageHandler(tornado.web.RequestHandler):
            def get(self) -> None:
                self.set_header("Content-Type", "text/html; charset=utf-8")
                self.set_header("Cache-Control", "no-store")
                self.write(server.page())

        class ScriptHandler(tornado.web.RequestHandler):
            def get(self) -> None:
                self.set_header("Content-Type", "application/javascript")
                self.write(viewer_script_path().read_bytes())

        class SceneSocket(tornado.websocket.WebSocketHandler):
            def check_origin(self, origin: str) -> bool:
                return origin.startswith((f"http://{HOST}:", "http://localhost:"))

            def open(self) -> None:
                server._sockets.add(self)
                for data in server.window.snapshot():
                    self.write_message(data, binary=True)

            def on_close(self) -> None:
                server._sockets.discard(self)

        class NoIcon(tornado.web.RequestHandler):
            def get(self) -> None:
                self.set_status(204)

        return tornado.web.Application(
            [
                (r"/", PageHandler),
                (r"/viewer/main.min.js", ScriptHandler),
                (r"/ws", SceneSocket),
                (r"/favicon.ico", NoIcon),
            ],
            log_function=lambda handler: None,  # no access log on the terminal
        )
