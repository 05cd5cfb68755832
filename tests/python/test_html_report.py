"""The HTML report (`hexembed mesh --report R.html`, MeshResult.write_report): one self-contained page,
opened in a real headless Chromium (Debian's chromium, driven over the DevTools protocol, cdp.py): it loads
without console errors or exceptions, the 3D view is drawn (a screenshot of its canvas has more than one
colour, and another picture once coloured by scaled Jacobian), the histogram is drawn, the entity table has
a row per B-Rep entity of the model (as `hexembed info` counts them), and every diagnostic of a failed mesh
is listed and marked in the view. Skipped (exit 77) without chromium."""

import json
import os
import re
import shutil
import sys
import tempfile
import time
import unittest
from html.parser import HTMLParser

import cdp
import hexembed
import support

CHROMIUM = shutil.which("chromium")


def entity_counts(model):
    """The model's entity counts, as `hexembed info --json` gives them (by kind: vertex, curve, ...)."""
    p = support.run([support.CLI, "info", model, "--json"])
    assert p.returncode == 0, p.stderr
    e = json.loads(p.stdout)["entities"]
    return {"vertex": e["vertices"], "curve": e["curves"], "surface": e["surfaces"], "volume": e["volumes"]}


class Rows(HTMLParser):
    """The rows of the entity table per kind, and every external reference of the page."""

    def __init__(self):
        super().__init__()
        self.kinds, self.external = {}, []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "tr" and "data-kind" in a:
            self.kinds[a["data-kind"]] = self.kinds.get(a["data-kind"], 0) + 1
        for key in ("src", "href"):
            if key in a and not (a[key].startswith("#") or a[key].startswith("data:")):
                self.external.append(f"<{tag} {key}={a[key]}>")


class HtmlReport(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="hexembed_html_")
        cls.good = os.path.join(cls.dir, "pyramid.html")
        cls.failed = os.path.join(cls.dir, "failed.html")
        p = support.run([support.CLI, "mesh", support.PYRAMID, "--cells", "10", "-q", "-o",
                         os.path.join(cls.dir, "p.msh"), "--report", cls.good])
        assert p.returncode == 0, p.stderr
        # Without boundary sheets the apex keeps inverted hexes: exit 1, the report still written.
        p = support.run([support.CLI, "mesh", support.PYRAMID, "--cells", "10", "--pillow", "none", "-q", "-o",
                         os.path.join(cls.dir, "f.msh"), "--report", cls.failed])
        assert p.returncode == 1, p.stderr
        cls.counts = entity_counts(support.PYRAMID)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def test_self_contained(self):
        with open(self.good, encoding="utf-8") as f:
            page = f.read()
        rows = Rows()
        rows.feed(page)
        self.assertEqual(rows.external, [], "the page refers to files outside it")
        self.assertEqual(rows.kinds, self.counts)
        self.assertIn('REVISION="111"', page)  # Debian's three.js, inlined
        self.assertIn("Chart.js v3", page)
        self.assertIsNone(re.search(r"<script[^>]*\ssrc=", page))
        self.assertIn("valid: topologically equivalent to the B-Rep (verified)", page)

    def test_module_writes_the_same_page(self):
        """MeshResult.write_report(.html) gives the command line's bytes (the page holds no time)."""
        m = hexembed.mesh(support.PYRAMID, cells=10)
        path = os.path.join(self.dir, "module.html")
        m.write_report(path)
        with open(path, "rb") as a, open(self.good, "rb") as b:
            self.assertTrue(a.read() == b.read(), "the module's page differs from the command line's")

    def test_in_browser(self):
        browser = cdp.Browser(CHROMIUM)
        self.addCleanup(browser.close)
        browser.open_page()
        for page, failed in ((self.good, False), (self.failed, True)):
            with self.subTest(page=os.path.basename(page)):
                self.check_page(browser, page, failed)

    def check_page(self, browser, page, failed):
        browser.events.clear()
        browser.send("Page.navigate", {"url": "file://" + page})
        browser.wait_event("Page.loadEventFired")
        deadline = time.monotonic() + 30
        while browser.evaluate("document.documentElement.dataset.view || ''") != "ready":
            self.assertLess(time.monotonic(), deadline, f"the view never got ready: {browser.problems()}")
            time.sleep(0.2)
        self.assertEqual(browser.problems(), [], "console errors or exceptions")
        rows = browser.evaluate("JSON.stringify(Array.from(document.querySelectorAll('#entities tr[data-kind]'))"
                                ".reduce((c, r) => (c[r.dataset.kind] = (c[r.dataset.kind] || 0) + 1, c), {}))")
        self.assertEqual(json.loads(rows), self.counts)

        def shot(selector):
            rect = json.loads(browser.evaluate(
                f"(function () {{ var e = document.querySelector('{selector}'); e.scrollIntoView(); "
                "var r = e.getBoundingClientRect(); "
                "return JSON.stringify({x: r.x, y: r.y, width: r.width, height: r.height}); })()"))
            self.assertGreater(rect["width"] * rect["height"], 0, selector)
            clip = dict(rect, scale=1)
            return browser.send("Page.captureScreenshot", {"format": "png", "clip": clip})["data"]

        by_surface = shot("#view canvas")
        n = len(cdp.colours(by_surface))
        self.assertGreater(n, 1, "the 3D view is blank")
        histogram = len(cdp.colours(shot("#histogram")))
        self.assertGreater(histogram, 1, "the histogram is blank")
        browser.evaluate("document.querySelector('input[value=sj]').click()")
        by_sj = shot("#view canvas")
        self.assertNotEqual(by_surface, by_sj, "colouring by scaled Jacobian changed nothing")
        print(f"{os.path.basename(page)}: view {n} colours by surface, {len(cdp.colours(by_sj))} by scaled "
              f"Jacobian; histogram {histogram} colours")

        findings = browser.evaluate("document.querySelectorAll('#findings li[data-marker]').length")
        markers = browser.evaluate("document.getElementById('view-status').textContent")
        if failed:
            self.assertGreaterEqual(findings, 1)
            self.assertIn(f", {findings} markers", markers)
            browser.evaluate("document.querySelector('#findings li[data-marker=\"1\"]').click()")
            self.assertEqual(browser.evaluate("document.querySelector('#findings li.selected').dataset.marker"), "1")
            self.assertIn("verdict-failed", browser.evaluate("document.querySelector('.summary').innerHTML"))
        else:
            self.assertEqual(findings, 0)
            self.assertIn(", 0 markers", markers)
        self.assertEqual(browser.problems(), [], "console errors or exceptions after the clicks")


if __name__ == "__main__":
    if CHROMIUM is None:
        print("skip: chromium not found (apt-get install chromium)")
        sys.exit(support.SKIP)
    support.main()
