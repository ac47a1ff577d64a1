"""Diagnostic codes of the panorama and landmark tools (E6xx/W6xx), rig file included."""

from __future__ import annotations

from navlang.diagnostics import CodeDoc

CODES: dict[str, CodeDoc] = {
    "E600": CodeDoc(
        "rig file missing or unreadable",
        "The `rig` named in `world.toml` does not exist, cannot be read, or is not UTF-8 text.",
        'rig = "rig.yaml"   # but there is no rig.yaml beside world.toml',
    ),
    "E601": CodeDoc(
        "invalid rig file",
        "The rig file must be YAML with a non-empty `cameras:` list; each camera has `name`, "
        "`width`, `height` (positive integers), `K: [fx, fy, cx, cy]` with positive focal "
        "lengths, optional `dist: [k1, k2, p1, p2, k3]`, a rotation `R` (3×3, orthonormal, "
        "determinant +1) and `t: [x, y, z]`. Camera 0 is the reference camera (identity `R`, "
        "zero `t`), names are unique file names, and every camera lies inside the stitching "
        "sphere (`sphere_radius`, metres).",
        "cameras:\n  - {name: front, width: 960, height: 600, K: [500, 500, 479.5, 299.5],\n"
        "     R: [[1, 0, 0], [0, 1, 0], [0, 0, 0]], t: [0, 0, 0]}   # singular R",
    ),
    "E602": CodeDoc(
        "keyframe image missing",
        "Every camera of the rig needs its image of the keyframe, "
        "`keyframes/<keyframe>/<camera name>.png` (or `.jpg`); a world with "
        "`keyframes_are_panoramas = true` needs `keyframes/<keyframe>.png` (or `.jpg`).",
        "navlang pano build --keyframe 12 -o pano.png   # keyframes/12/front.png is missing",
    ),
    "E603": CodeDoc(
        "image cannot be read",
        "A keyframe image exists but OpenCV cannot decode it: it is truncated, corrupt, or "
        "not an image.",
        "keyframes/12/front.png holds a few bytes of text",
    ),
    "E604": CodeDoc(
        "image size differs from the rig",
        "A camera image must have the `width` and `height` the rig file gives that camera, "
        "because its intrinsics `K` are in those pixels.",
        "keyframes/12/front.png is 640×480 but the rig says `front` is 960×600",
    ),
    "E605": CodeDoc(
        "world has no rig or keyframes",
        "The panorama tools need `keyframes` in `world.toml`, and `rig` unless "
        "`keyframes_are_panoramas = true`; landmark editing needs `landmarks`.",
        '[world]\nposegraph = "poses.g2o"   # no rig, no keyframes',
    ),
    "E610": CodeDoc(
        "no camera sees the box",
        "The panorama box lies where no camera of the rig looks (black in `navlang pano "
        "build`), so there is no image to crop.",
        "navlang landmark add lamp --keyframe 3 --pano-box 0.2,0.0,0.3,0.05   # the zenith",
    ),
    "E611": CodeDoc(
        "box spans two cameras",
        "A landmark is a box in one camera image, and no single camera sees the whole "
        "panorama box. The box is not split: draw it inside one camera's view (the message "
        "says which cameras see which share of it), or declare two landmarks.",
        "navlang landmark add wall --keyframe 3 --pano-box 0.28,0.4,0.42,0.6",
    ),
    "E612": CodeDoc(
        "box reaches behind the camera",
        "Part of the panorama box lies behind the only camera that sees the rest of it (or "
        "beyond the range of its lens model), so its image box is unbounded. Draw a smaller "
        "box.",
        "# a rig of one forward camera: the box reaches 90° to either side\n"
        "navlang landmark add wall --keyframe 3 --pano-box 0.0,0.4,0.5,0.6",
    ),
    "E613": CodeDoc(
        "landmark already exists",
        "`navlang landmark add` refuses to overwrite an entry of the landmark file; pass "
        "`--replace` to replace it in place.",
        "navlang landmark add door --keyframe 3 --camera 0 --box 10,10,50,80   # door exists",
    ),
    "E614": CodeDoc(
        "landmark file cannot be edited",
        "The landmark file must be YAML whose top level is a `landmarks:` mapping of names to "
        "entries, with no duplicate names, before an entry can be added to it.",
        "landmarks:\n  - door   # a list, not a mapping",
    ),
    "E615": CodeDoc(
        "unknown landmark",
        "The landmark named on the command line is not in the world's landmark file.",
        "navlang landmark show dor -o door.png   # did you mean `door`?",
    ),
    "E616": CodeDoc(
        "landmark has no image region",
        "`navlang landmark show` needs the landmark's `keyframe` and `bbox` (and `camera`, "
        "unless keyframes are panoramas).",
        "landmarks:\n  dock: {node: 4}   # no keyframe, no bbox",
    ),
    "E617": CodeDoc(
        "keyframe is not a pose-graph vertex",
        "`navlang landmark add` puts the landmark at its keyframe's roadmap node, so the "
        "keyframe must be the id of a vertex of the world's pose graph.",
        "navlang landmark add door --keyframe 9999 --camera 0 --box 10,10,50,80",
    ),
    "E620": CodeDoc(
        "node is not a pose-graph vertex",
        "`navlang landmark add NAME --node ID` puts the landmark at roadmap node ID, which must "
        "be the id of a vertex of the world's pose graph. `navlang roadmap --near X,Y` lists "
        "the nodes nearest a place and `navlang render --roadmap-only --ids` draws their ids.",
        "navlang landmark add dock --node 9999   # the pose graph's ids end at 1227",
    ),
    "W620": CodeDoc(
        "label font missing",
        "`navlang landmark show` draws labels with Noto Sans CJK from the package "
        "`noto-cjk-sans-jp-regular` (a dependency of navlang): Latin, Greek, Cyrillic, kana, "
        "Han and Hangul. Without that package it falls back to OpenCV's built-in font, which "
        "draws only Latin letters and shows the others as `?`.",
        "navlang landmark show ロボット -o robot.png   # in an install without the font",
    ),
    "W610": CodeDoc(
        "box clipped to the image",
        "Part of the box lies outside the camera image that sees the rest, and no other "
        "camera sees that part; the landmark's box is clipped to the image.",
        "navlang landmark add shelf --keyframe 3 --camera 0 --box 900,500,100,200",
    ),
    "E630": CodeDoc(
        "landmark not found in that keyframe",
        "`navlang landmark show NAME --seen-from K` highlights the landmark where `navlang "
        "landmark find --save` found it in keyframe K (its `seen_from` list); the list has no "
        "sighting in K. The message lists the keyframes it has.",
        "navlang landmark show door --seen-from 3 -o door.png   # door was not found in 3",
    ),
    "W630": CodeDoc(
        "landmark crop too plain to find",
        "`navlang landmark find` matches local image features (corners and blobs of texture) "
        "of the landmark's crop; a crop with too few of them, such as a blank wall, would be "
        "'found' anywhere or nowhere, so it is not searched. Crop a more detailed part of the "
        "object, or a larger box.",
        "navlang landmark find wall   # its crop is one flat colour",
    ),
    "W631": CodeDoc(
        "landmark seen from keyposes far apart",
        "`navlang landmark find` found the landmark from groups of keyposes more than 10 m "
        "apart with no sighting in between: likely two objects that look alike (two doors of "
        "the same make), and a program that goes to it could go to either. Check the "
        "sightings and crop a part only this object has.",
        "navlang landmark find door   # the same door model on two floors",
    ),
    "W632": CodeDoc(
        "landmark has no crop to find",
        "`navlang landmark find` searches for the landmark's crop (its `keyframe`, `camera` "
        "and `bbox`); an entry with only a `node` has no image to search for.",
        "landmarks:\n  dock: {node: 4}   # navlang landmark find dock",
    ),
}
