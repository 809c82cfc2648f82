#!/usr/bin/env bash
# Regenerates fuzz/corpus/checkpoint/ from tiny training runs (after a change
# to the checkpoint format). Each seed input is one byte choosing the loader
# (see checkpoint_fuzz.cc), then a real checkpoint.bin.
# Usage: fuzz/make_checkpoint_corpus.sh QPOLE_BINARY
set -euo pipefail
q="$1"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$root/fuzz/corpus/checkpoint"
t="$(mktemp -d)"
trap 'rm -rf "$t"' EXIT
common=(--set output.figures=false --set eval.episodes=1 -q)
"$q" train "$root/configs/seed/tabular.toml" --set tabular.episodes=20 \
  --set "tabular.bins=[2,2,3,3]" "${common[@]}" --out "$t/tab" >/dev/null
"$q" train "$root/configs/seed/dqn.toml" --set dqn.episodes=4 --set "dqn.hidden=[3]" \
  --set dqn.buffer_size=16 --set dqn.batch_size=4 --set dqn.learning_starts=4 \
  --set dqn.eval_every=2 --set dqn.eval_episodes=1 "${common[@]}" --out "$t/dqn" >/dev/null
"$q" train "$root/configs/seed/dqn.toml" --set dqn.episodes=3 --set "dqn.hidden=[2,2]" \
  --set dqn.buffer_size=8 --set dqn.batch_size=2 --set dqn.learning_starts=2 \
  --set dqn.replay=prioritized --set dqn.n_step=2 --set dqn.target=hard "${common[@]}" \
  --out "$t/dqnper" >/dev/null
rm -f "$out"/*.bin
mkdir -p "$out"
for k in 0 3; do (printf "\\x0$k"; cat "$t/tab/checkpoint.bin") >"$out/tabular_$k.bin"; done
for k in 1 2 4; do
  (printf "\\x0$k"; cat "$t/dqn/checkpoint.bin") >"$out/dqn_$k.bin"
  (printf "\\x0$k"; cat "$t/dqnper/checkpoint.bin") >"$out/dqn_per_$k.bin"
done
echo "checkpoint corpus: $(ls "$out" | wc -l) inputs in $out"
