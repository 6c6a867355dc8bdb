"""The run report in a real headless browser (Chromium over the DevTools
protocol): the demo's report.html loads with no console error, every image
loads, and every number in its tables is the one in summary.json (Tables I
and II and per-link delivery must all be there). Then the same report with a
Table II experiment folder must show that experiment's plot, and the report
of a synthetic run (whose phases all have evaluated frames) must hold every
Table I and II cell. Takes the
screenshot the README shows.

usage: test_report_browser.py RUN_DIR SCREENSHOT.png"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from headless_page import HeadlessPage  # noqa: E402

SHOT_W, SHOT_H = 1280, 1200


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def small(png):
    """The screenshot at two thirds of its size in 128 colours: small enough to commit."""
    from PIL import Image
    im = Image.open(png).convert("RGB")
    im = im.resize((im.width * 2 // 3, im.height * 2 // 3), Image.LANCZOS)
    im.quantize(colors=128, method=Image.Quantize.MEDIANCUT).save(png, optimize=True)


def expected(summary, key):
    """summary.json's value for a cell's data-key, e.g. perfect/table1/ego/recall."""
    parts = key.split("/")
    v = summary["phases"][parts[0]]
    rest = ["links_to_ego" if parts[1] == "links" else parts[1]] + parts[2:]
    for p in rest:
        v = v[p]
    if v is None:
        return "-"
    return f"{v:.3f}" if isinstance(v, float) else str(v)


def check_page(page, url, summary):
    page.load(url)
    errs = page.errors()
    if errs:
        fail(f"{url}: console errors: {errs}")
    imgs = page.evaluate("[...document.images].map(i => [i.alt, i.complete, i.naturalWidth, i.naturalHeight])")
    bad = [i for i in imgs if not (i[1] and i[2] > 0 and i[3] > 0)]
    if not imgs or bad:
        fail(f"{url}: {len(imgs)} images, not loaded: {bad}")
    cells = page.evaluate("[...document.querySelectorAll('[data-key]')].map(c => [c.dataset.key, c.dataset.value || '', c.textContent])")
    n = 0
    for key, value, text in cells:
        if key.endswith("/none"):
            continue
        want = expected(summary, key)
        if value != want or not text.strip().startswith(want):
            fail(f"{url}: cell {key} shows {text.strip()!r} (data-value {value!r}), summary.json has {want}")
        n += 1
    return imgs, {c[0] for c in cells}, n


def required_keys(summary):
    ph = summary["phases"]
    need = set()
    if "perfect" in ph:
        p = ph["perfect"]
        if p["ego_frames_evaluated"]:
            for k in p["table1"]:
                need |= {f"perfect/table1/{k}/{m}" for m in ("mean_iou", "recall", "f1", "n_gt", "tp", "episodes",
                                                               "frames", "pedestrians")}
        else:
            need.add("perfect/table1/none")
    for c in ("emulated", "paper", "random", "nearest", "farthest"):
        if c in ph:
            for src in ("oracle", "ground"):
                e = ph[c]["table2"][src]
                need |= ({f"{c}/table2/{src}/{m}" for m in ("recall", "f1", "n_gt", "frames", "pedestrians")}
                         if e["frames"] else {f"{c}/table2/{src}/none"})
    for n, s in ph.items():
        for tx in s["links_to_ego"]:
            need |= {f"{n}/links/{tx}/{m}" for m in ("sent", "delivered", "pdr")}
    return need


def main():
    run_dir, shot = sys.argv[1], sys.argv[2]
    summary = json.load(open(os.path.join(run_dir, "summary.json")))
    report = os.path.join(run_dir, "report.html")
    page = HeadlessPage(width=SHOT_W, height=SHOT_H)
    try:
        # the harness itself sees a broken page
        with tempfile.TemporaryDirectory() as d:
            bad = os.path.join(d, "bad.html")
            open(bad, "w").write('<!DOCTYPE html><img src="missing.png" alt="x"><script>console.error("e")</script>')
            page.load("file://" + bad)
            if len(page.errors()) < 2 or page.evaluate("document.images[0].naturalWidth") != 0:
                fail("the harness does not see a missing image and a console error")
        imgs, keys, n = check_page(page, "file://" + os.path.abspath(report), summary)
        missing = required_keys(summary) - keys
        if missing:
            fail(f"report lacks cells {sorted(missing)[:12]}")
        frames = [i for i in imgs if i[0].startswith(("ego ", "helper "))]
        if "emulated" in summary["phases"] and summary["phases"]["emulated"]["frames"] and len(frames) < 2:
            fail(f"helper frames arrived but the report shows {len(frames)} moment pictures")
        print(f"report: {len(imgs)} images loaded ({len(frames)} camera frames), {n} numbers equal to summary.json, "
              "no console error")
        page.screenshot(shot, SHOT_W, SHOT_H)
        small(shot)
        print(f"screenshot: {shot} ({os.path.getsize(shot) // 1024} KiB)")
        # with an experiment folder: its plot is on the page and loads
        with tempfile.TemporaryDirectory() as d:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
            fig, ax = plt.subplots(figsize=(3, 2))
            ax.bar(["ga", "random"], [0.3, 0.2])
            fig.savefig(os.path.join(d, "table2.png"))
            json.dump({"note": "made by the browser test"}, open(os.path.join(d, "table2.json"), "w"))
            out = os.path.join(d, "report.html")
            subprocess.run([sys.executable, os.path.join(os.environ["CPOBU_SOURCE_DIR"], "tools", "report", "make_report.py"),
                            run_dir, "--out", out, "--experiment", d], check=True, stdout=subprocess.DEVNULL)
            imgs2, _, _ = check_page(page, "file://" + out, summary)
            if "table2.png" not in [i[0] for i in imgs2]:
                fail("the experiment's plot is not on the page")
            print("experiment: table2.png shown and loaded")
        # a synthetic run (make_synthetic_run.py) has evaluated frames in both
        # phases whatever the load did to the short demo: every Table I and II
        # cell must be there and equal summary.json
        with tempfile.TemporaryDirectory() as d:
            tools = os.path.join(os.environ["CPOBU_SOURCE_DIR"], "tools")
            for cmd in ([os.path.join(os.path.dirname(os.path.abspath(__file__)), "make_synthetic_run.py"), d],
                        [os.path.join(tools, "demo_summary.py"), d, "--phases", "perfect", "emulated"],
                        [os.path.join(tools, "report", "make_report.py"), d]):
                subprocess.run([sys.executable] + cmd, check=True, stdout=subprocess.DEVNULL)
            synth = json.load(open(os.path.join(d, "summary.json")))
            _, keys3, n3 = check_page(page, "file://" + os.path.join(d, "report.html"), synth)
            missing = required_keys(synth) - keys3
            if missing or any(k.endswith("/none") for k in keys3 if "/table" in k):
                fail(f"synthetic run: report lacks cells {sorted(missing)[:12]} or has a phase without frames")
            print(f"synthetic run: {n3} numbers equal to summary.json")
    finally:
        page.close()
    print("1 passed, 0 failed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
