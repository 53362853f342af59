#!/usr/bin/env python3
"""Draws docs/contact-lock-12_01.png, a picture in the manner of the paper's Fig. 7 (the left
heel after retargeting beside the original): one clip's left heel under limb-vector and under
contact-lock, height and horizontal speed over time, with the frames the lock touches shaded.

Uses the footfall package (docs/python.md) for the numbers and oiiotool (Debian's
openimageio-tools) to draw, with a DejaVu font (fonts-dejavu-core):

    PYTHONPATH=build/release/python /usr/bin/python3 tools/contact_lock_figure.py \\
        --data ../shared/data -o docs/contact-lock-12_01.png
"""

import argparse
import pathlib
import subprocess

import numpy as np

import footfall

FONT = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
W, H = 1200, 720
LEFT, RIGHT = 90, 30
PANELS = [(100, 340), (410, 660)]  # (top, bottom) of the height and the speed panel


def linear(rgb):
    """sRGB 0-255 to the linear values oiiotool draws (converted back to sRGB on output)."""
    c = np.asarray(rgb, dtype=float) / 255.0
    c = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    return ",".join(f"{v:.5f}" for v in c)


BACKGROUND = linear((250, 250, 247))
GRID = linear((215, 215, 210))
TEXT = linear((30, 30, 30))
SHADE = linear((222, 236, 222))
SOURCE = linear((150, 150, 150))
LIMB = linear((230, 120, 20))
LOCK = linear((30, 90, 200))


def polyline(xs, ys, color):
    points = ",".join(f"{x:.1f},{y:.1f}" for x, y in zip(xs, ys))
    return [f"--line:color={color}", points]


def text(x, y, s, size=16, color=TEXT):
    return [f"--text:x={x}:y={y}:size={size}:color={color}:font={FONT}", s]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--data", required=True, help="the shared data folder (holds cmu-bvh/)")
    ap.add_argument("--clip", default="12_01")
    ap.add_argument("--target", default="paper-table1")
    ap.add_argument("--seconds", type=float, default=4.0, help="how much of the clip to draw")
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args()

    clip = footfall.read(pathlib.Path(a.data) / "cmu-bvh" / f"{a.clip}.bvh")
    limb = footfall.retarget(clip, a.target, method="limb-vector")
    lock = footfall.retarget(clip, a.target, method="contact-lock")
    heel = clip.legs["left"]["ankle"]
    n = min(clip.num_frames, int(round(a.seconds * clip.fps)) + 1)
    t = np.arange(n) / clip.fps
    source = limb.scale * clip.positions[:n, heel]  # the scaled source (about y = 0 and the origin)
    paths = {"source": source, "limb": limb.positions[:n, heel], "lock": lock.positions[:n, heel]}
    height = {k: p[:, 1] for k, p in paths.items()}
    speed = {k: np.r_[0.0, np.hypot(*np.diff(p[:, [0, 2]], axis=0).T) * clip.fps] for k, p in paths.items()}
    leg = [j for j in clip.legs["left"].values() if j >= 0]
    touched = np.any(np.abs(lock.positions[:n, leg] - limb.positions[:n, leg]) > 1e-9, axis=(1, 2))

    def x_of(seconds):
        return LEFT + (W - LEFT - RIGHT) * seconds / t[-1]

    cmd = ["oiiotool", "--create", f"{W}x{H}", "3", f"--fill:color={BACKGROUND}", f"{W}x{H}+0+0"]
    # Frames the lock touches (its phases and blends), shaded in both panels.
    f = 0
    while f < n:
        if not touched[f]:
            f += 1
            continue
        b = f
        while f < n and touched[f]:
            f += 1
        x0, x1 = int(x_of(t[b])), max(int(x_of(t[f - 1])), int(x_of(t[b])) + 1)
        for top, bottom in PANELS:
            cmd += [f"--fill:color={SHADE}", f"{x1 - x0}x{bottom - top}+{x0}+{top}"]
    panels = [
        (PANELS[0], height, 0.0, 0.25, 0.05, "left heel height above the ground, m"),
        (PANELS[1], speed, 0.0, 0.5, 0.1, "left heel horizontal speed, m/s (swing speeds run off the top)"),
    ]
    for (top, bottom), series, lo, hi, step, label in panels:
        def y_of(v, top=top, bottom=bottom, lo=lo, hi=hi):
            return bottom - (bottom - top) * (np.clip(v, lo, hi) - lo) / (hi - lo)

        for v in np.arange(lo, hi + 1e-9, step):
            y = float(y_of(v))
            cmd += polyline([LEFT, W - RIGHT], [y, y], GRID)
            cmd += text(LEFT - 48, int(y) + 5, f"{v:.2f}", 14)
        cmd += text(LEFT, top - 10, label, 16)
        for key, color in (("source", SOURCE), ("limb", LIMB), ("lock", LOCK)):
            cmd += polyline(x_of(t), y_of(series[key]), color)
    for s in np.arange(0.0, t[-1] + 1e-9, 0.5):
        x = x_of(s)
        cmd += polyline([x, x], [PANELS[1][1], PANELS[1][1] + 6], TEXT)
        cmd += text(int(x) - 10, PANELS[1][1] + 24, f"{s:.1f}", 14)
    cmd += text(W // 2 - 30, PANELS[1][1] + 50, "time, s", 16)
    cmd += text(LEFT, 30, f"CMU {a.clip} onto {a.target}: the left heel, limb-vector against contact-lock", 20)
    legend_y = 62
    for i, (name, color) in enumerate(
        (("scaled source", SOURCE), ("limb-vector", LIMB), ("contact-lock", LOCK), ("lock at work", SHADE))
    ):
        x = LEFT + 230 * i
        cmd += [f"--fill:color={color}", f"28x6+{x}+{legend_y - 6}"]
        cmd += text(x + 36, legend_y + 1, name, 15)
    cmd += ["--colorconvert", "linear", "sRGB", "-d", "uint8", "-o", a.output]
    subprocess.run(cmd, check=True)
    slow = speed["source"] < 0.3 * limb.scale  # the contact rule's speed bound, scaled
    print(
        f"{a.output}: {n} frames; over the {int(slow.sum())} frames the scaled source's heel is slower than the "
        f"contact rule's bound, the heel moves at {speed['source'][slow].mean():.3f} m/s (scaled source), "
        f"{speed['limb'][slow].mean():.3f} (limb-vector), {speed['lock'][slow].mean():.3f} (contact-lock)"
    )


if __name__ == "__main__":
    main()
