"""`snakemake --report report.html`: Snakemake's self-contained HTML report, rendered in headless
Chromium: every image loads, one section (category) per study, every figure captioned with the
source's figure and its claim's verdict.

The report is built from the committed ``paper/`` (the outputs of a finished quick run; the
report marks only analysis outputs, so it needs no trial files): cheap, and the same figures a
reader sees. Without Chromium (Debian: ``apt-get install -y chromium``) the test is skipped.
"""

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from conftest import ROOT

from replication.animate import read_animations
from replication.studies import STUDIES

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run"]
# appended to a copy of the report: decodes every image the report embeds, in the browser
CHECK = """<script>
window.addEventListener("load", async () => {
  const images = Object.entries(results).filter(([p, r]) => r.mime_type.startsWith("image/"));
  const loaded = await Promise.all(images.map(([p, r]) => new Promise(done => {
    const img = new Image();
    img.onload = () => done([p, img.naturalWidth > 0 && img.naturalHeight > 0]);
    img.onerror = () => done([p, false]);
    img.src = r.data_uri;
  })));
  const out = document.createElement("pre");
  out.id = "report-check";
  out.textContent = JSON.stringify({images: loaded, categories: Object.keys(categories)});
  document.body.appendChild(out);
});
</script>
"""


@pytest.fixture(scope="module")
def report_html(tmp_path_factory) -> Path:
    if CHROMIUM is None:
        pytest.skip("chromium not installed (Debian: apt-get install -y chromium)")
    # Snakemake refuses a report whose marked files are missing: a paper/ made before the
    # episode animations (experiments/<study>/animations.csv) existed cannot be reported until
    # it is regenerated
    missing = [f"{s}/animations/{a['name']}.gif" for s in STUDIES
               for a in read_animations(ROOT / "experiments" / s)
               if not (ROOT / "paper" / s / "animations" / f"{a['name']}.gif").is_file()]
    if missing:
        pytest.skip(f"the committed paper/ lacks {len(missing)} animations ({missing[0]}, ...): "
                    "regenerate it (snakemake; snakemake publish)")
    work = tmp_path_factory.mktemp("report")
    scale = json.loads((ROOT / "paper" / "PROVENANCE.json").read_text())["scale"]
    html = work / "report.html"
    # a copy of the committed paper/: no workflow run may name the committed paper/ itself
    # (replication.guard), and the report only reads it
    paper = work / "paper"
    shutil.copytree(ROOT / "paper", paper)
    run = subprocess.run([sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "-d", str(work),
                          "--report", str(html), "--config", f"scale={scale}", f"paper_dir={paper}"],
                         capture_output=True, text=True, cwd=work)
    assert run.returncode == 0 and html.is_file(), run.stderr[-3000:]
    return html


def _embedded(html: Path, name: str) -> dict:
    pattern = rf'<script id="{name}">\s*var {name} = (\{{.*?\}});\s*</script>'
    found = re.search(pattern, html.read_text(), re.S)
    assert found, f"no {name} in the report"
    return json.loads(found.group(1))


def test_report_renders_every_image_and_a_section_per_study(report_html, tmp_path):
    page = tmp_path / "check.html"
    head, body_end, tail = report_html.read_text().rpartition("</body>")  # the page's own, not a script's
    page.write_text(head + CHECK + body_end + tail)
    dom = subprocess.run([CHROMIUM, *FLAGS, f"--user-data-dir={tmp_path / 'profile'}",
                          "--virtual-time-budget=20000", "--dump-dom", page.as_uri()],
                         capture_output=True, text=True, timeout=300).stdout
    found = re.search(r'<pre id="report-check">(.*?)</pre>', dom, re.S)
    assert found, "the check script did not run in Chromium"
    check = json.loads(found.group(1).replace("&quot;", '"').replace("&amp;", "&"))
    assert sorted(check["categories"]) == sorted(STUDIES)
    paper = report_html.parent / "paper"  # the fixture's copy of the committed paper/
    pngs = sorted(str(p) for s in STUDIES for p in (paper / s / "figures").glob("*.png"))
    # the episode animations (GIFs) the committed paper/ holds (none before its first run with them)
    gifs = sorted(str(p) for s in STUDIES for p in (paper / s / "animations").glob("*.gif"))
    assert sorted(p for p, _ in check["images"]) == sorted(pngs + gifs)
    assert [p for p, ok in check["images"] if not ok] == []
    # the rendered menu: one entry per study
    menu = re.findall(r"<span>([a-z0-9_]+)</span>", dom)
    assert sorted(set(menu) & set(STUDIES)) == sorted(STUDIES), "the report's menu did not render"


def test_every_figure_caption_names_the_source_figure_and_the_verdict(report_html):
    results = _embedded(report_html, "results")
    categories = _embedded(report_html, "categories")
    for study in STUDIES:
        animated = sorted((report_html.parent / "paper" / study / "animations").glob("*.gif"))
        assert set(categories[study]) == {"claims", "figures", "tables"} | ({"animations"} if animated else set())
        for path in categories[study].get("animations", []):  # captioned with what and when
            label = results[path]["labels"]
            meta = json.loads(Path(path).with_suffix(".json").read_text())
            assert (label["study"], label["condition"], label["seed"]) == (study, meta["condition"], str(meta["seed"]))
            assert label["score"] == repr(meta["score"]) and label["generation"] == str(meta["generation"])
            assert f"seed {meta['seed']}, scored at generation {meta['generation']}" in results[path]["caption"]
        claims = pd.read_csv(ROOT / "paper" / study / "claims.csv").set_index("claim_id")
        for path in categories[study]["figures"]:
            r = results[path]
            label = r["labels"]
            assert label["source figure"] and label["source figure"] in r["caption"].replace("&quot;", '"')
            if label["claim"] != "-":
                assert label["verdict"] == claims.loc[label["claim"], "verdict"]
                assert f"<strong>{label['verdict']}</strong>" in r["caption"]
        assert categories[study]["claims"] == [str(report_html.parent / "paper" / study / "claims.csv")]

# its module-scoped fixtures run once: every test of the file on one xdist worker
pytestmark = [pytest.mark.xdist_group("html_report"), pytest.mark.exhaustive]
