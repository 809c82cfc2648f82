#!/usr/bin/env bash
# End-to-end checks of qpole sweep and qpole aggregate: --jobs 1 and --jobs 2
# give identical summaries; a sweep killed with kill -9 and run again gives
# the summary of an uninterrupted one; running every --index of --list
# separately and then aggregating gives the full sweep's summary; every class
# of bad input exits 2 with a clear message and leaves what is there intact.
# Usage: sweep_test.sh QPOLE_BINARY SOURCE_DIR
set -u
source "$(dirname "$0")/lib.sh" "$@"

# same_summaries A B: summary.json, summary.csv and every curve identical.
same_summaries() {
  local a="$1" b="$2" what="$3" f
  for f in summary.json summary.csv; do
    cmp -s "$a/$f" "$b/$f" && ok || bad "$what: $f differs"
  done
  for f in "$a"/curves/*.csv; do
    cmp -s "$f" "$b/curves/$(basename "$f")" && ok || bad "$what: curves/$(basename "$f") differs"
  done
}

# write_study FILE NAME SEEDS EPISODES AXES
write_study() {
  cat >"$1" <<EOF
[study]
name = "$2"
description = "sweep_test.sh"
base = "$src/configs/seed/tabular.toml"
seed = 5
seeds = $3

[set]
tabular.episodes = $4
eval.episodes = 3
tabular.bins = [6, 6, 12, 12]

[axes]
$5
EOF
}

write_study tiny.toml tiny 2 150 $'"tabular.alpha" = [0.1, 0.5]\ntabular.epsilon_decay = [0.001, 0.01]'

# --jobs 1 and --jobs 2: identical bytes.
"$qpole" sweep tiny.toml --out j1 --jobs 1 -q >/dev/null 2>"$work/err" && ok || { bad "sweep --jobs 1"; cat "$work/err"; }
"$qpole" sweep tiny.toml --out j2 --jobs 2 -q >/dev/null 2>"$work/err" && ok || { bad "sweep --jobs 2"; cat "$work/err"; }
[[ $(ls j1/runs | wc -l) -eq 8 ]] && ok || bad "j1 has $(ls j1/runs | wc -l) runs, want 8"
[[ -s j1/curves/p03.csv ]] && ok || bad "no curve for p03"
same_summaries j1 j2 "--jobs 1 vs 2"
grep -q '"n": 2' j1/summary.json && ok || bad "summary.json lacks n = 2"
# The comparison can fail: another study seed changes the summary.
sed 's/^seed = 5$/seed = 6/' tiny.toml >other_seed.toml
"$qpole" sweep other_seed.toml --out s6 --jobs 2 -q >/dev/null 2>&1
cmp -s j1/summary.json s6/summary.json && bad "study seed 6 gave seed 5's summary" || ok

# kill -9 in the middle, then the same command again.
write_study killme.toml killme 4 300 '"tabular.alpha" = [0.1, 0.5, 1.0]'
"$qpole" sweep killme.toml --out ref --jobs 2 -q >/dev/null 2>&1 && ok || bad "reference sweep"
"$qpole" sweep killme.toml --out killed --jobs 1 -q >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 400); do
  n=$(ls killed/runs/*/summary.json 2>/dev/null | wc -l)
  [[ $n -ge 3 ]] && break
  sleep 0.02
done
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
before=$(ls killed/runs/*/summary.json 2>/dev/null | wc -l)
echo "kill -9 after $before of 12 runs had finished"
if [[ -e killed/summary.json ]]; then
  echo "note: the sweep finished before kill -9 ($before runs)"
fi
# Also leave a half-written run behind, as a kill during TrainRun would.
rm -f killed/summary.json killed/summary.csv
rm -f killed/runs/p02-s003/summary.json
"$qpole" sweep killme.toml --out killed --jobs 2 -q >"$work/out" 2>"$work/err" && ok || { bad "resume after kill -9"; cat "$work/err"; }
grep -qE "already finished" "$work/out" && ok || bad "resume output: $(cat "$work/out")"
same_summaries ref killed "resume after kill -9"
[[ $(ls killed/runs | wc -l) -eq 12 ]] && ok || bad "killed has $(ls killed/runs | wc -l) runs, want 12"

# --list / --index / aggregate round trip.
"$qpole" sweep tiny.toml --out split --list >list.jsonl 2>"$work/err" && ok || { bad "--list"; cat "$work/err"; }
[[ $(wc -l <list.jsonl) -eq 8 ]] && ok || bad "--list printed $(wc -l <list.jsonl) lines, want 8"
grep -q '"id":"p01-s001"' list.jsonl && grep -q '"axes":{"tabular.alpha":0.1,"tabular.epsilon_decay":0.01}' list.jsonl && ok || bad "--list content: $(head -2 list.jsonl)"
[[ ! -e split ]] && ok || bad "--list wrote the study directory"
sed -n 's/.*"command":"\(.*\)"}$/\1/p' list.jsonl | tac >commands.txt
[[ $(wc -l <commands.txt) -eq 8 ]] && ok || bad "commands: $(cat commands.txt)"
while read -r cmd; do
  bash -c "$cmd -q" >/dev/null 2>"$work/err" || { bad "index run: $cmd"; cat "$work/err"; }
done <commands.txt
[[ ! -e split/summary.json ]] && ok || bad "--index runs aggregated"
"$qpole" aggregate split >/dev/null 2>"$work/err" && ok || { bad "aggregate"; cat "$work/err"; }
same_summaries j1 split "--index runs + aggregate"
# A partial study aggregates too: what has finished.
"$qpole" sweep tiny.toml --out partial --index 0 -q >/dev/null 2>&1
"$qpole" aggregate partial >"$work/out" 2>&1 && grep -q "aggregated 1 of 8 runs" "$work/out" && ok || bad "partial aggregate: $(cat "$work/out")"

# Bad input: exit 2, a clear message, nothing lost.
cp j1/study.json study.before
cp j1/summary.json summary.before
sed 's/"tabular.alpha"/"tabular.alpah"/' tiny.toml >typo.toml
expect_error "unknown key" "typo.toml:[0-9]+: key 'axes.tabular.alpah': unknown key \(did you mean 'tabular.alpha'\?" \
  "$qpole" sweep typo.toml --out bad1
sed 's/^tabular.epsilon_decay = .*/tabular.epsilon_decay = []/' tiny.toml >empty.toml
expect_error "empty axis" "empty.toml:[0-9]+: key 'axes.tabular.epsilon_decay': the list is empty" "$qpole" sweep empty.toml --out bad1
sed 's/^seeds = 2$/seeds = 0/' tiny.toml >zero.toml
expect_error "seeds = 0" "zero.toml:[0-9]+: key 'study.seeds': 0 is out of range; allowed: an integer >= 1" "$qpole" sweep zero.toml --out bad1
expect_error "--seeds 0" "seeds" "$qpole" sweep tiny.toml --seeds 0 --out bad1
sed "s|^base = .*|base = \"nope.toml\"|" tiny.toml >nobase.toml
expect_error "missing base" "nobase.toml:[0-9]+: key 'study.base': \"nope.toml\".*does not exist" "$qpole" sweep nobase.toml --out bad1
sed 's/0.1, 0.5\]/0.1, 1.5]/' tiny.toml >range.toml
expect_error "bad value" "range.toml:[0-9]+: key 'tabular.alpha': 1.5 is out of range" "$qpole" sweep range.toml --out bad1
expect_error "missing study" "study file 'none.toml' does not exist" "$qpole" sweep none.toml --out bad1
[[ ! -e bad1 ]] && ok || bad "a refused sweep left bad1 behind"
sed 's/^name = "tiny"$/name = "other"/' tiny.toml >renamed.toml
expect_error "different study (name)" "holds a different study: it holds study 'tiny', not 'other'" \
  "$qpole" sweep renamed.toml --out j1
sed 's/0.1, 0.5\]/0.1, 0.6]/' tiny.toml >changed.toml
expect_error "different study (value)" "holds a different study: .*tabular.alpha=0.6" \
  "$qpole" sweep changed.toml --out j1
cmp -s j1/study.json study.before && cmp -s j1/summary.json summary.before && ok || bad "a refused sweep changed j1"
[[ $(ls j1/runs/*/summary.json | wc -l) -eq 8 ]] && ok || bad "a refused sweep lost runs of j1"
expect_error "index out of range" "--index 8 is out of range: study 'tiny' has 8 runs, indices 0 to 7" \
  "$qpole" sweep tiny.toml --out j1 --index 8
expect_error "list and index" "not both" "$qpole" sweep tiny.toml --list --index 1
mkdir notastudy && echo mine >notastudy/notes.txt
expect_error "not a study dir" "not empty and holds no study.json" "$qpole" sweep tiny.toml --out notastudy
[[ $(ls notastudy) == notes.txt ]] && ok || bad "notastudy was touched"
expect_error "aggregate non-study" "not a study directory" "$qpole" aggregate notastudy

finish sweep_test.sh
