#!/usr/bin/env bash
# The README stays true: its config-key reference is exactly what
# `qpole keys` prints, and every file path it names as a config exists.
# Usage: readme_test.sh QPOLE_BINARY SOURCE_DIR
set -u
qpole="$1"
src="$2"
readme="$src/README.md"
fail=0
want="$("$qpole" keys)"
got="$(sed -n '/<!-- keys:begin -->/,/<!-- keys:end -->/p' "$readme" | sed '1,2d;$d' | sed '$d')"
if [[ "$want" != "$got" ]]; then
  echo "FAIL: README's config keys differ from 'qpole keys' (regenerate the block):"
  diff <(echo "$want") <(echo "$got") | head -20
  fail=1
fi
for f in $(grep -oE 'configs/[A-Za-z0-9_/.-]+\.toml' "$readme" | sort -u); do
  [[ -f "$src/$f" ]] || { echo "FAIL: README names $f, which does not exist"; fail=1; }
done
if [[ $fail -eq 0 ]]; then echo "readme: 2 passed, 0 failed"; else echo "readme: failed"; fi
exit $fail
