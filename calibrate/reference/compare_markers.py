#!/usr/bin/env python3
"""Per-step marker differences between two phantom measurement files (the phantom CSV format,
docs/formats.md): RMS and max of |A - B| over the markers more than --occlusion-mm (flat-sheet
distance) from the grasp point, as every fit counts them; the rest state over all markers.
Standard library only (the grid-convergence table of docs/calibration.md, "The phantom's grid")."""
import argparse
import csv
import math
import sys


def read(path):
    rows = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(line for line in f if not line.startswith("#")):
            key = ("rest", -1) if row["grasp"] == "rest" else (int(row["grasp"]), int(row["step"]))
            point = None if row["grasp"] == "rest" else (float(row["grasp_x_mm"]), float(row["grasp_y_mm"]))
            disp = None if row["grasp"] == "rest" else math.dist((0, 0, 0), [float(row[c]) for c in ("disp_x_mm", "disp_y_mm", "disp_z_mm")])
            entry = rows.setdefault(key, {"point": point, "disp": disp, "markers": {}})
            entry["markers"][int(row["marker"])] = ((float(row["marker_x_mm"]), float(row["marker_y_mm"])),
                                                    (float(row["x_mm"]), float(row["y_mm"]), float(row["z_mm"])))
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--occlusion-mm", type=float, default=6.0)
    args = ap.parse_args()
    a, b = read(args.a), read(args.b)
    w = csv.writer(sys.stdout, lineterminator="\n")
    w.writerow(["grasp", "grasp_x_mm", "grasp_y_mm", "step", "displacement_mm", "rms_mm", "max_mm"])
    per_grasp = {}
    for key in sorted((k for k in a if k in b), key=lambda k: (k[0] != "rest", k)):
        ea, eb = a[key], b[key]
        sq, worst, n = 0.0, 0.0, 0
        for i, (layout, xa) in ea["markers"].items():
            if i not in eb["markers"]:
                continue
            if ea["point"] is not None and math.dist(layout, ea["point"]) <= args.occlusion_mm:
                continue
            d = math.dist(xa, eb["markers"][i][1])
            sq, worst, n = sq + d * d, max(worst, d), n + 1
        if n == 0:
            continue
        rms = math.sqrt(sq / n)
        if key[0] == "rest":
            w.writerow(["rest", "", "", "", "", f"{rms:.3f}", f"{worst:.3f}"])
            continue
        g = per_grasp.setdefault(key[0], [0.0, 0])
        g[0], g[1] = g[0] + sq, g[1] + n
        w.writerow([key[0], f"{ea['point'][0]:g}", f"{ea['point'][1]:g}", key[1] + 1, f"{ea['disp']:.1f}",
                    f"{rms:.3f}", f"{worst:.3f}"])
    for g, (sq, n) in sorted(per_grasp.items()):
        w.writerow([g, "", "", "all", "", f"{math.sqrt(sq / n):.3f}", ""])


if __name__ == "__main__":
    main()
