#!/usr/bin/env bash
# `qpole judge` gives the verdict bytes of `qpole report` on a study whose
# runs carry the same values: a tiny tabular study with three [variants] is
# swept (at fixed seeds, and again with --decide), each run's metrics are
# exported into a values CSV (point = variant, seed = seed index), and judge
# on that CSV, with the same claims less their `study` lines, must give every
# claim the same findings.json object as report: verdict, reason, alpha,
# margin, seeds, look(s), measured lines, comparisons with every interval and
# p-value, and the ratio interval, byte for byte. Dropped from the
# comparison: only the `measured` lines of claims on `auc`, the one metric
# the study's summary.json summarises, whose point-mean intervals the report
# quotes from summary.json (bootstrapped from the study's seed) while judge,
# having no summary.json, computes them with the findings' seed (report/
# judge_values.h); their point estimates and run counts are still compared.
# Then: the outputs (--json, --out, the summary lines) and bad input (one
# line on stderr, exit 2, nothing written).
# Usage: judge_test.sh QPOLE_BINARY SOURCE_DIR
set -u
source "$(dirname "$0")/lib.sh" "$@"

# The study: 3 variants x 8 seeds of tabular Q-learning, 400 episodes each.
cat >tiny.toml <<EOF
[study]
name = "tiny"
description = "judge_test.sh"
base = "$src/configs/seed/tabular.toml"
seed = 11
seeds = 8
metrics = ["auc"]
[set]
tabular.episodes = 400
eval.episodes = 3
tabular.bins = [6, 6, 12, 12]
[variants]
slow = { "tabular.alpha" = 0.05 }
mid = { "tabular.alpha" = 0.2 }
fast = { "tabular.alpha" = 1.0 }
EOF
# Every kind of claim, on plain, summarised and censored metrics.
cat >claims.toml <<'EOF'
[[claim]]
id = "mid_best_auc"
text = "alpha 0.2 learns most"
study = "tiny"
metric = "auc"
kind = "best"
point = { variant = "mid" }

[[claim]]
id = "fast_worst_final"
text = "alpha 1.0 ends worst"
study = "tiny"
metric = "final_avg_return"
kind = "worst"
point = { variant = "fast" }

[[claim]]
id = "slow_best_among"
text = "alpha 0.05 beats alpha 1.0 at its best"
study = "tiny"
metric = "best_avg_return"
kind = "best"
point = { variant = "slow" }
among = [{ variant = "slow" }, { variant = "fast" }]

[[claim]]
id = "mid_better_fast"
text = "alpha 0.2 beats alpha 1.0"
study = "tiny"
metric = "auc"
kind = "better"
point = { variant = "mid" }
other = { variant = "fast" }

[[claim]]
id = "mid_reaches_sooner"
text = "alpha 0.2 reaches 195 sooner than alpha 0.05"
study = "tiny"
metric = "episodes_to_195"
kind = "better"
point = { variant = "mid" }
other = { variant = "slow" }

[[claim]]
id = "mid_twice_fast"
text = "alpha 0.2's final return is about twice alpha 1.0's"
study = "tiny"
metric = "final_avg_return"
kind = "ratio"
point = { variant = "mid" }
other = { variant = "fast" }
ratio = 2.0
ratio_low = 1.5
ratio_high = 2.5

[[claim]]
id = "mid_above_20"
text = "alpha 0.2's best average is above 20"
study = "tiny"
metric = "best_avg_return"
kind = "above"
threshold = 20
point = { variant = "mid" }

[[claim]]
id = "all_above_auc"
text = "every alpha's area under the curve is above 15"
study = "tiny"
metric = "auc"
kind = "above"
threshold = 15
EOF
grep -v '^study = ' claims.toml >judge_claims.toml

# export_values STUDY_DIR CSV: one row per finished run, its metrics as the
# report reads them (studies/aggregate.h ReadMetric): episodes_to_195 is
# avg_195.episode + 1, inf when never reached; a null metric is 'diverged'.
export_values() {
  python3 - "$1" "$2" <<'EOF'
import json, os, sys
study_dir, out = sys.argv[1], sys.argv[2]
study = json.load(open(os.path.join(study_dir, "study.json")))
metrics = ["auc", "final_avg_return", "best_avg_return", "episodes_to_195"]
rows = ["point,seed," + ",".join(metrics)]
for run in study["runs"]:
    summary_file = os.path.join(study_dir, "runs", run["id"], "summary.json")
    if not os.path.exists(summary_file):
        continue
    s = json.load(open(summary_file))
    point = study["points"][run["point"]]["axes"]["variant"]
    seed = int(run["id"].rsplit("-s", 1)[1])
    cells = []
    for m in metrics:
        if m == "episodes_to_195":
            a = s["avg_195"]
            cells.append(repr(float(a["episode"] + 1)) if a["reached"] else "inf")
        else:
            cells.append("diverged" if s[m] is None else repr(float(s[m])))
    rows.append(point + "," + str(seed) + "," + ",".join(cells))
open(out, "w").write("\n".join(rows) + "\n")
EOF
}

# compare REPORT_FINDINGS JUDGE_FINDINGS: each claim's object, byte for byte
# (as JSON text), less the measured lines' intervals of claims on auc.
compare() {
  python3 - "$1" "$2" <<'EOF'
import json, re, sys
report = {c["id"]: c for c in json.load(open(sys.argv[1]))["claims"]}
judge = {c["id"]: c for c in json.load(open(sys.argv[2]))["claims"]}
bad = 0
if sorted(report) != sorted(judge):
    print("claims differ:", sorted(report), sorted(judge)); sys.exit(1)
for cid, r in report.items():
    j = judge[cid]
    if r["metric"] == "auc":
        strip = lambda lines: [re.sub(r" \[[^\]]*\]", "", l) for l in lines]
        r = dict(r, measured=strip(r["measured"]))
        j = dict(j, measured=strip(j["measured"]))
    a, b = json.dumps(r, indent=1), json.dumps(j, indent=1)
    if a != b:
        bad += 1
        print("claim %s differs:\n--- report\n%s\n--- judge\n%s" % (cid, a, b))
print("%d claims compared, %d differ" % (len(report), bad))
sys.exit(1 if bad else 0)
EOF
}

# 1. Fixed seeds: sweep, report, export, judge.
"$qpole" sweep tiny.toml --out tiny -q >"$work/out" 2>"$work/err" && ok || { bad "sweep"; cat "$work/err"; }
"$qpole" report tiny --claims claims.toml >"$work/out" 2>"$work/err" && ok || { bad "report"; cat "$work/err"; }
export_values tiny tiny.csv
"$qpole" judge tiny.csv --claims judge_claims.toml --json >judge.json 2>"$work/err" && ok || { bad "judge --json"; cat "$work/err"; }
compare tiny/findings.json judge.json && ok || bad "fixed seeds: judge differs from report"
# The verdicts are not all alike (the comparison would prove little).
[[ $(python3 -c "import json; print(len({c['verdict'] for c in json.load(open('judge.json'))['claims']}))") -ge 2 ]] &&
  ok || bad "every claim has the same verdict"

# 2. Seeds chosen by the data: sweep --decide (first look 5, cap 16) with
# its report, then judge --decide with the same plan on its runs. The values
# file is named tiny.csv, so that the claims' study is "tiny" as in the
# report (judge's other fields do not depend on the name).
"$qpole" sweep tiny.toml --out tinyd --decide --seeds 5 --max-seeds 16 --claims claims.toml -q \
  >"$work/out" 2>"$work/err" && ok || { bad "sweep --decide"; cat "$work/err"; }
mkdir -p d
export_values tinyd d/tiny.csv
"$qpole" judge d/tiny.csv --claims judge_claims.toml --decide --seeds 5 --max-seeds 16 --json \
  >judged.json 2>"$work/err" && ok || { bad "judge --decide"; cat "$work/err"; }
compare tinyd/findings.json judged.json && ok || bad "--decide: judge differs from report"
grep -q '"look": ' judged.json && ok || bad "judge --decide gives no look"

# 3. Outputs: --out writes findings.json (the --json bytes) and report.html;
# the summary has a line per claim.
"$qpole" judge tiny.csv --claims judge_claims.toml --out outdir >"$work/out" 2>"$work/err" && ok || bad "judge --out"
cmp -s judge.json outdir/findings.json && ok || bad "--out's findings.json differs from --json's"
grep -q 'alpha 0.2 learns most' outdir/report.html && grep -q 'id="study-tiny"' outdir/report.html &&
  ok || bad "report.html lacks the claims table or the runs"
"$qpole" judge tiny.csv --claims judge_claims.toml >"$work/out" 2>"$work/err" && ok || bad "judge summary"
[[ $(grep -cE '^  [a-z_0-9]+: (holds|does not hold|no meaningful difference|inconclusive|not measured) \(' "$work/out") -eq 8 ]] &&
  ok || { bad "summary lines:"; cat "$work/out"; }

# 4. Bad input: exit 2, one clear line, nothing written.
one_line() {  # one_line NAME PATTERN ARGS...: exit 2, stderr one line matching, no nothing/
  local name="$1" pattern="$2"
  shift 2
  rm -rf nothing
  expect_error "$name" "$pattern" "$qpole" judge "$@" --out nothing
  [[ $(grep -c . "$work/err") -eq 1 ]] && ok || { bad "$name: stderr is not one line:"; cat "$work/err"; }
  [[ ! -e nothing ]] && ok || bad "$name: wrote nothing/"
}
sed 's/^point,seed/algo,seed/' tiny.csv >nopoint.csv
one_line "no point column" "no 'point' column \(columns: 'algo', 'seed', 'auc'" nopoint.csv --claims judge_claims.toml
cut -d, -f1,3- tiny.csv >noseed.csv
one_line "no seed column" "no 'seed' column" noseed.csv --claims judge_claims.toml
cut -d, -f1-5 tiny.csv >nocensored.csv
one_line "metric not a column" "claim 'mid_reaches_sooner': metric 'episodes_to_195' is no column .* \(columns: 'point', 'seed', 'auc', 'final_avg_return', 'best_avg_return'\)" \
  nocensored.csv --claims judge_claims.toml
{ head -1 tiny.csv; grep -v '^fast,' tiny.csv | tail -n +2; } >nofast.csv
one_line "absent point" "claim 'fast_worst_final': no point of .* is \{ variant = \"fast\" \} \(points: 'slow', 'mid'\)" \
  nofast.csv --claims judge_claims.toml
{ head -1 tiny.csv; grep -vE '^mid,[4-7],' tiny.csv | tail -n +2; } >fewmid.csv
one_line "too few seeds" "point 'mid' has 4 run\(s\) .*a verdict needs at least 5" fewmid.csv --claims judge_claims.toml
one_line "fewer than --seeds" "--decide's first look needs 10 \(--seeds\)" tiny.csv --claims judge_claims.toml --decide
{ cat tiny.csv; grep '^mid,3,' tiny.csv; } >dup.csv
one_line "duplicate run" "row 25 \(line 26\): point 'mid' seed 3 is given twice \(also row" dup.csv --claims judge_claims.toml
sed '3s/^\([a-z]*\),[0-9]*,/\1,2.5,/' tiny.csv >badseed.csv
one_line "non-integer seed" "row 2 \(line 3\), column 'seed': '2.5' is not an integer" badseed.csv --claims judge_claims.toml
sed '4s/^\([a-z]*,[0-9]*\),[^,]*,/\1,nan,/' tiny.csv >nan.csv
one_line "non-finite value" "row 3 \(line 4\), column 'auc': 'nan' is not finite; allowed: a finite number, or diverged" nan.csv --claims judge_claims.toml
sed '4s/^\([a-z]*,[0-9]*\),[^,]*,/\1,12x,/' tiny.csv >junk.csv
one_line "unparsable value" "row 3 \(line 4\), column 'auc': '12x' is not a number" junk.csv --claims judge_claims.toml
one_line "--seeds without --decide" "--seeds is given without --decide" tiny.csv --claims judge_claims.toml --seeds 5
one_line "missing claims file" "/nonexistent.toml" tiny.csv --claims /nonexistent.toml
# `qpole report` still requires `study`.
mkdir -p tiny2 && cp -r tiny/. tiny2/
expect_error "report without study" "study" "$qpole" report tiny2 --claims judge_claims.toml
# A diverged run counts as the worst in a rank claim, and a mean claim on it
# is not measured (the study's rule, verdicts/findings.h).
sed '/^mid,0,/s/^\([a-z]*,[0-9]*,[^,]*\),[^,]*,/\1,diverged,/' tiny.csv >diverged.csv
"$qpole" judge diverged.csv --claims judge_claims.toml --json >div.json 2>"$work/err" && ok || { bad "judge diverged"; cat "$work/err"; }
python3 - div.json <<'EOF' && ok || bad "a diverged run is not judged as in a study"
import json, sys
c = {c["id"]: c for c in json.load(open(sys.argv[1]))["claims"]}
ratio = c["mid_twice_fast"]
assert ratio["verdict"] == "not measured", ratio
assert ratio["reason"].startswith("1 run(s) of mid diverged"), ratio["reason"]
worst = c["fast_worst_final"]
assert any(m.startswith("mid: median") and "1 diverged" in m for m in worst["measured"]), worst
EOF

finish judge_test
