#!/usr/bin/env python3
"""`footfall diff` and `footfall report` on two runs of the bundled data/ (docs/nightly.md).

  nightly_test.py FOOTFALL SOURCE_DIR WORK_DIR setup     the two runs (a CTest fixture)
  nightly_test.py FOOTFALL SOURCE_DIR WORK_DIR diff      the diff names exactly what changed
  nightly_test.py FOOTFALL SOURCE_DIR WORK_DIR html      report.html: static, parseable, one SVG per plot
  nightly_test.py FOOTFALL SOURCE_DIR WORK_DIR browser   report.html rendered by headless chromium

The second run differs from the first in exactly two ways: one input file is damaged (its clip
fails to parse) and one target has other proportions (long-shin's shin 0.48 m -> 0.62 m). The
expected distorted-share rises are computed here from the two summary.csv files with Python's
csv module, not taken from Footfall. Exit 77 = skipped (CTest SKIP_RETURN_CODE).
"""
import csv
import html.parser
import json
import os
import re
import shutil
import subprocess
import sys

SKIP = 77
DAMAGED = "cmu-bvh/75_16"
CHANGED_TARGET = "long-shin"


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def two_runs(exe, src, work, fresh=False):
    """Runs demo.yaml on a copy of data/ (old), damages one clip, changes one target (new).
    Reuses the runs an earlier call made unless fresh."""
    stamp = os.path.join(work, "runs.done")
    old, new = os.path.join(work, "old"), os.path.join(work, "new")
    if os.path.exists(stamp) and not fresh:
        return old, new
    shutil.rmtree(work, ignore_errors=True)
    data = os.path.join(work, "data")
    shutil.copytree(os.path.join(src, "data"), data)
    demo = os.path.join(src, "configs", "demo.yaml")
    r = run([exe, "run", demo, "--input", data, "--out", old])
    if r.returncode != 0:
        fail("first run: " + r.stdout + r.stderr)
    with open(demo) as f:
        text = f.read()
    assert "length_m: 0.48" in text, "demo.yaml's long-shin target changed; update this test"
    changed = os.path.join(work, "changed.yaml")
    with open(changed, "w") as f:
        f.write(text.replace("length_m: 0.48", "length_m: 0.62"))
    bvh = os.path.join(data, DAMAGED + ".bvh")
    with open(bvh, "rb") as f:
        b = bytearray(f.read())
    at = b.index(b"MOTION") + 200
    b[at:at + 8] = b"garbage!"
    with open(bvh, "wb") as f:
        f.write(b)
    r = run([exe, "run", changed, "--input", data, "--out", new])
    if r.returncode != 1:
        fail("second run should fail one clip (exit 1): %d\n%s%s" % (r.returncode, r.stdout, r.stderr))
    open(stamp, "w").close()
    return old, new


def shares(out):
    with open(os.path.join(out, "summary.csv"), newline="") as f:
        return {(r["clip"], r["target"], r["method"]): float(r["distorted_share"]) for r in csv.DictReader(f)}


def sections(md):
    """diff.md's '## Title (n)' sections: title -> list of item lines."""
    out, title = {}, None
    for line in md.splitlines():
        m = re.match(r"## (.*) \((\d+)\)$", line)
        if m:
            title = re.sub(r" by more than .*", "", m.group(1))
            out[title] = []
            count = int(m.group(2))
            out[title + "#count"] = count
        elif title and (line.startswith("- ") or (line.startswith("| ") and not line.startswith("| clip"))):
            out[title].append(line)
    return out


def diff(exe, old, new, *extra, out=None):
    args = [exe, "diff", old, new, *extra] + (["--out", out] if out else [])
    r = run(args)
    with open(os.path.join(out or new, "diff.md")) as f:
        return r, f.read()


def unescape_md(s):
    return re.sub(r"\\(.)", r"\1", s)


def check_diff(exe, src, work):
    old, new = two_runs(exe, src, work)
    before, after = shares(old), shares(new)
    for threshold in (0.01, 0.3, 0.9, 1.0):
        r, md = diff(exe, old, new, "--threshold", str(threshold), out=os.path.join(work, "t%g" % threshold))
        s = sections(md)
        expected = sorted(k for k in after if k in before and after[k] - before[k] > threshold)
        got = sorted(tuple(unescape_md(c.strip()) for c in line.strip("|").split("|")[:3])
                     for line in s["Distorted share rose"])
        if got != expected:
            fail("threshold %g: rises %s, expected %s" % (threshold, got, expected))
        if any(k[1] != CHANGED_TARGET for k in got):
            fail("a rise outside the changed target: %s" % got)
        if threshold == 0.01 and not got:
            fail("the changed target raised no share above 1 point: the test shows nothing")
        if threshold == 1.0 and got:
            fail("threshold 1.0: a share cannot rise by more than 1")
        failing = [unescape_md(line[2:].split(" ")[0]) for line in s["Newly failing clips"]]
        if failing != [DAMAGED]:
            fail("newly failing %s, expected [%s]" % (failing, DAMAGED))
        targets = [unescape_md(line[2:].split(":")[0]) for line in s["Changed targets"]]
        if targets != [CHANGED_TARGET] or "shin=0.48m -> thigh=0.85,shin=0.62m" not in s["Changed targets"][0]:
            fail("changed targets %s" % s["Changed targets"])
        for empty in ("New clips", "Removed clips", "Changed inputs", "New targets", "Removed targets"):
            if s[empty] or s[empty + "#count"] != 0:
                fail("%s should be empty: %s" % (empty, s[empty]))
        if ("Not compared: the new run failed before it loaded (and hashed) the input of %s." % DAMAGED) not in md:
            fail("the damaged input's missing hash is not explained")
        if r.returncode != 1 or "regressions:" not in r.stdout or "1 newly failing" not in r.stdout:
            fail("exit %d (expected 1), stdout %s" % (r.returncode, r.stdout))
    # The same run twice: nothing changed, exit 0; diff.md byte-identical when repeated.
    r, md = diff(exe, old, old, out=os.path.join(work, "same"))
    if r.returncode != 0 or "no regressions" not in r.stdout:
        fail("old vs old: exit %d %s" % (r.returncode, r.stdout + r.stderr))
    if any(v for k, v in sections(md).items() if not k.endswith("#count")):
        fail("old vs old lists something:\n" + md)
    r2, md2 = diff(exe, old, old, out=os.path.join(work, "same"))
    if md2 != md:
        fail("diff.md differs between two identical invocations")
    # A changed input that still loads: its content hash is compared.
    rehashed = os.path.join(work, "rehashed")
    if not os.path.exists(os.path.join(rehashed, "manifest.json")):
        shutil.copytree(old, rehashed)
    manifest = os.path.join(rehashed, "manifest.json")
    with open(manifest) as f:
        text = f.read()
    m = json.loads(text)
    m["clips"][0]["sha256"] = "0" * 64
    with open(manifest, "w") as f:
        json.dump(m, f, indent=1, sort_keys=True)
    r, md = diff(exe, old, rehashed, out=os.path.join(work, "rehash"))
    s = sections(md)
    if len(s["Changed inputs"]) != 1 or m["clips"][0]["id"] not in unescape_md(s["Changed inputs"][0]):
        fail("changed input not named: %s" % s["Changed inputs"])
    if r.returncode != 0:
        fail("a changed input alone is not a regression: exit %d" % r.returncode)
    # Missing and malformed manifests: exit 2, the file named.
    missing = os.path.join(work, "no-such-run")
    r = run([exe, "diff", missing, new])
    if r.returncode != 2 or os.path.join(missing, "manifest.json") not in r.stderr:
        fail("missing manifest: exit %d %s" % (r.returncode, r.stderr))
    broken = os.path.join(work, "broken")
    os.makedirs(broken, exist_ok=True)
    with open(os.path.join(broken, "manifest.json"), "w") as f:
        f.write('{"schema_version": 1, "clips": [')
    r = run([exe, "diff", old, broken])
    if r.returncode != 2 or os.path.join(broken, "manifest.json") + ":1:" not in r.stderr:
        fail("malformed manifest: exit %d %s" % (r.returncode, r.stderr))
    shutil.copy(os.path.join(old, "manifest.json"), os.path.join(broken, "manifest.json"))
    with open(os.path.join(broken, "summary.csv"), "w") as f:
        f.write("not,a,summary\n")
    r = run([exe, "diff", old, broken])
    if r.returncode != 2 or os.path.join(broken, "summary.csv") not in r.stderr:
        fail("malformed summary.csv: exit %d %s" % (r.returncode, r.stderr))
    print("diff: ok")


VOID = {"meta", "br", "hr", "img", "input", "link", "area", "base", "col", "source", "wbr"}
SVG_EMPTY = {"rect", "line", "polyline", "path", "circle"}


class Checker(html.parser.HTMLParser):
    """Every element closed in order; counts svg elements and collects hrefs."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.svgs, self.hrefs, self.errors = [], 0, [], []

    def handle_starttag(self, tag, attrs):
        if tag == "svg":
            self.svgs += 1
        for k, v in attrs:
            if k == "href":
                self.hrefs.append(v)
            if k.startswith("on"):
                self.errors.append("event handler attribute " + k)
        if tag not in VOID:
            self.stack.append(tag)

    def handle_startendtag(self, tag, attrs):
        if tag not in VOID and tag not in SVG_EMPTY:
            self.errors.append("self-closed <%s/>" % tag)
        for k, v in attrs:
            if k == "href":
                self.hrefs.append(v)

    def handle_endtag(self, tag):
        if not self.stack or self.stack[-1] != tag:
            self.errors.append("</%s> closes %s" % (tag, self.stack[-1:] or "nothing"))
        else:
            self.stack.pop()


def check_page(path, plots):
    with open(path, encoding="utf-8") as f:
        page = f.read()
    low = page.lower()
    for bad in ("<script", "http", "@import", "url(", "<link", "<iframe", "<img", "javascript:"):
        if bad in low:
            fail("%s contains %r" % (path, bad))
    c = Checker()
    c.feed(page)
    c.close()
    if c.errors or c.stack:
        fail("%s is not well formed: %s, unclosed %s" % (path, c.errors[:5], c.stack))
    if plots is not None and c.svgs != plots:
        fail("%s has %d svg elements, expected %d (the bar chart and one per worst clip)" % (path, c.svgs, plots))
    out = os.path.dirname(path)
    from urllib.parse import unquote
    for h in c.hrefs:
        if h.startswith("/") or ":" in h or not os.path.isfile(os.path.join(out, unquote(h))):
            fail("link %r does not name a file of the run" % h)
    return page, c


def check_html(exe, src, work):
    old, new = two_runs(exe, src, work)
    r = run([exe, "report", old])
    if r.returncode != 0:
        fail("report: " + r.stdout + r.stderr)
    page, c = check_page(os.path.join(old, "report.html"), 4)
    with open(os.path.join(old, "manifest.json")) as f:
        manifest = json.load(f)
    for clip in manifest["clips"]:
        for o in clip["outputs"]:
            if o["path"] not in c.hrefs:
                fail("no link to " + o["path"])
    if "Changes since the previous run" in page:
        fail("footfall report shows a diff")
    r = run([exe, "report", old])
    with open(os.path.join(old, "report.html"), encoding="utf-8") as f:
        if f.read() != page:
            fail("report.html differs between two runs of footfall report")
    # The feet were found (heel and toe curves, not a note) in every worst clip.
    if page.count("<polyline") != 3 * 4 or "No foot heights" in page:
        fail("worst-clip plots lack their heel and toe curves")
    # By diff: the findings on top; the failing clip has no files to link, its error is shown.
    diff(exe, old, new, out=os.path.join(work, "html-diff"))
    page, c = check_page(os.path.join(new, "report.html"), 4)
    top = page.index("Changes since the previous run")
    section = page[top:page.index("</section>")]
    if top > page.index("<svg") or DAMAGED not in section or "Inputs not compared" not in section:
        fail("the diff's findings are not at the top of report.html")
    # Every string from data is escaped: a target name with markup (its tensors are then not
    # found, so its plots become notes: the SVG count is not checked).
    evil = os.path.join(work, "evil")
    shutil.rmtree(evil, ignore_errors=True)
    shutil.copytree(old, evil)
    name = "<b>x</b>&amp;'"
    p = os.path.join(evil, "summary.csv")
    with open(p) as f:
        text = f.read()
    with open(p, "w") as f:
        f.write(text.replace(",paper-table1,", "," + name + ","))
    p = os.path.join(evil, "manifest.json")
    with open(p) as f:
        m = json.load(f)
    for t in m["targets"]:
        if t["name"] == "paper-table1":
            t["name"] = name
    with open(p, "w") as f:
        json.dump(m, f, indent=1, sort_keys=True)
    r = run([exe, "report", evil])
    if r.returncode != 0:
        fail("report of the edited run: " + r.stdout + r.stderr)
    page, c = check_page(os.path.join(evil, "report.html"), None)
    if "<b>" in page or "&lt;b&gt;x&lt;/b&gt;&amp;amp;&#39;" not in page:
        fail("a target name from data is not escaped")
    check_joint_map(exe, src, work)
    print("html: ok")


def check_joint_map(exe, src, work):
    """The plots find the feet with the run's joint map while its config still loads with the
    run's fingerprint, else by name: a map that takes the toe joint for the toe tip shows."""
    out = os.path.join(work, "mapped")
    shutil.rmtree(out, ignore_errors=True)
    config = os.path.join(work, "mapped.yaml")
    with open(config, "w") as f:
        f.write("""version: 1
inputs:
  roots: [%s]
  globs: ["cmu-bvh/*.bvh"]
  files:
    - {match: "**/75_*.bvh", fps: 60}
    - {match: "cmu-bvh/16_05.bvh", joint_map: {left.toe_tip: LeftToeBase, right.toe_tip: RightToeBase}}
retarget:
  targets: [{preset: uniform-60}]
  methods: [copy]
outputs:
  artefacts: [tensor]
""" % json.dumps(os.path.join(src, "data")))
    r = run([exe, "run", config, "--out", out])
    if r.returncode != 0:
        fail("mapped run: " + r.stdout + r.stderr)

    def plot_of(clip):
        run([exe, "report", out])
        with open(os.path.join(out, "report.html"), encoding="utf-8") as f:
            page = f.read()
        at = page.index("<h3>" + clip + " ")
        return page[at:page.index("</p>", page.index("</svg>", at))]

    mapped = plot_of("cmu-bvh/16_05")
    if "left toe (LeftToeBase)" not in mapped or "by the joint map of" not in mapped:
        fail("the config's joint map was not applied:\n" + mapped)
    if "left toe (LeftToeBase_End)" not in plot_of("cmu-bvh/07_12"):
        fail("a clip without a map lost its toe tip")
    os.rename(config, config + ".moved")
    try:
        detected = plot_of("cmu-bvh/16_05")
    finally:
        os.rename(config + ".moved", config)
    if "left toe (LeftToeBase_End)" not in detected or "by joint name" not in detected:
        fail("without its config the feet are not found by name:\n" + detected)


def check_browser(exe, src, work):
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        print("SKIP: chromium is not installed (tools/install-deps.sh installs it)")
        sys.exit(SKIP)
    try:
        import numpy
        import OpenImageIO as oiio
    except ImportError as e:
        print("SKIP: %s (python3-openimageio, python3-numpy)" % e)
        sys.exit(SKIP)
    old, new = two_runs(exe, src, work)
    diff(exe, old, new, out=os.path.join(work, "browser-diff"))
    page = os.path.join(new, "report.html")
    shot = os.path.join(work, "report-html.png")
    if os.path.exists(shot):
        os.remove(shot)
    profile = os.path.join(work, "chromium-profile")
    base = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--user-data-dir=" + profile,
            "--no-first-run", "--enable-logging=stderr", "--v=0"]
    r = run(base + ["--screenshot=" + shot, "--window-size=1200,1600", "file://" + page], timeout=180)
    log = r.stdout + r.stderr
    if r.returncode != 0 or not os.path.isfile(shot):
        fail("chromium exit %d, no screenshot:\n%s" % (r.returncode, log))
    for bad in ("CONSOLE", "Uncaught", "ERR_FILE_NOT_FOUND", "Failed to load"):
        if bad in log:
            fail("chromium reports %r:\n%s" % (bad, log))
    dom = run(base + ["--dump-dom", "file://" + page], timeout=180)
    if dom.stdout.count("<svg") != 4 or "Footfall run report" not in dom.stdout:
        fail("the rendered DOM lacks the page's 4 SVG plots")
    for bad in ("CONSOLE", "Uncaught"):
        if bad in dom.stderr:
            fail("chromium reports %r:\n%s" % (bad, dom.stderr))
    img = oiio.ImageBuf(shot)
    pixels = img.get_pixels(oiio.UINT8)
    if pixels is None or pixels.shape[0] != 1600 or pixels.shape[1] != 1200:
        fail("screenshot is not 1200x1600: %s" % (None if pixels is None else pixels.shape))
    rgb = pixels[:, :, :3].reshape(-1, 3)
    colours = len(numpy.unique(rgb, axis=0))
    white = float(numpy.mean(numpy.all(rgb == 255, axis=1)))
    # A blank page is one colour; the report has text, bars in 3 method colours, red bands
    # and anti-aliased curves.
    if colours < 50 or white > 0.97:
        fail("screenshot looks blank: %d colours, %.1f %% white" % (colours, 100 * white))
    for name, colour in (("copy bar", (0x1f, 0x77, 0xb4)), ("root-scale bar", (0xff, 0x7f, 0x0e)),
                         ("distorted band", (0xfd, 0xe0, 0xdd))):
        if not numpy.any(numpy.all(rgb == colour, axis=1)):
            fail("the screenshot has no pixel of the %s colour" % name)
    print("browser: ok, %d colours, %.1f %% white, %s" % (colours, 100 * white, shot))


def main():
    if len(sys.argv) != 5:
        print(__doc__)
        return 2
    exe, src, work, what = sys.argv[1:]
    os.makedirs(work, exist_ok=True)
    {"setup": lambda exe, src, work: two_runs(exe, src, work, fresh=True), "diff": check_diff, "html": check_html,
     "browser": check_browser}[what](exe, src, os.path.join(work, "runs"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
