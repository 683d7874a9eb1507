"""``mayaio view``: the server as a command (URL, token, stopping), and the page in a real
headless Chromium (Debian's ``chromium`` + ``chromium-driver``, driven by Selenium).

Browser tests skip when Chromium, its driver or Selenium is missing, except under
``MAYAIO_REQUIRE_BROWSER=1`` (``.ci/run`` sets it and installs them), where they fail.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import time
import urllib.error
import urllib.request
from pathlib import Path
from typing import Any, Iterator

import numpy as np
import pytest

import mayaio.image as mi
from conftest import ROOT, mayaio_exe, run_mayaio, shared_path

EXAMPLES = ROOT / "examples"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")
REQUIRE_BROWSER = os.environ.get("MAYAIO_REQUIRE_BROWSER") == "1"


class Viewer:
    """A running ``mayaio view --no-browser``."""

    def __init__(self, *paths: str | os.PathLike[str]) -> None:
        self.proc = subprocess.Popen(
            [*mayaio_exe(), "view", "--no-browser", *map(str, paths)],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
        )
        assert self.proc.stdout is not None
        line = self.proc.stdout.readline().decode().strip()
        if not line.startswith("http://"):
            self.proc.kill()
            raise AssertionError(f"no URL printed: {line!r} {self.proc.stderr.read()!r}")
        self.url = line
        self.base, _, self.token = line.partition("/?token=")

    def get(self, path: str, token: str | None = None, **headers: str) -> tuple[int, bytes]:
        sep = "&" if "?" in path else "?"
        url = f"{self.base}{path}"
        if token is not False:
            url += f"{sep}token={token or self.token}"
        req = urllib.request.Request(url, headers=headers)
        try:
            with urllib.request.urlopen(req, timeout=30) as r:
                return r.status, r.read()
        except urllib.error.HTTPError as e:
            return e.code, e.read()

    def json(self, path: str) -> Any:
        status, body = self.get(path)
        assert status == 200, body
        return json.loads(body)

    def stop(self, sig: int = signal.SIGINT) -> int:
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
        return self.proc.wait(timeout=10)


@pytest.fixture
def viewer() -> Iterator[Any]:
    started: list[Viewer] = []

    def make(*paths: str | os.PathLike[str]) -> Viewer:
        v = Viewer(*paths)
        started.append(v)
        return v

    yield make
    for v in started:
        if v.proc.poll() is None:
            v.proc.kill()
            v.proc.wait()


def write_sequence(folder: Path, frames: int = 24, size: tuple[int, int] = (64, 48)) -> Path:
    """Frames whose red channel is the frame number (and a moving bar)."""
    folder.mkdir(parents=True, exist_ok=True)
    h, w = size[1], size[0]
    for f in range(1, frames + 1):
        px = np.zeros((h, w, 4), np.uint8)
        px[..., 0] = f * 10
        px[:, (f * 2) % w, 1] = 255
        px[..., 3] = 255
        mi.write(folder / f"render.{f:04d}.iff", px)
    return folder / "render.####.iff"


# ---- the command -----------------------------------------------------------------------


def test_view_prints_a_token_url_and_stops_on_sigint(viewer: Any) -> None:
    v = viewer(EXAMPLES / "render.iff", EXAMPLES / "scene.ma")
    assert v.base.startswith("http://127.0.0.1:")
    assert len(v.token) == 64
    assert v.get("/", token=False)[0] == 200
    assert v.get("/api/items", token=False)[0] == 403
    items = v.json("/api/items")["items"]
    assert [i["kind"] for i in items] == ["image", "scene"]
    t = time.monotonic()
    assert v.stop(signal.SIGINT) == 0
    assert time.monotonic() - t < 6
    port = int(v.base.rsplit(":", 1)[1])
    with pytest.raises(OSError):
        urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=2)


def test_view_stops_on_sigterm(viewer: Any) -> None:
    v = viewer(EXAMPLES / "bouncing_ball.anim")
    assert v.json("/api/item/0/curves")[0]["name"]
    assert v.stop(signal.SIGTERM) == 0


def test_view_refuses_what_it_cannot_show(tmp_path: Path) -> None:
    r = run_mayaio("view", "--no-browser", tmp_path / "missing.iff")
    assert r.returncode == 2
    (tmp_path / "notes.txt").write_text("hello")
    r = run_mayaio("view", "--no-browser", tmp_path / "notes.txt")
    assert r.returncode == 2
    assert b"not a picture" in r.stderr


def test_curve_values_are_the_librarys(viewer: Any) -> None:
    v = viewer(EXAMPLES / "bouncing_ball.anim")
    curves = v.json("/api/item/0/curves")
    name = next(c for c in curves if c["name"] == "ball.translateY")
    got = v.json(f"/api/item/0/curve/{name['index']}/eval?from=1&to=49&n=13")
    r = run_mayaio(
        "anim",
        "eval",
        EXAMPLES / "bouncing_ball.anim",
        "ball.translateY",
        "--frames",
        "1:49:4",
        "--json",
    )
    assert r.returncode == 0, r.stderr
    cli = json.loads(r.stdout)
    assert got["times"] == cli["times"]
    assert got["values"] == cli["curves"][0]["values"]


def test_static_site(tmp_path: Path) -> None:
    out = tmp_path / "site"
    r = run_mayaio(
        "view",
        "--static",
        out,
        EXAMPLES / "render.iff",
        EXAMPLES / "scene.ma",
        EXAMPLES / "bouncing_ball.anim",
    )
    assert r.returncode == 0, r.stderr
    assert (out / "index.html").is_file()
    assert (out / "api" / "item" / "0" / "frame" / "0.js").stat().st_size > 1000
    assert list((out / "api" / "item" / "1" / "node").glob("*.js"))
    assert (out / "api" / "item" / "2" / "curve" / "0" / "eval.js").is_file()


# ---- the page in Chromium ----------------------------------------------------------------


@pytest.fixture(scope="module")
def browser(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Any]:
    missing = [n for n, p in (("chromium", CHROMIUM), ("chromedriver", DRIVER)) if not p]
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        missing.append("selenium")
    if missing:
        need = ", ".join(missing)
        message = f"browser tests need {need} (apt-get install chromium chromium-driver)"
        if REQUIRE_BROWSER:
            pytest.fail(message)
        pytest.skip(message)
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for arg in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--disable-dev-shm-usage",
        "--window-size=1280,900",
        f"--user-data-dir={tmp_path_factory.mktemp('chromium-profile')}",
    ):
        options.add_argument(arg)
    driver = webdriver.Chrome(options=options, service=Service(executable_path=DRIVER))
    driver.set_script_timeout(30)
    try:
        yield driver
    finally:
        driver.quit()


def wait_for(driver: Any, script: str, timeout: float = 15.0) -> Any:
    """Polls a JavaScript expression until it is truthy; fails with the page's status."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = driver.execute_script(f"return {script};")
        if value:
            return value
        time.sleep(0.05)
    status = driver.execute_script("return document.getElementById('status').textContent")
    raise AssertionError(f"timed out waiting for {script} (status: {status!r})")


def probe_rows(driver: Any) -> dict[str, str]:
    return driver.execute_script(
        "const o = {}; for (const tr of document.querySelectorAll('#probe tr'))"
        " o[tr.cells[0].textContent] = tr.cells[1].textContent; return o;"
    )


def probe(driver: Any, x: int, y: int) -> dict[str, str]:
    driver.execute_script(
        "document.getElementById('probe-x').value = arguments[0];"
        "document.getElementById('probe-y').value = arguments[1];"
        "document.getElementById('probe-form').requestSubmit();",
        x,
        y,
    )
    return probe_rows(driver)


def canvas_signature(driver: Any) -> tuple[int, ...]:
    """Sums of red, green and blue over a grid of the displayed canvas."""
    return tuple(
        driver.execute_script(
            "const c = document.getElementById('canvas'), g = c.getContext('2d');"
            "const d = g.getImageData(0, 0, c.width, c.height).data, s = [0, 0, 0];"
            "for (let y = 0; y < c.height; y += 7) for (let x = 0; x < c.width; x += 7) {"
            " const i = (y * c.width + x) * 4; s[0] += d[i]; s[1] += d[i + 1]; s[2] += d[i + 2]; }"
            "return s;"
        )
    )


@pytest.mark.parametrize(
    "rel", ["iff/cortex/image.iff", "iff/kde/ps_testcard_rgba16_maya.iff"], ids=["8bit", "16bit"]
)
def test_browser_image_channels_and_probe(
    browser: Any, viewer: Any, tmp_path: Path, rel: str
) -> None:
    path = shared_path("corpus", rel)
    v = viewer(path)
    browser.get(v.url)
    wait_for(browser, "document.body.dataset.firstImage")
    seen = {}
    for ch in ["rgb", "r", "g", "b", "a", "l", "z"]:
        before = browser.execute_script("return window.mayaioStats.drawn")
        browser.find_element("css selector", f'#channels button[data-ch="{ch}"]').click()
        wait_for(browser, f"window.mayaioStats.drawn > {before}")
        seen[ch] = canvas_signature(browser)
        browser.save_screenshot(str(tmp_path / f"channel-{ch}.png"))
    assert (
        browser.find_element("css selector", '#channels button[data-ch="z"]').get_attribute("class")
        == "on"
    )
    assert len(set(seen.values())) >= 6, seen
    info = json.loads(run_mayaio("image", "info", "--json", path).stdout)[0]
    w, h = info["width"], info["height"]
    for x, y in [(0, 0), (w // 2, h // 3), (w - 1, h - 1)]:
        rows = probe(browser, x, y)
        r = run_mayaio("image", "pixel", "--json", path, x, y)
        assert r.returncode == 0, r.stderr
        want = json.loads(r.stdout)
        assert rows["file row"] == str(want["file_row"])
        for c, value in zip(want["channels"], want["values"]):
            assert rows[c].split()[0] == str(value), (x, y, c, rows)
    browser.save_screenshot(str(tmp_path / "probe.png"))


def test_browser_depth_map(browser: Any, viewer: Any, tmp_path: Path) -> None:
    z = np.zeros((40, 60), np.float32)
    z[10:30, 10:50] = -1.0 / np.linspace(5, 50, 40, dtype=np.float32)
    mi.write(tmp_path / "shadow.iff", None, depth=z)
    v = viewer(tmp_path / "shadow.iff")
    browser.get(v.url)
    wait_for(browser, "document.body.dataset.firstImage")
    rows = probe(browser, 30, 20)
    assert float(rows["Z"]) == pytest.approx(float(z[20, 30]), rel=1e-6)
    assert float(rows["distance"]) == pytest.approx(-1.0 / float(z[20, 30]), rel=1e-5)
    assert probe(browser, 0, 0)["distance"] == "nothing hit"
    # An adjustable range: everything past FAR shows dark grey, nearer brighter.
    browser.find_element("id", "z-near").send_keys("5")
    far = browser.find_element("id", "z-far")
    far.send_keys("20\n")
    wait_for(browser, "window.mayaioStats.drawn > 1")
    browser.save_screenshot(str(tmp_path / "depth.png"))


def test_browser_sequence_plays(browser: Any, viewer: Any, tmp_path: Path) -> None:
    pattern = write_sequence(tmp_path / "seq")
    v = viewer(pattern)
    browser.get(v.url)
    wait_for(browser, "document.body.dataset.firstImage")
    assert "1/24" in browser.find_element("id", "frame-out").text
    browser.find_element("id", "fwd").click()
    wait_for(browser, "document.getElementById('frame-out').textContent.includes('2/24')")
    assert probe(browser, 0, 0)["R"].split()[0] == "20"
    browser.find_element("id", "play").click()
    time.sleep(1.5)
    stats = browser.execute_script("return window.mayaioStats")
    browser.save_screenshot(str(tmp_path / "playing.png"))
    browser.find_element("id", "play").click()
    assert stats["shown"] >= 10, stats
    frame = browser.execute_script("return window.mayaioStats.frame")
    # Frames advance and wrap (loop on): the probe follows the frame shown.
    time.sleep(0.2)
    r = int(probe(browser, 0, 0)["R"].split()[0])
    assert r == (frame + 1) * 10
    cache = v.json("/api/cache")
    assert cache["frames"] == 24 and cache["decodes"] == 24


def parse_tree(text: str) -> list[tuple[int, str, str]]:
    rows = []
    for line in text.splitlines():
        if not line.strip():
            continue
        depth = (len(line) - len(line.lstrip(" "))) // 2
        name, _, rest = line.strip().partition(" (")
        rows.append((depth, name, rest.split(")")[0]))
    return rows


@pytest.mark.parametrize(
    "scene",
    ["examples/scene.ma", "corpus/ma/maya-usd/plugin/al/translators/tests/cube.ma"],
    ids=["example", "corpus"],
)
def test_browser_outliner_matches_tree(
    browser: Any, viewer: Any, tmp_path: Path, scene: str
) -> None:
    path = ROOT / scene if scene.startswith("examples") else shared_path(*scene.split("/"))
    v = viewer(path)
    browser.get(v.url)
    wait_for(browser, "document.querySelectorAll('#outliner .row').length")
    browser.find_element("id", "expand-all").click()
    wait_for(browser, "document.body.dataset.expanded")
    rows = browser.execute_script(
        "return [...document.querySelectorAll('#outliner .row')].map(r => "
        "[+r.dataset.depth, r.dataset.name, r.dataset.type])"
    )
    r = run_mayaio("tree", path)
    assert r.returncode == 0, r.stderr
    assert [tuple(x) for x in rows] == parse_tree(r.stdout.decode())
    # Selecting a node shows its typed attributes and connections.
    browser.find_elements("css selector", "#outliner .row .name")[0].click()
    wait_for(browser, "document.querySelector('#node h2')")
    browser.save_screenshot(str(tmp_path / "outliner.png"))


def test_browser_script_node_highlighted(browser: Any, viewer: Any) -> None:
    v = viewer(EXAMPLES / "scene.ma")
    browser.get(v.url)
    wait_for(browser, "document.querySelector('.script-alert')")
    text = browser.find_element("css selector", "#node .script-alert").text
    assert "when the file opens" in text and "never run" in text


def test_browser_curves(browser: Any, viewer: Any, tmp_path: Path) -> None:
    v = viewer(EXAMPLES / "bouncing_ball.anim")
    browser.get(v.url)
    wait_for(browser, "document.body.dataset.curvesDrawn")
    from selenium.webdriver.common.action_chains import ActionChains

    plot = browser.find_element("id", "plot")
    ActionChains(browser).move_to_element(plot).perform()
    wait_for(browser, "document.getElementById('readout').value.includes('t ')")
    browser.save_screenshot(str(tmp_path / "curves.png"))


def test_browser_static_site(browser: Any, tmp_path: Path) -> None:
    out = tmp_path / "site"
    r = run_mayaio("view", "--static", out, EXAMPLES / "render.iff", EXAMPLES / "scene.ma")
    assert r.returncode == 0, r.stderr
    browser.get((out / "index.html").as_uri())
    wait_for(browser, "document.body.dataset.firstImage")
    assert probe(browser, 84, 75)["A"]
    browser.find_element("css selector", '#items button[data-kind="scene"]').click()
    wait_for(browser, "document.querySelectorAll('#outliner .row').length")
    browser.save_screenshot(str(tmp_path / "static.png"))
