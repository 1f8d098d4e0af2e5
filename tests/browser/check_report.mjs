// Loads a softik report in Debian's headless Chromium and checks what a person would see:
// the page loads with no console errors, no failed requests and no page errors; the <video>
// reports a finite duration > 0; the badge is present. Saves a screenshot.
// usage: node check_report.mjs REPORT_DIR/index.html SCREENSHOT.png [CHROMIUM]
// Prints one JSON line {"duration": s, "console_errors": [...], "failed": [...], "badge": "PASS"}
// and exits 0 when every check holds, 1 otherwise.
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { pathToFileURL } from "node:url";
import puppeteer from "puppeteer-core";

const [page_path, screenshot, chromium = "/usr/bin/chromium"] = process.argv.slice(2);
if (!page_path || !screenshot) {
  console.error("usage: node check_report.mjs INDEX_HTML SCREENSHOT_PNG [CHROMIUM]");
  process.exit(2);
}
const profile = fs.mkdtempSync(path.join(os.tmpdir(), "softik-chromium-"));
const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  userDataDir: profile,
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--autoplay-policy=no-user-gesture-required"],
});
const result = { duration: null, console_errors: [], page_errors: [], failed: [], badge: null };
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1280, height: 900 });
  page.on("console", (m) => { if (m.type() === "error") result.console_errors.push(m.text()); });
  page.on("pageerror", (e) => result.page_errors.push(String(e)));
  // A <video preload="metadata"> request is aborted by design once the metadata is read
  page.on("requestfailed", (r) => {
    const why = r.failure()?.errorText ?? "";
    if (r.resourceType() === "media" && why === "net::ERR_ABORTED") return;
    result.failed.push(r.url() + " " + why);
  });
  page.on("response", (r) => { if (r.status() >= 400) result.failed.push(r.url() + " HTTP " + r.status()); });
  await page.goto(pathToFileURL(path.resolve(page_path)).href, { waitUntil: "load", timeout: 30000 });
  result.badge = await page.$eval("#badge", (e) => e.textContent.trim()).catch(() => null);
  // The report's own script writes the duration into data-duration on loadedmetadata
  await page.waitForFunction(() => {
    const v = document.querySelector("video");
    return v && v.hasAttribute("data-duration");
  }, { timeout: 20000 }).catch(() => {});
  result.duration = await page.$eval("video", (v) => Number(v.getAttribute("data-duration"))).catch(() => null);
  await page.screenshot({ path: screenshot, fullPage: true });
} finally {
  await browser.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
console.log(JSON.stringify(result));
const ok = result.duration !== null && Number.isFinite(result.duration) && result.duration > 0 &&
  result.console_errors.length === 0 && result.page_errors.length === 0 && result.failed.length === 0 &&
  result.badge !== null;
process.exit(ok ? 0 : 1);
