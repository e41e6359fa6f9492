"""The HTML reports of `calibrate`, `update` and `size` render in a real browser (docs/provenance.md).

    html_report_test.py BIN_DIR WORK_DIR DATA_ROOT

Writes the three reports from the shared real data, opens each report.html in headless Chromium
(one run gives the screenshot, the DOM and the console log) and checks that the screenshot is
not blank, that the DOM holds one <svg> per plot the report wrote, and that the console shows
no error. A control page with a script error on a blank page must fail both checks, so the
checks are known to catch what they look for. Exit 77 (ctest: skipped) without chromium.
"""

import html.parser
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
from PIL import Image

SKIP = 77


def read_png(path):
    """The screenshot as an (h, w, 3) uint8 array."""
    with Image.open(path) as im:
        return np.asarray(im.convert("RGB"))


def inked_fraction(png):
    """Share of pixels that differ from the page's most common colour."""
    rgb = png[:, :, :3].reshape(-1, 3)
    values, counts = np.unique(rgb, axis=0, return_counts=True)
    background = values[np.argmax(counts)]
    return float(np.mean(np.any(rgb != background, axis=1)))


class SvgCounter(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.svg = 0

    def handle_starttag(self, tag, attrs):
        self.svg += tag == "svg"


def open_in_chromium(chromium, page, work):
    """Starts one headless run; returns the process and its screenshot path."""
    shot = work / (page.parent.name + "-" + page.stem + ".png")
    cmd = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
           "--enable-logging=stderr", "--v=0", "--window-size=1200,1600",
           f"--user-data-dir={work / ('profile-' + page.parent.name)}", f"--screenshot={shot}",
           "--dump-dom", page.resolve().as_uri()]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True), shot


def console_errors(log):
    # Chromium logs page console messages as INFO:CONSOLE lines; errors say Uncaught / Error.
    return [l for l in log.splitlines() if ":CONSOLE" in l and re.search(r"Uncaught|Error", l)]


def expected_plots(report_dir):
    md = (report_dir / "report.md").read_text()
    referenced = re.findall(r"^!\[[^\]]*\]\(([^)]+\.svg)\)$", md, re.M)
    written = [f for f in referenced if (report_dir / f).exists()]
    return written, sorted(p.name for p in report_dir.glob("*.svg"))


def main():
    bin_dir, work, root = Path(sys.argv[1]), Path(sys.argv[2]), Path(sys.argv[3])
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        print("html_report_test: SKIPPED: chromium is not installed (scripts/setup.sh installs it)")
        return SKIP
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    reports = []
    if (root / "cwru" / "130.mat").exists():
        subprocess.run([bin_dir / "update", "--dataset", "cwru", "130", "--data-root", root,
                        "--twin-seconds", "0.2", "--max-steps", "0", "--twin-replicates", "1",
                        "--bootstrap", "0", "--quiet", "--report", work / "update"],
                       check=True, stdout=subprocess.DEVNULL)
        reports.append(work / "update")
    if (root / "cwru" / "234.mat").exists():
        subprocess.run([bin_dir / "size", "--dataset", "cwru", "234", "--data-root", root, "--quiet",
                        "--report", work / "size"], check=True, stdout=subprocess.DEVNULL)
        reports.append(work / "size")
    if (root / "xjtu-sy-excerpt").exists():
        subprocess.run([bin_dir / "calibrate", "--dataset", "xjtu", "2_5", "--data-root", root,
                        "--no-synthetic", "--quiet", "--out", work / "xjtu.json",
                        "--report", work / "calibrate"], check=True, stdout=subprocess.DEVNULL)
        reports.append(work / "calibrate")
    if not reports:
        print(f"html_report_test: SKIPPED: no CWRU 130 or XJTU-SY data under {root}")
        return SKIP
    control = work / "control" / "report.html"
    control.parent.mkdir()
    control.write_text("<!DOCTYPE html><html><body><script>no_such_function()</script></body></html>")

    runs = [(d / "report.html", *open_in_chromium(chromium, d / "report.html", work)) for d in reports]
    runs.append((control, *open_in_chromium(chromium, control, work)))
    failures = []
    for page, proc, shot in runs:
        dom, log = proc.communicate(timeout=120)
        ink = inked_fraction(read_png(shot))
        errors = console_errors(log)
        svg = SvgCounter()
        svg.feed(dom)
        if page == control:
            if ink > 0.001 or not errors:
                failures.append(f"control page: ink {ink:.4f}, console errors {errors}: the "
                                "blank or console check cannot fail")
            continue
        written, on_disk = expected_plots(page.parent)
        print(f"{page}: {svg.svg} <svg> in the DOM, {len(written)} plots written "
              f"({', '.join(written)}), {ink:.1%} of the screenshot inked, "
              f"{len(errors)} console errors")
        if svg.svg != len(written) or sorted(written) != on_disk:
            failures.append(f"{page}: {svg.svg} <svg> elements, plots written {written}, "
                            f"SVG files {on_disk}")
        if ink < 0.01:
            failures.append(f"{page}: the screenshot is blank ({ink:.2%} inked)")
        if errors:
            failures.append(f"{page}: console errors: {errors}")
        if re.search(r"(src|href)=\"(https?:)?//", page.read_text()):
            failures.append(f"{page}: fetches something from the network")
    for f in failures:
        print("html_report_test: FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
