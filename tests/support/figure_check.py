"""Checks that every chart under a folder reads: no legend box over a plotted mark, and axes labelled with units.

A chart is an SVG drawn by finforge's plotting layer (src/core/svg_plot.cpp): a plot frame
(<rect fill="none" stroke="#333">), marks (circles, polylines, error bars, bars) and a legend box
(<rect class="legend">). Inline charts in HTML pages are checked too. For each chart:
- no marker, line segment, error bar or bar may touch the legend box (4 px of margin, as the layer places it);
- both axis labels must end in ", <unit>" (or ", <what the categories are in order>"), except the count
  axes "generation" and "evaluation".
Usage: figure_check.py FOLDER [MIN_CHARTS]; prints one line per fault, exit 1 on a fault or when fewer
than MIN_CHARTS charts were checked.
"""

import os
import re
import sys
import xml.etree.ElementTree as ET

NS = "{http://www.w3.org/2000/svg}"
COUNTS = {"generation", "evaluation"}
INLINE_SVG = re.compile(r"<svg\b.*?</svg>", re.S)
MARGIN = 4.0


def f(el, key, default=0.0):
    return float(el.get(key, default))


def segment_hits(box, a, b):
    """Liang-Barsky: whether segment a-b crosses the box (x0, y0, x1, y1)."""
    (ax, ay), (bx, by) = a, b
    dx, dy = bx - ax, by - ay
    t0, t1 = 0.0, 1.0
    for p, q in ((-dx, ax - box[0]), (dx, box[2] - ax), (-dy, ay - box[1]), (dy, box[3] - ay)):
        if p == 0:
            if q < 0:
                return False
            continue
        t = q / p
        if p < 0:
            t0 = max(t0, t)
        else:
            t1 = min(t1, t)
        if t0 > t1:
            return False
    return True


def marks(root):
    """Every plotted mark as ('point', x, y, r), ('segment', a, b) or ('box', x0, y0, x1, y1)."""
    out = []
    for el in root.iter():
        tag = el.tag.replace(NS, "")
        if tag == "circle":
            out.append(("point", f(el, "cx"), f(el, "cy"), f(el, "r")))
        elif tag == "polyline":
            pts = [tuple(map(float, p.split(","))) for p in el.get("points", "").split()]
            out += [("segment", pts[i], pts[i + 1]) for i in range(len(pts) - 1)]
        elif tag == "line" and el.get("stroke") != "#ddd":  # grid lines are not data
            out.append(("segment", (f(el, "x1"), f(el, "y1")), (f(el, "x2"), f(el, "y2"))))
        elif tag == "rect" and el.get("fill-opacity") and el.get("class") != "legend":
            x, y = f(el, "x"), f(el, "y")
            out.append(("box", x, y, x + f(el, "width"), y + f(el, "height")))
    return out


def touches(box, mark):
    x0, y0, x1, y1 = box[0] - MARGIN, box[1] - MARGIN, box[2] + MARGIN, box[3] + MARGIN
    if mark[0] == "point":
        _, x, y, r = mark
        return x0 - r <= x <= x1 + r and y0 - r <= y <= y1 + r
    if mark[0] == "segment":
        return segment_hits((x0, y0, x1, y1), mark[1], mark[2])
    _, a0, b0, a1, b1 = mark
    return a0 <= x1 and a1 >= x0 and b0 <= y1 and b1 >= y0


def axis_labels(root):
    """The x label (the last text centred under the frame) and the y label (the text rotated -90)."""
    frame = next(el for el in root.iter(NS + "rect") if el.get("fill") == "none" and el.get("stroke") == "#333")
    bottom = f(frame, "y") + f(frame, "height")
    x_label = y_label = None
    for el in root.iter(NS + "text"):
        if "rotate(-90)" in el.get("transform", ""):
            y_label = "".join(el.itertext())
        elif el.get("text-anchor") == "middle" and f(el, "y", -1) > bottom + 20:
            x_label = "".join(el.itertext())
    return x_label, y_label


def has_unit(label):
    return label is not None and (label in COUNTS or re.search(r", \S", label) is not None)


def chart_faults(root):
    if not any(el.get("fill") == "none" and el.get("stroke") == "#333" for el in root.iter(NS + "rect")):
        return None  # not a chart (a fin's picture, a tail-beat)
    faults = []
    for legend in (el for el in root.iter(NS + "rect") if el.get("class") == "legend"):
        x, y = f(legend, "x"), f(legend, "y")
        box = (x, y, x + f(legend, "width"), y + f(legend, "height"))
        hit = sum(1 for m in marks(root) if touches(box, m))
        if hit:
            faults.append(f"the legend touches {hit} plotted mark(s)")
    for axis, label in zip(("x", "y"), axis_labels(root)):
        if not has_unit(label):
            faults.append(f"the {axis} axis label {label!r} has no unit (expected 'quantity, unit')")
    return faults


def charts_in(path):
    text = open(path, encoding="utf-8").read()
    if path.endswith(".svg"):
        return [ET.fromstring(text)]
    return [ET.fromstring(s) for s in INLINE_SVG.findall(text)]


def main():
    folder = sys.argv[1]
    minimum = int(sys.argv[2]) if len(sys.argv) > 2 else 1
    checked, faulty = 0, 0
    for top, _, files in sorted(os.walk(folder)):
        for name in sorted(files):
            if not name.endswith((".svg", ".html")):
                continue
            path = os.path.join(top, name)
            for k, root in enumerate(charts_in(path)):
                faults = chart_faults(root)
                if faults is None:
                    continue
                checked += 1
                for fault in faults:
                    faulty += 1
                    print(f"{path}{'' if path.endswith('.svg') else f' (chart {k + 1})'}: {fault}")
    if checked < minimum:
        print(f"{checked} chart(s) checked under {folder}, expected at least {minimum}")
        return 1
    return 1 if faulty else 0


if __name__ == "__main__":
    sys.exit(main())
