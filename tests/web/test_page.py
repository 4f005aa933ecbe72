"""The web page (docs/web.md) in headless Chromium with SwiftShader, driven by Selenium.

Environment (tests/web/CMakeLists.txt): STAPLES_WEB_SITE (the built site folder),
STAPLES_BIN (the native `staples`), STAPLES_TEST_TMP (scratch directory).
"""

import base64
import functools
import gzip
import http.server
import json
import math
import os
import pathlib
import struct
import subprocess
import threading
import time
import tomllib
import zlib

import pytest
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys

SITE = pathlib.Path(os.environ["STAPLES_WEB_SITE"])
STAPLES = os.environ["STAPLES_BIN"]
TMP = pathlib.Path(os.environ.get("STAPLES_TEST_TMP", ".")).resolve()

SMALL_SCENE = """title = "test scene"
[system]
N = {N}
A = 4.0
phi0 = {phi0}
seed = {seed}
[[stage]]
protocol = "compress"
rate = 1e-2
until_phi = {until}
[[stage]]
protocol = "shear"
rate = 1e-2
strain = {strain}
[output]
dir = "out"
"""


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map, ".wasm": "application/wasm",
                      ".js": "text/javascript"}

    def log_message(self, *args):
        pass


@pytest.fixture(scope="module")
def server():
    handler = functools.partial(QuietHandler, directory=str(SITE))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}/index.html"
    httpd.shutdown()
    httpd.server_close()


@pytest.fixture()
def downloads():
    d = TMP / "downloads"
    d.mkdir(parents=True, exist_ok=True)
    for f in d.iterdir():
        f.unlink()
    return d


@pytest.fixture()
def browser(server, downloads):
    options = webdriver.ChromeOptions()
    options.binary_location = "/usr/bin/chromium"
    for arg in ("--headless=new", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                "--window-size=1400,1000", "--disable-dev-shm-usage", f"--user-data-dir={TMP / 'profile'}"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    options.add_experimental_option("prefs", {"download.default_directory": str(downloads),
                                              "download.prompt_for_download": False})
    driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)
    driver.set_script_timeout(240)
    driver.get(server)
    wait_for(driver, "return window.staples && staples.ready && staples.frames >= 2", 60)
    yield driver
    driver.quit()


def wait_for(driver, script, timeout, *args):
    end = time.time() + timeout
    while time.time() < end:
        value = driver.execute_script(script, *args)
        if value:
            return value
        time.sleep(0.1)
    raise AssertionError(f"timed out after {timeout} s waiting for: {script}")


def status(driver):
    return driver.execute_script("return staples.status")


def severe_logs(driver):
    return [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]


def parse_xyz(text):
    lines = text.strip().splitlines()
    n = int(lines[0])
    header = lines[1]
    rows = [[float(v) for v in line.split()[1:]] for line in lines[2:2 + n]]
    return header, rows


def load(driver, text, name="test.toml"):
    message = driver.execute_script("return staples.loadScene(arguments[0], arguments[1])", text, name)
    assert message == "", message


def type_into(driver, field, text):
    element = driver.find_element(By.ID, field)
    element.clear()
    element.send_keys(text)


def canvas_png(driver):
    url = driver.execute_script("return document.getElementById('scene').toDataURL('image/png')")
    return base64.b64decode(url.split(",", 1)[1])


def decode_png(data):
    """RGBA pixels of an 8-bit, non-interlaced RGB/RGBA PNG (what Chromium's toDataURL writes)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, chunks, ihdr = 8, [], None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            chunks.append(body)
        pos += 12 + length
    width, height, depth, color, _, _, interlace = ihdr
    assert depth == 8 and interlace == 0 and color in (2, 6)
    channels = 4 if color == 6 else 3
    raw = zlib.decompress(b"".join(chunks))
    stride = width * channels
    rows, previous, at = [], bytearray(stride), 0
    for _ in range(height):
        kind = raw[at]
        line = bytearray(raw[at + 1:at + 1 + stride])
        at += 1 + stride
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = previous[i]
            c = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        previous = line
    return width, height, channels, rows


def test_loads_without_errors_on_webgl2(browser):
    """The page loads with no console error, draws with WebGL2 and steps."""
    wait_for(browser, "return staples.status.steps > 20", 60)
    assert severe_logs(browser) == []
    assert browser.execute_script("return staples.errors") == []
    assert browser.find_element(By.ID, "message").text == ""
    kinds = browser.execute_script(
        "const c = document.getElementById('scene');"
        "return [c.getContext('webgl2') !== null, c.getContext('webgl') === null]")
    assert kinds == [True, True], "the canvas's context is not WebGL2"
    s = status(browser)
    unmasked = browser.execute_script(
        "const gl = document.getElementById('scene').getContext('webgl2');"
        "const info = gl.getExtension('WEBGL_debug_renderer_info');"
        "return info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : ''")
    print(f"\nGL_RENDERER: {s['gl_renderer']} ({unmasked}); first frame after {browser.execute_script('return staples.firstFrameMs'):.0f} ms")
    assert s["gl_renderer"]
    assert s["N"] == 256 and s["drive"] == "compress"
    presets = browser.execute_script("return staples.presets.map(p => p.file)")
    assert presets == sorted(p.name for p in (pathlib.Path(os.environ["STAPLES_SOURCE"]) / "assets/scenes/viewer").glob("*.toml"))


def test_screenshot_shows_staples_where_the_state_puts_them(browser):
    """Pixels on each staple's spine and barbs are drawn; the inside of each U and the
    margin are background."""
    browser.execute_script("staples.setPaused(true)")
    load(browser, SMALL_SCENE.format(N=3, phi0=0.02, seed=5, until=0.03, strain=1.0))
    browser.find_element(By.ID, "overlay").click()   # no text over the staples
    frames = browser.execute_script("return staples.frames")
    wait_for(browser, "return staples.frames > arguments[0] + 2", 30, frames)
    png = canvas_png(browser)
    (TMP / "screenshot.png").write_bytes(png)
    width, height, channels, rows = decode_png(png)
    _, state = parse_xyz(browser.execute_script("return staples.page.stateXyz()"))
    s = status(browser)
    L = s["L"]
    ppu = min(width, height) / (L * (1 + 2 * 0.03))

    def pixel(x, y):
        col = int(round(width / 2 + x * ppu - 0.5))
        row = int(round(height / 2 - y * ppu - 0.5))
        p = rows[row][col * channels:col * channels + 3]
        return tuple(p)

    def wrap(v):
        return v - L * math.floor(v / L + 0.5)

    white = (255, 255, 255)
    A, c, h = 4.0, 8.0 / 7.0, 3.0
    checked = 0
    for x, y, _, theta in state:
        co, si = math.cos(theta), math.sin(theta)

        def at(bx, by):
            return wrap(x + co * bx - si * by), wrap(y + si * bx + co * by)

        for bx, by in ((0.0, c), (h, c - A / 2), (-h, c - A / 2)):  # spine and barb midpoints
            px, py = at(bx, by)
            if abs(px) < L / 2 - 1 and abs(py) < L / 2 - 1:
                assert pixel(px, py) != white, f"no staple drawn at ({px:.2f}, {py:.2f})"
                checked += 1
        px, py = at(0.0, c - A / 2)  # the empty inside of the U
        if abs(px) < L / 2 - 1 and abs(py) < L / 2 - 1:
            assert pixel(px, py) == white, f"the inside of a U is drawn at ({px:.2f}, {py:.2f})"
            checked += 1
    assert checked >= 6
    # The margin outside the box outline is background.
    assert tuple(rows[2][2 * channels:2 * channels + 3]) == white


def test_compression_lands_on_target_and_holds(browser):
    """A compression typed into the fields stops exactly at the target phi and stays there."""
    load(browser, SMALL_SCENE.format(N=64, phi0=0.2, seed=2, until=0.21, strain=1000.0))
    browser.find_element(By.CSS_SELECTOR, "#drive option[value=compress]").click()
    type_into(browser, "target", "0.3")
    type_into(browser, "epsilon", "0.01")
    browser.find_element(By.ID, "apply").click()
    assert browser.find_element(By.ID, "message").text == ""
    wait_for(browser, "return staples.status.drive === 'relax' && staples.status.stages_done", 180)
    phi = status(browser)["phi"]
    assert abs(phi - 0.3) < 1e-9 * 0.3, phi
    steps = status(browser)["steps"]
    wait_for(browser, "return staples.status.steps > arguments[0] + 200", 60, steps)
    assert abs(status(browser)["phi"] - 0.3) < 1e-9 * 0.3
    assert severe_logs(browser) == []


def test_state_agrees_with_staples_run(browser):
    """After the same scene (same seed, same number of steps) the page's state is
    `staples run`'s final.xyz."""
    scene = SMALL_SCENE.format(N=48, phi0=0.25, seed=7, until=0.3, strain=0.2)
    path = TMP / "agree.toml"
    path.write_text(scene)
    subprocess.run([STAPLES, "run", str(path), "--out", str(TMP / "agree"), "--overwrite", "--quiet"], check=True)
    native_header, native = parse_xyz((TMP / "agree" / "final.xyz").read_text())
    summary = json.loads((TMP / "agree" / "summary.json").read_text())

    browser.execute_script("staples.setPaused(true)")
    load(browser, scene)
    steps = browser.execute_script("return staples.page.runStages(1e7)")
    assert browser.execute_script("return staples.status.error || ''") == ""
    text = browser.execute_script("return staples.page.stateXyz()")
    (TMP / "page.xyz").write_text(text)
    page_header, page = parse_xyz(text)
    assert len(page) == len(native) == 48
    worst = max(abs(a - b) for r, q in zip(page, native) for a, b in zip(r, q))
    identical = text == (TMP / "agree" / "final.xyz").read_text()
    print(f"\n{steps} steps; largest difference from final.xyz {worst:.3g}; bit-identical: {identical}; "
          f"summary steps: {summary.get('steps')}")
    assert worst <= 1e-9
    assert page_header.split("Time=")[1].split()[0] == native_header.split("Time=")[1].split()[0]


def test_hostile_values_leave_the_simulation_as_it_was(browser):
    """N = -1, phi = 2 and eps = NaN get a message naming the field; the simulation runs on
    unchanged."""
    wait_for(browser, "return staples.status.steps > 5", 60)

    def message():
        return browser.find_element(By.ID, "message").text

    # A compression slow enough not to reach its target while the test runs (on a quiet
    # machine the preset's own would land and turn into relax).
    browser.find_element(By.CSS_SELECTOR, "#drive option[value=compress]").click()
    type_into(browser, "target", "0.7")
    type_into(browser, "epsilon", "1e-6")
    browser.find_element(By.ID, "apply").click()
    first = status(browser)["steps"]
    wait_for(browser, "return staples.status.steps > arguments[0] + 5", 60, first)
    before = status(browser)
    assert before["drive"] == "compress", before

    type_into(browser, "N", "-1")
    browser.find_element(By.ID, "reset").click()
    assert message().startswith("N: must be > 0"), message()

    browser.find_element(By.CSS_SELECTOR, "#drive option[value=compress]").click()  # applies at once: valid
    type_into(browser, "target", "2")
    browser.find_element(By.ID, "apply").click()
    assert message().startswith("target φ: must be in (0, 1)"), message()

    type_into(browser, "target", "0.6")
    type_into(browser, "epsilon", "NaN")
    browser.find_element(By.ID, "apply").click()
    assert message().startswith("ε:"), message()

    type_into(browser, "epsilon", "inf")
    browser.find_element(By.ID, "epsilon").send_keys(Keys.ENTER)
    assert message().startswith("ε: must be finite"), message()

    after_steps = status(browser)["steps"]
    wait_for(browser, "return staples.status.steps > arguments[0] + 20", 60, after_steps)
    after = status(browser)
    assert after["N"] == before["N"] == 256
    assert after["drive"] == "compress" and after["compression_rate"] == before["compression_rate"]
    assert after["error"] == ""
    assert severe_logs(browser) == []


def test_downloads_are_files_staples_run_reads(browser, downloads):
    """The state (.xyz) is a state file `staples eval` reads, identical to the page's
    state; the scene (.toml) runs with `staples run`; the screenshot is a PNG."""
    browser.execute_script("staples.setPaused(true)")
    load(browser, SMALL_SCENE.format(N=16, phi0=0.2, seed=4, until=0.22, strain=1000.0))
    browser.find_element(By.CSS_SELECTOR, "#drive option[value=shear]").click()
    type_into(browser, "gamma", "0.02")
    browser.find_element(By.ID, "apply").click()
    browser.execute_script("staples.page.advance(1e9, 50, 0)")
    for button in ("save-xyz", "save-toml", "save-png"):
        browser.find_element(By.ID, button).click()
    names = {"staples-state.xyz", "staples-scene.toml", "staples.png"}
    end = time.time() + 30
    while time.time() < end and not names <= {f.name for f in downloads.iterdir()}:
        time.sleep(0.2)
    assert names <= {f.name for f in downloads.iterdir()}
    state = downloads / "staples-state.xyz"
    assert state.read_text() == browser.execute_script("return staples.page.stateXyz()")
    evaluated = json.loads(subprocess.run([STAPLES, "eval", str(state)], check=True, capture_output=True,
                                          text=True).stdout)
    assert evaluated["N"] == 16
    scene = downloads / "staples-scene.toml"
    saved = tomllib.loads(scene.read_text())
    assert saved["stage"] == [{"protocol": "shear", "rate": 0.02, "strain": 1000.0}]
    assert saved["system"]["N"] == 16 and saved["system"]["seed"] == 4
    subprocess.run([STAPLES, "run", str(scene), "--set", "stage.0.strain=0.01", "--out", str(TMP / "saved"),
                    "--overwrite", "--quiet"], check=True)
    assert (TMP / "saved" / "final.xyz").exists()
    png = (downloads / "staples.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    width, height, _, _ = decode_png(png)
    assert width == height and width >= 256


def test_page_weight_and_rates(browser):
    """Page weight (gzip) within 2 MB; prints the page's own frame and step counters for
    N = 256 compressing and N = 1024 sheared (not asserted: the machine is shared)."""
    files = ["index.html", "page.js", "style.css", "chart.min.js", "staples.js", "staples.wasm", "staples.data"]
    weight = sum(len(gzip.compress((SITE / f).read_bytes(), 9)) for f in files)
    print(f"\npage weight, gzip -9: {weight / 1e6:.2f} MB")
    assert weight <= 2_000_000

    def measure(seconds):
        browser.execute_script("staples.fps = 0")
        time.sleep(seconds)
        return browser.execute_script("return [staples.fps, staples.stepsPerSecond]")

    browser.execute_script("staples.setPaused(false)")
    wait_for(browser, "return staples.status.steps > 50", 60)
    fps, sps = measure(4)
    print(f"N = 256 compressing: {fps:.1f} frames/s, {sps:.0f} steps/s "
          f"(first frame after {browser.execute_script('return staples.firstFrameMs'):.0f} ms)")
    load(browser, SMALL_SCENE.format(N=1024, phi0=0.3, seed=1, until=0.31, strain=1000.0))
    browser.find_element(By.CSS_SELECTOR, "#drive option[value=shear]").click()
    type_into(browser, "gamma", "0.001")
    browser.find_element(By.ID, "apply").click()
    fps, sps = measure(6)
    print(f"N = 1024 sheared: {fps:.1f} frames/s, {sps:.0f} steps/s")
    assert status(browser)["N"] == 1024 and status(browser)["drive"] == "shear"
    assert fps > 0 and sps > 0
