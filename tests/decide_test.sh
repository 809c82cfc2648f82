#!/usr/bin/env bash
# Seeds chosen by the data, end to end: `qpole sweep --decide` on a study
# whose claim is decided at the first look (10 seeds) and on one that needs
# three (10, 20, 40); `qpole reproduce --decide` of both killed with kill -9
# during a later look and run again gives the same bytes as an uninterrupted
# one; a reproduction without --decide reports fixed seeds and is titled by
# its studies (not as the seed report's); bad options, and claims naming a
# point or metric their study lacks, exit 2 with a clear message before
# anything runs.
# Usage: decide_test.sh QPOLE_BINARY SOURCE_DIR
set -u
source "$(dirname "$0")/lib.sh" "$@"

# A field of findings.json's claim ID: json_field DIR ID FIELD.
json_field() {
  python3 -c "import json,sys; c=[c for c in json.load(open(sys.argv[1]+'/findings.json'))['claims'] if c['id']==sys.argv[2]][0]; print(c.get(sys.argv[3]))" "$1" "$2" "$3"
}

mkdir studies
# write_study NAME ALPHAS: tabular, 600 episodes, a small table.
write_study() {
  cat >"studies/$1.toml" <<EOF
[study]
name = "$1"
description = "decide_test.sh"
base = "$src/configs/seed/tabular.toml"
seed = 5
seeds = 10
[set]
tabular.episodes = 600
eval.episodes = 3
tabular.bins = [6, 6, 12, 12]
[axes]
"tabular.alpha" = [$2]
EOF
}
write_study fast "0.1, 1.0"   # P(0.1 > 1.0) = 1 in the area under the curve
write_study slow "0.1, 0.2"   # P about 0.7: 10 and 20 seeds do not decide it
cat >claims.toml <<EOF
[[claim]]
id = "fast_better"
text = "alpha 0.1 learns more than alpha 1.0"
study = "fast"
metric = "auc"
kind = "better"
point = { "tabular.alpha" = 0.1 }
other = { "tabular.alpha" = 1.0 }

[[claim]]
id = "slow_better"
text = "alpha 0.1 learns more than alpha 0.2"
study = "slow"
metric = "auc"
kind = "better"
point = { "tabular.alpha" = 0.1 }
other = { "tabular.alpha" = 0.2 }
EOF

# One look: decided at 10 seeds, nothing more run.
"$qpole" sweep studies/fast.toml --out fast --decide --max-seeds 40 --claims claims.toml -q \
  >"$work/out" 2>"$work/err" && ok || { bad "sweep --decide fast"; cat "$work/err"; }
grep -qE "1 look\(s\), 10 seed\(s\) per point" "$work/out" && ok || bad "fast: $(cat "$work/out")"
[[ $(ls fast/runs | wc -l) -eq 20 ]] && ok || bad "fast has $(ls fast/runs | wc -l) runs, want 20"
[[ "$(json_field fast fast_better verdict)" == holds ]] && ok || bad "fast verdict $(json_field fast fast_better verdict)"
[[ "$(json_field fast fast_better look)" == 1 && "$(json_field fast fast_better seeds)" == 10 ]] && ok || bad "fast look/seeds"
# Three looks: 10, 20 and 40 seeds, decided at the third; the runs of the
# first looks are kept (80 run directories, not 140).
"$qpole" sweep studies/slow.toml --out slow --decide --max-seeds 40 --claims claims.toml -q \
  >"$work/out" 2>"$work/err" && ok || { bad "sweep --decide slow"; cat "$work/err"; }
grep -qE "3 look\(s\), 40 seed\(s\) per point; 80 run\(s\) trained" "$work/out" && ok || bad "slow: $(cat "$work/out")"
[[ $(ls slow/runs | wc -l) -eq 80 ]] && ok || bad "slow has $(ls slow/runs | wc -l) runs, want 80"
[[ "$(json_field slow slow_better look)" == 3 && "$(json_field slow slow_better seeds)" == 40 ]] && ok || bad "slow look $(json_field slow slow_better look)"
grep -q '"looks": \[' slow/decide.json && ok || bad "slow/decide.json lacks the looks"
grep -q "look 3 of 3" slow/report.html && ok || bad "slow/report.html does not say which look decided"
# Rerunning skips every run and gives the same findings.
cp slow/findings.json findings.before
"$qpole" sweep studies/slow.toml --out slow --decide --max-seeds 40 --claims claims.toml -q \
  >"$work/out" 2>&1 && grep -q "0 run(s) trained, 80 already finished" "$work/out" && ok || bad "rerun: $(cat "$work/out")"
cmp -s findings.before slow/findings.json && ok || bad "rerun changed findings.json"

# A study whose seeds are a seed_list keeps them under --decide: one sweep
# of the listed seeds, judged at fixed seeds (no decide.json).
sed -e 's/^name = "fast"/name = "listed"/' -e 's/^seeds = 10/seed_list = [100, 101, 102, 103, 104]/' \
  studies/fast.toml >listed.toml
sed -e 's/study = "fast"/study = "listed"/' claims.toml | awk '/^\[\[claim\]\]/{n++} n<2' >listed_claims.toml
"$qpole" sweep listed.toml --out listed --decide --claims listed_claims.toml -q \
  >"$work/out" 2>"$work/err" && ok || { bad "sweep --decide on a seed_list study"; cat "$work/err"; }
grep -qE "1 look\(s\), 5 seed\(s\) per point" "$work/out" && ok || bad "listed: $(cat "$work/out")"
[[ $(ls listed/runs | wc -l) -eq 10 && ! -e listed/decide.json ]] && ok || bad "listed: $(ls listed/runs | wc -l) runs (want 10), decide.json $(ls listed/decide.json 2>&1)"
grep -q '"seed": 104' listed/runs/p00-s004/summary.json && ok || bad "listed: the fifth run is not seed 104"

# reproduce --decide: an uninterrupted reference, and one killed with kill -9
# once the second study's later looks have started, then run again.
mkdir ref killed
(cd ref && "$qpole" reproduce --decide --studies ../studies --claims ../claims.toml --max-seeds 40 \
   --out out -q >../ref.log 2>&1) && ok || { bad "reproduce --decide"; cat ref.log; }
(cd killed && exec "$qpole" reproduce --decide --studies ../studies --claims ../claims.toml \
   --max-seeds 40 --out out --jobs 1 -q >/dev/null 2>&1) &
pid=$!
for _ in $(seq 1 1000); do
  n=$(ls killed/out/slow/runs/*/summary.json 2>/dev/null | wc -l)
  [[ $n -ge 26 ]] && break
  sleep 0.01
done
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
echo "kill -9 after $(ls killed/out/slow/runs/*/summary.json 2>/dev/null | wc -l) of slow's 80 runs"
[[ ! -e killed/out/findings.json ]] && ok || echo "note: the reproduction finished before kill -9"
(cd killed && "$qpole" reproduce --decide --studies ../studies --claims ../claims.toml --max-seeds 40 \
   --out out -q >../killed.log 2>&1) && ok || { bad "reproduce --decide after kill -9"; cat killed.log; }
diff -r -x timing.json -x report.html -x figures ref/out killed/out >diff.txt && ok || { bad "killed and resumed differs:"; head -20 diff.txt; }
[[ "$(json_field ref/out slow_better look)" == 3 ]] && ok || bad "reproduction: slow not at look 3"
grep -q '"decide"' ref/out/reproduce.json && ok || bad "reproduce.json lacks the looks"
# The check can fail: another plan gives other findings.
(cd ref && "$qpole" reproduce --decide --studies ../studies --claims ../claims.toml --max-seeds 20 \
   --out other -q >/dev/null 2>&1)
cmp -s ref/out/findings.json ref/other/findings.json && bad "--max-seeds 20 gave the same findings" || ok
# The plan is set before the data: a directory judged under one cap refuses
# another, before anything runs, and keeps its files.
(cd ref/out && find . -type f | sort | xargs sha256sum) >before.txt
(cd ref && "$qpole" reproduce --decide --studies ../studies --claims ../claims.toml --max-seeds 320 \
   --out out -q >../plan.log 2>&1); rc=$?
[[ $rc == 2 ]] && grep -q "was judged under the plan set before its data (looks at 10, 20, 40 seeds per point, alpha 0.05), and this run asks for another (looks at 10, 20, 40, 80, 160, 320" plan.log \
  && ok || { bad "reproduce --decide with another --max-seeds was not refused (rc $rc)"; cat plan.log; }
"$qpole" sweep studies/slow.toml --out slow --decide --max-seeds 80 --claims claims.toml -q >plan.log 2>&1; rc=$?
[[ $rc == 2 ]] && grep -q "rerun with --seeds 10 --max-seeds 40" plan.log \
  && ok || { bad "sweep --decide with another --max-seeds was not refused (rc $rc)"; cat plan.log; }
(cd ref/out && find . -type f | sort | xargs sha256sum) | cmp -s - before.txt && ok || bad "a refused plan changed ref/out"

# Without --decide: fixed seeds, and the report says so.
"$qpole" reproduce --studies studies --claims claims.toml --seeds 10 --out fixed -q >/dev/null 2>"$work/err" && ok || { bad "plain reproduce"; cat "$work/err"; }
grep -q '"seeds_chosen_by_data": false' fixed/findings.json && ok || bad "fixed findings.json"
grep -q "Seeds: fixed" fixed/report.html && ok || bad "fixed report.html does not say fixed seeds"
# A reproduction of the user's own studies is titled by them, not as the seed
# report's recheck; its claims stand under "claim" and "source".
grep -q "<h1>fast, slow: findings</h1>" fixed/report.html && ok || bad "fixed report.html: $(grep -o '<h1>[^<]*</h1>' fixed/report.html)"
grep -q '<th style="width:28%">claim</th><th>source</th>' fixed/report.html && ok || bad "fixed report.html's claim column"
grep -q "rechecked with many seeds" fixed/report.html && bad "fixed report.html is titled as the seed report's" || ok
"$qpole" report ref/out >/dev/null 2>&1 && grep -q "Seeds: chosen by the data" ref/out/report.html && ok || bad "report of a --decide reproduction"

# Bad options: exit 2, nothing run.
expect_error "--decide with --index" "cannot be combined with --index" \
  "$qpole" sweep studies/fast.toml --out bad --decide --index 0
expect_error "--decide with --list" "cannot be combined with --list" \
  "$qpole" sweep studies/fast.toml --out bad --decide --list
expect_error "--max-seeds without --decide" "--max-seeds is given without --decide" \
  "$qpole" sweep studies/fast.toml --out bad --max-seeds 40
expect_error "--max-seeds too large" "--max-seeds 5000 is out of range; allowed: at most 1000" \
  "$qpole" reproduce --decide --studies studies --claims claims.toml --max-seeds 5000 --out bad
expect_error "--seeds too few" "the first look needs at least 5 seeds" \
  "$qpole" sweep studies/fast.toml --out bad --decide --seeds 3 --claims claims.toml
sed -n '/id = "slow_better"/,$p' claims.toml | sed '1i [[claim]]' >slow_only.toml
expect_error "no claim" "no claim in 'slow_only.toml' is about study 'fast'" \
  "$qpole" sweep studies/fast.toml --out bad --decide --claims slow_only.toml
# A claim naming a point or a metric the study does not have is refused
# before the first run, by every command that judges claims, naming the
# claim, what it names and what the study has.
sed 's/other = { "tabular.alpha" = 0.2 }/other = { "tabular.alpha" = 0.3 }/' claims.toml >typo_point.toml
sed 's/metric = "auc"/metric = "acu"/' claims.toml >typo_metric.toml
point_error="typo_point.toml:[0-9]+: key 'claim\[2\]\.other': \{ tabular\.alpha = 0\.3 \} is no point of study 'slow'; did you mean \{ tabular\.alpha = 0\.2 \}\? \(claim 'slow_better'\); allowed: one of its 2 points"
expect_error "sweep --decide, point" "$point_error" \
  "$qpole" sweep studies/slow.toml --out bad --decide --claims typo_point.toml
expect_error "reproduce, point" "$point_error" \
  "$qpole" reproduce --studies studies --claims typo_point.toml --out bad
expect_error "reproduce --decide, metric" "typo_metric.toml:[0-9]+: key 'claim\[1\]\.metric': 'acu' is not recorded by study 'fast' at tabular\.alpha=0\.1; did you mean 'auc'\? \(claim 'fast_better'\)" \
  "$qpole" reproduce --decide --studies studies --claims typo_metric.toml --out bad
expect_error "report, point" "$point_error" "$qpole" report fixed --claims typo_point.toml
[[ $(grep -c . "$work/err") -eq 1 ]] && ok || bad "the refusal is not one line: $(cat "$work/err")"
[[ ! -e bad ]] && ok || bad "a refused command left 'bad' behind"

finish decide_test.sh
