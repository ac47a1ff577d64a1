"""The studio in real headless Chromium over the office sample: the page is ready within a
second, the browser's panorama geometry is navlang's, one looks around a keypose and moves to a
neighbour, draws a landmark box and names it, types a program with a misspelt name, fixes it,
sees the path and saves. One browser and one server for the module."""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tests.studio import browser
from tests.studio.browser import click_node, draw_box, js, look_node
from tests.studio.studio_fixtures import Client

why = browser.missing()
if why is not None and not browser.in_ci():
    pytest.skip(why, allow_module_level=True)


@pytest.fixture(scope="module")
def page(client: Client) -> Iterator[Any]:
    from navlang.studio.server import url

    assert why is None, why  # in CI a missing browser fails here instead of skipping
    with browser.chromium() as driver:
        driver.get(url(client.server))
        browser.wait_for(lambda: driver.execute_script("return document.body.dataset.ready"))
        yield driver


# The landmark `test_draw_a_landmark_box_and_name_it` draws (its box in panorama fractions).
POSTER = {"name": "poster", "keyframe": 12, "box": [0.084, 0.35, 0.157, 0.468], "label": "poster"}


@pytest.fixture
def poster(page: Any, client: Client, world: Path) -> None:
    """The drawn landmark, for the tests that use it: saved through the studio's API, and the
    page reloaded to list it, when the drawing test has not run before in this module (a test
    run alone, or on another xdist worker)."""
    if "  poster:" in (world / "landmarks.yaml").read_text(encoding="utf-8"):
        return
    status, reply = client.json("POST", "/api/landmarks", POSTER)
    assert status == 200, reply
    page.refresh()
    browser.wait_for(lambda: page.execute_script("return document.body.dataset.ready"))


def test_the_page_marks_when_it_is_ready_with_the_path_on_the_map(page: Any) -> None:
    # The page's own marks are what benchmarks/bench_studio.py holds to the speed targets;
    # a timed assertion here would fail on a busy machine and prove nothing about speed.
    ready = js(page, "return performance.getEntriesByName('ready')[0].startTime")
    assert ready > 0
    assert js(page, "return document.body.dataset.path") == "1"  # mcs1 compiles
    # Something is drawn in the path's colours on the path layer.
    drawn = js(
        page,
        """const c = document.getElementById('map-path'), d = c.getContext('2d')
             .getImageData(0, 0, c.width, c.height).data;
           let blue = 0;
           for (let i = 0; i < d.length; i += 4)
             if (d[i] === 0 && d[i + 1] === 114 && d[i + 2] === 178) blue++;
           return blue;""",
    )
    assert drawn > 100
    legend = page.find_element("id", "legend").text
    assert "4:1 go to pillar" in legend


def test_the_browsers_geometry_is_navlangs(page: Any) -> None:
    from navlang.pano.sphere import texture_coords
    from navlang.pano.view import view_directions

    width, height = 64, 40
    for yaw, pitch, fov in ((0.0, 0.0, 90.0), (-60.0, 10.0, 70.0), (170.0, -45.0, 120.0)):
        expected = view_directions(yaw, pitch, fov, width, height)
        u, v = texture_coords(expected)
        got = js(
            page,
            """const [yaw, pitch, fov, width, height] = arguments, out = [];
               const view = {yaw, pitch, fov, width, height};
               for (const [x, y] of [[0, 0], [31, 17], [63, 39], [10, 30]]) {
                 const g = Studio.geometry, d = g.viewDirection(x, y, view);
                 out.push([x, y, d, g.textureCoords(d), g.viewPixel(d, view)]);
               }
               return out;""",
            yaw,
            pitch,
            fov,
            width,
            height,
        )
        for x, y, d, (gu, gv), back in got:
            assert np.allclose(d, expected[y, x], atol=1e-9)
            assert math.isclose(gu, u[y, x], abs_tol=1e-9) and math.isclose(
                gv, v[y, x], abs_tol=1e-9
            )
            assert np.allclose(back, [x, y], atol=1e-6)


def test_look_around_a_keypose_and_move_to_a_neighbour(page: Any) -> None:
    from selenium.webdriver.common.action_chains import ActionChains

    click_node(page, 12)
    browser.wait_for(lambda: look_node(page) == "12", what="keypose 12's panorama")
    assert "sign" in page.find_element("css selector", "#landmark-list li.seen").text
    view = page.find_element("id", "look-view")
    before = js(page, "return Studio.look.view.yaw")
    ActionChains(page).move_to_element(view).click_and_hold().move_by_offset(
        -120, 0
    ).release().perform()
    assert js(page, "return Studio.look.view.yaw") > before + 5  # dragged left: turned right
    js(page, "Studio.look.view.yaw = 0; Studio.look.view.pitch = 0; Studio.look.render()")
    arrows = {
        b.get_attribute("data-node"): b
        for b in page.find_elements("css selector", "#look-arrows button")
    }
    assert set(arrows) == {"5", "17"}
    arrows["17"].click()
    browser.wait_for(lambda: look_node(page) == "17", what="moving to keypose 17")
    assert "exit" in page.find_element("css selector", "#landmark-list li.seen").text


def test_draw_a_landmark_box_and_name_it(page: Any, world: Path) -> None:
    click_node(page, 12)
    browser.wait_for(lambda: look_node(page) == "12", what="keypose 12 again")
    form = draw_box(page)
    page.find_element("id", "crop-name").send_keys("poster")
    page.find_element("id", "crop-label").send_keys("yellow poster")
    form.find_element("css selector", "button[type=submit]").click()
    landmarks = world / "landmarks.yaml"
    browser.wait_for(lambda: "poster:" in landmarks.read_text(encoding="utf-8"), what="save")
    text = landmarks.read_text(encoding="utf-8")
    assert text.startswith("# Landmarks of the generated office world")  # comments kept
    assert "label: yellow poster" in text and "keyframe: 12" in text
    assert (world / "thumbnails" / "poster.png").is_file()
    browser.wait_for(
        lambda: page.find_elements("css selector", '#landmark-list li[data-name="poster"]'),
        what="the new landmark in the list",
    )


@pytest.mark.usefixtures("poster")
def test_type_a_misspelt_name_fix_it_and_save(page: Any, world: Path) -> None:
    browser.set_program(page, "start at door\ngo to pilar\nstop at poster\n")
    browser.wait_for(lambda: "E201" in page.find_element("id", "diagnostics").text, what="E201")
    assert page.find_elements("css selector", "#backdrop mark.error")
    assert js(page, "return document.body.dataset.errors") == "1"
    page.find_element("css selector", "#diagnostics button.fix").click()
    browser.wait_for(
        lambda: (
            js(page, "return document.body.dataset.errors") == "0"
            and js(page, "return document.body.dataset.path") == "1"
        ),
        what="the fixed program's path",
    )
    assert (
        page.find_element("id", "source")
        .get_attribute("value")
        .startswith("start at door\ngo to pillar\n")
    )
    rows = page.find_elements("css selector", "#statements tbody tr")
    assert len(rows) == 3 and "37 → 5" in rows[1].text
    assert "stop at poster" in page.find_element("id", "legend").text  # the new landmark
    assert page.find_elements("css selector", "#graph svg rect")
    page.find_element("id", "save").click()
    program = world / "mcs1.nav"
    status = page.find_element("id", "status")
    browser.wait_for(lambda: status.text == "saved mcs1.nav", what="the save")
    assert program.read_text(encoding="utf-8") == "start at door\ngo to pillar\nstop at poster\n"
    # Changed on disk behind the page's back: the next save is refused.
    program.write_text("start at door\n", encoding="utf-8")
    page.find_element("id", "source").send_keys("# more\n")
    page.find_element("id", "save").click()
    browser.wait_for(lambda: "not saved" in page.find_element("id", "status").text, what="409")
    assert program.read_text(encoding="utf-8") == "start at door\n"


def test_the_palette_inserts_a_statement_with_a_landmark(page: Any) -> None:
    from selenium.webdriver.common.keys import Keys
    from selenium.webdriver.support.ui import Select

    browser.set_program(page, "start at door")
    commands = Select(page.find_element("id", "palette-command"))
    titles = [o.text for o in commands.options]
    assert titles[:3] == ["start at", "go to", "stop at"] and "loop" in titles
    commands.select_by_visible_text("go to")
    Select(page.find_element("id", "palette-landmark")).select_by_visible_text("exit")
    page.find_element("id", "source").send_keys(Keys.CONTROL, Keys.END)
    page.find_element("id", "palette-insert").click()
    browser.wait_for(
        lambda: (
            page.find_element("id", "source").get_attribute("value") == "start at door\ngo to exit"
        ),
        what="the inserted statement",
    )
    browser.wait_for(lambda: js(page, "return document.body.dataset.path") == "1", what="path")


def test_every_edit_is_measured_to_its_redrawn_path(page: Any) -> None:
    program = "start at door\ngo to pillar\ngo to exit\nstop at corner\n"
    times = browser.edit_timings(page, program, "patrol the office")
    assert len(times) == len("patrol the office")
    assert all(t > 0 for t in times), times


def test_screenshots_show_the_map_and_the_look_around_view(
    page: Any, tmp_path: Path, pytestconfig: pytest.Config
) -> None:
    """The pictures in docs/images come from this page (`benchmarks/bench_studio.py
    --screenshots docs/images` writes them); here they are checked to be real pictures. It
    looks around a keypose first, so that it does not depend on an earlier test having done so
    (alone, or on another xdist worker, the look panel would be empty)."""
    click_node(page, 12)
    browser.wait_for(lambda: look_node(page) == "12", what="keypose 12's panorama")
    map_png = tmp_path / "map.png"
    page.find_element("id", "map-panel").screenshot(str(map_png))
    look_png = tmp_path / "look.png"
    page.find_element("id", "look-panel").screenshot(str(look_png))
    for shot in (map_png, look_png):
        assert shot.read_bytes().startswith(b"\x89PNG") and shot.stat().st_size > 10_000


def click_in_list(page: Any, selector: str) -> None:
    """Clicks an element of the landmark list, which the page draws anew whenever the world or
    the keypose looked at changes (a look-around of an earlier test may still be finishing):
    found again when it was replaced between finding and clicking."""
    from selenium.common.exceptions import StaleElementReferenceException

    for _ in range(20):
        try:
            page.find_element("css selector", selector).click()
            return
        except StaleElementReferenceException:
            continue
    raise AssertionError(f"{selector} was replaced 20 times in a row")


@pytest.mark.usefixtures("poster")
def test_rename_and_delete_a_landmark_from_the_list(page: Any, world: Path) -> None:
    landmarks = world / "landmarks.yaml"
    item = '#landmark-list li[data-name="{}"]'
    click_in_list(page, item.format("poster") + " button.rename")
    alert = page.switch_to.alert
    alert.send_keys("notice")
    alert.accept()
    browser.wait_for(lambda: "  notice:" in landmarks.read_text(encoding="utf-8"), what="rename")
    assert "  poster:" not in landmarks.read_text(encoding="utf-8")  # its thumbnail keeps the name
    browser.wait_for(lambda: page.find_elements("css selector", item.format("notice")))
    click_in_list(page, item.format("notice") + " button.delete")
    page.switch_to.alert.accept()
    browser.wait_for(
        lambda: "  notice:" not in landmarks.read_text(encoding="utf-8"), what="delete"
    )
    assert landmarks.read_text(encoding="utf-8").startswith("# Landmarks of the generated office")
