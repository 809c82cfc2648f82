#!/usr/bin/env bash
# End-to-end checks of qpole tune on configs/tune/tiny.toml: --jobs 1 and
# --jobs 2 give the same best.toml and tune.json; a tuning killed with kill -9
# and run again gives them too, and so does running the sweep --index
# commands that --list prints; the outputs are there (best.toml loads as a
# run config, report.html and its figures); a space whose held-out seeds
# overlap its tuning seeds and a directory of another space are refused with
# exit 2 and a clear message, and so are, before anything runs, in one line
# and writing nothing, a misspelled or non-number objective, more trials
# than distinct configs, a schedule that leaves a rung empty and a key
# searched twice (named as written, not as toml++ garbles it); eval_mean
# tunes as eval.mean; a winner that loses to the base on the held-out seeds
# is warned about in the summary and in best.toml; --trials adds trials to a
# tuning, giving the bytes of one that drew them from the start.
# Usage: tune_test.sh QPOLE_BINARY SOURCE_DIR
set -u
source "$(dirname "$0")/lib.sh" "$@"
same() {  # same A B WHAT: best.toml and tune.json identical
  local f
  for f in best.toml tune.json; do
    cmp -s "$1/$f" "$2/$f" && ok || bad "$3: $f differs"
  done
}

# The space file, with its base given absolutely so it can live here.
sed "s|^base = .*|base = \"$src/configs/tuned/dqn.toml\"|" "$src/configs/tune/tiny.toml" >tiny.toml

"$qpole" tune tiny.toml --out j1 --jobs 1 -q >"$work/out" 2>"$work/err" && ok || { bad "tune --jobs 1"; cat "$work/err"; }
grep -q "best t00" "$work/out" && ok || bad "summary line: $(cat "$work/out")"
"$qpole" tune tiny.toml --out j2 --jobs 2 -q >/dev/null 2>"$work/err" && ok || { bad "tune --jobs 2"; cat "$work/err"; }
same j1 j2 "--jobs 1 vs 2"
for f in best.toml tune.json report.html heldout/summary.json rung-0/study.json rung-1/study.json \
         figures/dqn.learning_rate.svg figures/dqn.gamma.png; do
  [[ -s j1/$f ]] && ok || bad "j1/$f missing"
done
[[ $(ls j1/rung-0/runs | wc -l) -eq 8 && $(ls j1/rung-1/runs | wc -l) -eq 4 && $(ls j1/heldout/runs | wc -l) -eq 6 ]] \
  && ok || bad "run counts: $(ls j1/rung-0/runs | wc -l) / $(ls j1/rung-1/runs | wc -l) / $(ls j1/heldout/runs | wc -l)"
grep -q "^# Tuning seeds: \[0, 1\]" j1/best.toml && grep -q "^# Held-out seeds: \[7, 8, 9\]" j1/best.toml \
  && grep -q "^# Objective: maximize the mean over the tuning seeds of eval.mean" j1/best.toml \
  && grep -q "^total_steps = 600" j1/best.toml && ok || { bad "best.toml header:"; head -20 j1/best.toml; }
# best.toml is a preset: it trains.
"$qpole" train j1/best.toml --out preset --set dqn.total_steps=200 -q >/dev/null 2>"$work/err" && ok || { bad "train best.toml"; cat "$work/err"; }
# The comparison can fail: another sampler seed gives another tuning.
sed 's/^seed = 1$/seed = 2/' tiny.toml >seed2.toml
"$qpole" tune seed2.toml --out s2 --jobs 2 -q >/dev/null 2>&1
cmp -s j1/tune.json s2/tune.json && bad "sampler seed 2 gave seed 1's tune.json" || ok

# kill -9 in the middle, then the same command again.
"$qpole" tune tiny.toml --out killed --jobs 1 -q >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 500); do
  n=$(ls killed/rung-0/runs/*/summary.json 2>/dev/null | wc -l)
  [[ $n -ge 3 ]] && break
  sleep 0.01
done
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
[[ -e killed/best.toml ]] && echo "note: the tuning finished before kill -9"
echo "kill -9 after $(ls killed/*/runs/*/summary.json 2>/dev/null | wc -l) runs had finished"
# Also leave a half-written run behind, as a kill during a run would.
rm -f killed/rung-0/runs/p01-s001/summary.json killed/best.toml killed/tune.json
"$qpole" tune tiny.toml --out killed --jobs 2 -q >"$work/out" 2>"$work/err" && ok || { bad "resume after kill -9"; cat "$work/err"; }
grep -qE "[1-9][0-9]* already finished" "$work/out" && ok || bad "resume output: $(cat "$work/out")"
same j1 killed "resume after kill -9"

# The cluster path: run what --list prints, rung after rung, as separate
# processes (a SLURM array would), until --list prints nothing.
rounds=0
"$qpole" tune tiny.toml --out split --list >list.jsonl 2>"$work/err" || { bad "tune --list"; cat "$work/err"; }
[[ $(wc -l <list.jsonl) -eq 8 && ! -e split/rung-0/runs ]] && ok || bad "first --list: $(wc -l <list.jsonl) lines, or it trained"
while [[ -s list.jsonl && $rounds -lt 5 ]]; do
  rounds=$((rounds + 1))
  sed -n 's/.*"command":"\(.*\)"}$/\1/p' list.jsonl >commands.txt
  while read -r cmd; do
    bash -c "$cmd -q" >/dev/null 2>"$work/err" || { bad "index run: $cmd"; cat "$work/err"; }
  done <commands.txt
  "$qpole" tune tiny.toml --out split --list >list.jsonl 2>"$work/err" || { bad "tune --list round $rounds"; cat "$work/err"; }
done
[[ $rounds -eq 3 ]] && ok || bad "--list took $rounds rounds, want 3 (two rungs, held-out)"
same j1 split "--list and sweep --index"

# Refusals: exit 2, a clear message.
sed 's/^heldout_seeds = .*/heldout_seeds = [7, 1, 9]/' tiny.toml >overlap.toml
expect_error "overlapping seeds" \
  "overlap.toml:[0-9]+: key 'tune.heldout_seeds': seed 1 is also a tuning seed .*allowed: seeds disjoint from 'tune.tuning_seeds'" \
  "$qpole" tune overlap.toml --out bad1
[[ ! -e bad1 ]] && ok || bad "a refused space wrote its directory"
expect_error "another space" "holds a tuning of another space file" "$qpole" tune seed2.toml --out j1
same j1 j2 "after a refused rerun"
sed 's/"dqn.gamma" = .*/"dqn.gamma" = { choice = [0.95, 1.5] }/' tiny.toml >range.toml
expect_error "value out of range" "range.toml:[0-9]+: key 'dqn.gamma'" "$qpole" tune range.toml --out bad2

# refused NAME PATTERN SPACE: exit 2, one (non-empty) line matching PATTERN, no
# --out made.
refused() {
  expect_error "$1" "$2" "$qpole" tune "$3" --out refused_out
  [[ $(grep -c . "$work/err") -eq 1 ]] && ok || { bad "$1: not one line:"; cat "$work/err"; }
  [[ ! -e refused_out ]] && ok || { bad "$1: wrote its --out"; rm -rf refused_out; }
}
sed 's/^metric = .*/metric = "eval.mena"/' tiny.toml >typo.toml
refused "misspelled objective" \
  "typo.toml:[0-9]+: key 'objective.metric': unknown metric 'eval.mena'; did you mean 'eval.mean'\?" typo.toml
grep -q "study.metrics" "$work/err" && bad "the typo's message names study.metrics" || ok
sed 's/^metric = .*/metric = "eval"/' tiny.toml >table.toml
refused "non-number objective" "key 'objective.metric': 'eval' is not a number" table.toml
# eval_mean, the study metric, tunes as its summary.json field eval.mean does.
sed 's/^metric = .*/metric = "eval_mean"/' tiny.toml >study_name.toml
"$qpole" tune study_name.toml --out eval_mean --jobs 2 -q >/dev/null 2>"$work/err" && ok || { bad "metric eval_mean"; cat "$work/err"; }
trials() { python3 -c 'import json, sys; print(json.dumps(json.load(open(sys.argv[1]))["trials"]))' "$1"; }
[[ "$(trials j1/tune.json)" == "$(trials eval_mean/tune.json)" ]] && ok || bad "eval_mean and eval.mean tuned different trials"
sed -e 's/^"dqn.learning_rate" = .*/"dqn.learning_rate" = { choice = [1e-3, 3e-3] }/' -e 's/^trials = .*/trials = 27/' \
    -e 's/^"dqn.target_update_interval" = .*/"dqn.target_update_interval" = { integer = [20, 21] }/' tiny.toml >finite.toml
refused "more trials than configs" "key 'tune.trials': 27 trials drawn from a space of 8 distinct configs" finite.toml
sed -e 's/^trials = .*/trials = 5/' -e 's/^eta = .*/eta = 3/' -e 's/^rungs = .*/rungs = 3/' tiny.toml >empty_rung.toml
refused "a rung left empty" "key 'tune.rungs': .*rung 2 would train no trial: rungs of 5, 1, 0 trials" empty_rung.toml
{ cat tiny.toml; echo '"dqn.gamma" = { choice = [0.9, 0.99] }'; } >twice.toml
refused "a key searched twice" \
  "twice.toml:[0-9]+:[0-9]+: invalid TOML: .*cannot redefine existing table '\"dqn.gamma\"'$" twice.toml

# A winner that loses to the base on the held-out seeds: drawn tabular
# configs that never stop exploring, against a base that learns.
sed -e 's/^alpha = 0.1$/alpha = 0.5/' -e 's/^epsilon_decay = 0.0002$/epsilon_decay = 0.01/' \
  "$src/configs/seed/tabular.toml" >learns.toml
cat >loses.toml <<EOF
[tune]
name = "loses"
base = "learns.toml"
trials = 2
eta = 2
rungs = 1
steps = 200
budget_key = "tabular.episodes"
tuning_seeds = [0, 1]
heldout_seeds = [5, 6, 7]
[objective]
metric = "final_avg_return"
direction = "maximize"
[set]
eval.episodes = 3
tabular.bins = [6, 6, 12, 12]
[space]
"tabular.epsilon_decay" = { log_uniform = [1e-6, 1e-5] }
EOF
"$qpole" tune loses.toml --out loses -q >"$work/out" 2>"$work/err" && ok || { bad "tune loses.toml"; cat "$work/err"; }
grep -qE "^  Warning: on the held-out seeds the winner t00[01] does worse than the base config: .* lies entirely below the base's" "$work/out" \
  && ok || bad "no warning in the summary: $(cat "$work/out")"
grep -q "^# Warning: on the held-out seeds the winner" loses/best.toml && ok || bad "no warning in best.toml"
# ... and best.toml keeps the base (issue 29): the winner solves no more
# held-out seeds than the base and scores lower; the summary says so and
# gives the seeds each network solved.
grep -q "^  Preset: the base config, kept: the winner t00[01] does worse than the base" "$work/out" \
  && ok || bad "no kept base in the summary: $(cat "$work/out")"
grep -q "^  solved on the held-out seeds (>= 475), final / kept network: this config n/a / " "$work/out" \
  && ok || bad "no solve counts in the summary"
grep -q "^# Preset: the base config, kept: the winner" loses/best.toml && ok || bad "no kept base in best.toml"
grep -q "^epsilon_decay = 0.01$" loses/best.toml && ok || bad "best.toml is not the base config"
grep -q "^# Base: learns.toml (relative to the space file).$" loses/best.toml && ok || bad "best.toml's base line"
grep -q "^# Base: /.*/configs/tuned/dqn.toml (an absolute path).$" j1/best.toml && ok || bad "j1's base line: $(grep '^# Base' j1/best.toml)"
grep -q "Warning" j1/best.toml && bad "tiny.toml's winner warned about" || ok

# --trials N on a tuning of fewer trials adds trials: the bytes of one that
# drew N from the start; fewer trials are refused, changing nothing.
cp -r j1 more
"$qpole" tune tiny.toml --out more --trials 6 --jobs 2 -q >"$work/out" 2>"$work/err" && ok || { bad "--trials 6 on j1"; cat "$work/err"; }
grep -qE "[1-9][0-9]* already finished" "$work/out" && ok || bad "--trials 6 kept no run: $(cat "$work/out")"
"$qpole" tune tiny.toml --out six --trials 6 --jobs 2 -q >/dev/null 2>"$work/err" && ok || { bad "--trials 6"; cat "$work/err"; }
same more six "--trials 6 added to a tuning of 4, and from the start"
cmp -s more/space.toml six/space.toml && ok || bad "space.toml differs after --trials 6"
expect_error "fewer trials" "holds a tuning of 6 trials, more than 4; --trials can add trials" \
  "$qpole" tune tiny.toml --out more --trials 4
same more six "after a refused --trials 4"

finish tune_test
