"""``mayaio view`` in headless Chromium: time to the first image of a 4K IFF, and the
playback rate of a 2K sequence from the cache.

    python benches/python/view_bench.py [--mayaio PATH] [--frames 48]

Needs Debian's ``chromium`` and ``chromium-driver`` and Selenium (requirements-dev.txt).
The browser is started first (as a user's browser would be running); the clock starts
when ``mayaio view`` is launched and stops when the page has drawn the picture.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import mayaio.image as mi


def picture(w: int, h: int, seed: int) -> np.ndarray:
    """A render-like RGBA picture: smooth gradients, some noise, an alpha matte."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:h, 0:w]
    px = np.empty((h, w, 4), np.uint8)
    px[..., 0] = (x * 255 // max(w - 1, 1)).astype(np.uint8)
    px[..., 1] = (y * 255 // max(h - 1, 1)).astype(np.uint8)
    px[..., 2] = ((x + y + seed * 37) % 256).astype(np.uint8)
    px[..., :3] |= rng.integers(0, 8, (h, w, 3), dtype=np.uint8)
    px[..., 3] = np.where((x - w / 2) ** 2 + (y - h / 2) ** 2 < (h / 2.5) ** 2, 255, 0)
    return px


def browser(profile: Path):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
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
        "--window-size=1600,1000",
        f"--user-data-dir={profile}",
    ):
        options.add_argument(arg)
    service = Service(executable_path=shutil.which("chromedriver") or "/usr/bin/chromedriver")
    driver = webdriver.Chrome(options=options, service=service)
    driver.set_script_timeout(120)
    return driver


WAIT_FIRST_IMAGE = """
const done = arguments[arguments.length - 1];
(function poll() {
  if (document.body && document.body.dataset.firstImage) done(performance.now());
  else setTimeout(poll, 2);
})();
"""


def start_view(mayaio: str, path: Path) -> tuple[subprocess.Popen, str]:
    """Starts ``mayaio view --no-browser PATH``; returns the process and the URL it printed."""
    proc = subprocess.Popen(
        [mayaio, "view", "--no-browser", str(path)],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
    )
    return proc, proc.stdout.readline().decode().strip()


def first_image(mayaio: str, driver, path: Path) -> dict[str, float]:
    t0 = time.perf_counter()
    proc, url = start_view(mayaio, path)
    try:
        t_url = time.perf_counter()
        driver.get(url)
        driver.execute_async_script(WAIT_FIRST_IMAGE)
        t1 = time.perf_counter()
    finally:
        proc.terminate()
        proc.wait()
    return {"total": t1 - t0, "server_start": t_url - t0, "page_to_image": t1 - t_url}


def playback(mayaio: str, driver, pattern: Path, frames: int, fps: int) -> dict[str, float]:
    proc, url = start_view(mayaio, pattern)
    try:
        driver.get(url)
        driver.execute_async_script(WAIT_FIRST_IMAGE)
        driver.execute_script(f"document.getElementById('fps').value = {fps};")
        driver.execute_script("document.getElementById('fps').dispatchEvent(new Event('change'))")
        t0 = time.perf_counter()
        driver.execute_script("document.getElementById('play').click()")
        # The first loop fills the caches (server decode-ahead, browser bitmaps).
        while driver.execute_script("return window.mayaioStats.shown") < frames:
            time.sleep(0.05)
        first_loop = time.perf_counter() - t0
        start = driver.execute_script("return window.mayaioStats.shown")
        t1 = time.perf_counter()
        time.sleep(4.0)
        shown = driver.execute_script("return window.mayaioStats.shown") - start
        rate = shown / (time.perf_counter() - t1)
        driver.execute_script("document.getElementById('play').click()")
    finally:
        proc.terminate()
        proc.wait()
    return {"first_loop_s": first_loop, "fps": rate}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    venv_bin = str(Path(sys.executable).parent)
    ap.add_argument("--mayaio", default=shutil.which("mayaio", path=venv_bin))
    ap.add_argument("--frames", type=int, default=48)
    ap.add_argument("--runs", type=int, default=5)
    a = ap.parse_args()
    if not a.mayaio or not (shutil.which("chromium") and shutil.which("chromedriver")):
        print("view_bench: needs mayaio, chromium and chromedriver; skipped")
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        big = tmp / "render4k.iff"
        mi.write(big, picture(4096, 2160, 1))
        print(f"4K IFF: 4096x2160 RGBA 8-bit RLE, {big.stat().st_size / 2**20:.1f} MiB")
        seq = tmp / "seq"
        seq.mkdir()
        for f in range(1, a.frames + 1):
            mi.write(seq / f"render.{f:04d}.iff", picture(2048, 1080, f))
        driver = browser(tmp / "profile")
        try:
            driver.get("about:blank")
            runs = [first_image(a.mayaio, driver, big) for _ in range(a.runs)]
            med = {k: statistics.median(r[k] for r in runs) for k in runs[0]}
            print(
                "first image, 4K IFF (median of {}): {:.3f} s total = {:.3f} s to the URL + "
                "{:.3f} s page, decode, transfer, display".format(
                    a.runs, med["total"], med["server_start"], med["page_to_image"]
                )
            )
            for fps in (24, 120):
                p = playback(a.mayaio, driver, seq / "render.####.iff", a.frames, fps)
                print(
                    f"2K sequence, {a.frames} frames 2048x1080, fps set to {fps}: first loop "
                    f"{p['first_loop_s']:.2f} s, then {p['fps']:.1f} fps from the cache"
                )
        finally:
            driver.quit()
    return 0


if __name__ == "__main__":
    sys.exit(main())
