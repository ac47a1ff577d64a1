"""Landmark recognition (`navlang landmark find`): precision, recall and time.

    python benchmarks/bench_recognition.py                   # office, garage and the real panorama
    python benchmarks/bench_recognition.py --worlds office --no-real

Sample worlds: every keyframe of the office (45 keyposes) and the garage (181) is rendered
(`navlang world generate KIND DIR --keyframes all`, into --work, reused when already there),
and the ray caster's object-id buffer (navlang.samples.visibility) says which landmark each
camera image shows. `search` runs over the whole world twice: cold (an empty feature cache)
and warm (the cache of the first run); then each landmark alone, warm, for the time per
landmark; then the whole `navlang landmark find --all` command, cold and warm, as a user runs
it (process start-up and world loading included).

Real images: objects cropped from the real equirectangular panorama in
../shared/datasets/panoramas/ are looked for in rectilinear views of it (as `navlang pano
view --pano` makes them) at 12 headings and two fields of view; the truth is the crop's
outline projected into each view.

Scoring, the same for both: a sighting is correct when the image shows the landmark and the
sighting's box overlaps the true box (intersection over union >= 0.3, since a box clipped at
the image border is rougher); precision = correct / sightings; recall = correct sightings /
images where the landmark covers at least 2 % of the image (sightings of smaller views count
for precision only). Targets (issue 16): precision >= 0.95, recall >= 0.8, garage --all
<= 60 s cold and <= 5 s warm.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import time
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np

from navlang.files import write_atomic
from navlang.pano import sphere
from navlang.pano.feature_cache import FeatureCache
from navlang.pano.features import IMAGE_FEATURES, IMAGE_SCALE, describe
from navlang.pano.recognise import find, make_crop
from navlang.pano.search import search
from navlang.pano.view import sample_panorama, view_directions
from navlang.samples.generate import generate
from navlang.samples.visibility import visibility
from navlang.world.ambiguity import overlap
from navlang.world.landmarks import read_landmark_file
from navlang.world.load import load_world_file

ROOT = Path(__file__).resolve().parent.parent
PANORAMA = ROOT.parent / "shared" / "datasets" / "panoramas" / "pannellum" / "examplepano.jpg"
CLI = "import sys; from navlang.cli import main; sys.exit(main(sys.argv[1:]))"
MIN_COVERAGE = 0.02
SAME_BOX = 0.3
VIEW_SIZE = (960, 600)
VIEW_YAWS = tuple(range(0, 360, 30))
VIEW_FOVS = (70.0, 100.0)
# Crops of the real panorama: [u0, v0, u1, v1] boxes along and below the horizon.
REAL_OBJECTS = tuple((i / 10 + 0.02, 0.52, i / 10 + 0.07, 0.6) for i in range(10))


@dataclass
class Score:
    correct: int = 0
    wrong: int = 0
    recalled: int = 0
    visible: int = 0
    seconds: float = 0.0
    wrongs: list[str] = field(default_factory=list)

    def add(self, other: Score) -> None:
        self.correct += other.correct
        self.wrong += other.wrong
        self.recalled += other.recalled
        self.visible += other.visible

    @property
    def precision(self) -> float:
        total = self.correct + self.wrong
        return self.correct / total if total else 1.0

    @property
    def recall(self) -> float:
        return self.recalled / self.visible if self.visible else 1.0


def score(
    found: dict[tuple[int, int], tuple[int, ...]],
    truth: dict[tuple[int, int], tuple[float, tuple[int, ...]]],
) -> Score:
    """`found` and `truth` by (image, camera): the sighting's box; the coverage and box."""
    out = Score()
    for where, box in found.items():
        shown = truth.get(where)
        if shown is not None and overlap(box, shown[1]) >= SAME_BOX:
            out.correct += 1
            out.recalled += shown[0] >= MIN_COVERAGE
        else:
            out.wrong += 1
            out.wrongs.append(f"{where} {box}")
    out.visible = sum(1 for coverage, _ in truth.values() if coverage >= MIN_COVERAGE)
    return out


def sample_world(kind: str, work: Path) -> dict[str, Score]:
    folder = work / kind
    if not (folder / "world.toml").exists():
        start = time.perf_counter()
        for relative, data in generate(kind, keyframes="all").items():
            write_atomic(folder / relative, data)
        print(f"{kind}: rendered every keyframe in {time.perf_counter() - start:.0f} s")
    truth: dict[str, dict[tuple[int, int], tuple[float, tuple[int, ...]]]] = defaultdict(dict)
    for seen in visibility(kind):
        truth[seen.name][(seen.keyframe, seen.camera)] = (seen.coverage, seen.bbox)
    world = load_world_file(folder / "world.toml")
    spans = read_landmark_file(folder / "landmarks.yaml").spans
    names = list(world.landmarks)
    cache_folder = work / f"{kind}-features"
    shutil.rmtree(cache_folder, ignore_errors=True)
    start = time.perf_counter()
    cold = search(world, names, spans, FeatureCache(cache_folder))
    cold_seconds = time.perf_counter() - start
    start = time.perf_counter()
    warm = search(world, names, spans, FeatureCache(cache_folder))
    warm_seconds = time.perf_counter() - start
    assert warm.sightings == cold.sightings, "a warm run must find what the cold run found"
    print(
        f"{kind}: --all over {cold.images} images, cold {cold_seconds:.1f} s, "
        f"warm {warm_seconds:.1f} s"
    )
    scores = {}
    for name in names:
        start = time.perf_counter()
        search(world, [name], spans, FeatureCache(cache_folder))
        seconds = time.perf_counter() - start
        found = {(s.keyframe, s.camera or 0): s.bbox for s in cold.sightings.get(name, [])}
        result = score(found, truth[name])
        result.seconds = seconds
        scores[f"{kind}/{name}"] = result
    scores[f"{kind} --all (cold, warm s)"] = Score(seconds=cold_seconds)
    scores[f"{kind} --all warm"] = Score(seconds=warm_seconds)
    cli_cold, cli_warm = command_seconds(folder, work / f"{kind}-cli-cache")
    print(
        f"{kind}: `navlang landmark find --all` process, cold {cli_cold:.1f} s, "
        f"warm {cli_warm:.1f} s"
    )
    scores[f"{kind} --all, whole command cold"] = Score(seconds=cli_cold)
    scores[f"{kind} --all, whole command warm"] = Score(seconds=cli_warm)
    return scores


def command_seconds(folder: Path, cache: Path) -> tuple[float, float]:
    """Wall time of the whole `navlang landmark find --all` process in `folder`, with an empty
    cache folder and then (the median of three runs) with the one it filled (start-up and
    world loading included). Processes keep bytecode, as an installed navlang has it: this
    machine's PYTHONDONTWRITEBYTECODE would make each compile navlang from source."""
    shutil.rmtree(cache, ignore_errors=True)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env.update(NAVLANG_CACHE_DIR=str(cache), PYTHONPYCACHEPREFIX=str(cache.parent / "pycache"))
    prime = "import navlang.cli.landmark_find, navlang.pano.search"
    subprocess.run([sys.executable, "-c", prime], env=env, check=True)
    times = []
    for _ in range(4):
        start = time.perf_counter()
        done = subprocess.run(
            [sys.executable, "-c", CLI, "landmark", "find", "--all"],
            cwd=folder,
            capture_output=True,
            text=True,
            env=env,
        )
        times.append(time.perf_counter() - start)
        if done.returncode != 0:
            raise SystemExit(f"landmark find --all failed:\n{done.stdout}{done.stderr}")
    return times[0], sorted(times[1:])[1]


def _view_truth(
    box: tuple[float, float, float, float], yaw: float, fov: float
) -> tuple[float, tuple[int, ...]] | None:
    """Coverage and box of a panorama box's outline in a level view (None if not in view)."""
    u0, v0, u1, v1 = box
    edge = np.linspace(0.0, 1.0, 50)
    us = np.concatenate(
        [u0 + (u1 - u0) * edge, np.full(50, u1), u1 - (u1 - u0) * edge, np.full(50, u0)]
    )
    vs = np.concatenate(
        [np.full(50, v0), v0 + (v1 - v0) * edge, np.full(50, v1), v1 - (v1 - v0) * edge]
    )
    directions = sphere.directions(us, vs)
    a = np.radians(yaw)
    turn = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    rays = directions @ turn  # into the view's camera frame (the inverse of the turn)
    if (rays[:, 2] <= 1e-6).any():
        return None
    width, height = VIEW_SIZE
    focal = (width / 2.0) / np.tan(np.radians(fov) / 2.0)
    x = focal * rays[:, 0] / rays[:, 2] + (width - 1) / 2.0
    y = focal * rays[:, 1] / rays[:, 2] + (height - 1) / 2.0
    x0, x1 = max(0.0, x.min() + 0.5), min(float(width), x.max() + 0.5)
    y0, y1 = max(0.0, y.min() + 0.5), min(float(height), y.max() + 0.5)
    if x1 <= x0 or y1 <= y0:
        return None
    coverage = (x1 - x0) * (y1 - y0) / (width * height)
    return coverage, (round(x0), round(y0), round(x1 - x0), round(y1 - y0))


def real_panorama() -> dict[str, Score]:
    panorama = cv2.imread(str(PANORAMA), cv2.IMREAD_COLOR)
    height, width = panorama.shape[:2]
    views = {}
    for yaw in VIEW_YAWS:
        for fov in VIEW_FOVS:
            directions = view_directions(yaw, 0.0, fov, *VIEW_SIZE)
            views[(yaw, int(fov))] = describe(
                sample_panorama(panorama, directions), IMAGE_SCALE, IMAGE_FEATURES
            )
    scores: dict[str, Score] = {}
    for index, box in enumerate(REAL_OBJECTS):
        u0, v0, u1, v1 = box
        x0, x1 = round(u0 * width), round(u1 * width)
        y0, y1 = round(v0 * height), round(v1 * height)
        crop = make_crop(panorama[y0:y1, x0:x1])
        name = f"pannellum/object {index} (u {u0:.2f})"
        if not crop.textured:
            print(f"{name}: too plain to search, skipped")
            continue
        start = time.perf_counter()
        found = {}
        for where, features in views.items():
            match = find(crop, features)
            if match is not None:
                found[where] = match.bbox
        truth = {}
        for yaw, fov in views:
            shown = _view_truth(box, yaw, fov)
            if shown is not None:
                truth[(yaw, fov)] = shown
        result = score(found, truth)
        result.seconds = time.perf_counter() - start
        scores[name] = result
    return scores


def table(scores: dict[str, Score]) -> str:
    lines = [
        "| landmark | sightings | correct | precision | visible (>= 2 %) | found | recall | s |",
        "|---|---|---|---|---|---|---|---|",
    ]
    total = Score()
    for name, s in scores.items():
        if "--all" in name:
            lines.append(f"| {name} | | | | | | | {s.seconds:.1f} |")
            continue
        total.add(s)
        lines.append(
            f"| {name} | {s.correct + s.wrong} | {s.correct} | {s.precision:.2f} | {s.visible} "
            f"| {s.recalled} | {s.recall:.2f} | {s.seconds:.2f} |"
        )
    lines.append(
        f"| **all** | {total.correct + total.wrong} | {total.correct} | "
        f"{total.precision:.2f} | {total.visible} | {total.recalled} | {total.recall:.2f} | |"
    )
    return "\n".join(lines)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--worlds", default="office,garage")
    parser.add_argument("--no-real", action="store_true", help="skip the real panorama")
    parser.add_argument("--work", type=Path, default=Path("/tmp/navlang-bench-recognition"))
    parser.add_argument("--wrong", action="store_true", help="list every wrong sighting")
    args = parser.parse_args()
    scores: dict[str, Score] = {}
    for kind in [k for k in args.worlds.split(",") if k]:
        scores.update(sample_world(kind, args.work))
    synthetic = dict(scores)
    print(table(synthetic))
    if not args.no_real:
        if PANORAMA.exists():
            real = real_panorama()
            print(table(real))
            scores.update(real)
        else:
            print(f"{PANORAMA} is not present: real images skipped")
    if args.wrong:
        for name, s in scores.items():
            for wrong in s.wrongs:
                print(f"wrong: {name} {wrong}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
