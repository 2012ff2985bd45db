"""The viewer in a real browser: Playwright driving Debian's headless Chromium against ``lgmcts serve``.

Loads the page, types an instruction, steps through the plan with the keyboard and the buttons,
and compares what the page shows with the API's answer for the same request. Screenshots are
saved under pytest's tmp dir (``viewer-*.png``). Skips, saying why, where Chromium or Playwright
cannot be had (``make test`` installs Debian's chromium when it runs as root).
"""

from __future__ import annotations

import os
import shutil

import pytest

from servicekit import example

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]
ELGR = example("elgr-v1-0001")


def _browser_or_skip():
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.skip("playwright is not installed (pip install 'lgmcts[dev]')")
    if not (os.path.exists(CHROMIUM) or shutil.which("chromium")):
        pytest.skip(f"Debian's chromium is not installed at {CHROMIUM} (apt-get install -y chromium, as root)")
    return sync_playwright


@pytest.fixture(scope="module")
def page(server):
    sync_playwright = _browser_or_skip()
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)
        context = browser.new_context(viewport={"width": 1366, "height": 900})  # a laptop screen
        pg = context.new_page()
        errors = []
        pg.on("pageerror", lambda e: errors.append(str(e)))
        pg.goto(server.url + "/")
        pg.click("#token-box summary")  # as a person would: open the token box, type the token
        pg.fill("#token", server.token)
        pg.dispatch_event("#token", "change")
        pg.wait_for_function("document.querySelector('#scene-info').textContent !== ''", timeout=30_000)
        yield pg
        assert not errors, errors
        browser.close()


_PIXELS_OF = """([x, y, color]) => {
  // pixels within 8 px of world (x, y) on the table canvas that have the object's fill colour
  const probe = document.createElement('canvas').getContext('2d', {willReadFrequently: true});
  probe.fillStyle = '#f1ede4'; probe.fillRect(0, 0, 1, 1);
  probe.globalAlpha = 0.85; probe.fillStyle = color; probe.fillRect(0, 0, 1, 1);
  const want = probe.getImageData(0, 0, 1, 1).data;
  const [u, v] = window.lgmctsViewer.view().toCanvas(x, y);
  const d = document.querySelector('#table').getContext('2d').getImageData(Math.round(u) - 8, Math.round(v) - 8, 17, 17).data;
  let n = 0;
  for (let i = 0; i < d.length; i += 4) {
    if (Math.abs(d[i] - want[0]) + Math.abs(d[i + 1] - want[1]) + Math.abs(d[i + 2] - want[2]) < 24) n++;
  }
  return n;
}"""


def _pixels_of(page, xy, color) -> int:
    css = page.evaluate("(c) => CSS.supports('color', c) ? c : '#b0b0b0'", color)
    return page.evaluate(_PIXELS_OF, [xy[0], xy[1], css])


def _shot(page, tmp_path, name):
    path = tmp_path / f"viewer-{name}.png"
    page.screenshot(path=str(path), full_page=True)
    return path


def test_viewer_steps_through_the_plan_the_api_answers(page, http, tmp_path):
    page.select_option("#example", "elgr-v1-0001")
    page.wait_for_function("document.querySelector('#scene-info').textContent.startsWith('elgr-v1-0001')")
    assert page.input_value("#instruction") == ELGR["instruction"]
    page.fill("#instruction", ELGR["instruction"])
    page.press("#instruction", "Enter")
    page.wait_for_selector("#actions tbody tr", timeout=60_000)

    parsed = http.post("/v1/parse", json={"scene": ELGR["scene"], "instruction": ELGR["instruction"]}).json()
    plan = http.post("/v1/plan", json={"scene": ELGR["scene"], "goal": parsed["goals"], "options": {"seed": 0}}).json()

    goals_shown = page.eval_on_selector_all("#goals li", "els => els.map(e => [e.dataset.pattern, e.dataset.objects])")
    assert goals_shown == [[g["pattern"], ",".join(map(str, g["objects"]))] for g in parsed["goals"]["goals"]]
    marks = page.eval_on_selector_all("#goals li:first-child mark", "els => els.map(e => [e.className, e.textContent])")
    ev = parsed["evidence"][0]
    assert ["pattern", ev["pattern_words"]] in marks and ["objects", ev["object_words"]] in marks
    assert page.text_content("#plan-status") == plan["status"] == "solved"

    rows = page.eval_on_selector_all("#actions tbody tr", "rs => rs.map(r => [...r.cells].map(c => c.textContent))")
    assert rows == [[str(k), str(a["object"]), a["purpose"], f"{a['to'][0]:.3f}", f"{a['to'][1]:.3f}",
                     f"{a['to'][2]:.2f}", "table" if a["on"] is None else str(a["on"])]
                    for k, a in enumerate(plan["actions"], start=1)]
    _shot(page, tmp_path, "planned")

    page.focus("#table")
    n = len(plan["actions"])
    for k in range(1, n + 1):  # the right arrow key steps forward; the shown step is the API's action k
        page.keyboard.press("ArrowRight")
        label = page.locator("#step-label")
        a = plan["actions"][k - 1]
        assert label.get_attribute("data-step") == str(k)
        assert label.get_attribute("data-object") == str(a["object"]) and label.get_attribute("data-purpose") == a["purpose"]
        assert label.text_content().startswith(f"step {k}/{n}: {a['purpose']}:")
        assert page.get_attribute(f"#actions tbody tr:nth-child({k})", "class") == "current"
        page.wait_for_timeout(600)  # the move animation ends
        color = next(o["color"] for o in ELGR["scene"]["objects"] if o["id"] == a["object"])
        assert _pixels_of(page, a["to"][:2], color) >= 12, f"step {k}: object {a['object']} not drawn at its target"
        if k == 2:
            _shot(page, tmp_path, "step2")
    page.keyboard.press("Home")
    assert page.get_attribute("#step-label", "data-step") == "0"
    page.click("#last")
    assert page.get_attribute("#step-label", "data-step") == str(n)
    page.click("#prev")
    assert page.get_attribute("#step-label", "data-step") == str(n - 1)
    page.focus("#table")
    page.keyboard.press(" ")  # play from here; it runs to the end and stops
    page.wait_for_function(f"document.querySelector('#step-label').dataset.step === '{n}'", timeout=10_000)
    page.wait_for_function("document.querySelector('#play').textContent.includes('play')", timeout=5_000)


def test_viewer_shows_prior_maps_and_the_execution(page, tmp_path):
    page.select_option("#prior-goal", "0")
    page.fill("#prior-placed", "1")
    page.click("#prior-btn")
    page.wait_for_function("document.querySelector('#prior-info').dataset.object !== undefined", timeout=30_000)
    lit = page.evaluate("""() => { const c = document.querySelector('#hm-product'), g = c.getContext('2d');
        const d = g.getImageData(0, 0, c.width, c.height).data; let n = 0;
        for (let i = 0; i < d.length; i += 4) if (d[i] > 200 && d[i + 1] > 100) n++; return n; }""")
    assert lit > 0, "the product heat map shows no bright cell"
    page.select_option("#mode", "fast")
    page.click("#execute")
    page.wait_for_function("document.querySelector('#exec-status').dataset.success !== undefined", timeout=120_000)
    assert page.get_attribute("#exec-status", "data-success") == "true"
    page.wait_for_function("document.querySelectorAll('#exec-media img, #exec-media video').length >= 3",
                           timeout=30_000)
    page.wait_for_function("""() => { const v = document.querySelector('#exec-media video');
        return v ? v.readyState >= 2 && v.duration > 0 : document.querySelector('#exec-media img').naturalWidth > 0; }""",
                           timeout=30_000)  # the browser decodes the execution video
    _shot(page, tmp_path, "executed")


def test_viewer_shows_errors_with_their_remedy(page):
    page.fill("#instruction", "put the purple elephants in a line")
    page.press("#instruction", "Enter")
    page.wait_for_function("document.querySelector('#status').classList.contains('error')", timeout=30_000)
    text = page.text_content("#status")
    assert text.startswith("error: could not place the words") and "\n  fix: " in text


def test_viewer_takes_an_uploaded_scene(page):
    from servicekit import ROOT

    page.set_input_files("#upload", str(ROOT / "examples" / "scenes" / "format-example.json"))
    page.wait_for_function("document.querySelector('#scene-info').textContent.startsWith('format-example.json')")
    assert page.text_content("#scene-info") == "format-example.json: 3 objects"
    page.fill("#instruction", "put the bowl to the left of the letter L")
    page.press("#instruction", "Enter")
    page.wait_for_selector("#actions tbody tr", timeout=60_000)
    assert page.eval_on_selector_all("#goals li", "els => els.map(e => e.dataset.pattern)") == ["spatial"]
