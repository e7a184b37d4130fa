"""No meshcat server, ever: the 3D scenes need none, nothing listens beyond loopback, nothing is left.

meshcat-python's server listens on 0.0.0.0:7000 and, under nbval, outlives the killed kernel.
Three layers of evidence:

* in-process: with meshcat's server start patched to fail, every scene, page and the live
  explorer still build (so they never try), and no child process appears;
* a notebook run like nbval's (fresh kernel, the chapter cells, kernel killed outright): while it
  runs no process of the kernel listens on a non-loopback address, afterwards no meshcat server
  process exists;
* the whole test session (tests, doctests, and the chapters under nbval, which run after this
  module): a watcher samples every listening socket of pytest's process tree each 0.5 s, and at
  the end of the session no meshcat server started during it may remain.
"""

import ipaddress
import os
import socket
import threading
import time

import nbformat
import psutil
import pytest
from nbclient import NotebookClient

import elastolab.presentation.delta as delta

SESSION_START = time.time()


def meshcat_servers(since: float) -> list:
    """(pid, command line) of meshcat server processes started after ``since`` (epoch s)."""
    found = []
    for proc in psutil.process_iter(["cmdline", "create_time"]):
        command = " ".join(proc.info["cmdline"] or [])
        if ("meshcat.servers.zmqserver" in command or "meshcat-server" in command) and (
            proc.info["create_time"] or 0.0
        ) >= since - 1.0:
            found.append((proc.pid, command))
    return found


def is_public(address: str) -> bool:
    """True unless ``address`` is a loopback address (0.0.0.0 and :: mean every interface)."""
    return not ipaddress.ip_address(address.split("%")[0]).is_loopback


def listeners(root_pid: int) -> list:
    """(pid, address, port) of listening TCP sockets of a process and its descendants."""
    try:
        root = psutil.Process(root_pid)
        processes = [root] + root.children(recursive=True)
    except psutil.NoSuchProcess:
        return []
    found = []
    for proc in processes:
        try:
            connections = proc.net_connections(kind="inet")
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            continue
        for c in connections:
            if c.status == psutil.CONN_LISTEN:
                found.append((proc.pid, c.laddr.ip, c.laddr.port))
    return found


def public_listeners(root_pid: int) -> list:
    """The :func:`listeners` of a process tree that are reachable beyond loopback."""
    return [entry for entry in listeners(root_pid) if is_public(entry[1])]


@pytest.mark.parametrize(
    "address, public",
    [("0.0.0.0", True), ("::", True), ("192.168.1.5", True), ("127.0.0.1", False), ("::1", False),
     ("fe80::1%eth0", True)],
)
def test_address_classification(address, public):
    assert is_public(address) == public


def test_listener_enumeration_sees_a_loopback_socket():
    with socket.socket() as server:
        server.bind(("127.0.0.1", 0))
        server.listen()
        port = server.getsockname()[1]
        assert (os.getpid(), "127.0.0.1", port) in listeners(os.getpid())
        assert public_listeners(os.getpid()) == []


@pytest.fixture(scope="session", autouse=True)
def session_watch():
    """Sample pytest's process tree for public listeners until the session ends (nbval included)."""
    seen, stop = [], threading.Event()

    def watch():
        while not stop.wait(0.5):
            seen.extend(public_listeners(os.getpid()))

    thread = threading.Thread(target=watch, name="public-listener-watch", daemon=True)
    thread.start()
    yield seen
    stop.set()
    thread.join()
    seen.extend(public_listeners(os.getpid()))
    assert not seen, f"processes of the test run listened on non-loopback addresses: {sorted(set(seen))}"
    assert not meshcat_servers(SESSION_START), "meshcat server processes remain after the test run"


@pytest.fixture
def server_forbidden(monkeypatch):
    """meshcat's server start (and Visualizer windows) fail loudly while the test runs."""
    import meshcat.servers.zmqserver
    import meshcat.visualizer

    def refuse(*args, **kwargs):
        raise AssertionError("a meshcat server was started")

    monkeypatch.setattr(meshcat.servers.zmqserver, "start_zmq_server_as_subprocess", refuse)
    monkeypatch.setattr(meshcat.visualizer, "start_zmq_server_as_subprocess", refuse)
    monkeypatch.setattr(meshcat.visualizer.ViewerWindow, "__init__", refuse)


def test_the_guard_would_catch_a_visualizer(server_forbidden):
    import meshcat

    with pytest.raises(AssertionError, match="meshcat server was started"):
        meshcat.Visualizer()


def test_scenes_and_explorer_need_no_server(server_forbidden):
    children_before = {p.pid for p in psutil.Process().children(recursive=True)}
    scene = delta.compare_moves(["solid", "fbc_damping"], after=0.2)
    for viewer in ("shared", "inline"):
        assert "MeshCat.Viewer" in scene.html(viewer)
    explorer = delta.live_explorer(["solid"], after=0.2)
    explorer.set(mass=0.4)
    assert explorer.scene is not None
    assert {p.pid for p in psutil.Process().children(recursive=True)} <= children_before
    assert public_listeners(os.getpid()) == []


CHAPTER_LIKE_CELLS = [
    "import os\nfrom elastolab.presentation import delta",
    "scene = delta.show_move('solid', view=delta.SceneView(slow_motion=2.0))\nassert scene.moves[0].residual > 10\nscene",
    "delta.compare_moves(['solid', 'fbc', 'fbc_damping'], after=0.5)",
    "explorer = delta.live_explorer(after=0.3)\nexplorer.set(mass=0.5)\nexplorer",
    "print(os.getpid())",
]


def test_notebook_run_like_nbval_leaves_no_server_and_listens_only_on_loopback(tmp_path):
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(src) for src in CHAPTER_LIKE_CELLS])
    started = time.time()
    client = NotebookClient(nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}})
    with client.setup_kernel():
        for index, cell in enumerate(nb.cells):
            client.execute_cell(cell, index)
        kernel_pid = int(nb.cells[-1].outputs[0]["text"])
        listening = listeners(kernel_pid)
        psutil.Process(kernel_pid).kill()  # as nbval does at the end: nothing may survive it
    assert listening and not [entry for entry in listening if is_public(entry[1])]  # the kernel's own ZMQ ports
    html_outputs = [o["data"]["text/html"] for c in nb.cells for o in c.outputs if "text/html" in o.get("data", {})]
    scenes = [h for h in html_outputs if "<iframe" in h]
    assert len(scenes) == 2 and all("data-srcdoc=" in h for h in scenes)  # book mode: no Jupyter server
    assert any("Live 3D explorer (needs a running kernel)" in h for h in html_outputs)
    assert not psutil.pid_exists(kernel_pid) or psutil.Process(kernel_pid).status() == psutil.STATUS_ZOMBIE
    assert meshcat_servers(started) == []
