#!/usr/bin/env python3
"""Opens a reconstruction's report.html (and a batch summary.html) in a real headless browser
(Debian's chromium) and checks what a person would see: the page loads with no console or
resource errors, every picture decodes at its size, there is no reference to the network, and
the figures on the page are those of report.json and traits.json.

    check_report_in_browser.py RECONSTRUCTION_FOLDER [SUMMARY_HTML]

Exit 0 on success, 1 on a failed check, 77 (ctest: skipped) without a browser.
"""
import html.parser
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

# Collects errors from the first moment (it is put first in <head>), then, once the page has
# loaded, writes every image's decoded size and the errors onto <html> for --dump-dom to show.
PROBE = """<script>
window.__errors = [];
window.addEventListener('error', e => __errors.push(String(e.message || (e.target && (e.target.src || e.target.href)))), true);
console.error = (...a) => __errors.push(a.join(' '));
window.addEventListener('load', () => {
  // After 'load' every image has loaded or failed: a broken one has no natural size.
  const root = document.documentElement;
  root.setAttribute('data-probe-images', JSON.stringify([...document.images].map(i => [i.complete ? i.naturalWidth : 0, i.naturalHeight])));
  root.setAttribute('data-probe-errors', JSON.stringify(__errors));
  root.setAttribute('data-probe-svgs', String(document.querySelectorAll('svg').length));
  root.setAttribute('data-probe-done', '1');
});
</script>"""


class Dom(html.parser.HTMLParser):
    """The dumped DOM's <html> attributes, the data-key cells and the table rows by table id."""

    def __init__(self):
        super().__init__()
        self.root, self.keys, self.rows, self.links = {}, {}, {}, []
        self._key, self._table = None, None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "html":
            self.root = a
        if "data-key" in a:
            self._key = a["data-key"]
            self.keys[self._key] = ""
        if tag == "table":
            self._table = a.get("id")
        if tag == "tr" and self._table:
            self.rows[self._table] = self.rows.get(self._table, 0) + 1
        if tag == "a" and "href" in a:
            self.links.append(a["href"])

    def handle_endtag(self, tag):
        if tag == "table":
            self._table = None
        if tag in ("td", "b", "span"):
            self._key = None

    def handle_data(self, data):
        if self._key:
            self.keys[self._key] += data


def browser():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        if shutil.which(name):
            return shutil.which(name)
    return None


def load(page, chrome):
    """The page's DOM after load, with the probe's findings; the probe goes into a copy beside it."""
    text = open(page, encoding="utf-8").read()
    probed = os.path.join(os.path.dirname(os.path.abspath(page)), ".probe-" + os.path.basename(page))
    with open(probed, "w", encoding="utf-8") as f:
        f.write(text.replace("<head>", "<head>\n" + PROBE, 1))
    try:
        with tempfile.TemporaryDirectory() as profile:
            out = subprocess.run([chrome, "--headless", "--no-sandbox", "--disable-gpu", "--user-data-dir=" + profile,
                                  "--virtual-time-budget=15000", "--dump-dom", "file://" + probed],
                                 capture_output=True, text=True, timeout=120)
    finally:
        os.remove(probed)
    dom = Dom()
    dom.feed(out.stdout)
    return text, dom


def check(condition, what, failures):
    print(("ok   " if condition else "FAIL ") + what)
    if not condition:
        failures.append(what)


def check_page(text, dom, images, failures, name):
    check(dom.root.get("data-probe-done") == "1", f"{name}: the page loaded", failures)
    errors = dom.root.get("data-probe-errors", "null")
    check(json.loads(errors) == [], f"{name}: no console or resource errors ({errors[:300]})", failures)
    sizes = json.loads(dom.root.get("data-probe-images", "[]"))
    check(len(sizes) == images and all(w > 0 and h > 0 for w, h in sizes), f"{name}: {images} images decode ({sizes})", failures)
    check(not re.search(r'(src|href)="(https?:)?//', text), f"{name}: nothing from the network", failures)


def check_reconstruction(folder, chrome, failures):
    report = json.load(open(os.path.join(folder, "report.json")))
    text, dom = load(os.path.join(folder, "report.html"), chrome)
    check_page(text, dom, 5 if report["mesh_triangles"] > 0 else 0, failures, "report.html")
    check(dom.root.get("data-probe-svgs") == "1", "report.html: the camera plot is there", failures)
    registered = report["views"] - len(report["unregistered_views"])
    expect = {"views": str(report["views"]), "registered_views": str(registered),
              "cloud_points": str(report["cloud_points"]), "mesh_triangles": str(report["mesh_triangles"])}
    if "green_share" in report:
        expect["green_share"] = "%.0f" % (100 * report["green_share"])
    if "evaluation" in report:
        expect["ate_rmse_mm"] = "%.2f" % report["evaluation"]["trajectory"]["ate_rmse_mm"]
    traits_file = os.path.join(folder, "traits.json")
    if os.path.exists(traits_file):
        traits = json.load(open(traits_file))
        expect["height_m"] = "%.1f" % (100 * traits["height_m"])
        expect["leaf_count"] = str(traits["leaf_count"])
    for key, value in expect.items():
        check(dom.keys.get(key) == value, f"report.html: {key} shows {dom.keys.get(key)!r}, report says {value!r}", failures)
    check(dom.rows.get("views") == report["views"] + 1, f"report.html: one row per view ({dom.rows.get('views')} rows)", failures)


def check_summary(page, chrome, failures):
    text, dom = load(page, chrome)
    check_page(text, dom, text.count('/model.png"'), failures, "summary.html")  # a picture per model
    rows = dom.rows.get("summary", 0) - 1
    check(rows == int(dom.keys.get("scans", "-1")), f"summary.html: one row per scan ({rows})", failures)
    here = os.path.dirname(os.path.abspath(page))
    missing = [l for l in dom.links if not os.path.exists(os.path.join(here, l))]
    check(dom.links and not missing, f"summary.html: every link opens a report ({len(dom.links)} links, missing {missing})", failures)


def main():
    chrome = browser()
    if not chrome:
        print("SKIP: no chromium (Debian: chromium)")
        return 77
    failures = []
    check_reconstruction(sys.argv[1], chrome, failures)
    if len(sys.argv) > 2:
        check_summary(sys.argv[2], chrome, failures)
    print("PASS" if not failures else f"{len(failures)} check(s) failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
