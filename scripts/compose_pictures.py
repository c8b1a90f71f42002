#!/usr/bin/env python3
"""Composes the README's side-by-side close-up from two skinrender renders, and measures how
they differ at the key light's shadow edges.

  compose_pictures.py side-by-side LEFT.png RIGHT.png OUT.png --crop X0,Y0,X1,Y1
      --left-label TEXT --right-label TEXT --caption TEXT [--caption TEXT ...]
  compose_pictures.py penumbra PLAIN.png TEXTURE_SPACE.png --crop X0,Y0,X1,Y1

The crop is in pixels of the renders (both must be the same size). The panels keep the
renders' pixels one to one (no resampling), so what the picture shows is what skinrender wrote.
Only python3 + matplotlib + numpy (Debian: python3-matplotlib, python3-numpy).
"""

import argparse
import sys

import matplotlib

matplotlib.use("Agg")  # headless: no display on the build machines
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

LABEL_STRIP_PX = 34
CAPTION_LINE_PX = 22
GAP_PX = 8
BACKGROUND = "#1c1c20"


def fail(message):
    print(f"compose_pictures: {message}", file=sys.stderr)
    sys.exit(2)


def read_rgb(path):
    try:
        image = mpimg.imread(path)
    except (OSError, ValueError) as e:
        fail(f"{path}: cannot read ({e})")
    if image.dtype != np.float32 or image.ndim != 3:
        fail(f"{path}: not an 8-bit RGB(A) PNG")
    return image[:, :, :3]  # PNG read as 0..1 floats; alpha is always 1 in skinrender's output


def parse_crop(text, shape):
    try:
        x0, y0, x1, y1 = (int(v) for v in text.split(","))
    except ValueError:
        fail(f"--crop {text}: needs X0,Y0,X1,Y1 in pixels")
    height, width = shape[:2]
    if not (0 <= x0 < x1 <= width and 0 <= y0 < y1 <= height):
        fail(f"--crop {text}: outside the {width}x{height} render")
    return x0, y0, x1, y1


def read_pair(first_path, second_path, crop_text):
    first, second = read_rgb(first_path), read_rgb(second_path)
    if first.shape != second.shape:
        fail(f"{first_path} is {first.shape[1]}x{first.shape[0]} but {second_path} is "
             f"{second.shape[1]}x{second.shape[0]}: render both at the same --size")
    x0, y0, x1, y1 = parse_crop(crop_text, first.shape)
    return first[y0:y1, x0:x1], second[y0:y1, x0:x1]


def side_by_side(args):
    left, right = read_pair(args.left, args.right, args.crop)
    panel_h, panel_w = left.shape[:2]
    width_px = 2 * panel_w + GAP_PX
    caption_px = CAPTION_LINE_PX * len(args.caption) + 10
    height_px = LABEL_STRIP_PX + panel_h + caption_px
    dpi = 100
    figure = plt.figure(figsize=(width_px / dpi, height_px / dpi), dpi=dpi, facecolor=BACKGROUND)

    def axes_at(x_px, y_from_top_px, w_px, h_px):
        bottom = 1 - (y_from_top_px + h_px) / height_px
        axes = figure.add_axes([x_px / width_px, bottom, w_px / width_px, h_px / height_px])
        axes.set_axis_off()
        return axes

    for x_px, panel, label in ((0, left, args.left_label),
                               (panel_w + GAP_PX, right, args.right_label)):
        axes_at(x_px, LABEL_STRIP_PX, panel_w, panel_h).imshow(panel, interpolation="nearest")
        figure.text((x_px + panel_w / 2) / width_px, 1 - (LABEL_STRIP_PX / 2) / height_px,
                    label, color="white", fontsize=15, ha="center", va="center")
    for line_index, line in enumerate(args.caption):
        y_px = LABEL_STRIP_PX + panel_h + 6 + CAPTION_LINE_PX * (line_index + 0.5)
        figure.text(0.5, 1 - y_px / height_px, line, color="#d0d0d0", fontsize=11,
                    ha="center", va="center")
    figure.savefig(args.out, dpi=dpi, facecolor=BACKGROUND)
    print(f"compose_pictures: wrote {args.out} ({width_px}x{height_px})", file=sys.stderr)


def dilate(mask, radius_px):
    grown = mask.copy()
    for dy in range(-radius_px, radius_px + 1):
        for dx in range(-radius_px, radius_px + 1):
            grown |= np.roll(np.roll(mask, dy, axis=0), dx, axis=1)
    return grown


def penumbra(args):
    """Plain's shadow is a hard step; texture-space blurs the light map, so light (more of it in
    red, whose profile reaches furthest) bleeds across. Measures both in a band either side of
    plain's shadow edges: texels plain leaves dark next to texels it lights."""
    plain, texture_space = read_pair(args.plain, args.texture_space, args.crop)
    luminance = plain @ np.array([0.2126, 0.7152, 0.0722])
    skin = plain.max(axis=2) > 0.2  # the background and the darkest creases are left out
    if skin.sum() < 100:
        fail(f"penumbra: --crop {args.crop} holds almost no skin (only background)")
    lit = (luminance > np.percentile(luminance[skin], 60)) & skin
    dark = (luminance < 0.55 * np.median(luminance[lit])) & skin
    band = dilate(lit, args.band_px) & dilate(dark, args.band_px) & skin
    if band.sum() < 100:
        fail(f"penumbra: only {band.sum()} pixels at plain's shadow edges in --crop {args.crop}: "
             "aim the light so the crop has a shadow edge")
    difference = (texture_space - plain) * 255  # in 8-bit sRGB steps

    def mean_rgb(mask):
        return difference[mask].mean(axis=0)

    # The two sides of the edge move opposite ways (light leaves the lit side and enters the
    # shadow), so they are reported apart: averaged together they would cancel.
    for side, mask in (("shadow side", band & dark), ("lit side", band & lit)):
        red, green, blue = mean_rgb(mask)
        print(f"penumbra {side}: {mask.sum()} px within {args.band_px} px of plain's shadow "
              f"edge; texture-space - plain, mean 8-bit sRGB: R {red:+.1f} G {green:+.1f} "
              f"B {blue:+.1f} (R-G {red - green:+.1f})")
    print(f"penumbra: mean |texture-space - plain| {np.abs(difference[band]).mean():.1f} at the "
          f"edges, {np.abs(difference[skin]).mean():.1f} over the whole crop (8-bit sRGB)")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    compose = commands.add_parser("side-by-side", help="two crops side by side, labelled")
    compose.add_argument("left")
    compose.add_argument("right")
    compose.add_argument("out")
    compose.add_argument("--crop", required=True)
    compose.add_argument("--left-label", required=True)
    compose.add_argument("--right-label", required=True)
    compose.add_argument("--caption", action="append", default=[])
    measure = commands.add_parser("penumbra", help="texture-space minus plain at shadow edges")
    measure.add_argument("plain")
    measure.add_argument("texture_space")
    measure.add_argument("--crop", required=True)
    measure.add_argument("--band-px", type=int, default=6)
    args = parser.parse_args()
    if args.command == "side-by-side":
        side_by_side(args)
    else:
        penumbra(args)


if __name__ == "__main__":
    main()
