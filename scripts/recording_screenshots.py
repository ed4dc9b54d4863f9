"""Screenshots of a recording.html at given times of the run, in headless Chromium.

For looking at what a recording shows (docs/visualization.md) without a display: a copy of the
page (the original is not touched) gets a script that pauses the animation at time T and, with
--whole, switches the camera to the fixed view of the whole run; Chromium (Debian's `chromium`
package) renders it and saves a PNG per time.

    python scripts/recording_screenshots.py out/run/recording.html --times 2,150 --out docs/images/NAME
        [--whole] [--size 1200,760] [--budget-ms 20000]

writes NAME_t2.png, NAME_t150.png (NAME_t150_whole.png with --whole).
"""

import argparse
import os
import pathlib
import shutil
import subprocess
import tempfile

SEEK = """
<script>
window.addEventListener("load", function () {
  let n = 0;
  const timer = setInterval(function () {
    if (viewer.animator.playing) { viewer.animator.pause(); }
    viewer.animator.seek(%(t)g);
    if (%(whole)s && n === 5) { document.getElementById("auvms-camera").click(); }
    if (++n > 40) { clearInterval(timer); }
  }, 50);
});
</script>
"""


def screenshot(page: pathlib.Path, t: float, png: pathlib.Path, whole: bool, size: str, budget_ms: int):
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        raise SystemExit("recording_screenshots: no chromium (apt install chromium)")
    text = page.read_text()
    with tempfile.TemporaryDirectory() as tmp:
        copy = pathlib.Path(tmp) / "page.html"
        copy.write_text(text.replace("</body>", SEEK % {"t": t, "whole": "true" if whole else "false"} + "</body>", 1))
        shot = pathlib.Path(tmp) / "shot.png"
        subprocess.run([chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                        "--disable-background-networking", "--disable-component-update", "--disable-sync",
                        f"--user-data-dir={tmp}/profile", f"--window-size={size}", f"--virtual-time-budget={budget_ms}",
                        f"--screenshot={shot}", copy.as_uri()], check=True, capture_output=True, timeout=300)
        png.parent.mkdir(parents=True, exist_ok=True)
        tmp_png = png.with_name(f".{png.name}.tmp")
        shutil.copyfile(shot, tmp_png)
        os.replace(tmp_png, png)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("page")
    parser.add_argument("--times", default="2")
    parser.add_argument("--out", required=True, help="path prefix of the PNGs")
    parser.add_argument("--whole", action="store_true", help="the fixed view of the whole run, not the following camera")
    parser.add_argument("--size", default="1200,760")
    parser.add_argument("--budget-ms", type=int, default=20000)
    args = parser.parse_args()
    for t in (float(x) for x in args.times.split(",")):
        png = pathlib.Path(f"{args.out}_t{t:g}{'_whole' if args.whole else ''}.png")
        screenshot(pathlib.Path(args.page), t, png, args.whole, args.size, args.budget_ms)
        print("wrote", png)


if __name__ == "__main__":
    main()
