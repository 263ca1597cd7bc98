#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
# Checks an `mpgc report` page as a user sees it (tests/cli/), from the measurements that
# report_geometry.js wrote into the DOM Chromium dumped (at a 1280 px wide window):
# - the summary is above the fold: its box ends within FOLD px (default 900) of the top;
# - the table of contents links every section of the page, and nothing else;
# - every figure's text is at least MIN_PX (default 10) CSS px high as laid out: for <text>
#   elements (Graphviz) their font size times their screen scale; for text drawn as glyph
#   outlines (cairo) the size the figure declares (data-font-size) times its screen scale, with
#   no glyph taller than 1.3 em of its largest text (so the declaration cannot understate the
#   scale by much);
# - the self-check line shows nothing; the induced grammar's download is a data: URL holding the
#   text shown (when the page has an induction).
# Prints every measurement; exits 1 with each failure listed.
# Usage: report_geometry.py DOM.html [FOLD] [MIN_PX]
import html
import json
import re
import sys

TALLEST_EM = 1.3   # no glyph of the report's text is taller than this, in em
TITLE_RATIO = 1.3  # a figure's largest text (its title, 13 pt) over its smallest (10 pt)


def main():
    dom = open(sys.argv[1], encoding="utf-8").read()
    fold = float(sys.argv[2]) if len(sys.argv) > 2 else 900.0
    min_px = float(sys.argv[3]) if len(sys.argv) > 3 else 10.0
    m = (re.findall(r'<pre id="geometry">(\{.*?)</pre>', dom, re.S) or [None])[-1]
    if not m:
        sys.exit(f"FAIL: {sys.argv[1]} has no measurements (the injected script did not run)")
    g = json.loads(html.unescape(m))
    fails = []
    print(f"viewport {g['viewport']['width']}x{g['viewport']['height']} px, "
          f"page {g['page_height']} px tall")
    s = g["summary"]
    if s is None:
        fails.append("the page has no summary (#summary)")
    else:
        print(f"summary: {s['top']:.0f} to {s['bottom']:.0f} px")
        if s["bottom"] > fold:
            fails.append(f"the summary ends at {s['bottom']:.0f} px, below the fold at {fold:.0f} px")
    want = ["#" + x for x in g["sections"]]
    print(f"sections {g['sections']}; contents {g['contents_links']}")
    if g["contents"] is None:
        fails.append("the page has no table of contents (#contents)")
    elif sorted(g["contents_links"]) != sorted(want):
        fails.append(f"the contents link {g['contents_links']}, the sections are {want}")
    for f in g["figures"]:
        name = f"figure {f['index'] + 1} ({f['caption'][:48]}…)"
        parts = [f"{f['width']:.0f} px wide"]
        if f["texts"]:
            parts.append(f"{f['texts']} texts, smallest {f['min_text_px']:.2f} px")
            if f["min_text_px"] < min_px:
                fails.append(f"{name}: text {f['min_text_px']:.2f} px high, under {min_px:g} px")
        sets = f["glyph_sets"]
        if sets:
            # cairo's text is glyph outlines: its size in user units is what the figure declares
            # (report::kFontSize); the scale to the screen is measured. The glyph sets' tallest
            # glyphs are printed for a person to compare (a set may hold x-height letters only).
            tallest = ", ".join(f"{h:.1f}" for h in sorted(sets.values()))
            parts.append(f"glyph sets' tallest glyphs {tallest} px")
            declared = f["declared_px"]
            if declared is None:
                fails.append(f"{name}: its text is glyph outlines and it declares no font size "
                             f"(at 10 user units, report::kFontSize, it is "
                             f"{10 * f['scale']:.2f} px)")
            else:
                parts.append(f"declared smallest text {declared:.2f} px")
                if declared < min_px:
                    fails.append(f"{name}: text {declared:.2f} px high, under {min_px:g} px")
                if max(sets.values()) > TALLEST_EM * TITLE_RATIO * declared:
                    fails.append(f"{name}: a glyph {max(sets.values()):.2f} px high is taller "
                                 f"than any text of the declared sizes")
        if not f["texts"] and not sets:
            fails.append(f"{name}: no text found to measure")
        print(f"{name}: " + "; ".join(parts))
    c = g["selfcheck"]
    if c is not None and (c["visible"] or c["text"].strip()):
        fails.append(f"the self-check shows on the page: '{c['text']}'")
    d = g["download"]
    if "induction" in g["sections"]:
        if d is None:
            fails.append("the induction offers no download of the induced grammar")
        else:
            print(f"download {d['name']}: data URL {d['data_url']}, same as shown "
                  f"{d['same_as_shown']}")
            if not d["name"].endswith(".mpg") or not d["data_url"] or not d["same_as_shown"]:
                fails.append(f"the download {d} is not a data: URL .mpg of the shown grammar")
    for x in fails:
        print("FAIL: " + x)
    sys.exit(1 if fails else 0)


main()
