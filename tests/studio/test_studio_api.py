"""Every route of the studio's API over the office sample, and the security rules: the token,
the Host header, traversal and symlinks out of the world folder, writes outside it."""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import pytest

from tests.studio.studio_fixtures import Client, office_copy, serving

# --- security ---------------------------------------------------------------------------------


@pytest.mark.parametrize("path", ["/", "/api/session", "/api/map", "/static/main.js"])
def test_every_request_needs_the_token(client: Client, path: str) -> None:
    assert client.request("GET", path, token=None)[0] == 403
    assert client.request("GET", path, token="wrong")[0] == 403
    assert client.request("GET", path)[0] == 200


def test_the_token_may_come_in_the_query_for_images(client: Client) -> None:
    assert client.request("GET", f"/api/map.png?token={client.token}", token=None)[0] == 200
    assert client.request("GET", "/api/map.png?token=nope", token=None)[0] == 403


def test_a_post_without_the_token_writes_nothing(client: Client, world: Path) -> None:
    before = (world / "mcs1.nav").read_bytes()
    status, _ = client.json(
        "POST", "/api/save", {"path": "mcs1.nav", "text": "x", "hash": None}, token=None
    )
    assert status == 403
    assert (world / "mcs1.nav").read_bytes() == before


@pytest.mark.parametrize(
    "host", ["evil.example:80", "evil.example", "localhost.evil.example:{port}", "10.0.0.1:{port}"]
)
def test_a_host_other_than_the_bound_address_is_refused(client: Client, host: str) -> None:
    status, body = client.json(
        "GET", "/api/session", host=host.format(port=client.server.bound_port)
    )
    assert status == 403 and "Host" in body["error"]


def test_a_missing_host_is_refused(client: Client) -> None:
    assert client.request("GET", "/api/session", host=None)[0] == 403


def test_localhost_with_the_port_is_the_loopback_address(client: Client) -> None:
    host = f"localhost:{client.server.bound_port}"
    assert client.request("GET", "/api/session", host=host)[0] == 200


def test_no_cors_headers_and_a_preflight_is_refused(client: Client) -> None:
    status, headers, _ = client.request("GET", "/api/session")
    assert status == 200
    assert not any(name.lower().startswith("access-control") for name in headers)
    status, headers, _ = client.request("OPTIONS", "/api/session")
    assert status == 405
    assert not any(name.lower().startswith("access-control") for name in headers)


@pytest.mark.parametrize(
    "path",
    [
        "/api/file?path=../office/mcs1.nav",
        "/api/file?path=/etc/passwd.nav",
        "/api/file?path=%2e%2e/x.nav",
        "/api/file?path=sub/../../x.nav",
        "/static/../app.py",
        "/static/%2e%2e/app.py",
        "/static/..%2fapp.py",
        "/api/thumbnail/..%2f..%2fworld.toml",
    ],
)
def test_traversal_is_not_found(client: Client, path: str) -> None:
    status, _, body = client.request("GET", path)
    assert status == 404, body


def test_only_nav_programs_are_read(client: Client) -> None:
    status, body = client.json("GET", "/api/file?path=world.toml")
    assert status == 400 and ".nav" in body["error"]


def test_a_symlink_out_of_the_world_folder_is_not_found(
    client: Client, world: Path, tmp_path: Path
) -> None:
    outside = tmp_path / "secret.nav"
    outside.write_text("start at door\n", encoding="utf-8")
    (world / "link.nav").symlink_to(outside)
    (world / "linked").symlink_to(tmp_path, target_is_directory=True)
    try:
        assert client.request("GET", "/api/file?path=link.nav")[0] == 404
        assert client.request("GET", "/api/file?path=linked/secret.nav")[0] == 404
        body = {"path": "link.nav", "text": "stop at door\n", "hash": None}
        assert client.request("POST", "/api/save", body)[0] == 404
        assert outside.read_text(encoding="utf-8") == "start at door\n"
    finally:
        (world / "link.nav").unlink()
        (world / "linked").unlink()


def test_a_thumbnail_folder_linked_out_of_the_world_is_never_written(
    client: Client, world: Path, tmp_path: Path
) -> None:
    (world / "thumbnails").symlink_to(tmp_path, target_is_directory=True)
    try:
        body = {"name": "notice", "keyframe": 12, "box": [0.084, 0.35, 0.157, 0.468]}
        status, reply = client.json("POST", "/api/landmarks", body)
        assert status == 403, reply
        assert list(tmp_path.iterdir()) == []
        assert "notice" not in (world / "landmarks.yaml").read_text(encoding="utf-8")
    finally:
        (world / "thumbnails").unlink()


# --- the page and the world -------------------------------------------------------------------


def test_the_page_carries_the_token_and_static_files_are_served(client: Client) -> None:
    status, headers, body = client.request("GET", "/")
    assert status == 200 and headers["Content-Type"].startswith("text/html")
    assert client.token.encode() in body and b"{{token}}" not in body
    assert "default-src 'self'" in headers["Content-Security-Policy"]
    status, headers, _ = client.request("GET", "/static/studio.css")
    assert status == 200 and headers["Content-Type"].startswith("text/css")
    assert client.request("GET", "/static/nothing.js")[0] == 404
    assert client.request("GET", "/nowhere")[0] == 404


def test_session_lists_programs_and_statements(client: Client) -> None:
    status, body = client.json("GET", "/api/session")
    assert status == 200
    assert body["program"] == "mcs1.nav"
    assert {"mcs1.nav", "mcs2.nav", "patrol.nav"} <= set(body["programs"])
    titles = [s["title"] for s in body["statements"]]
    assert titles[:3] == ["start at", "go to", "stop at"] and "loop" in titles
    assert "avoid_begin" not in titles


def test_map_holds_the_roadmap_landmarks_and_map_image(client: Client) -> None:
    status, body = client.json("GET", "/api/map")
    assert status == 200
    assert len(body["ids"]) == 45 and len(body["nodes"]) == 90
    assert len(body["edges"]) == 2 * len(body["pose_graph"]) > 0
    assert {m["name"] for m in body["landmarks"]} == {"door", "pillar", "sign", "exit", "corner"}
    assert body["keyframes"] == [5, 12, 17, 22, 37]
    assert body["colours"]["segments"][0] == "#0072b2"  # render's first segment colour
    status, headers, png = client.request("GET", "/api/map.png")
    assert status == 200 and png.startswith(b"\x89PNG") and headers["Content-Type"] == "image/png"


def test_a_keyframe_has_neighbours_along_the_roads_and_its_landmarks(client: Client) -> None:
    status, body = client.json("GET", "/api/keyframe/12")
    assert status == 200 and body["images"]
    by_node = {n["node"]: n for n in body["neighbours"]}
    # Keypose 12 lies on the corridor between 5 (behind the robot) and 17 (ahead).
    assert set(by_node) == {5, 17}
    assert abs(by_node[17]["yaw"]) < 20 and abs(abs(by_node[5]["yaw"]) - 180) < 20
    (sign,) = body["landmarks"]
    u0, v0, u1, v1 = sign["box"]
    # docs/panorama.md: the sign is at about 0.084,0.35,0.157,0.468 in keyframe 12's panorama.
    assert sign["name"] == "sign" and abs(u0 - 0.084) < 0.01 and abs(u1 - 0.157) < 0.01
    assert abs(v0 - 0.35) < 0.02 and abs(v1 - 0.468) < 0.02


def test_a_keypose_without_images_still_has_arrows(client: Client) -> None:
    status, body = client.json("GET", "/api/keyframe/14")
    assert status == 200 and not body["images"] and body["landmarks"] == []
    assert {n["node"] for n in body["neighbours"]} == {12, 17}


def test_unknown_keyframes_are_not_found(client: Client) -> None:
    assert client.request("GET", "/api/keyframe/999")[0] == 404
    status, body = client.json("GET", "/api/panorama/14.jpg")
    assert status == 404 and body["diagnostics"][0]["code"] == "E602"


def test_a_panorama_is_built_once_and_served_as_jpeg(client: Client) -> None:
    status, headers, first = client.request("GET", "/api/panorama/12.jpg")
    assert status == 200 and headers["Content-Type"] == "image/jpeg"
    assert first[:2] == b"\xff\xd8"
    assert client.request("GET", "/api/panorama/12.jpg")[2] == first


def test_a_thumbnail_is_a_world_image(client: Client, world: Path) -> None:
    # The shipped landmarks have no thumbnail yet.
    assert client.request("GET", "/api/thumbnail/door")[0] == 404


# --- programs ---------------------------------------------------------------------------------


def test_analyse_gives_the_engines_diagnostics_with_fixes(client: Client) -> None:
    text = "start at door\ngo to pilar\n"
    status, body = client.json(
        "POST", "/api/analyse", {"path": "mcs1.nav", "text": text, "version": 1}
    )
    assert status == 200 and body["path"] is None and body["errors"] == 1
    (d,) = body["diagnostics"]
    assert d["code"] == "E201" and d["here"]
    # Files are named relative to the world's folder.
    assert d["primary"]["file"] == "mcs1.nav" and d["secondary"][0]["file"] == "landmarks.yaml"
    assert d["fixes"] == [
        {
            "title": "change to `pillar`",
            "text": "pillar",
            "range": {"line": 2, "column": 7, "end_line": 2, "end_column": 12},
        }
    ]


def test_analyse_compiles_a_valid_program(client: Client) -> None:
    text = "start at door\ngo to pillar\nloop 2 <\n  go to exit\n  go to sign\n>\n"
    status, body = client.json(
        "POST", "/api/analyse", {"path": "mcs1.nav", "text": text, "version": 2}
    )
    assert status == 200 and body["errors"] == 0
    path = body["path"]
    assert [s["command"] for s in path["segments"]][:2] == ["start at door", "go to pillar"]
    assert path["segments"][1]["from"] == 37 and path["segments"][1]["to"] == 5
    assert len(path["points"]) == len(path["nodes"])
    assert {n["kind"] for n in body["graph"]["nodes"]} >= {"start at", "go to", "loop"}
    assert any(e["condition"] for e in body["graph"]["edges"])


@pytest.mark.parametrize(
    "body",
    [
        {"path": "mcs1.nav", "text": 3, "version": 1},
        {"path": "mcs1.nav", "text": "x"},
        {"path": 5, "text": "x", "version": 1},
        [1, 2],
    ],
)
def test_bad_analyse_requests_are_400(client: Client, body: object) -> None:
    status, reply = client.json("POST", "/api/analyse", body)
    assert status == 400 and "error" in reply


def test_a_body_that_is_not_json_is_400(client: Client) -> None:
    status, _, data = client.request("POST", "/api/analyse", raw=b"{not json")
    assert status == 400 and b"not JSON" in data


def test_a_deeply_nested_body_is_400(client: Client, capfd: pytest.CaptureFixture[str]) -> None:
    depth = 100_000
    status, reply = client.json("POST", "/api/analyse", raw=b"[" * depth + b"]" * depth)
    assert status == 400 and "nested too deeply" in reply["error"]
    assert "Traceback" not in capfd.readouterr().err


def test_save_writes_and_refuses_a_file_changed_on_disk(client: Client, world: Path) -> None:
    status, opened = client.json("GET", "/api/file?path=patrol.nav")
    assert status == 200
    text = opened["text"] + "# saved from the studio\n"
    status, saved = client.json(
        "POST", "/api/save", {"path": "patrol.nav", "text": text, "hash": opened["hash"]}
    )
    assert status == 200
    assert (world / "patrol.nav").read_text(encoding="utf-8") == text
    assert saved["hash"] == hashlib.sha256(text.encode()).hexdigest()
    # Someone else edits the file: the page's hash is stale now.
    (world / "patrol.nav").write_text("stop at door\n", encoding="utf-8")
    status, reply = client.json(
        "POST", "/api/save", {"path": "patrol.nav", "text": "x\n", "hash": saved["hash"]}
    )
    assert status == 409 and "changed on disk" in reply["error"]
    assert (world / "patrol.nav").read_text(encoding="utf-8") == "stop at door\n"


def test_save_creates_a_new_program_but_never_overwrites_one_it_did_not_open(
    client: Client, world: Path
) -> None:
    body = {"path": "tours/tour.nav", "text": "start at door\n", "hash": None}
    assert client.request("POST", "/api/save", body)[0] == 200
    assert (world / "tours" / "tour.nav").read_text(encoding="utf-8") == "start at door\n"
    assert client.request("POST", "/api/save", body)[0] == 409


# --- landmarks --------------------------------------------------------------------------------


def test_a_landmark_is_saved_renamed_and_deleted(client: Client, world: Path) -> None:
    landmarks = world / "landmarks.yaml"
    body = {"name": "notice", "keyframe": 12, "box": [0.084, 0.35, 0.157, 0.468], "label": "n"}
    status, reply = client.json("POST", "/api/landmarks", body)
    assert status == 200, reply
    assert reply["entry"]["camera"] == 5
    text = landmarks.read_text(encoding="utf-8")
    assert text.startswith("# Landmarks of the generated office world")  # comments kept
    assert "  notice:\n" in text and (world / "thumbnails" / "notice.png").is_file()
    # Usable in a program at once: the engine read the landmark file again.
    status, analysis = client.json(
        "POST", "/api/analyse", {"path": "mcs2.nav", "text": "start at notice\n", "version": 1}
    )
    assert analysis["errors"] == 0
    assert client.request("GET", "/api/thumbnail/notice")[0] == 200
    status, reply = client.json("POST", "/api/landmarks", body)
    assert status == 422 and reply["diagnostics"][0]["code"] == "E613"

    renamed = {"name": "notice", "new_name": "poster"}
    assert client.json("POST", "/api/landmarks/rename", renamed)[0] == 200
    text = landmarks.read_text(encoding="utf-8")
    assert "  poster:\n" in text and "notice:" not in text
    status, reply = client.json(
        "POST", "/api/landmarks/rename", {"name": "poster", "new_name": "door"}
    )
    assert status == 422 and reply["diagnostics"][0]["code"] == "E613"

    assert client.json("POST", "/api/landmarks/delete", {"name": "poster"})[0] == 200
    assert "poster" not in landmarks.read_text(encoding="utf-8")
    status, reply = client.json("POST", "/api/landmarks/delete", {"name": "poster"})
    assert status == 422 and reply["diagnostics"][0]["code"] == "E615"


@pytest.mark.parametrize(
    "body",
    [
        {"name": "", "keyframe": 12, "box": [0.1, 0.3, 0.2, 0.4]},
        {"name": "a\nb", "keyframe": 12, "box": [0.1, 0.3, 0.2, 0.4]},
        {"name": "x", "keyframe": "12", "box": [0.1, 0.3, 0.2, 0.4]},
        {"name": "x", "keyframe": 12, "box": [0.1, 0.3, 0.2]},
        {"name": "x", "keyframe": 12, "box": [0.1, 0.5, 0.2, 0.4]},
        {"name": "x", "keyframe": 12, "box": [0.1, 0.3, 0.2, "a"]},
        {"name": "x", "keyframe": 12, "box": [0.1, 0.3, 1.5, 0.4]},
    ],
)
def test_bad_landmark_requests_are_400(client: Client, body: object) -> None:
    status, reply = client.json("POST", "/api/landmarks", body)
    assert status == 400, reply


def test_a_box_no_camera_can_take_is_a_diagnostic(client: Client) -> None:
    body = {"name": "sky", "keyframe": 12, "box": [0.2, 0.0, 0.3, 0.05]}
    status, reply = client.json("POST", "/api/landmarks", body)
    assert status == 422 and reply["diagnostics"][0]["code"] in {"E610", "E611", "E612"}
    body = {"name": "far", "keyframe": 999, "box": [0.1, 0.3, 0.2, 0.4]}
    status, reply = client.json("POST", "/api/landmarks", body)
    assert status == 422 and reply["diagnostics"][0]["code"] == "E617"


def test_wrong_methods_and_huge_bodies(client: Client) -> None:
    assert client.request("GET", "/api/save")[0] == 405
    assert client.request("PUT", "/api/save")[0] == 405
    # Refused from the header alone, before the body is read.
    status, _, _ = client.request("POST", "/api/analyse", raw=b"{}", length=9 * 1024 * 1024)
    assert status == 413


def test_the_server_survives_an_internal_error(client: Client, world: Path) -> None:
    os.chmod(world / "mcs2.nav", 0o000)
    try:
        status, reply = client.json("GET", "/api/file?path=mcs2.nav")
        # root reads anything; anyone else gets a 404, never a traceback.
        assert status in (200, 404) and "Traceback" not in str(reply)
    finally:
        os.chmod(world / "mcs2.nav", 0o644)
    assert client.request("GET", "/api/session")[0] == 200


def test_a_fifo_named_like_a_program_never_hangs_the_server(client: Client, world: Path) -> None:
    fifo = world / "pipe.nav"
    os.mkfifo(fifo)
    try:
        status, reply = client.json("GET", "/api/file?path=pipe.nav")
        assert status == 422 and "not a regular file" in reply["error"]
        body = {"path": "pipe.nav", "text": "start at door\n", "hash": None}
        assert client.request("POST", "/api/save", body)[0] == 422
    finally:
        fifo.unlink()


def test_the_path_carries_the_rings_of_what_it_avoids(client: Client) -> None:
    text = "start at door\ngo to pillar\navoid sign within 2 m\ngo to exit\n"
    status, body = client.json(
        "POST", "/api/analyse", {"path": "mcs2.nav", "text": text, "version": 7}
    )
    assert status == 200 and body["errors"] == 0
    (ring,) = body["path"]["avoided"]
    assert ring["name"] == "sign" and ring["radius"] == 2.0
    assert ring["commands"] == ["3:1 avoid sign within 2 m (next move)"]


def test_a_world_file_changed_on_disk_shows_in_the_next_analysis(
    client: Client, world: Path
) -> None:
    stamp = client.json("GET", "/api/map")[1]["stamp"]
    body = {"path": "mcs2.nav", "text": "start at door\n", "version": 20}
    assert client.json("POST", "/api/analyse", body)[1]["world_stamp"] == stamp
    landmarks = world / "landmarks.yaml"
    text = landmarks.read_text(encoding="utf-8")
    landmarks.write_text(text + "  lobby:\n    node: 3\n", encoding="utf-8")
    try:
        body = {"path": "mcs2.nav", "text": "start at lobby\n", "version": 21}
        status, reply = client.json("POST", "/api/analyse", body)
        assert status == 200 and reply["errors"] == 0 and reply["world_stamp"] != stamp
        assert "lobby" in {m["name"] for m in client.json("GET", "/api/map")[1]["landmarks"]}
    finally:
        landmarks.write_text(text, encoding="utf-8")


def test_a_malformed_request_gets_a_json_refusal(client: Client) -> None:
    import socket

    with socket.create_connection((client.server.bound_host, client.server.bound_port)) as s:
        s.sendall(b"BREW /api/session HTTP/1.1\r\nHost: x\r\n\r\n")
        # The server closes a refused request's connection: read to the end.
        reply = b""
        while chunk := s.recv(4096):
            reply += chunk
    assert reply.split(b"\r\n")[0] == b"HTTP/1.1 405 Method Not Allowed"
    assert b"application/json" in reply and b"BREW" in reply
    assert client.request("GET", "/api/session")[0] == 200


def test_a_broken_world_is_a_422_with_its_diagnostics(tmp_path: Path) -> None:
    broken = office_copy(tmp_path)
    (broken / "posegraph.g2o").write_text("VERTEX_SE2 0 1 2\n", encoding="utf-8")
    with serving(broken, "mcs1.nav") as c:
        status, body = c.json("GET", "/api/map")
        assert status == 422 and body["diagnostics"] and body["diagnostics"][0]["code"]
        status, body = c.json(
            "POST", "/api/analyse", {"path": "mcs1.nav", "text": "", "version": 1}
        )
        assert status == 200 and body["errors"] >= 1 and body["path"] is None
        assert c.request("GET", "/api/session")[0] == 200


def test_landmarks_found_elsewhere_are_highlighted_where_seen(tmp_path: Path) -> None:
    """`seen_from` (written by `landmark find --save`) marks a landmark in other keyframes."""
    copy = office_copy(tmp_path)
    landmarks = copy / "landmarks.yaml"
    text = landmarks.read_text(encoding="utf-8")
    sighting = "    seen_from:\n      - {keyframe: 12, camera: 0, bbox: [300, 200, 200, 150]}\n"
    landmarks.write_text(text + sighting, encoding="utf-8")  # on `corner`, the last entry
    with serving(copy, "mcs1.nav") as c:
        status, body = c.json("GET", "/api/keyframe/12")
        assert status == 200
        seen = {m["name"]: m for m in body["landmarks"]}
        assert set(seen) == {"sign", "corner"}
        u0, v0, u1, v1 = seen["corner"]["box"]
        assert 0.15 < u0 < u1 < 0.35 and 0.3 < v0 < v1 < 0.7  # camera 0 looks at u = 0.25


def test_a_world_whose_keyframes_are_panoramas(tmp_path: Path) -> None:
    """A 360° camera's world: keyframes are `keyframes/<id>.jpg`, boxes are panorama pixels."""
    import shutil

    from navlang.pano.images import encode
    from navlang.pano.keyframe import open_keyframe
    from navlang.world.config import load_config

    copy = office_copy(tmp_path)
    panorama = open_keyframe(load_config(copy / "world.toml"), 12).build(1024)
    shutil.rmtree(copy / "keyframes")
    (copy / "keyframes").mkdir()
    (copy / "keyframes" / "12.jpg").write_bytes(encode(panorama, Path("12.jpg")))
    toml = (copy / "world.toml").read_text(encoding="utf-8")
    toml = toml.replace(
        'keyframes = "keyframes"\n', 'keyframes = "keyframes"\nkeyframes_are_panoramas = true\n'
    )
    (copy / "world.toml").write_text(toml.replace('rig = "rig.yaml"\n', ""), encoding="utf-8")
    (copy / "landmarks.yaml").write_text(
        "landmarks:\n  sign:\n    keyframe: 12\n    bbox: [88, 180, 72, 120]\n", encoding="utf-8"
    )
    with serving(copy, "mcs1.nav") as c:
        status, body = c.json("GET", "/api/map")
        assert status == 200 and body["keyframes"] == [12]
        status, body = c.json("GET", "/api/keyframe/12")
        assert status == 200 and body["images"]
        (sign,) = body["landmarks"]
        assert [round(x, 3) for x in sign["box"]] == [0.086, 0.352, 0.156, 0.586]
        box = {"name": "seam", "keyframe": 12, "box": [0.95, 0.4, 0.05, 0.6]}
        status, reply = c.json("POST", "/api/landmarks", box)
        assert status == 200, reply
        assert reply["entry"]["camera"] is None and reply["entry"]["bbox"][0] == 972


def test_the_engine_keeps_only_the_programs_edited_lately(client: Client) -> None:
    """Programs left are closed, the least recently edited first, so a long session does not
    pile them up (a few stay open: two tabs on two programs each keep theirs)."""
    from navlang.studio.app import KEEP_DOCUMENTS, Studio

    router = client.server.router
    assert isinstance(router, Studio)
    names = ["mcs1.nav", "mcs2.nav", "patrol.nav", "rounds.nav", "scoped.nav", "turns.nav"]
    assert len(names) > KEEP_DOCUMENTS
    for name in [*names, "mcs1.nav"]:
        body = {"path": name, "text": "start at door\n", "version": 1}
        assert client.json("POST", "/api/analyse", body)[0] == 200
    kept = sorted(d.path.name for d in router.engine.documents())
    assert kept == sorted([*names[-(KEEP_DOCUMENTS - 1) :], "mcs1.nav"])


def test_the_studio_has_the_language_servers_quick_fixes(client: Client) -> None:
    """One set of fixes (navlang.workspace.fixes) behind both faces."""
    cases = [
        (
            "start at door\n  right at exit\n",
            "E504",
            "add `go to exit` before it",
            "  go to exit\n",
        ),
        ("start at door\ngo to café\n", "E004", 'quote the name: "café"', '"café"'),
    ]
    for version, (text, code, title, new_text) in enumerate(cases, 10):
        body = {"path": "mcs1.nav", "text": text, "version": version}
        status, reply = client.json("POST", "/api/analyse", body)
        assert status == 200, reply
        [found] = [d for d in reply["diagnostics"] if d["code"] == code]
        assert [(f["title"], f["text"]) for f in found["fixes"]] == [(title, new_text)]
    go_first = {"line": 2, "column": 1, "end_line": 2, "end_column": 1}
    body = {"path": "mcs1.nav", "text": cases[0][0], "version": 20}
    shown = client.json("POST", "/api/analyse", body)[1]["diagnostics"]
    [found] = [d for d in shown if d["code"] == "E504"]
    assert found["fixes"][0]["range"] == go_first  # an insertion before the turn's line
