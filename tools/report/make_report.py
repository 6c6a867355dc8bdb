"""make_report: one self-contained HTML page (images inline) for a
tools/demo.sh run folder: what the ego and its chosen helpers saw at a few
moments, who was chosen over time and why, per-link delivery, the paper's
Tables I and II with sample sizes and 95 % bootstrap confidence intervals,
and the Table II experiment's plot when there is one.

usage: make_report.py RUN_DIR [--out RUN_DIR/report.html] [--experiment DIR]

Numbers come from RUN_DIR/summary.json (tools/demo_summary.py); pictures
from each phase's run.lcmlog. Where summary.json has no confidence interval
the page computes one here: a percentile bootstrap (2000 resamples, seed 1)
over the evaluated ego frames (Table I) or over cp-detect's evaluation
reports (Table II), resampling frames and recomputing the pooled ratios."""
import argparse
import base64
import glob
import html
import io
import json
import math
import os
import sys
from collections import defaultdict

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

MIN_VISIBLE = 0.3            # as tools/demo_summary.py: ground truth that counts
MOMENTS = 3                  # moments shown side by side
MOMENT_GAP_US = 3_000_000    # moments at least this far apart
HELPER_AGE_US = 2_500_000    # a helper frame this much older than the ego frame still shows (as fused)
BOOT_RESAMPLES = 2000
BOOT_SEED = 1
GT_RGB, DET_RGB, LOST_RGB = (30, 230, 60), (255, 140, 0), (230, 25, 25)
TABLE2_PHASES = ("emulated", "paper", "random", "nearest", "farthest")


def esc(v):
    return html.escape(str(v), quote=True)


def num(v, nd=3):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    return f"{v:.{nd}f}" if isinstance(v, float) else str(v)


def data_uri(raw, mime):
    return f"data:{mime};base64,{base64.b64encode(raw).decode()}"


def img_tag(raw, mime, alt, cls=""):
    return f'<img class="{cls}" alt="{esc(alt)}" src="{data_uri(raw, mime)}">'


# --------------------------------------------------------------- statistics
def bootstrap(rows, cols, seed=BOOT_SEED, resamples=BOOT_RESAMPLES):
    """95 % percentile CIs of recall, precision, F1 and mean IoU from per-unit
    counts; `cols` names the positions of n_gt, tp, n_det, iou_sum (and
    tp_all, the detections of any real pedestrian, for precision) in a row.
    Returns {metric: (lo, hi)} and the number of units, or ({}, n) when n < 2."""
    import numpy as np

    n = len(rows)
    if n < 2:
        return {}, n
    a = np.asarray(rows, dtype=float)
    g, t, d, s = (a[:, cols[k]] for k in ("n_gt", "tp", "n_det", "iou_sum"))
    ta = a[:, cols["tp_all"]] if "tp_all" in cols else t   # detections of any real pedestrian
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, n, size=(resamples, n))
    G, T, D, S, TA = g[idx].sum(1), t[idx].sum(1), d[idx].sum(1), s[idx].sum(1), ta[idx].sum(1)
    with np.errstate(divide="ignore", invalid="ignore"):
        rec = np.where(G > 0, T / G, 0.0)
        pre = np.where(D > 0, TA / D, 0.0)
        f1 = np.where(rec + pre > 0, 2 * rec * pre / (rec + pre), 0.0)
        iou = np.where(T > 0, S / T, np.nan)
    out = {}
    for k, v in (("recall", rec), ("precision", pre), ("f1", f1), ("mean_iou", iou)):
        v = v[np.isfinite(v)]
        if len(v):
            out[k] = (float(np.percentile(v, 2.5)), float(np.percentile(v, 97.5)))
    return out, n


T1_COLS = {"n_gt": 0, "tp": 1, "n_det": 2, "iou_sum": 3, "tp_all": 4}   # demo_summary.py's per_frame rows


def cell(key, value, ci=None, nd=3):
    """A table cell whose number the browser test compares with summary.json."""
    txt = num(value, nd)
    if ci:
        txt += f' <span class="ci">[{ci[0]:.{nd}f}, {ci[1]:.{nd}f}]</span>'
    return f'<td data-key="{esc(key)}" data-value="{esc(num(value, nd))}">{txt}</td>'


# ------------------------------------------------------------------ pictures
def _font(size):
    from PIL import ImageFont
    for p in ("/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf",
              "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"):
        if os.path.exists(p):
            return ImageFont.truetype(p, size)
    return ImageFont.load_default()


def draw_frame(jpeg, gts, dets, lost=(), width=None):
    """JPEG bytes with ground truth (green), detections (orange) and lost
    stripes (red, hatched) drawn; returns JPEG bytes, or None if it does not decode."""
    from PIL import Image, ImageDraw

    try:
        im = Image.open(io.BytesIO(jpeg)).convert("RGB")
    except Exception:
        return None
    W = width or im.width
    over = Image.new("RGBA", im.size, (0, 0, 0, 0))
    od = ImageDraw.Draw(over)
    for (y, h) in lost:
        od.rectangle([0, y, im.width - 1, y + h - 1], fill=LOST_RGB + (70,), outline=LOST_RGB + (255,), width=2)
        for x in range(-h, im.width, 16):
            od.line([x, y + h - 1, x + h, y], fill=LOST_RGB + (150,), width=1)
    im = Image.alpha_composite(im.convert("RGBA"), over).convert("RGB")
    d = ImageDraw.Draw(im)
    f = _font(max(11, im.height // 36))
    for pid, (x, y, w, h) in gts:
        d.rectangle([x, y, x + w, y + h], outline=GT_RGB, width=3)
        d.text((x + 2, y + h + 2), f"gt {pid}", fill=GT_RGB, font=f)
    for (x, y, w, h, sc) in dets:
        d.rectangle([x, y, x + w, y + h], outline=DET_RGB, width=2)
        d.text((x + 2, max(0, y - f.size - 2)), f"{sc:.2f}", fill=DET_RGB, font=f)
    out = io.BytesIO()
    im.save(out, "JPEG", quality=82)
    return out.getvalue()


def fig_png(fig):
    import matplotlib.pyplot as plt
    b = io.BytesIO()
    fig.savefig(b, format="png", dpi=100)
    plt.close(fig)
    return b.getvalue()


# ---------------------------------------------------------------- log reading
class PhaseLog:
    """What the report needs from one phase's log, with its times."""

    def __init__(self, run_dir, ego):
        from run_log import Run

        run = Run(run_dir, skip=("ota_packet_t",))
        self.ego = ego
        self.t0 = min((t for lst in run.by_type.values() if isinstance(lst, list) and lst and isinstance(lst[0], tuple)
                       for t, _, _ in lst[:1]), default=0)
        self.ego_frames = [(t, m) for t, _, m in run.by_type.get("camera_frame_t", []) if m.vehicle_id == ego]
        self.helper_frames = [(t, m) for t, _, m in run.by_type.get("helper_frame_t", []) if m.ego_id == ego]
        self.cycles = [(t, m) for t, _, m in run.by_type.get("ego_cycle_t", []) if m.ego_id == ego]
        self.gt = {}
        for _, _, g in run.by_type.get("ground_truth_t", []):
            self.gt[(g.vehicle_id, g.frame_id)] = [
                (p.ped_id, tuple(float(v) for v in p.box)) for p in g.pedestrians[: max(0, min(g.n, 64))]
                if p.in_view and p.box[2] > 0 and p.box[3] > 0 and p.visible_fraction >= MIN_VISIBLE]
        self.dets = {}
        for _, _, d in run.by_type.get("detections_t", []):
            if d.ego_id == ego:
                self.dets[(d.source_id, d.frame_id)] = [
                    (x.x, x.y, x.w, x.h, x.score) for x in d.dets[: max(0, min(d.n, 64))] if x.class_id == 0]

    def selection_at(self, t):
        cur = None
        for tc, c in self.cycles:
            if tc > t:
                break
            if c.needed_help and c.n_selected > 0:
                cur = c
        return cur

    def helper_frame_at(self, helper, t):
        best = None
        for ta, h in self.helper_frames:
            if h.helper_id == helper and t - HELPER_AGE_US <= ta <= t:
                best = (ta, h)
        return best

    def moments(self, k=MOMENTS):
        """Ego frames where the chosen helpers' arrived frames show the most
        visible pedestrians, preferring frames the detector ran on (a partly
        lost frame counts a little extra)."""
        scored = []
        for t, f in self.ego_frames:
            c = self.selection_at(t)
            if c is None:
                continue
            hs = [self.helper_frame_at(h, t) for h in c.selected_ids[: c.n_selected]]
            hs = [x for x in hs if x]
            if not hs:
                continue
            peds = sum(len(self.gt.get((h.helper_id, h.frame_id), [])) for _, h in hs)
            partial = sum(1 for _, h in hs if h.n_missing)
            # frames the detector ran on show what it found and missed
            detected = ((self.ego, f.frame_id) in self.dets) + sum((h.helper_id, h.frame_id) in self.dets for _, h in hs)
            scored.append((peds + 0.5 * min(partial, 1) + 0.1 * len(hs) + 2 * detected, t, f, c, hs))
        scored.sort(key=lambda x: -x[0])
        chosen = []
        for s in scored:
            if all(abs(s[1] - o[1]) >= MOMENT_GAP_US for o in chosen):
                chosen.append(s)
            if len(chosen) == k:
                break
        return sorted(chosen, key=lambda x: x[1])


# ------------------------------------------------------------------- sections
def section_moments(name, pl):
    out = [f"<h3>Moments of phase <code>{esc(name)}</code></h3>"]
    ms = pl.moments()
    if not ms:
        out.append('<p class="warn">No moment to show: no ego frame has a selected helper\'s frame that arrived '
                   'within 2.5 s before it.</p>')
        return "\n".join(out)
    out.append('<p class="legend"><span style="color:rgb(30,180,60)">green</span>: ground truth (pedestrians at least '
               '30 % visible), <span style="color:rgb(230,120,0)">orange</span>: detections with score, '
               '<span style="color:rgb(230,25,25)">red hatched</span>: stripes lost on the air (grey where the '
               'ego had nothing).</p>')
    for _, t, f, c, hs in ms:
        gts = pl.gt.get((pl.ego, f.frame_id), [])
        dets = pl.dets.get((pl.ego, f.frame_id), [])
        pic = draw_frame(bytes(f.jpeg[: f.jpeg_size]), gts, dets)
        cards = [figure(pic, f"ego {pl.ego}, frame {f.frame_id}",
                        f"own camera: {len(gts)} pedestrians in view, {len(dets)} detected"
                        + ("" if (pl.ego, f.frame_id) in pl.dets else " (not detected yet)"))]
        for ta, h in hs:
            n = max(0, min(h.frag_count, 256))
            lost = [(h.stripe_y[k], h.stripe_h[k]) for k in range(n) if h.missing[k]]
            hg = pl.gt.get((h.helper_id, h.frame_id), [])
            hd = pl.dets.get((h.helper_id, h.frame_id), [])
            pic = draw_frame(bytes(h.jpeg[: h.jpeg_size]), hg, hd, lost)
            age = (f.capture_utime - h.capture_utime) / 1000.0
            cards.append(figure(pic, f"helper {h.helper_id}, frame {h.frame_id}",
                                f"{h.n_missing}/{h.frag_count} stripes lost ({100 * h.missing_fraction:.0f} % of rows); "
                                f"{len(hg)} pedestrians, {len(hd)} detected"
                                + ("" if (h.helper_id, h.frame_id) in pl.dets else " (not detected)")
                                + f"; captured {age:.0f} ms before the ego frame"))
        sel = ", ".join(f"{hid} ({s} slots)" for hid, s in zip(c.selected_ids[: c.n_selected], c.slots[: c.n_selected]))
        out.append(f'<div class="moment"><p>t = {(t - pl.t0) / 1e6:.1f} s, cycle {c.seq}: helpers {esc(sel)}</p>'
                   f'<div class="row">{"".join(cards)}</div></div>')
    return "\n".join(out)


def figure(jpeg, title, caption):
    if jpeg is None:
        return f'<figure><div class="warn">{esc(title)}: the JPEG does not decode</div></figure>'
    return (f'<figure>{img_tag(jpeg, "image/jpeg", title, "frame")}'
            f'<figcaption><b>{esc(title)}</b><br>{esc(caption)}</figcaption></figure>')


def selection_plot(name, pl):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cyc = [(t, c) for t, c in pl.cycles if c.needed_help]
    if not cyc:
        return None
    fig, ax = plt.subplots(3, 1, figsize=(9, 6.4), sharex=True)
    per_helper = defaultdict(list)
    for t, c in cyc:
        x = (t - pl.t0) / 1e6
        sel = set(c.selected_ids[: c.n_selected])
        for i, p in zip(c.candidate_ids[: c.n_candidates], c.per_est[: c.n_candidates]):
            per_helper[i].append((x, p, i in sel))
        ax[0].scatter([x] * len(sel), sorted(sel), c="tab:blue", s=22)
        ax[0].scatter([x] * c.n_candidates, list(c.candidate_ids[: c.n_candidates]), facecolors="none",
                      edgecolors="0.7", s=22)
    for i, pts in sorted(per_helper.items()):
        line, = ax[1].plot([p[0] for p in pts], [p[1] for p in pts], lw=0.8, label=str(i))
        ax[1].scatter([p[0] for p in pts if p[2]], [p[1] for p in pts if p[2]], color=line.get_color(), s=14)
    xs = [(t - pl.t0) / 1e6 for t, _ in cyc]
    ax[2].plot(xs, [c.total_us for _, c in cyc], "o-", ms=3, label="decision time")
    ax[2].plot(xs, [c.deadline_us for _, c in cyc], "r--", label="deadline")
    ax[0].set_ylabel("helper id")
    ax[0].set_title(f"{name}: chosen (filled) among candidates (open)", fontsize=10)
    ax[1].set_ylabel("estimated PER")
    ax[1].legend(fontsize=6, ncol=6, title="candidate (dots: chosen)", title_fontsize=6)
    ax[2].set_ylabel("µs")
    ax[2].set_yscale("log")
    ax[2].legend(fontsize=7)
    ax[2].set_xlabel("seconds since the phase's first message")
    fig.tight_layout()
    return fig_png(fig)


def section_selection(name, s, pl, open_=False):
    c = s["cycles"]
    out = [f"<details{' open' if open_ else ''}><summary>Selection in phase <code>{esc(name)}</code>: "
           f"{c['helped']} cycles asked for help, misses {c['misses']}, decision p99 "
           f"{num(c['decision_us_p99'])} µs vs deadline {num(c['deadline_us'])} µs</summary>"]
    if pl is not None:
        png = selection_plot(name, pl)
        if png:
            out.append(img_tag(png, "image/png", f"selection over time, {name}", "plot"))
    rows = []
    for pc in c["per_cycle"]:
        margin = (c["deadline_us"] - pc["total_us"]) if c["deadline_us"] is not None else None
        why = "; ".join(f"{h}: x {w['x_m']} m, lane {w['lane']}, range {num(w['visual_range_m'], 0)} m, "
                        f"PER {w['per']}" for h, w in pc["why"].items())
        rows.append(f"<tr><td>{pc['cycle']}</td><td>{pc['candidates']}</td><td>{esc(pc['selected'])}</td>"
                    f"<td>{esc(pc['slots'])}</td><td>{pc['F1']:.4f}</td><td>{pc['total_us']}</td>"
                    f"<td>{num(margin)}</td><td>{'yes' if pc['missed'] else ''}</td><td class=\"why\">{esc(why)}</td></tr>")
    if rows:
        out.append('<table class="small"><tr><th>cycle</th><th>candidates</th><th>chosen</th><th>slots</th><th>F1</th>'
                   '<th>decision µs</th><th>margin µs</th><th>missed</th><th>why (position, lane, visual range, '
                   'estimated PER)</th></tr>' + "".join(rows) + "</table>")
    out.append("</details>")
    return "\n".join(out)


def section_links(name, s):
    rows = []
    for tx, l in s["links_to_ego"].items():
        fr = s["frames"].get(tx, {})
        rows.append(f"<tr><td>{esc(tx)}</td>{cell(f'{name}/links/{tx}/sent', l['sent'])}"
                    f"{cell(f'{name}/links/{tx}/delivered', l['delivered'])}{cell(f'{name}/links/{tx}/pdr', l['pdr'])}"
                    f"<td>{num(l['distance_m'], 0)}</td><td>{l['lost']['hd']}/{l['lost']['sen']}/{l['lost']['pro']}/"
                    f"{l['lost']['col']}</td><td>{fr.get('frames', 0)}</td><td>{fr.get('whole', 0)}</td>"
                    f"<td>{fr.get('partial', 0)}</td><td>{num(fr.get('fragment_loss'))}</td></tr>")
    if not rows:
        return f"<p>Phase <code>{esc(name)}</code>: no link statistics to the ego.</p>"
    ch = s["channel"]
    return (f"<h3>Phase <code>{esc(name)}</code></h3><p>mean CBR {num(ch['cbr_mean'])}, worst delivery lateness p99 "
            f"{num(ch['late_p99_us_max'], 0)} µs, {ch['reports']} reports</p>"
            '<table class="small"><tr><th>helper</th><th>sent</th><th>delivered</th><th>PDR</th><th>distance m</th>'
            '<th>lost HD/SEN/PRO/COL</th><th>frames</th><th>whole</th><th>partial</th><th>fragment loss</th></tr>'
            + "".join(rows) + "</table>")


METRICS = (("mean_iou", "IoU"), ("recall", "recall"), ("f1", "F1"))


def sample_cells(prefix, m):
    """What stands behind a row: episodes, ego frames, pedestrians, pedestrian-frames, found."""
    return "".join(cell(f"{prefix}/{k}", m[k]) for k in ("episodes", "frames", "pedestrians", "n_gt", "tp"))


SAMPLE_HEAD = ("<th>episodes</th><th>ego frames</th><th>pedestrians</th><th>pedestrian-frames (n_gt)</th>"
               "<th>found (tp)</th>")


def roi_text(s):
    r = s.get("roi", {})
    return (f"Denominator: the pedestrians 0-{num(r.get('ahead_m'), 0)} m ahead of the ego camera on the road or "
            f"its shoulders (|y| &lt;= {num(r.get('half_width_m'), 2)} m), seen by a camera or not, the same for "
            "every source and method (demo_summary.py). A live phase is one episode.")


def section_table1(ph):
    s = ph.get("perfect")
    if s is None:
        return "<p>Table I needs the perfect-channel phase, which this run did not have.</p>"
    if not s["ego_frames_evaluated"]:
        return '<p class="warn" data-key="perfect/table1/none">Table I: no frames evaluated in the perfect-channel phase.</p>'
    rows = []
    for k, m in s["table1"].items():
        ci, n = bootstrap(s.get("table1_per_frame", {}).get(k, []), T1_COLS)
        tds = "".join(cell(f"perfect/table1/{k}/{key}", m[key], ci.get(key)) for key, _ in METRICS)
        rows.append(f"<tr><td>{esc(k)}</td>{tds}{sample_cells(f'perfect/table1/{k}', m)}</tr>")
    return ("<p>Perfect channel, the paper's oracle rule (per pedestrian, the best IoU among the sources). "
            f"{roi_text(s)} Brackets: 95 % bootstrap CI over the {s['ego_frames_evaluated']} evaluated ego "
            "frames.</p>"
            '<table><tr><th>source</th><th>IoU</th><th>recall</th><th>F1</th>' + SAMPLE_HEAD + "</tr>"
            + "".join(rows) + "</table>")


def section_table2(ph):
    cols = [c for c in TABLE2_PHASES if c in ph]
    if not cols:
        return "<p>Table II needs an emulated-channel phase, which this run did not have.</p>"
    head = "".join(f"<th>{esc(c)}</th>" for c in cols)
    rows = []
    sizes = (("episodes", "episodes"), ("frames", "ego frames"), ("pedestrians", "pedestrians"),
             ("n_gt", "pedestrian-frames (n_gt)"), ("tp", "found (tp)"))
    for src, label, metrics in (("oracle", "ego + granted, oracle rule", METRICS),
                                ("ground", "ego + granted, ground-plane fusion", METRICS[1:])):
        for key, mlabel in metrics + sizes:
            tds = []
            for c in cols:
                e = ph[c].get("table2", {}).get(src)
                if not e or not e.get("frames"):
                    tds.append(f'<td data-key="{esc(c)}/table2/{src}/none" class="warn">no frames evaluated</td>')
                    continue
                ci = None
                if key in dict(METRICS):
                    ci = bootstrap(ph[c].get("table2_per_frame", {}).get(src, []), T1_COLS)[0].get(key)
                tds.append(cell(f"{c}/table2/{src}/{key}", e[key], ci))
            rows.append(f"<tr><td>{esc(label)}</td><td>{esc(mlabel)}</td>{''.join(tds)}</tr>")
    return ("<p>Emulated channel, the ego with the helpers it had granted when cp-detect took its frame, per "
            f"selection method. {roi_text(ph[cols[0]])} Brackets: 95 % bootstrap CI over the evaluated ego frames "
            "(one live phase: the frames are autocorrelated, so the intervals are optimistic; the offline "
            "experiment below has independent episodes).</p>"
            f"<table><tr><th></th><th></th>{head}</tr>" + "".join(rows) + "</table>")


def section_experiment(paths):
    for d in paths:
        j = os.path.join(d, "table2.json")
        if not os.path.isfile(j):
            continue
        pngs = sorted(p for p in glob.glob(os.path.join(d, "*.png")) if os.path.basename(p).startswith("table2"))
        pngs = pngs or sorted(glob.glob(os.path.join(d, "*.png")))
        out = [f"<p>From <code>{esc(j)}</code>.</p>"]
        for p in pngs:
            out.append(img_tag(open(p, "rb").read(), "image/png", os.path.basename(p), "plot"))
        try:
            body = json.load(open(j))
            txt = json.dumps(body, indent=1)[:20000]
        except (OSError, ValueError) as e:
            txt = f"(table2.json does not parse: {e})"
        out.append(f"<details><summary>table2.json</summary><pre>{esc(txt)}</pre></details>")
        return "\n".join(out)
    return "<p>No Table II experiment in this run folder (tools/experiments/table2.sh writes table2.json and its plot; " \
           "pass its folder with --experiment).</p>"


CSS = """
body{font-family:DejaVu Sans,Arial,sans-serif;margin:1.2em 2em;color:#222;max-width:1500px}
h1{font-size:1.5em} h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.6em}
table{border-collapse:collapse;margin:.5em 0} td,th{border:1px solid #ccc;padding:2px 7px;text-align:right}
th{background:#f0f0f0} td:first-child{text-align:left} .small{font-size:.85em} .why{text-align:left;font-size:.9em}
.ci{color:#777;font-size:.85em} .warn{color:#b00;font-weight:bold} .row{display:flex;flex-wrap:wrap;gap:8px}
figure{margin:0;width:290px} figure img.frame{width:290px;border:1px solid #999}
figcaption{font-size:.8em} img.plot{max-width:900px;display:block} .moment{margin-bottom:1em}
code{background:#f4f4f4;padding:0 3px}
"""


def build(run_dir, summary, experiment_dirs, with_logs=True):
    ph = summary["phases"]
    ego = summary.get("ego_id", 0)
    main = next((n for n in ("emulated",) + tuple(ph) if n in ph), None)
    logs = {}
    if with_logs:
        for n, s in ph.items():
            if os.path.exists(os.path.join(s["dir"], "run.lcmlog")):
                logs[n] = PhaseLog(s["dir"], ego)
    parts = [f"<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>cpobu run {esc(os.path.basename(run_dir))}"
             f"</title><style>{CSS}</style></head><body>",
             f"<h1>cpobu demo run <code>{esc(run_dir)}</code></h1>",
             f"<p>Phases: {', '.join(esc(n) for n in ph)}; ego {ego}. Summary: <code>summary.json</code>, "
             f"<code>summary.txt</code>; each phase's LCM log and MCAP file are in its folder.</p>"]
    bad = []
    for n, s in ph.items():
        for f in s.get("failure", []):
            bad.append(f"<li>phase <code>{esc(n)}</code>: {esc(f['daemon'])} {esc(f['why'])} during {esc(f['when'])} "
                       f"at t = {esc(f['t_s'])} s</li>")
        if not s["ego_frames_evaluated"]:
            bad.append(f"<li>phase <code>{esc(n)}</code>: no ego frame was evaluated; it has no detection metrics</li>")
    if bad:
        parts.append('<div class="warn"><p>This run is incomplete:</p><ul>' + "".join(bad) + "</ul></div>")
    parts.append("<h2>What the ego and its helpers saw</h2>")
    if main in logs:
        parts.append(section_moments(main, logs[main]))
    else:
        parts.append("<p>No phase log to take pictures from.</p>")
    parts.append("<h2>Selection over time</h2>")
    for n, s in ph.items():
        parts.append(section_selection(n, s, logs.get(n), open_=(n == main)))
    parts.append("<h2>Per-link delivery (helper &rarr; ego, cp-chemu's counters)</h2>")
    for n, s in ph.items():
        parts.append(section_links(n, s))
    parts.append("<h2>Table I: ego and each helper, perfect channel</h2>" + section_table1(ph))
    parts.append("<h2>Table II: selection algorithms, emulated channel</h2>" + section_table2(ph))
    plots = [p for p in summary.get("plots", []) if os.path.isfile(p)]
    if plots:
        parts.append("<h2>Across phases</h2>" + "".join(
            img_tag(open(p, "rb").read(), "image/png", os.path.basename(p), "plot") for p in plots))
    parts.append("<h2>Table II experiment</h2>" + section_experiment(experiment_dirs))
    parts.append("</body></html>")
    return "\n".join(parts)


def main():
    ap = argparse.ArgumentParser(prog="make_report", description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--out", help="HTML file (default RUN_DIR/report.html)")
    ap.add_argument("--experiment", help="folder with table2.json and its PNG (default: RUN_DIR if it has one)")
    a = ap.parse_args()
    path = os.path.join(a.run_dir, "summary.json")
    try:
        summary = json.load(open(path))
        summary["phases"]
    except (OSError, ValueError, KeyError, TypeError) as e:
        sys.exit(f"make_report: cannot read {path} ({e}); run tools/demo_summary.py first")
    dirs = [d for d in (a.experiment, a.run_dir) if d]
    page = build(os.path.abspath(a.run_dir), summary, dirs)
    out = a.out or os.path.join(a.run_dir, "report.html")
    with open(out + ".part", "w") as f:
        f.write(page)
    os.replace(out + ".part", out)
    print(f"report: {out} ({len(page) // 1024} KiB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
