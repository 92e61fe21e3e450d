"""Open the built docs site in headless Chromium and check every page.

Serves ``docs/_build/html`` on a localhost port (``http.server`` in a
thread), visits every ``.html`` page with Playwright driving Debian's
Chromium (``/usr/bin/chromium``, no browser download) and checks that

* the page loads with no console error, no uncaught exception and no failed
  request (a request to another host counts as failed: the site must work
  offline);
* every ``<img>`` has loaded (``naturalWidth > 0``);
* every internal ``<a href>`` resolves to a file of the build and, with a
  ``#fragment``, to an element of that page with that id;
* on each env page (``envs/<slug>.html``) and the landing page the GIF
  (``img.env-gif``) renders: a screenshot of the element is not blank,
  judged by its pixels (grey-level standard deviation and distinct colours).

Prints a table of the pages and the screenshots' sizes, then every failure;
exits with status 1 on any failure. Usage::

    python docs/_scripts/check_site.py [docs/_build/html] [--out docs/_build/site_check]
"""

from __future__ import annotations

import argparse
import functools
import http.server
import sys
import threading
from collections.abc import Sequence
from dataclasses import dataclass, field
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

__all__ = ["PageReport", "check_site", "main"]

DOCS = Path(__file__).resolve().parents[1]
CHROMIUM = "/usr/bin/chromium"
# as root in a container: no sandbox; nothing that phones home
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
#: A GIF screenshot is blank below either figure.
MIN_STD = 8.0
MIN_COLOURS = 16


@dataclass
class PageReport:
    """What one page's visit found.

    Attributes
    ----------
    path : str
        The page, relative to the site's root.
    images : int
        ``<img>`` elements on the page.
    internal_links : int
        Internal ``<a href>`` checked.
    screenshot : str
        ``WxH`` of the GIF's screenshot, with its grey-level standard deviation
        and distinct colours, or empty where the page has no GIF to check.
    failures : list of str
        Every failure, one sentence each.
    """

    path: str
    images: int = 0
    internal_links: int = 0
    screenshot: str = ""
    failures: list[str] = field(default_factory=list)


class _Ids(HTMLParser):
    """Collect the ``id`` (and ``name``) attributes of an HTML file."""

    def __init__(self) -> None:
        super().__init__()
        self.ids: set[str] = set()

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        for key, value in attrs:
            if key == "id" or (key == "name" and tag == "a"):
                if value:
                    self.ids.add(value)


@functools.cache
def _ids_of(path: Path) -> frozenset[str]:
    """Return the element ids of a built HTML file."""
    parser = _Ids()
    parser.feed(path.read_text(encoding="utf-8", errors="replace"))
    return frozenset(parser.ids)


def _serve(root: Path) -> tuple[http.server.ThreadingHTTPServer, str]:
    """Serve ``root`` on a free localhost port in a daemon thread; return it and its URL."""

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, format: str, *args: object) -> None:
            pass

    handler = functools.partial(Quiet, directory=str(root))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server, f"http://127.0.0.1:{server.server_address[1]}/"


def _target_file(root: Path, url_path: str) -> Path:
    """Return the file a site path serves (``a/`` -> ``a/index.html``)."""
    rel = unquote(url_path).lstrip("/")
    target = root / rel
    if rel == "" or rel.endswith("/") or target.is_dir():
        target = target / "index.html"
    return target


def _blankness(png: Path) -> tuple[str, bool]:
    """Return a description of a screenshot and whether it is blank (by its pixels)."""
    from PIL import Image, ImageStat

    with Image.open(png) as image:
        rgb = image.convert("RGB")
        std = ImageStat.Stat(rgb.convert("L")).stddev[0]
        colours = len(rgb.getcolors(maxcolors=1 << 24) or [])
        size = f"{rgb.width}x{rgb.height}"
    blank = std < MIN_STD or colours < MIN_COLOURS
    return f"{size} std {std:.1f}, {colours} colours", blank


_PAGE_STATE = """
async () => {
  // MathJax typesets after the load event and then fetches its fonts: wait for both
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
    await MathJax.startup.promise;
  }
  await document.fonts.ready;
  const images = Array.from(document.images);
  for (const img of images) { img.loading = "eager"; }
  await Promise.all(images.map((img) => img.complete ? null : new Promise((done) => {
    img.addEventListener("load", done); img.addEventListener("error", done);
    setTimeout(done, 10000);
  })));
  return {
    images: images.map((img) => ({src: img.currentSrc || img.src, width: img.naturalWidth})),
    links: Array.from(document.querySelectorAll("a[href]")).map((a) => a.href),
  };
}
"""


def check_site(html: Path, out: Path, chromium: str = CHROMIUM) -> list[PageReport]:
    """Visit every page of the built site ``html``; write GIF screenshots into ``out``.

    Returns
    -------
    list of PageReport
        One per page, in path order.
    """
    from playwright.sync_api import sync_playwright

    root = html.resolve()
    pages = sorted(p.relative_to(root).as_posix() for p in root.rglob("*.html"))
    out.mkdir(parents=True, exist_ok=True)
    server, base = _serve(root)
    origin = urlsplit(base).netloc
    reports: list[PageReport] = []
    try:
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
            context = browser.new_context(viewport={"width": 1280, "height": 900})
            page = context.new_page()
            events: list[str] = []

            def on_console(msg: object) -> None:
                if msg.type == "error":  # type: ignore[attr-defined]
                    events.append(f"console error: {msg.text}")  # type: ignore[attr-defined]

            def on_route(route: object) -> None:
                url = route.request.url  # type: ignore[attr-defined]
                if urlsplit(url).netloc not in (origin, ""):
                    events.append(f"request to another host: {url}")
                    route.abort()  # type: ignore[attr-defined]
                else:
                    route.continue_()  # type: ignore[attr-defined]

            page.on("console", on_console)
            page.on("pageerror", lambda exc: events.append(f"uncaught exception: {exc}"))
            page.on(
                "requestfailed",
                lambda req: events.append(f"request failed: {req.url} ({req.failure})"),
            )
            page.on(
                "response",
                lambda resp: (
                    events.append(f"HTTP {resp.status}: {resp.url}") if resp.status >= 400 else None
                ),
            )
            page.route("**/*", on_route)
            for rel in pages:
                report = PageReport(rel)
                events.clear()
                try:
                    page.goto(base + rel, wait_until="load", timeout=60_000)
                    state = page.evaluate(_PAGE_STATE)
                except Exception as exc:  # a page that does not load is a failure, not a crash
                    report.failures.append(f"did not load: {exc}")
                    reports.append(report)
                    continue
                report.images = len(state["images"])
                for img in state["images"]:
                    if not img["width"]:
                        report.failures.append(f"broken image: {img['src']}")
                for href in state["links"]:
                    parts = urlsplit(href)
                    if parts.scheme not in ("http", "https") or parts.netloc != origin:
                        continue
                    report.internal_links += 1
                    target = _target_file(root, parts.path)
                    if not target.is_file():
                        report.failures.append(f"broken link: {href}")
                    elif parts.fragment and target.suffix == ".html":
                        if unquote(parts.fragment) not in _ids_of(target):
                            report.failures.append(f"missing anchor: {href}")
                if (rel.startswith("envs/") and rel != "envs/index.html") or rel == "index.html":
                    gif = page.locator("img.env-gif").first
                    if not gif.count():
                        report.failures.append("no GIF (img.env-gif) on the page")
                    elif not gif.evaluate("(img) => img.complete && img.naturalWidth > 0"):
                        report.failures.append("the GIF did not load")
                    else:
                        gif.scroll_into_view_if_needed()
                        page.wait_for_timeout(300)  # a few GIF frames
                        shot = out / (rel.replace("/", "_").removesuffix(".html") + ".png")
                        gif.screenshot(path=str(shot))
                        report.screenshot, blank = _blankness(shot)
                        if blank:
                            report.failures.append(f"blank GIF screenshot ({report.screenshot})")
                report.failures += events
                reports.append(report)
            browser.close()
    finally:
        server.shutdown()
    return reports


def main(argv: Sequence[str] | None = None) -> int:
    """Check the built site; print the table; return 1 on any failure."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "html", type=Path, nargs="?", default=DOCS / "_build" / "html", help="the built site"
    )
    parser.add_argument("--out", type=Path, default=DOCS / "_build" / "site_check")
    parser.add_argument("--chromium", default=CHROMIUM)
    args = parser.parse_args(argv)
    if not (args.html / "index.html").is_file():
        print(f"no built site at {args.html} (run sphinx-build first)", file=sys.stderr)
        return 2
    reports = check_site(args.html, args.out, args.chromium)
    width = max(len(r.path) for r in reports)
    print(f"{'page':<{width}}  result  images  links  GIF screenshot")
    for r in reports:
        result = "ok" if not r.failures else "FAIL"
        print(
            f"{r.path:<{width}}  {result:<6}  {r.images:>6}  {r.internal_links:>5}  {r.screenshot}"
        )
    failures = [(r.path, f) for r in reports for f in r.failures]
    shots = sum(bool(r.screenshot) for r in reports)
    print(
        f"\n{len(reports)} pages, {sum(r.images for r in reports)} images, "
        f"{sum(r.internal_links for r in reports)} internal links, {shots} GIF screenshots "
        f"(in {args.out}); {len(failures)} failures"
    )
    for path, failure in failures:
        print(f"FAIL {path}: {failure}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
