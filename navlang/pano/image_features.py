"""The features of every keyframe image a search looks at, in order: from the feature cache,
else described, by a pool of processes when many are missing.

A cold search of a large world is nearly all SIFT, which OpenCV runs on one core for most of
its work; the images are independent, so one process per core (each with one OpenCV thread)
describes them side by side. Results come back in image order through a window of a few
images per process, so the search's output and its memory do not depend on the pool: features
are matched and dropped as they arrive. The pool is started with `spawn` (no fork of a process
that holds OpenCV's threads) and only when enough images are missing to repay its start-up;
as with any `spawn` pool, a script that calls the search keeps its own work under
`if __name__ == "__main__":` (a worker that cannot start leaves its images to this process).
"""

from __future__ import annotations

import os
from collections import deque
from collections.abc import Iterable, Iterator
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, replace
from multiprocessing import get_context
from pathlib import Path

import cv2
import numpy as np

from navlang.diagnostics import DiagnosticError
from navlang.pano import images as img
from navlang.pano.feature_cache import FeatureCache
from navlang.pano.features import IMAGE_FEATURES, IMAGE_SCALE, Features, describe
from navlang.world.files import IMAGE_LIMIT, read_bytes
from navlang.world.model import Rig

# Fewer missing images than this are described in this process: a pool's start-up (a fresh
# interpreter importing OpenCV per worker) costs about as much as describing a dozen.
POOL_FROM = 32
# Images in flight per worker: enough to keep every worker busy while this process matches.
WINDOW_PER_WORKER = 4


@dataclass(frozen=True)
class KeyframeImage:
    keyframe: int
    camera: int | None  # None in a panorama world
    path: Path


def pixels(folder: Path, rig: Rig | None, keyframe: int, camera: int | None) -> np.ndarray:
    """One keyframe image, checked as the panorama tools check it (DiagnosticError)."""
    if rig is None or camera is None:
        return img.panorama_image(folder, keyframe)
    one = Rig(rig.source, (rig.cameras[camera],), rig.sphere_radius)
    return img.camera_images(folder, one, keyframe)[0]


def _describe(folder: Path, rig: Rig | None, image: KeyframeImage) -> Features:
    return describe(pixels(folder, rig, image.keyframe, image.camera), IMAGE_SCALE, IMAGE_FEATURES)


def _describe_for_pool(folder: Path, rig: Rig | None, image: KeyframeImage) -> Features:
    """`_describe` with the descriptors as bytes for the trip back (whole numbers 0 … 255,
    see feature_cache): a quarter of the pickled size, which is most of a cold search's
    traffic between processes."""
    features = _describe(folder, rig, image)
    return replace(features, descriptors=features.descriptors.astype(np.uint8))


def _one_thread() -> None:
    cv2.setNumThreads(1)  # the pool is the parallelism: one thread per worker process


def _workers() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


Outcome = Features | DiagnosticError


def features_in_order(
    folder: Path, rig: Rig | None, images: Iterable[KeyframeImage], cache: FeatureCache | None
) -> Iterator[tuple[KeyframeImage, Outcome]]:
    """(image, its features or the DiagnosticError saying why it cannot be read) for each
    image, in the order given; described features are saved to `cache`."""
    todo = list(images)
    workers = _workers()
    pool: ProcessPoolExecutor | None = None
    threads = cv2.getNumThreads()
    pending: deque[tuple[KeyframeImage, str | None, Outcome | Future[Features] | None]] = deque()
    try:
        for index, image in enumerate(todo):
            key, found = _cached(image, cache)
            job: Outcome | Future[Features] | None = found
            if found is None and workers > 1 and len(todo) - index >= POOL_FROM and pool is None:
                pool = ProcessPoolExecutor(workers, get_context("spawn"), _one_thread)
                # The workers have every core; OpenCV's threads here would only contend.
                cv2.setNumThreads(1)
            if found is None and pool is not None:
                try:
                    job = pool.submit(_describe_for_pool, folder, rig, image)
                except BrokenProcessPool:
                    workers = 1  # the rest here, and no new pool
            pending.append((image, key, job))
            while pending and (
                len(pending) > workers * WINDOW_PER_WORKER or not isinstance(pending[0][2], Future)
            ):
                yield _finish(folder, rig, cache, *pending.popleft())
        while pending:
            yield _finish(folder, rig, cache, *pending.popleft())
    finally:
        if pool is not None:
            pool.shutdown(cancel_futures=True)
            cv2.setNumThreads(threads)


def _cached(image: KeyframeImage, cache: FeatureCache | None) -> tuple[str | None, Outcome | None]:
    if cache is None:
        return None, None
    try:
        key = cache.key(read_bytes(image.path, img.shown(image.path), IMAGE_LIMIT))
    except DiagnosticError as exc:
        return None, exc
    return key, cache.load(key)


def _finish(
    folder: Path,
    rig: Rig | None,
    cache: FeatureCache | None,
    image: KeyframeImage,
    key: str | None,
    job: Outcome | Future[Features] | None,
) -> tuple[KeyframeImage, Outcome]:
    if job is not None and not isinstance(job, Future):
        return image, job
    try:
        try:
            if job is None:
                features = _describe(folder, rig, image)
            else:
                packed = job.result()
                features = replace(packed, descriptors=packed.descriptors.astype(np.float32))
        except BrokenProcessPool:
            # A worker died (killed, out of memory, or a script without a `__main__` guard
            # that `spawn` cannot import): the same features are computed here, only slower.
            features = _describe(folder, rig, image)
    except DiagnosticError as exc:
        return image, exc
    if cache is not None and key is not None:
        cache.save(key, features)
    return image, features
