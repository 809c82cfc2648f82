#!/usr/bin/env bash
# Rewrites the config-key reference in docs/config-keys.md from `qpole keys`.
# Usage: tools/update_readme_keys.sh [QPOLE_BINARY]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
qpole="${1:-$root/build/src/cli/qpole}"
keys="$("$qpole" keys)"
python3 - "$root/docs/config-keys.md" "$keys" <<'PY'
import sys
path, keys = sys.argv[1], sys.argv[2]
text = open(path).read()
begin, end = "<!-- keys:begin -->", "<!-- keys:end -->"
head, rest = text.split(begin, 1)
_, tail = rest.split(end, 1)
open(path, "w").write(head + begin + "\n```text\n" + keys + "\n```\n" + end + tail)
PY
