"""Checks that every SVG and HTML page under a folder is well-formed; prints one line per fault.

An SVG must parse as XML. An HTML page must close every element it opens, in order (void elements
excepted), hold no control characters, and each inline <svg> in it must parse as XML too: a browser
forgives what a figure's reader (an XML tool, a journal's converter) does not.
Usage: wellformed.py FOLDER [MIN_FILES]; exit 1 on a fault or when fewer than MIN_FILES were checked.
"""

import html.parser
import os
import re
import sys
import xml.etree.ElementTree as ET

VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source", "track", "wbr"}
CONTROL = re.compile(r"[\x00-\x08\x0b\x0c\x0e-\x1f\x7f]")
INLINE_SVG = re.compile(r"<svg\b.*?</svg>", re.S)


class Balance(html.parser.HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.open = []
        self.faults = []

    def handle_starttag(self, tag, attrs):
        if tag not in VOID:
            self.open.append((tag, self.getpos()[0]))

    def handle_endtag(self, tag):
        if tag in VOID:
            return
        if not self.open or self.open[-1][0] != tag:
            top = self.open[-1] if self.open else ("nothing", 0)
            self.faults.append(f"line {self.getpos()[0]}: </{tag}> closes <{top[0]}> of line {top[1]}")
            return
        self.open.pop()


def html_faults(text):
    faults = []
    match = CONTROL.search(text)
    if match:
        faults.append(f"a control character {match.group()!r} at offset {match.start()}")
    parser = Balance()
    parser.feed(text)
    parser.close()
    faults += parser.faults
    faults += [f"<{tag}> of line {line} is never closed" for tag, line in parser.open]
    for svg in INLINE_SVG.findall(text):
        try:
            ET.fromstring(svg)
        except ET.ParseError as e:
            faults.append(f"an inline <svg> is not XML: {e}")
    return faults


def main():
    folder, least = sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 1
    checked, bad = 0, 0
    for here, _, names in os.walk(folder):  # links (examples/, build/) are not followed
        for name in sorted(names):
            path = os.path.join(here, name)
            if os.path.islink(path) or not name.endswith((".svg", ".html")):
                continue
            checked += 1
            text = open(path, encoding="utf-8").read()
            if name.endswith(".svg"):
                try:
                    ET.fromstring(text)
                    faults = []
                except ET.ParseError as e:
                    faults = [str(e)]
            else:
                faults = html_faults(text)
            for fault in faults:
                bad += 1
                print(f"{path}: {fault}")
    print(f"{checked} pages checked, {bad} faults")
    return 1 if bad or checked < least else 0


if __name__ == "__main__":
    sys.exit(main())
