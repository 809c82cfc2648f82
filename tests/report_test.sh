#!/usr/bin/env bash
# qpole reproduce --quick end to end into a temporary directory, then its
# report.html in headless Chromium: every figure must decode with a non-zero
# size and the page must log no console error. A screenshot is kept as a test
# artifact. Chromium is required: without it the test fails (scripts/deps.sh
# installs it).
#
# usage: report_test.sh QPOLE SOURCE_DIR [ARTIFACT_DIR]
set -uo pipefail
qpole="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
root="$2"
artifacts="${3:-$(pwd)/test-artifacts}"
mkdir -p "$artifacts"

failures=0
ok() { :; }
bad() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

chromium_bin="$(command -v chromium || command -v chromium-browser || true)"
if [[ -z "$chromium_bin" ]]; then
  echo "FAIL: chromium is not installed, so report.html cannot be checked in a browser." >&2
  echo "      Install it with: sudo bash $root/scripts/deps.sh (Debian package 'chromium')." >&2
  exit 1
fi

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"

# Headless Chromium with nothing that reaches the network. Prints the DOM
# after the page has loaded (virtual time), its log on stderr.
browse() {
  local profile
  profile="$(mktemp -d "$work/profile.XXXXXX")"
  timeout 120 "$chromium_bin" --headless --no-sandbox --disable-gpu --disable-quic \
    --no-first-run --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$profile" --enable-logging=stderr --v=1 \
    --virtual-time-budget=10000 "$@"
}

# Reads data-figures and data-rendered from the render check in a dumped DOM.
render_counts() {
  local dom="$1"
  local figures rendered
  figures="$(grep -o 'data-figures="[0-9]*"' "$dom" | head -1 | grep -o '[0-9]*')"
  rendered="$(grep -o 'data-rendered="[0-9]*"' "$dom" | head -1 | grep -o '[0-9]*')"
  echo "${figures:-none} ${rendered:-none}"
}

console_errors() {
  # Chromium logs every console message of the page, including failed
  # resource loads ("Failed to load resource: net::ERR_..."), as
  # "...:CONSOLE:line] ..." (older versions "CONSOLE(line)]"); its own
  # background chatter is not the page's.
  grep -E ':CONSOLE[:(][0-9]+\)?\]' "$1" || true
}

# 1. The checks can fail: a page with a broken image and a console error.
cat >control.html <<'EOF'
<!DOCTYPE html><html><head><meta charset="utf-8"><script>
window.addEventListener('load', function () {
  var imgs = document.querySelectorAll('img.figure'), ok = 0;
  for (var i = 0; i < imgs.length; i++) if (imgs[i].naturalWidth > 0) ok++;
  var el = document.getElementById('render-check');
  el.setAttribute('data-figures', String(imgs.length));
  el.setAttribute('data-rendered', String(ok));
  console.error('control page error');
});
</script></head><body><span id="render-check"></span>
<img class="figure" src="data:image/png;base64,bm90IGEgcG5n"></body></html>
EOF
browse --dump-dom "file://$work/control.html" >control.dom 2>control.log
read -r cf cr <<<"$(render_counts control.dom)"
[[ "$cf" == 1 && "$cr" == 0 ]] || bad "control page: figures=$cf rendered=$cr, want 1 and 0 (render check broken?)"
[[ -n "$(console_errors control.log)" ]] || bad "control page: its console error was not seen in Chromium's log"

# 2. The quick reproduction, from a directory without configs/ (so the
#    source tree's studies are found).
start=$(date +%s)
if ! "$qpole" reproduce --quick --out "$work/r" --jobs 2 -q >reproduce.out 2>reproduce.err; then
  cat reproduce.out reproduce.err >&2
  bad "qpole reproduce --quick failed"
  exit 1
fi
echo "report_test: qpole reproduce --quick took $(( $(date +%s) - start )) s"
grep -q "report: $work/r/report.html" reproduce.out || bad "reproduce does not print where the report is"
html="$work/r/report.html"
[[ -s "$html" ]] || { bad "no report.html"; exit 1; }
# Every study but those run only on request (study.on_request).
nstudies=$(grep -L '^on_request = true' "$root"/configs/studies/*.toml | wc -l)
[[ $nstudies -lt $(ls "$root"/configs/studies/*.toml | wc -l) ]] || bad "no study is on request"
[[ $(ls -d "$work"/r/*/study.json | wc -l) -eq $nstudies ]] || bad "not every study of configs/studies was run"
[[ ! -e "$work"/r/rainbow_each_tuned ]] || bad "the on-request study ran in the main reproduction"
[[ -s "$work/r/findings.json" && -s "$work/r/reproduce.json" ]] || bad "findings.json or reproduce.json missing"

# 3. The file: self-contained, every figure inline, every claim judged.
grep -q 'src="http' "$html" && bad "report.html loads something over http (src)"
grep -q 'href="http' "$html" && bad "report.html links over http (href)"
grep -q '<link' "$html" && bad "report.html has a <link> element"
nimg=$(grep -o '<img class="figure"' "$html" | wc -l)
npng=$(ls "$work"/r/*/figures/*.png | wc -l)
[[ $nimg -gt 0 && $nimg -eq $npng ]] || bad "report.html inlines $nimg figures, the study directories hold $npng PNGs"
nclaims=$(grep -c '^\[\[claim\]\]' "$root/configs/claims.toml")
nverdicts=$(grep -o '<span class="verdict ' "$html" | wc -l)
[[ $nverdicts -eq $nclaims ]] || bad "findings table has $nverdicts verdicts, configs/claims.toml $nclaims claims"
# The seed report's reproduction, and only it, is titled as its recheck.
grep -q "<h1>Cart-Pole control using Q-learning: the findings, rechecked with many seeds</h1>" "$html" || bad "report.html lacks the seed report's title"
# Each claim's row names who makes it: the seed report or Hessel et al.
grep -q "<th style=\"width:28%\">claim</th><th>source</th>" "$html" || bad "report.html's findings table has no source column"
grep -q "</td><td>the seed report, Fig. 3a" "$html" || bad "report.html's rows do not name the seed report as a claim's source"
grep -q "</td><td>Hessel et al. 2018 (Rainbow), Fig. 1</td>" "$html" || bad "report.html's rows do not name Hessel et al. as a claim's source"
# Its figures carry the report's numbers (Fig. 2, Fig. 3a, Fig. 3c.1, ...),
# its tables Fig. 1 and Fig. 5 included; none says "Figure N (the seed
# report's Fig. M)" any more.
for n in 1 2 3 4 5 6 7 8 9; do
  grep -qE "<figcaption>Fig\. ${n}([a-z]+)?(\.[0-9]+)?\. " "$html" || bad "the seed report's Fig. $n is missing"
done
grep -q "the seed report's Fig\." "$html" && bad "a caption still says \"(the seed report's Fig. N)\""
grep -q '<td class="num">600</td>' "$html" || bad "Fig. 5 lacks the second layer's 600 parameters"

# 4. Resumable: the same command again trains nothing.
"$qpole" reproduce --quick --out "$work/r" --jobs 2 -q >again.out 2>&1 || bad "second reproduce failed"
grep -q ", 0 run(s) trained" again.out || bad "second reproduce trained runs again: $(head -1 again.out)"

# 5. In the browser: every figure decodes, nothing is logged as an error.
browse --dump-dom "file://$html" >report.dom 2>report.log
read -r figures rendered <<<"$(render_counts report.dom)"
[[ "$figures" == "$nimg" ]] || bad "browser sees $figures figures, the file has $nimg"
[[ "$rendered" == "$nimg" ]] || bad "only $rendered of $nimg figures rendered with a non-zero size"
errors="$(console_errors report.log)"
[[ -z "$errors" ]] || bad "the page logged errors: $errors"

# 6. A screenshot of the top of the page, kept in the build tree.
rm -f "$artifacts/report.png"
browse --window-size=1280,2400 --screenshot="$artifacts/report.png" "file://$html" \
  >screenshot.log 2>&1 || true
if [[ "$(head -c 8 "$artifacts/report.png" 2>/dev/null | od -An -tx1 | tr -d ' \n')" != "89504e470d0a1a0a" ]]; then
  bad "no screenshot written to $artifacts/report.png"
  tail -5 screenshot.log >&2
fi
cp "$html" "$artifacts/report.html"

# 7. The animation of the best DQN-family run: it is there, and it plays.
#    Its fragment alone on a page, screenshotted after 0.1 s and after 3 s of
#    virtual time: the pole's region of the canvas must differ between the two
#    and show the pole's colour.
nanim=$(grep -o '<div class="qpole-animation"' "$html" | wc -l)
[[ $nanim -gt 0 ]] || bad "report.html has no animation of a trained agent"
python3 - "$html" "$work/anim.html" <<'PY'
import re, sys
html = open(sys.argv[1]).read()
m = re.search(r'<div class="qpole-animation".*?</script>\n</div>', html, re.S)
open(sys.argv[2], "w").write(
    '<!DOCTYPE html><html><head><meta charset="utf-8"><style>body{margin:0}</style></head><body>'
    + (m.group(0) if m else "") + "</body></html>")
PY
pole_region() {  # the canvas rows 120..295, columns 150..450, as raw RGB
  ffmpeg -loglevel error -i "$1" -vf crop=300:175:151:121 -f rawvideo -pix_fmt rgb24 - 2>/dev/null
}
for t in 100 3000; do
  profile="$(mktemp -d "$work/profile.XXXXXX")"
  timeout 120 "$chromium_bin" --headless --no-sandbox --disable-gpu --no-first-run \
    --disable-background-networking --user-data-dir="$profile" --window-size=700,500 \
    --virtual-time-budget=$t --screenshot="$work/anim-$t.png" "file://$work/anim.html" >/dev/null 2>&1 || true
  pole_region "$work/anim-$t.png" >"$work/anim-$t.rgb"
  cp "$work/anim-$t.png" "$artifacts/animation-$t.png" 2>/dev/null || true
done
if [[ ! -s "$work/anim-100.rgb" || ! -s "$work/anim-3000.rgb" ]]; then
  bad "no screenshots of the animation (chromium or ffmpeg failed)"
elif cmp -s "$work/anim-100.rgb" "$work/anim-3000.rgb"; then
  bad "the animation does not advance: the pole's region is the same after 0.1 s and 3 s"
else
  python3 -c "
import sys
d = open('$work/anim-3000.rgb', 'rb').read()
n = sum(1 for i in range(0, len(d) - 2, 3) if abs(d[i]-202) < 8 and abs(d[i+1]-152) < 8 and abs(d[i+2]-101) < 8)
sys.exit(0 if n > 200 else 1)" || bad "the animation's screenshot shows no pole in the pole's region"
fi

if [[ $failures -ne 0 ]]; then
  echo "report_test: $failures check(s) failed" >&2
  exit 1
fi
echo "report_test: ok ($nimg figures rendered, $nclaims claims; screenshot $artifacts/report.png)"
