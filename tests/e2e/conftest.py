"""Fixtures of the browser tests: a JupyterLab server and a voila server on free localhost ports,
a headless Chromium (Debian's ``/usr/bin/chromium``) driven by Playwright, and the artefacts.

* ``lab_server`` serves a *copy* of ``notebooks/`` from a temporary root (ledlib finds ``data/``
  from its own location, so the copies run as the originals do), with a random token, its own
  Jupyter config, data, runtime, settings and workspace folders, autosave and the news
  notification off: nothing the tests do in the browser reaches the committed notebooks.
* ``voila_server`` serves ``notebooks/09-sizing-app.ipynb`` with voila.
* Every server is started in its own process group and stopped in the fixture's teardown,
  also when a test failed: its kernels shut down through the REST API, then SIGTERM to the
  group, SIGKILL after a grace period.
* ``shots`` saves a screenshot per step into ``tests/e2e/artifacts/steps/<test>/``; the folder
  is kept when the test fails and removed when it passes. ``artifacts/`` is git-ignored.
"""

import fcntl
import json
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent.parent
# JupyterLab and voila of the interpreter running the tests (whatever environment that is: .venv,
# conda, a system venv, a CI image), so that the servers' kernels import the same ledlib.
JUPYTER_LAB = [sys.executable, "-m", "jupyterlab"]
VOILA = [sys.executable, "-m", "voila"]
ARTIFACTS = Path(__file__).resolve().parent / "artifacts"
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]
SIZING_APP = ROOT / "notebooks" / "09-sizing-app.ipynb"
START_TIMEOUT_S = 90  # a server answers in ~10 s on an idle machine; 2 busy cores are slower
STOP_GRACE_S = 15

# JupyterLab user settings for the test server: every cell in the DOM (no windowing, so the
# tests see all outputs), no autosave, no news or update notification.
LAB_SETTINGS = {
    "@jupyterlab/notebook-extension/tracker.jupyterlab-settings": {"windowingMode": "none"},
    "@jupyterlab/docmanager-extension/plugin.jupyterlab-settings": {"autosave": False},
    "@jupyterlab/apputils-extension/notification.jupyterlab-settings": {"fetchNews": "false",
                                                                       "checkForUpdates": False},
}


def free_port():
    """A TCP port on 127.0.0.1 that nothing listens on now."""
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


class Server:
    """A server process started in its own process group, its URL and token.

    Parameters
    ----------
    name : str
        For the log file's name and the messages.
    command : list of str
    url : str
        The base URL, ending in ``/``.
    token : str
        Sent as ``Authorization: token ...``; empty for none.
    cwd, env, log_dir : path-like, dict, path-like
    """

    def __init__(self, name, command, url, token, cwd, env, log_dir):
        self.name, self.url, self.token = name, url, token
        self.log_path = Path(log_dir) / f"{name}.log"
        self._log = open(self.log_path, "wb")
        self.process = subprocess.Popen(command, cwd=cwd, env=env, stdout=self._log, stderr=subprocess.STDOUT,
                                        stdin=subprocess.DEVNULL, start_new_session=True)

    def request(self, method, path, timeout=10):
        """The decoded JSON answer (or None) of a REST call to the server."""
        headers = {"Authorization": f"token {self.token}"} if self.token else {}
        req = urllib.request.Request(self.url + path, method=method, headers=headers)
        with urllib.request.urlopen(req, timeout=timeout) as answer:
            body = answer.read()
        return json.loads(body) if body else None

    def wait_until_up(self, path, timeout_s=START_TIMEOUT_S):
        """Poll ``path`` until the server answers it (any HTTP status); raise with the log's tail if the
        process dies or the time runs out."""
        deadline = time.monotonic() + timeout_s
        headers = {"Authorization": f"token {self.token}"} if self.token else {}
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise RuntimeError(f"{self.name} exited with {self.process.returncode}:\n{self.log_tail()}")
            try:
                with urllib.request.urlopen(urllib.request.Request(self.url + path, headers=headers), timeout=5):
                    return
            except urllib.error.HTTPError:
                return  # it answers
            except (urllib.error.URLError, ConnectionError, TimeoutError):
                time.sleep(0.3)
        raise RuntimeError(f"{self.name} did not answer {self.url + path} within {timeout_s} s:\n{self.log_tail()}")

    def log_tail(self, lines=40):
        self._log.flush()
        return "\n".join(self.log_path.read_text(errors="replace").splitlines()[-lines:])

    def shutdown_kernels(self):
        """Shut down every kernel the server runs (JupyterLab's REST API); errors are ignored."""
        try:
            for kernel in self.request("GET", "api/kernels") or []:
                self.request("DELETE", f"api/kernels/{kernel['id']}", timeout=20)
        except (urllib.error.URLError, ConnectionError, TimeoutError, OSError, ValueError):
            pass

    def stop(self):
        """SIGTERM to the process group, SIGKILL after :data:`STOP_GRACE_S`; close the log."""
        try:
            if self.process.poll() is None:
                _signal_group(self.process.pid, signal.SIGTERM)
                try:
                    self.process.wait(STOP_GRACE_S)
                except subprocess.TimeoutExpired:
                    pass
            _signal_group(self.process.pid, signal.SIGKILL)  # whatever of the group is left
            self.process.wait(STOP_GRACE_S)
        finally:
            self._log.close()


def _signal_group(pgid, sig):
    try:
        os.killpg(pgid, sig)
    except ProcessLookupError:
        pass


class _TerminateAsInterrupt:
    """While active, SIGTERM to the test run raises KeyboardInterrupt, so fixtures' teardowns stop the servers."""

    def __enter__(self):
        self.previous = signal.getsignal(signal.SIGTERM)
        if self.previous == signal.SIG_DFL:
            signal.signal(signal.SIGTERM, self._raise)
        return self

    def __exit__(self, *exc):
        if self.previous == signal.SIG_DFL:
            signal.signal(signal.SIGTERM, self.previous)

    @staticmethod
    def _raise(signum, frame):
        raise KeyboardInterrupt(f"signal {signum}")


def _isolated_env(base):
    """os.environ with Jupyter's config, data, runtime, settings and workspace folders under ``base``."""
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONUNBUFFERED="1")
    for variable, folder in (("JUPYTER_CONFIG_DIR", "config"), ("JUPYTER_DATA_DIR", "data"),
                             ("JUPYTER_RUNTIME_DIR", "runtime"), ("JUPYTERLAB_SETTINGS_DIR", "settings"),
                             ("JUPYTERLAB_WORKSPACES_DIR", "workspaces"), ("IPYTHONDIR", "ipython")):
        (base / folder).mkdir(parents=True, exist_ok=True)
        env[variable] = str(base / folder)
    env.pop("JUPYTER_TOKEN", None)
    return env


@pytest.fixture(scope="session")
def artifacts():
    """``tests/e2e/artifacts/`` (git-ignored), created."""
    ARTIFACTS.mkdir(exist_ok=True)
    return ARTIFACTS


def _write_artifact(path, merge, value):
    """Write ``value`` as JSON to ``path``; under pytest-xdist, with what another worker of this run wrote there.

    The two browser-test modules may run on two workers, each with its own session fixtures: the
    second to finish merges its part into the first's (``merge(theirs, ours)``) instead of replacing it
    (``<name>.run`` beside the file names the run that wrote it). Returns what was written.
    """
    run, stamp = os.environ.get("PYTEST_XDIST_TESTRUNUID", ""), path.with_suffix(".run")
    with open(path.with_suffix(".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if run and stamp.is_file() and stamp.read_text() == run and path.is_file():
            value = merge(json.loads(path.read_text()), value)
        path.write_text(json.dumps(value, indent=1) + "\n")
        stamp.write_text(run)
    return value


@pytest.fixture(scope="session")
def redraw_samples(artifacts):
    """Every redraw time measured (dicts: notebook, input, seconds); written to ``artifacts/redraw-times.json``."""
    from lab_ui import summarize
    samples = []
    yield samples
    samples = _write_artifact(artifacts / "redraw-times.json",
                              lambda theirs, ours: {"goal_s": 0.2, "samples": theirs["samples"] + ours["samples"],
                                                    "summary": summarize(theirs["samples"] + ours["samples"])},
                              {"goal_s": 0.2, "summary": summarize(samples), "samples": samples})["samples"]
    print(f"\nredraw times (s), slider input to new figure: {json.dumps(summarize(samples))}")


@pytest.fixture(scope="session")
def run_times(artifacts):
    """Seconds Run All Cells took, per notebook; written to ``artifacts/run-all-times.json``."""
    times = {}
    yield times
    _write_artifact(artifacts / "run-all-times.json", lambda theirs, ours: theirs | ours, times)


@pytest.fixture(scope="session")
def layout_log(artifacts):
    """Per page and viewport, the geometry of what was screenshotted; written to ``artifacts/layout.json``."""
    log = {}
    yield log
    _write_artifact(artifacts / "layout.json", lambda theirs, ours: theirs | ours, log)


# The servers and the browser last one test module each: Playwright's sync API keeps an asyncio
# loop marked as running in pytest's thread while it is started, which the rest of the test run
# must not see (asyncio.run fails under it, and code asking for a running loop finds one).
@pytest.fixture(scope="module")
def lab_server(tmp_path_factory):
    """JupyterLab serving a temporary copy of ``notebooks/`` as ``<root>/notebooks/``; stopped at the end.

    Yields
    ------
    Server
        ``.url`` is ``http://127.0.0.1:<port>/``, ``.token`` the random token; ``.root`` the served folder.
    """
    base = tmp_path_factory.mktemp("lab")
    root = base / "root"
    shutil.copytree(ROOT / "notebooks", root / "notebooks", ignore=shutil.ignore_patterns(".ipynb_checkpoints"))
    env = _isolated_env(base)
    for name, values in LAB_SETTINGS.items():
        path = base / "settings" / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(values))
    port, token = free_port(), secrets.token_hex(16)
    command = [*JUPYTER_LAB, "--no-browser", "--allow-root", f"--ServerApp.root_dir={root}",
               f"--ServerApp.port={port}", "--ServerApp.port_retries=0", "--ServerApp.ip=127.0.0.1",
               f"--IdentityProvider.token={token}", "--ServerApp.open_browser=False"]
    server = Server("jupyterlab", command, f"http://127.0.0.1:{port}/", token, base, env, base)
    server.root = root
    with _TerminateAsInterrupt():
        try:
            server.wait_until_up("api/status")
            yield server
        finally:
            server.shutdown_kernels()
            server.stop()


@pytest.fixture(scope="module")
def voila_server(tmp_path_factory):
    """voila serving ``notebooks/09-sizing-app.ipynb`` (read, never written); stopped at the end.

    Yields
    ------
    Server
        ``.url`` is ``http://127.0.0.1:<port>/``: the app's page.
    """
    if not SIZING_APP.is_file():
        pytest.fail(f"{SIZING_APP.relative_to(ROOT)} does not exist: the voila app is missing")
    base = tmp_path_factory.mktemp("voila")
    port = free_port()
    command = [*VOILA, str(SIZING_APP), "--no-browser", f"--port={port}", "--Voila.ip=127.0.0.1",
               "--Voila.port_retries=0"]
    server = Server("voila", command, f"http://127.0.0.1:{port}/", "", SIZING_APP.parent, _isolated_env(base), base)
    with _TerminateAsInterrupt():
        try:
            server.wait_until_up("voila/static/voila.js")  # not "/": that runs the app
            yield server
        finally:
            server.stop()


@pytest.fixture(scope="module")
def browser():
    """Headless Chromium (Debian's package, never a downloaded one), closed at the end."""
    if not Path(CHROMIUM).is_file():
        pytest.fail(f"{CHROMIUM} is missing: apt-get install chromium (.ci/run does it)")
    from playwright.sync_api import sync_playwright
    with sync_playwright() as playwright:
        chromium = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, timeout=60_000)
        try:
            yield chromium
        finally:
            chromium.close()


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """Keep each phase's report on the item, so ``shots`` knows whether the test failed."""
    outcome = yield
    report = outcome.get_result()
    setattr(item, f"report_{report.when}", report)


class Shots:
    """Screenshots of a test's steps, numbered, into ``folder``."""

    def __init__(self, folder):
        self.folder = folder
        self.count = 0

    def __call__(self, page, step):
        self.count += 1
        name = "".join(c if c.isalnum() or c in "-_" else "_" for c in step)
        try:
            page.screenshot(path=self.folder / f"{self.count:02d}-{name}.png", timeout=15_000)
        except Exception as err:  # a screenshot must never hide the test's own failure
            (self.folder / f"{self.count:02d}-{name}.txt").write_text(f"no screenshot: {err}")


def _failed(node):
    return any(getattr(node, f"report_{when}", None) is not None and getattr(node, f"report_{when}").failed
               for when in ("setup", "call"))


@pytest.fixture
def shots(request, artifacts):
    """``shots(page, "step name")``: a screenshot per step, kept only if the test fails."""
    folder = artifacts / "steps" / "".join(c if c.isalnum() or c in "-_." else "_" for c in request.node.name)
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    yield Shots(folder)
    if not _failed(request.node):
        shutil.rmtree(folder, ignore_errors=True)


@pytest.fixture
def new_page(request, browser, shots):
    """``new_page(width, height)``: a page in a fresh browser context of that viewport.

    The contexts close at the test's end, each page screenshotted first if the test failed.
    Console errors and uncaught page errors are collected in ``page.errors`` (list of str).
    """
    contexts = []

    def make(width=1280, height=800):
        context = browser.new_context(viewport={"width": width, "height": height}, accept_downloads=True)
        context.set_default_timeout(30_000)
        contexts.append(context)
        page = context.new_page()
        page.errors = []
        page.on("pageerror", lambda err: page.errors.append(f"page error: {err}"))
        page.on("console", lambda msg: page.errors.append(f"console {msg.type}: {msg.text}")
                if msg.type == "error" else None)
        return page

    yield make
    for context in contexts:
        if _failed(request.node):
            for page in context.pages:
                shots(page, "at-failure")
        context.close()
