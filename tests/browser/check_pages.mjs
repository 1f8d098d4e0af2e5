// Loads softik's nightly, history and diff pages in Debian's headless Chromium at the given
// widths and checks what a person would see: no console errors, no page errors, no failed
// requests, no horizontal scrolling of the page, every <img> loaded (complete, naturalWidth > 0).
// On a diff page it also switches through the overlay, blink and slider views and the failing-
// only filter; on a nightly page it reads the trend charts' hover texts.
// usage: node check_pages.mjs OUT_DIR WIDTHS PAGE.html... (WIDTHS e.g. 1280,420; screenshots go
// to OUT_DIR/<page stem>-<width>.png)
// Prints one JSON line {"pages": [{page, width, scroll_width, console_errors, page_errors,
// failed, broken_images, images, trend_titles, modes}]} and exits 0 when every check holds.
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { pathToFileURL } from "node:url";
import puppeteer from "puppeteer-core";

const [out_dir, widths_text, ...pages] = process.argv.slice(2);
if (!out_dir || !widths_text || pages.length === 0) {
  console.error("usage: node check_pages.mjs OUT_DIR WIDTHS PAGE.html...");
  process.exit(2);
}
const chromium = process.env.CHROMIUM || "/usr/bin/chromium";
const profile = fs.mkdtempSync(path.join(os.tmpdir(), "softik-chromium-"));
const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  userDataDir: profile,
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"],
});
const results = [];
let ok = true;
try {
  for (const page_path of pages) {
    for (const width of widths_text.split(",").map(Number)) {
      const r = { page: page_path, width, scroll_width: null, console_errors: [], page_errors: [], failed: [],
                  broken_images: [], images: 0, trend_titles: 0, modes: [] };
      const page = await browser.newPage();
      await page.setViewport({ width, height: 900 });
      page.on("console", (m) => { if (m.type() === "error") r.console_errors.push(m.text()); });
      page.on("pageerror", (e) => r.page_errors.push(String(e)));
      // A <video preload="metadata"> request is aborted by design once the metadata is read
      page.on("requestfailed", (q) => {
        const why = q.failure()?.errorText ?? "";
        if (q.resourceType() === "media" && why === "net::ERR_ABORTED") return;
        r.failed.push(q.url() + " " + why);
      });
      await page.goto(pathToFileURL(path.resolve(page_path)).href, { waitUntil: "load", timeout: 30000 });
      const measure = () => page.evaluate(() => {
        const imgs = [...document.images];
        return {
          scroll_width: document.documentElement.scrollWidth,
          inner_width: window.innerWidth,
          images: imgs.length,
          broken: imgs.filter((i) => !i.complete || i.naturalWidth === 0).map((i) => i.getAttribute("src")),
          trend_titles: [...document.querySelectorAll("svg.trend circle.pt title")].filter((t) => /night .*\nrevision .*\n.+: /.test(t.textContent)).length,
        };
      });
      let m = await measure();
      r.scroll_width = m.scroll_width;
      r.images = m.images;
      r.broken_images = m.broken;
      r.trend_titles = m.trend_titles;
      let scrolls = m.scroll_width > m.inner_width;
      // A diff page: every view and the filter, with no errors and no sideways scroll
      if (await page.$("input[name=mode]")) {
        for (const mode of ["overlay", "blink", "slider", "sbs"]) {
          await page.click(`input[name=mode][value=${mode}]`);
          await new Promise((res) => setTimeout(res, 700));
          const body = await page.evaluate(() => document.body.className);
          const vm = await measure();
          r.modes.push({ mode, body, scroll_width: vm.scroll_width });
          scrolls = scrolls || vm.scroll_width > vm.inner_width;
          ok = ok && body.includes("mode-" + mode);
        }
        await page.click("#failing-only");
      }
      const shot = path.join(out_dir, path.basename(page_path, ".html") + "-" + path.basename(path.dirname(page_path)) + "-" + width + ".png");
      await page.screenshot({ path: shot, fullPage: true });
      await page.close();
      r.scrolls = scrolls;
      ok = ok && !scrolls && r.console_errors.length === 0 && r.page_errors.length === 0 && r.failed.length === 0 &&
           r.broken_images.length === 0;
      results.push(r);
    }
  }
} finally {
  await browser.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
console.log(JSON.stringify({ ok, pages: results }));
process.exit(ok ? 0 : 1);
