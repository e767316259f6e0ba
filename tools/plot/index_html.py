#!/usr/bin/env python3
"""index_html.py OUT_DIR TASK...: make sim's page OUT_DIR/index.html, readable offline.

Per task (in the order given): the result code, the key numbers and the paper's value (from
OUT_DIR/TASK/summary.tsv, written by make_sim.sh, and TASK/result.json), the figures and the
video (OUT_DIR/TASK/video.mp4), all by relative links. The page's script marks itself when every
figure and video has loaded: <body data-media="ok" ...> and the line #media-status, which
test/tools/plot/index_page_test.sh checks in headless Chromium.
"""
import html
import json
import os
import sys

# Result codes that mean the run itself failed (not a primitive's own ending).
FAILED = {"not run", "sim_diverged", "sim_timeout", "env_unavailable", "io_error",
          "invalid_parameters", "ik_failure", "sensor_fault"}

SCRIPT = """
function mediaCheck() {
  const imgs = Array.from(document.images);
  const vids = Array.from(document.querySelectorAll('video'));
  const okImg = imgs.filter(i => i.complete && i.naturalWidth > 0).length;
  const okVid = vids.filter(v => v.readyState >= 2).length;
  const done = okImg === imgs.length && okVid === vids.length;
  const s = document.getElementById('media-status');
  s.textContent = (done ? 'all media loaded: ' : 'loading: ') + okImg + '/' + imgs.length +
      ' figures, ' + okVid + '/' + vids.length + ' videos';
  s.className = done ? 'ok' : 'wait';
  document.body.dataset.media = done ? 'ok' : 'wait';
  document.body.dataset.images = okImg + '/' + imgs.length;
  document.body.dataset.videos = okVid + '/' + vids.length;
  if (!done) setTimeout(mediaCheck, 100);
}
window.addEventListener('load', mediaCheck);
"""

STYLE = """
body { font-family: sans-serif; margin: 1em 2em; background: #fafafa; color: #222; }
section { border-top: 1px solid #ccc; padding: 0.5em 0 1em; }
.result { font-weight: bold; padding: 0 0.4em; border-radius: 3px; background: #ddd; }
.result.good { background: #bfe5bf; } .result.other { background: #f3d9a4; }
.media { display: flex; flex-wrap: wrap; gap: 8px; align-items: flex-start; }
.media img { width: 480px; } .media video { width: 480px; background: #000; }
#media-status { padding: 0.3em; } #media-status.ok { background: #bfe5bf; }
#media-status.wait { background: #f3d9a4; }
td, th { text-align: left; padding: 0 1em 0 0; vertical-align: top; }
"""


def main():
    out, tasks = sys.argv[1], sys.argv[2:]
    parts = []
    rows = []
    for t in tasks:
        d = os.path.join(out, t)
        try:
            with open(os.path.join(d, "summary.tsv"), encoding="utf-8") as f:
                name, result, key, paper, figs = (f.read().rstrip("\n").split("\t") + [""] * 5)[:5]
        except OSError:
            name, result, key, paper, figs = t, "not run", "", "", ""
        try:
            with open(os.path.join(d, "result.json"), encoding="utf-8") as f:
                js = json.load(f)
        except (OSError, ValueError):
            js = {}
        cls = "other" if result in FAILED or result.startswith("not run") else "good"
        rows.append(f'<tr><td><a href="#{html.escape(t)}">{html.escape(t)}</a></td>'
                    f'<td><span class="result {cls}">{html.escape(result)}</span></td>'
                    f'<td>{html.escape(paper)}</td></tr>')
        media = []
        for png in figs.split():
            media.append(f'<img src="{html.escape(png)}" alt="{html.escape(png)}">')
        if os.path.exists(os.path.join(d, "video.mp4")):
            media.append(f'<video src="{html.escape(t)}/video.mp4" controls muted preload="auto">'
                         '</video>')
        extra = ""
        if js:
            extra = (f"<tr><th>path</th><td>{html.escape(str(js.get('path', '')))}, "
                     f"{html.escape(str(js.get('cartesian_period_ms', '')))} ms Cartesian period, "
                     f"{html.escape(str(js.get('can_cycles', '')))} servo cycles on the bus</td></tr>")
        parts.append(
            f'<section id="{html.escape(t)}"><h2>{html.escape(t)} '
            f'<span class="result {cls}">{html.escape(result)}</span></h2>\n'
            f"<table><tr><th>sim</th><td>{html.escape(key)}</td></tr>"
            f"<tr><th>paper</th><td>{html.escape(paper)}</td></tr>{extra}</table>\n"
            f'<div class="media">{"".join(media)}</div>\n'
            f'<p><a href="{html.escape(t)}/result.json">result.json</a> · '
            f'<a href="{html.escape(t)}/log.csv">log.csv</a></p></section>')
    page = (
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
        "<title>GCMSC make sim</title>"
        f"<style>{STYLE}</style><script>{SCRIPT}</script></head>\n<body data-media=\"wait\">\n"
        "<h1>make sim: the paper's Sec. VIII tasks in simulation</h1>\n"
        "<p>Every task file run by <code>gcmsc-sim</code> (CAN path, 10 ms Cartesian period, "
        "1 ms servo and MuJoCo plant); figures from log.csv (gnuplot); each video drawn "
        "afterwards from the run's logged states (states.csv, gcmsc-render). The same numbers: "
        "<a href=\"REPORT.md\">REPORT.md</a>.</p>\n"
        "<p id=\"media-status\" class=\"wait\">loading</p>\n"
        f"<table><tr><th>task</th><th>result</th><th>paper</th></tr>{''.join(rows)}</table>\n"
        + "\n".join(parts) + "\n</body></html>\n")
    with open(os.path.join(out, "index.html"), "w", encoding="utf-8") as f:
        f.write(page)


if __name__ == "__main__":
    main()
