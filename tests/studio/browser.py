"""Headless Chromium driven by selenium, with the flags a machine without network needs
(otherwise Chromium waits on refused connections), for the browser tests and the benchmark.
Without the browser the tests skip, except in CI (CI=true), where a missing browser fails."""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

CHROMIUM = Path("/usr/bin/chromium")
CHROMEDRIVER = Path("/usr/bin/chromedriver")
FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-dev-shm-usage",
    "--window-size=1500,1150",
)


def missing() -> str | None:
    """Why the browser tests cannot run here, or None."""
    for path in (CHROMIUM, CHROMEDRIVER):
        if not path.exists():
            return f"{path} is not installed (apt-get install chromium chromium-driver)"
    try:
        import selenium  # noqa: F401
    except ImportError:
        return "selenium is not installed"
    return None


@contextmanager
def chromium() -> Iterator[Any]:
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    profile = tempfile.mkdtemp(prefix="navlang-chromium-")
    options = webdriver.ChromeOptions()
    options.binary_location = str(CHROMIUM)
    for flag in (*FLAGS, f"--user-data-dir={profile}"):
        options.add_argument(flag)
    driver = webdriver.Chrome(options=options, service=Service(str(CHROMEDRIVER)))
    try:
        yield driver
    finally:
        driver.quit()
        shutil.rmtree(profile, ignore_errors=True)


def wait_for(condition: Callable[[], Any], timeout: float = 15.0, what: str = "") -> Any:
    deadline = time.monotonic() + timeout
    while True:
        value = condition()
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what or condition}")
        time.sleep(0.02)


def in_ci() -> bool:
    return os.environ.get("CI", "").lower() in ("1", "true", "yes")


def open_page(driver: Any, address: str, timeout: float = 60.0) -> float:
    """Load the studio and wait until it says it is ready; the `ready` mark in ms."""
    driver.get(address)
    wait_for(lambda: driver.execute_script("return document.body.dataset.ready"), timeout)
    ready: float = driver.execute_script(
        "return performance.getEntriesByName('ready')[0].startTime"
    )
    return ready


def set_program(driver: Any, text: str) -> None:
    from selenium.webdriver.common.keys import Keys

    source = driver.find_element("id", "source")
    source.send_keys(Keys.CONTROL, "a")
    source.send_keys(Keys.DELETE)
    source.send_keys(text)


def edit_timings(driver: Any, program: str, keys: str, timeout: float = 60.0) -> list[float]:
    """Milliseconds from each keystroke to its path drawn (the page's performance measures),
    typing `keys` one at a time as a comment after `program`, which must compile: every
    keystroke then keeps it valid and redraws the path."""
    from selenium.webdriver.common.keys import Keys

    def script(text: str) -> Any:
        return driver.execute_script(text)

    # The program in one edit: typed key by key, a big world would compile every prefix.
    driver.execute_script(
        "const s = document.getElementById('source'); s.value = arguments[0];"
        "s.dispatchEvent(new Event('input'))",
        program,
    )
    wait_for(lambda: script("return document.body.dataset.path") == "1", timeout, "a path")
    source = driver.find_element("id", "source")
    source.send_keys(Keys.CONTROL, Keys.END)
    source.send_keys("#")
    wait_for(
        lambda: (
            str(script("return document.body.dataset.version"))
            == str(script("return window.studioVersion()"))
        ),
        timeout,
        "the comment's analysis",
    )
    script("window.studioTimings.length = 0")
    for key in keys:
        count = script("return window.studioTimings.length")
        source.send_keys(key)
        wait_for(lambda c=count: script("return window.studioTimings.length") > c, timeout)
    timings = script("return window.studioTimings")
    if not all(t["path"] for t in timings):
        raise AssertionError("an edit of a valid program drew no path")
    return [float(t["ms"]) for t in timings]


def p95(values: list[float]) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, max(0, -(-95 * len(ordered) // 100) - 1))]


def js(page: Any, script: str, *args: Any) -> Any:
    return page.execute_script(script, *args)


def click_node(page: Any, node: int) -> None:
    """Click keypose `node` on the map."""
    from selenium.webdriver.common.action_chains import ActionChains

    stack = page.find_element("id", "map-stack")
    x, y = js(page, "return Studio.map.canvasPixel(arguments[0])", node)
    size = stack.size
    ActionChains(page).move_to_element_with_offset(
        stack, int(x - size["width"] / 2), int(y - size["height"] / 2)
    ).click().perform()


def look_node(page: Any) -> str | None:
    """The keypose the look-around view shows."""
    node: str | None = js(page, "return document.getElementById('look-stack').dataset.node")
    return node


def draw_box(page: Any) -> Any:
    """Draw a landmark box on the look-around view (60° left, 90° wide); the form it opens."""
    from selenium.webdriver.common.action_chains import ActionChains

    js(page, "Studio.look.view.yaw = -60; Studio.look.view.fov = 90; Studio.look.render()")
    page.find_element("id", "crop-mode").click()
    view = page.find_element("id", "look-view")
    w, h = view.size["width"], view.size["height"]
    ActionChains(page).move_to_element_with_offset(
        view, int(-w * 0.06), int(-h * 0.2)
    ).click_and_hold().move_by_offset(int(w * 0.12), int(h * 0.2)).release().perform()
    form = page.find_element("id", "crop-form")
    wait_for(form.is_displayed, what="the landmark form")
    return form
