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
for precision only). Targets (issue 16): precision >= 0.95, recall >= 0.8 (office and garage
together), garage --all <= 60 s cold and <= 5 s warm; precision and recall are judged
(PASS/FAIL, exit 1 on a FAIL) when both worlds ran, the times when the garage did.

Baselines, measured in the same run on the same images and scored alike: for precision,
recall and the cold time, the plain OpenCV recipe a robotics engineer would write first
(OpenCV's feature-homography tutorial: default SIFT on grey, brute-force k = 2 matching with
the 0.7 ratio, more than 10 good matches, a RANSAC homography; in this process, no cache);
for the warm time, the same `landmark find --all` command cold, whose ratio is the feature
cache's speed-up. Ratios are the baseline's time over navlang's, and navlang's precision or
recall over the baseline's: above 1 is navlang ahead. The times come with their CPU seconds
(a process's pool workers included), which other work on a shared machine moves less.
"""

from __future__ import annotations

import argparse
import resource
import shutil
import subprocess
import sys
import time
from collections import defaultdict
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import cv2
import numpy as np
from timing import cold_env

from navlang.files import write_atomic
from navlang.pano import images as img
from navlang.pano import sphere
from navlang.pano.feature_cache import FeatureCache
from navlang.pano.features import IMAGE_FEATURES, IMAGE_SCALE, describe
from navlang.pano.image_features import pixels
from navlang.pano.keyframe import world_rig
from navlang.pano.recognise import find, make_crop
from navlang.pano.search import landmark_crop, search
from navlang.pano.view import sample_panorama, view_directions
from navlang.samples.generate import generate
from navlang.samples.visibility import visibility
from navlang.world.ambiguity import overlap
from navlang.world.landmarks import read_landmark_file
from navlang.world.load import load_world_file
from navlang.world.model import World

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
# Issue 16's targets: precision and recall over both sample worlds, the garage's whole
# `landmark find --all` command cold and warm (seconds).
TARGETS = {"precision": 0.95, "recall": 0.8, "cold": 60.0, "warm": 5.0}
# The plain recipe (OpenCV's feature-homography tutorial): Lowe's ratio, the good matches a
# sighting needs (more than this many) and RANSAC's reprojection threshold in pixels.
PLAIN_RATIO = 0.7
PLAIN_MIN_MATCHES = 10
PLAIN_REPROJECTION = 5.0

Where = tuple[int, int]
Truth = dict[Where, tuple[float, tuple[int, ...]]]
# A plain description: keypoint positions (n, 2), descriptors (None without keypoints), and
# the image's (width, height).
PlainFeatures = tuple[np.ndarray, Any, tuple[int, int]]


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
    def sightings(self) -> int:
        return self.correct + self.wrong

    @property
    def precision(self) -> float:
        return self.correct / self.sightings if self.sightings else 1.0

    @property
    def recall(self) -> float:
        return self.recalled / self.visible if self.visible else 1.0


@dataclass
class Run:
    """What one sample world (or the real panorama) gave: navlang's and the plain recipe's
    score per landmark, and named times in seconds."""

    navlang: dict[str, Score] = field(default_factory=dict)
    plain: dict[str, Score] = field(default_factory=dict)
    seconds: dict[str, float] = field(default_factory=dict)


def total(scores: Iterable[Score]) -> Score:
    out = Score()
    for s in scores:
        out.add(s)
    return out


def score(found: Mapping[Where, tuple[int, ...]], truth: Truth) -> Score:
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


class Plain:
    """The baseline: OpenCV's feature-homography tutorial as it stands. SIFT with its defaults
    on the grey image, brute-force k = 2 matching with Lowe's ratio, more than
    PLAIN_MIN_MATCHES good matches, and the crop's outline mapped by a RANSAC homography;
    no colour, no crop copies, no second round, no cache, one process."""

    def __init__(self) -> None:
        self.sift = cv2.SIFT.create()
        self.matcher = cv2.BFMatcher(cv2.NORM_L2)

    def describe(self, image: np.ndarray) -> PlainFeatures:
        grey = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
        keypoints, descriptors = self.sift.detectAndCompute(grey, None)
        points = np.array([k.pt for k in keypoints], np.float32).reshape(-1, 2)
        return points, descriptors, (grey.shape[1], grey.shape[0])

    def find(self, crop: PlainFeatures, image: PlainFeatures) -> tuple[int, int, int, int] | None:
        """The crop's box (x, y, w, h) in the image, or None when it is not found."""
        crop_points, crop_descriptors, (w, h) = crop
        points, descriptors, (width, height) = image
        if crop_descriptors is None or descriptors is None or len(descriptors) < 2:
            return None
        good = [
            pair[0]
            for pair in self.matcher.knnMatch(crop_descriptors, descriptors, k=2)
            if len(pair) == 2 and pair[0].distance < PLAIN_RATIO * pair[1].distance
        ]
        if len(good) <= PLAIN_MIN_MATCHES:
            return None
        source = crop_points[[m.queryIdx for m in good]]
        target = points[[m.trainIdx for m in good]]
        homography, _ = cv2.findHomography(source, target, cv2.RANSAC, PLAIN_REPROJECTION)
        if homography is None:
            return None
        corners = np.array([[0, 0], [0, h - 1], [w - 1, h - 1], [w - 1, 0]], np.float32)
        mapped = cv2.perspectiveTransform(corners.reshape(-1, 1, 2), homography).reshape(-1, 2)
        if not np.isfinite(mapped).all():
            return None
        x0, y0 = max(0.0, float(mapped[:, 0].min())), max(0.0, float(mapped[:, 1].min()))
        x1 = min(float(width), float(mapped[:, 0].max()))
        y1 = min(float(height), float(mapped[:, 1].max()))
        if x1 <= x0 or y1 <= y0:
            return None
        return round(x0), round(y0), round(x1 - x0), round(y1 - y0)


def plain_world(
    world: World, names: list[str], truth: dict[str, Truth]
) -> tuple[dict[str, Score], int, float, float]:
    """The plain recipe for each landmark's declared crop in every keyframe camera image:
    the scores, the images searched, the seconds and this process's CPU seconds (all its
    threads; reading the images included, as the search's time includes it)."""
    start, cpu = time.perf_counter(), time.process_time()
    plain = Plain()
    rig = world_rig(world.config)
    folder = world.config.keyframes
    assert folder is not None
    crops = {}
    for name in names:
        declared = landmark_crop(world, rig, world.landmarks[name])
        if declared is not None and declared.size:
            crops[name] = plain.describe(declared)
    found: dict[str, dict[Where, tuple[int, ...]]] = {name: {} for name in names}
    images = 0
    for keyframe in sorted(int(k) for k in world.posegraph.ids):
        for camera, lens in enumerate(rig.cameras):
            if img.find_image(folder / str(keyframe) / lens.name) is None:
                continue
            features = plain.describe(pixels(folder, rig, keyframe, camera))
            images += 1
            for name, crop in crops.items():
                box = plain.find(crop, features)
                if box is not None:
                    found[name][(keyframe, camera)] = box
    seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
    return {name: score(found[name], truth[name]) for name in names}, images, seconds, cpu


def sample_world(kind: str, work: Path) -> Run:
    folder = work / kind
    if not (folder / "world.toml").exists():
        start = time.perf_counter()
        for relative, data in generate(kind, keyframes="all").items():
            write_atomic(folder / relative, data, parents=True)
        print(f"{kind}: rendered every keyframe in {time.perf_counter() - start:.0f} s")
    truth: dict[str, Truth] = defaultdict(dict)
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
    run = Run(seconds={"search cold": cold_seconds, "search warm": warm_seconds})
    for name in names:
        start = time.perf_counter()
        search(world, [name], spans, FeatureCache(cache_folder))
        seconds = time.perf_counter() - start
        found = {(s.keyframe, s.camera or 0): s.bbox for s in cold.sightings.get(name, [])}
        result = score(found, truth[name])
        result.seconds = seconds
        run.navlang[f"{kind}/{name}"] = result
    plain, images, plain_seconds, plain_cpu = plain_world(world, names, truth)
    assert images == cold.images, f"the plain recipe saw {images} images, the search {cold.images}"
    print(
        f"{kind}: the plain OpenCV recipe over {images} images, {plain_seconds:.1f} s "
        f"(cpu {plain_cpu:.1f} s)"
    )
    run.plain = {f"{kind}/{name}": s for name, s in plain.items()}
    run.seconds.update({"plain": plain_seconds, "plain cpu": plain_cpu})
    cli_cold, cli_warm, cpu_cold, cpu_warm = command_seconds(folder, work / f"{kind}-cli-cache")
    print(
        f"{kind}: `navlang landmark find --all` process, cold {cli_cold:.1f} s "
        f"(cpu {cpu_cold:.1f} s), warm {cli_warm:.1f} s (cpu {cpu_warm:.1f} s)"
    )
    run.seconds.update(
        {
            "command cold": cli_cold,
            "command warm": cli_warm,
            "command cold cpu": cpu_cold,
            "command warm cpu": cpu_warm,
        }
    )
    return run


def command_seconds(folder: Path, cache: Path) -> tuple[float, float, float, float]:
    """Wall time of the whole `navlang landmark find --all` process in `folder`, with an empty
    cache folder and then (the median of three runs) with the one it filled (start-up and
    world loading included), and the same two for its CPU time (its pool's workers
    included), which other work on the machine moves less. Processes keep bytecode, as an
    installed navlang has it: this machine's PYTHONDONTWRITEBYTECODE would make each compile
    navlang from source."""
    shutil.rmtree(cache, ignore_errors=True)
    env = cold_env(cache.parent / "pycache", NAVLANG_CACHE_DIR=str(cache))
    prime = "import navlang.cli.landmark_find, navlang.pano.search"
    subprocess.run([sys.executable, "-c", prime], env=env, check=True)
    times, cpus = [], []
    for _ in range(4):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        done = subprocess.run(
            [sys.executable, "-c", CLI, "landmark", "find", "--all"],
            cwd=folder,
            capture_output=True,
            text=True,
            env=env,
        )
        times.append(time.perf_counter() - start)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
        if done.returncode != 0:
            raise SystemExit(f"landmark find --all failed:\n{done.stdout}{done.stderr}")
    return times[0], sorted(times[1:])[1], cpus[0], sorted(cpus[1:])[1]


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


def real_panorama() -> Run:
    """Each crop of the real panorama looked for in the views, by navlang and by the plain
    recipe; the times are each side's whole work (describing the views, then every crop)."""
    panorama = cv2.imread(str(PANORAMA), cv2.IMREAD_COLOR)
    if panorama is None:
        raise SystemExit(f"{PANORAMA} cannot be read")
    height, width = panorama.shape[:2]
    plain = Plain()
    rendered = {}
    for yaw in VIEW_YAWS:
        for fov in VIEW_FOVS:
            directions = view_directions(yaw, 0.0, fov, *VIEW_SIZE)
            rendered[(yaw, int(fov))] = sample_panorama(panorama, directions)
    start = time.perf_counter()
    views = {w: describe(v, IMAGE_SCALE, IMAGE_FEATURES) for w, v in rendered.items()}
    navlang_seconds = time.perf_counter() - start
    start = time.perf_counter()
    plain_views = {where: plain.describe(view) for where, view in rendered.items()}
    plain_seconds = time.perf_counter() - start
    run = Run()
    for index, box in enumerate(REAL_OBJECTS):
        u0, v0, u1, v1 = box
        x0, x1 = round(u0 * width), round(u1 * width)
        y0, y1 = round(v0 * height), round(v1 * height)
        start = time.perf_counter()
        crop = make_crop(panorama[y0:y1, x0:x1])
        name = f"pannellum/object {index} (u {u0:.2f})"
        if not crop.textured:
            print(f"{name}: too plain to search, skipped")
            continue
        found = {}
        for where, features in views.items():
            match = find(crop, features)
            if match is not None:
                found[where] = match.bbox
        seconds = time.perf_counter() - start
        navlang_seconds += seconds
        start = time.perf_counter()
        plain_crop = plain.describe(panorama[y0:y1, x0:x1])
        plain_found = {}
        for where, described in plain_views.items():
            plain_box = plain.find(plain_crop, described)
            if plain_box is not None:
                plain_found[where] = plain_box
        plain_seconds += time.perf_counter() - start
        truth = {}
        for yaw, fov in views:
            shown = _view_truth(box, yaw, fov)
            if shown is not None:
                truth[(yaw, fov)] = shown
        result = score(found, truth)
        result.seconds = seconds
        run.navlang[name] = result
        run.plain[name] = score(plain_found, truth)
    run.seconds = {"navlang": navlang_seconds, "plain": plain_seconds}
    return run


def table(navlang: dict[str, Score], plain: dict[str, Score], seconds: str) -> str:
    """Per landmark: navlang's figures, its time (`seconds` says which), and the plain
    recipe's sightings, precision and recall."""
    lines = [
        "| landmark | sightings | correct | precision | visible (>= 2 %) | found | recall "
        f"| {seconds} | plain: sightings | plain: precision | plain: recall |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, s in navlang.items():
        p = plain[name]
        lines.append(
            f"| {name} | {s.sightings} | {s.correct} | {s.precision:.2f} | {s.visible} "
            f"| {s.recalled} | {s.recall:.2f} | {s.seconds:.2f} "
            f"| {p.sightings} | {p.precision:.2f} | {p.recall:.2f} |"
        )
    s, p = total(navlang.values()), total(plain.values())
    lines.append(
        f"| **all** | {s.sightings} | {s.correct} | {s.precision:.2f} | {s.visible} "
        f"| {s.recalled} | {s.recall:.2f} | | {p.sightings} | {p.precision:.2f} "
        f"| {p.recall:.2f} |"
    )
    return "\n".join(lines)


def verdict(ok: bool, judged: bool) -> str:
    return ("PASS" if ok else "FAIL") if judged else "info"


def ratio(better: float, base: float) -> str:
    return f"{better / base:.2f}x" if base > 0 else "-"


def summary(runs: dict[str, Run]) -> list[str]:
    """The targets and the other times, each beside its baseline from this run. Precision
    and recall are judged only over both sample worlds, the times only on the garage."""
    both = {"office", "garage"} <= runs.keys()
    lines = [
        "| measurement | navlang | baseline (same run) | ratio | target | result |",
        "|---|---|---|---|---|---|",
    ]

    def row(name: str, ours: str, base: str, against: str, target: str, result: str) -> None:
        lines.append(f"| {name} | {ours} | {base} | {against} | {target} | {result} |")

    worlds = [kind for kind in runs if kind != "real panorama"]
    if worlds:
        ours = total(s for kind in worlds for s in runs[kind].navlang.values())
        plain = total(s for kind in worlds for s in runs[kind].plain.values())
        where = " + ".join(worlds)
        for what in ("precision", "recall"):
            value, base = getattr(ours, what), getattr(plain, what)
            ok = value >= TARGETS[what]
            target = f">= {TARGETS[what]}"
            row(
                f"{what}, {where}",
                f"{value:.2f}",
                f"{base:.2f} plain recipe",
                ratio(value, base),
                target,
                verdict(ok, both),
            )
    for kind in worlds:
        t = runs[kind].seconds
        judged = kind == "garage"
        cold, warm = t["command cold"], t["command warm"]
        cold_cpu, warm_cpu, plain_cpu = t["command cold cpu"], t["command warm cpu"], t["plain cpu"]
        row(
            f"{kind} --all, whole command, cold",
            f"{cold:.1f} s (cpu {cold_cpu:.1f} s)",
            f"{t['plain']:.1f} s (cpu {plain_cpu:.1f} s) plain recipe",
            f"{ratio(t['plain'], cold)} (cpu {ratio(plain_cpu, cold_cpu)})",
            f"<= {TARGETS['cold']:.0f} s" if judged else "",
            verdict(cold <= TARGETS["cold"], judged),
        )
        row(
            f"{kind} --all, whole command, warm",
            f"{warm:.1f} s (cpu {warm_cpu:.1f} s)",
            f"{cold:.1f} s (cpu {cold_cpu:.1f} s) same command cold",
            f"{ratio(cold, warm)} (cpu {ratio(cold_cpu, warm_cpu)})",
            f"<= {TARGETS['warm']:.0f} s" if judged else "",
            verdict(warm <= TARGETS["warm"], judged),
        )
        row(
            f"{kind} --all, search in this process, warm",
            f"{t['search warm']:.1f} s",
            f"{t['search cold']:.1f} s same search cold",
            ratio(t["search cold"], t["search warm"]),
            "",
            "info",
        )
    real = runs.get("real panorama")
    if real is not None:
        ours, plain = total(real.navlang.values()), total(real.plain.values())
        for what in ("precision", "recall"):
            value, base = getattr(ours, what), getattr(plain, what)
            row(
                f"{what}, real panorama",
                f"{value:.2f}",
                f"{base:.2f} plain recipe",
                ratio(value, base),
                "",
                "info",
            )
        t = real.seconds
        row(
            f"real panorama, {len(real.navlang)} crops x {len(VIEW_YAWS) * len(VIEW_FOVS)} views",
            f"{t['navlang']:.1f} s",
            f"{t['plain']:.1f} s plain recipe",
            ratio(t["plain"], t["navlang"]),
            "",
            "info",
        )
    return lines


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--worlds", default="office,garage")
    parser.add_argument("--no-real", action="store_true", help="skip the real panorama")
    parser.add_argument("--work", type=Path, default=Path("/tmp/navlang-bench-recognition"))
    parser.add_argument("--wrong", action="store_true", help="list every wrong sighting")
    args = parser.parse_args()
    runs: dict[str, Run] = {}
    for kind in [k for k in args.worlds.split(",") if k]:
        runs[kind] = sample_world(kind, args.work)
    navlang = {name: s for run in runs.values() for name, s in run.navlang.items()}
    plain = {name: s for run in runs.values() for name, s in run.plain.items()}
    print(table(navlang, plain, "s, alone, warm"))
    if not args.no_real:
        if PANORAMA.exists():
            real = real_panorama()
            print(table(real.navlang, real.plain, "s per crop"))
            runs["real panorama"] = real
        else:
            print(f"{PANORAMA} is not present: real images skipped")
    lines = summary(runs)
    print("\n".join(lines))
    if args.wrong:
        for run in runs.values():
            for name, s in run.navlang.items():
                for wrong in s.wrongs:
                    print(f"wrong: {name} {wrong}")
    return 1 if any(line.endswith("| FAIL |") for line in lines) else 0


if __name__ == "__main__":
    sys.exit(main())
