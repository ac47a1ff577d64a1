"""What an audit of the studio's page found, each driven in headless Chromium as a user would:
edits lost to a program switch, line endings rewritten by a save, a broken keyframe image, fast
clicks on the map, a landmark box carried to another keypose, a world fixed on disk, and the
keyboard. Each test opens the page it needs (one browser for the module)."""

from __future__ import annotations

import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from tests.studio import browser
from tests.studio.browser import click_node, draw_box, js, look_node
from tests.studio.studio_fixtures import OFFICE, Client, office_copy, serving

why = browser.missing()
if why is not None and not browser.in_ci():
    pytest.skip(why, allow_module_level=True)

CRLF = b"start at door\r\ngo to pillar\r\nstop at exit\r\n"
BOM = b"\xef\xbb\xbfstart at door\ngo to exit\n"


@pytest.fixture(scope="module")
def driver(world: Path) -> Iterator[Any]:
    assert why is None, why  # in CI a missing browser fails here instead of skipping
    (world / "crlf.nav").write_bytes(CRLF)
    (world / "bom.nav").write_bytes(BOM)
    with browser.chromium() as d:
        yield d


@pytest.fixture
def page(driver: Any, client: Client, world: Path) -> Any:
    """The office page, freshly loaded on mcs1.nav (mcs1.nav as shipped)."""
    from navlang.studio.server import url

    (world / "mcs1.nav").write_bytes((OFFICE / "mcs1.nav").read_bytes())
    browser.open_page(driver, url(client.server))
    return driver


def alert_text(page: Any, timeout: float = 3.0) -> str | None:
    """The text of the dialog the page opened (left open), or None when it opened none."""
    from selenium.common.exceptions import NoAlertPresentException

    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            text: str = page.switch_to.alert.text
            return text
        except NoAlertPresentException:
            time.sleep(0.05)
    return None


def look_at(page: Any, node: int) -> None:
    click_node(page, node)
    browser.wait_for(lambda: look_node(page) == str(node), what=f"keypose {node}")


def program_name(page: Any) -> str:
    name: str = page.find_element("id", "program-name").text
    return name


def source(page: Any) -> str:
    text: str = page.find_element("id", "source").get_attribute("value")
    return text


# --- edits are not lost -----------------------------------------------------------------------


def test_switching_programs_with_unsaved_edits_asks_first(page: Any) -> None:
    from selenium.webdriver.support.ui import Select

    page.find_element("id", "source").send_keys("# my unsaved edit\n")
    edited = source(page)
    programs = Select(page.find_element("id", "program-select"))
    programs.select_by_visible_text("mcs2.nav")
    assert alert_text(page) is not None, "the edits were dropped without a question"
    page.switch_to.alert.dismiss()
    assert program_name(page) == "mcs1.nav" and source(page) == edited
    assert programs.first_selected_option.text == "mcs1.nav"
    # Reload asks too.
    page.find_element("id", "reload").click()
    assert alert_text(page) is not None
    page.switch_to.alert.dismiss()
    assert source(page) == edited
    # Leaving the page is held while there are edits (the browser asks).
    leave = """const e = new Event('beforeunload', {cancelable: true});
               dispatchEvent(e); return e.defaultPrevented"""
    assert js(page, leave) is True
    # Once saved, nothing is lost: switching goes ahead without a question.
    page.find_element("id", "save").click()
    browser.wait_for(lambda: page.find_element("id", "status").text == "saved mcs1.nav")
    assert js(page, leave) is False
    programs.select_by_visible_text("mcs2.nav")
    assert alert_text(page, 0.5) is None
    browser.wait_for(lambda: program_name(page) == "mcs2.nav", what="mcs2.nav")


def test_a_crlf_program_keeps_its_line_endings(page: Any, world: Path) -> None:
    from selenium.webdriver.common.keys import Keys
    from selenium.webdriver.support.ui import Select

    Select(page.find_element("id", "program-select")).select_by_visible_text("crlf.nav")
    browser.wait_for(lambda: program_name(page) == "crlf.nav" and "pillar" in source(page))
    status = page.find_element("id", "status")
    page.find_element("id", "save").click()
    browser.wait_for(lambda: status.text == "saved crlf.nav", what="the save")
    assert (world / "crlf.nav").read_bytes() == CRLF  # saved as read: nothing changed
    editor = page.find_element("id", "source")
    editor.send_keys(Keys.CONTROL, Keys.END)
    editor.send_keys("# one more\n")
    js(page, "document.getElementById('status').textContent = ''")
    page.find_element("id", "save").click()
    browser.wait_for(lambda: status.text == "saved crlf.nav", what="the second save")
    assert (world / "crlf.nav").read_bytes() == CRLF + b"# one more\r\n"


def test_a_program_with_a_byte_order_mark_keeps_it(page: Any, world: Path) -> None:
    from selenium.webdriver.support.ui import Select

    Select(page.find_element("id", "program-select")).select_by_visible_text("bom.nav")
    browser.wait_for(lambda: program_name(page) == "bom.nav" and "exit" in source(page))
    assert source(page).startswith("start at door")  # the mark is not shown
    page.find_element("id", "save").click()
    status = page.find_element("id", "status")
    browser.wait_for(lambda: status.text == "saved bom.nav", what="the save")
    assert (world / "bom.nav").read_bytes() == BOM


def test_a_program_that_cannot_be_opened_leaves_the_one_shown(page: Any, world: Path) -> None:
    from selenium.webdriver.support.ui import Select

    (world / "latin1.nav").write_bytes(b"start at caf\xe9\n")
    try:
        programs = Select(page.find_element("id", "program-select"))
        js(
            page,
            "const o = document.createElement('option'); o.value = o.textContent = "
            "'latin1.nav'; document.getElementById('program-select').appendChild(o)",
        )
        programs.select_by_visible_text("latin1.nav")
        status = page.find_element("id", "status")
        browser.wait_for(lambda: "not UTF-8" in status.text, what="the refusal")
        assert program_name(page) == "mcs1.nav"
        assert programs.first_selected_option.text == "mcs1.nav"
        assert "Paper MCS #1" in source(page)
    finally:
        (world / "latin1.nav").unlink()


# --- looking around ---------------------------------------------------------------------------


def test_a_broken_keyframe_image_says_what_is_wrong(driver: Any, tmp_path: Path) -> None:
    from navlang.studio.server import url

    copy = office_copy(tmp_path)
    (copy / "keyframes" / "12" / "cam0.jpg").write_bytes(b"not a picture")
    with serving(copy, "mcs1.nav") as c:
        browser.open_page(driver, url(c.server))
        look_at(driver, 5)
        click_node(driver, 12)
        message = driver.find_element("id", "look-message")
        browser.wait_for(message.is_displayed, what="the look panel's message")
        assert "E603" in message.text and "cam0.jpg" in message.text
        assert look_node(driver) == "12"
        assert driver.find_element("id", "look-title").text == "keypose 12"
        # Not keypose 5's panorama under keypose 12's name: the view is empty.
        centre = js(
            driver,
            """const c = document.getElementById('look-view'), d = c.getContext('2d');
               return Array.from(d.getImageData(c.width / 2, c.height / 2, 1, 1).data)""",
        )
        assert centre == [34, 34, 34, 255]
        # The roads still lead on.
        arrows = driver.find_elements("css selector", "#look-arrows button")
        assert {b.get_attribute("data-node") for b in arrows} == {"5", "17"}


def test_fast_clicks_show_the_keypose_clicked_last(page: Any) -> None:
    look_at(page, 5)  # its panorama is built and kept; keypose 22's is not yet
    click_node(page, 22)
    click_node(page, 5)
    finished = """return performance.getEntriesByType('resource')
                    .some(e => e.name.includes('/api/panorama/22') && e.responseEnd > 0)"""
    browser.wait_for(lambda: js(page, finished), what="keypose 22's panorama")
    time.sleep(1.0)  # its decoding and drawing
    assert page.find_element("id", "look-title").text == "keypose 5"
    assert look_node(page) == "5"
    arrows = {
        b.get_attribute("data-node")
        for b in page.find_elements("css selector", "#look-arrows button")
    }
    assert arrows == {"12", "37"}
    shown = js(page, "return document.getElementById('look-view').toDataURL()")
    js(page, "document.getElementById('look-stack').dataset.node = ''")
    look_at(page, 5)
    time.sleep(0.3)
    assert js(page, "return document.getElementById('look-view').toDataURL()") == shown


def test_a_box_drawn_at_one_keypose_is_not_saved_at_another(page: Any, world: Path) -> None:
    before = (world / "landmarks.yaml").read_bytes()
    look_at(page, 12)
    draw_box(page)
    page.find_element("id", "crop-name").send_keys("poster")
    page.find_element("css selector", '#look-arrows button[data-node="17"]').click()
    browser.wait_for(lambda: look_node(page) == "17", what="keypose 17")
    form = page.find_element("id", "crop-form")
    assert not form.is_displayed(), "keypose 12's box is still offered for keypose 17"
    assert page.find_element("id", "crop-mode").get_attribute("aria-pressed") == "false"
    assert (world / "landmarks.yaml").read_bytes() == before


# --- a broken world ---------------------------------------------------------------------------


def test_a_world_fixed_on_disk_is_drawn_at_the_next_edit(driver: Any, tmp_path: Path) -> None:
    from navlang.studio.server import url

    copy = office_copy(tmp_path)
    landmarks = copy / "landmarks.yaml"
    good = landmarks.read_text(encoding="utf-8")
    landmarks.write_text(good + "  broken: [\n", encoding="utf-8")
    with serving(copy, "mcs1.nav") as c:
        driver.get(url(c.server))
        diagnostics = driver.find_element("id", "diagnostics")
        browser.wait_for(lambda: "E330" in diagnostics.text, what="the world's diagnostic")
        assert driver.find_elements("css selector", "#landmark-list li") == []
        landmarks.write_text(good, encoding="utf-8")
        driver.find_element("id", "source").send_keys("# the world is fixed\n")
        browser.wait_for(
            lambda: len(driver.find_elements("css selector", "#landmark-list li")) == 5,
            what="the landmarks of the fixed world",
        )
        assert js(driver, "return Studio.map.keyframes()") == [5, 12, 17, 22, 37]
        assert "E330" not in diagnostics.text
        assert driver.find_element("id", "status").text == ""


def test_a_world_mended_while_its_first_map_was_on_its_way(driver: Any, tmp_path: Path) -> None:
    """The first map's refusal arrives after analyses that saw the mended files: the page tries
    again instead of showing the stale diagnostic and waiting for another keystroke."""
    import threading

    from navlang.studio.app import Studio
    from navlang.studio.http import ApiError, Request, Response
    from navlang.studio.server import url

    copy = office_copy(tmp_path)
    landmarks = copy / "landmarks.yaml"
    good = landmarks.read_text(encoding="utf-8")
    landmarks.write_text(good + "  broken: [\n", encoding="utf-8")
    gate = threading.Event()
    with serving(copy, "mcs1.nav") as c:
        router = c.server.router
        assert isinstance(router, Studio)
        first = router.map

        def late_map(request: Request) -> Response:
            try:
                return first(request)
            except ApiError:
                if not gate.is_set():
                    gate.wait(30)  # refused now, answered after the files are mended
                raise

        router.routes = [
            (m, pattern, late_map if handler == first else handler)
            for m, pattern, handler in router.routes
        ]
        driver.get(url(c.server))
        diagnostics = driver.find_element("id", "diagnostics")
        browser.wait_for(lambda: "E330" in diagnostics.text, what="the program's analysis")
        landmarks.write_text(good, encoding="utf-8")
        driver.find_element("id", "source").send_keys("# mended\n")
        browser.wait_for(lambda: "E330" not in diagnostics.text, what="the mended analysis")
        gate.set()
        browser.wait_for(
            lambda: len(driver.find_elements("css selector", "#landmark-list li")) == 5,
            what="the landmarks of the mended world",
        )
        assert "E330" not in diagnostics.text
        browser.wait_for(lambda: driver.find_element("id", "status").text == "", what="status")


# --- the keyboard -----------------------------------------------------------------------------


def test_the_editor_lets_the_keyboard_out(page: Any) -> None:
    from selenium.webdriver.common.keys import Keys

    editor = page.find_element("id", "source")
    browser.set_program(page, "start at door")
    editor.send_keys(Keys.TAB)
    assert js(page, "return document.activeElement.id") == "source"
    assert source(page) == "start at door    "  # Tab indents
    editor.send_keys(Keys.ESCAPE, Keys.TAB)
    assert js(page, "return document.activeElement.id") != "source"  # Escape, Tab: leave
    assert source(page) == "start at door    "


def test_ctrl_s_saves_with_caps_lock_on(page: Any) -> None:
    status = page.find_element("id", "status")
    caps = """const e = new KeyboardEvent('keydown', {key: 'S', code: 'KeyS', ctrlKey: true,
                                                 cancelable: true, bubbles: true});
              document.getElementById('source').dispatchEvent(e); return e.defaultPrevented"""
    assert js(page, caps) is True  # not the browser's "save page as"
    browser.wait_for(lambda: status.text == "saved mcs1.nav", what="the save")


def test_look_around_from_the_keyboard(page: Any) -> None:
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.keys import Keys

    # A landmark's Look button opens the keypose it was cropped from.
    look = page.find_element("css selector", '#landmark-list li[data-name="sign"] button.look')
    js(page, "arguments[0].focus()", look)
    ActionChains(page).send_keys(Keys.ENTER).perform()
    browser.wait_for(lambda: look_node(page) == "12", what="keypose 12 from the keyboard")
    stack = page.find_element("id", "look-stack")
    assert stack.get_attribute("tabindex") == "0"
    js(page, "arguments[0].focus(); Studio.look.view.yaw = 0; Studio.look.view.pitch = 0", stack)
    fov = js(page, "return Studio.look.view.fov")
    ActionChains(page).send_keys(Keys.ARROW_RIGHT, Keys.ARROW_UP, "+").perform()
    browser.wait_for(lambda: js(page, "return Studio.look.view.yaw") > 0, what="turning right")
    assert js(page, "return Studio.look.view.pitch") > 0
    assert js(page, "return Studio.look.view.fov") < fov
    ActionChains(page).send_keys(Keys.ARROW_LEFT, Keys.ARROW_LEFT, Keys.ARROW_DOWN, "-").perform()
    browser.wait_for(lambda: js(page, "return Studio.look.view.yaw") < 0, what="turning left")
    # Escape leaves drawing a box and drops the box drawn.
    draw_box(page)
    ActionChains(page).send_keys(Keys.ESCAPE).perform()
    browser.wait_for(
        lambda: not page.find_element("id", "crop-form").is_displayed(), what="the form closed"
    )
    assert page.find_element("id", "crop-mode").get_attribute("aria-pressed") == "false"
