#!/usr/bin/env bash
# The Python API reference (docs/api, Sphinx autodoc) builds without a single
# warning, and documents every public name: qpole.__all__, the vector env and
# the spaces must each be an entry of its objects.inv.
# Usage: docs_test.sh SOURCE_DIR PYTHON OUT_DIR (PYTHONPATH: the package).
# Exits 77 (CTest: skipped), saying why, without Sphinx.
set -euo pipefail
src="$1"
python="$2"
out="$3"
if ! "$python" -c "import sphinx" 2>/dev/null; then
  echo "SKIP: $python has no sphinx (scripts/deps.sh installs python3-sphinx)"
  exit 77
fi
rm -rf "$out"
"$python" -m sphinx -W --keep-going -q -E -b html -d "$out/doctrees" "$src/docs/api" "$out/html"
"$python" - "$out/html/objects.inv" <<'PY'
import sys
from sphinx.util.inventory import InventoryFile
import qpole, qpole.vector

with open(sys.argv[1], "rb") as f:
    inventory = InventoryFile.load(f, "", lambda base, uri: uri)
documented = {name for entries in inventory.values() for name in entries}
wanted = {f"qpole.{n}" for n in qpole.__all__} | {"qpole.vector.CartPole", "qpole.__version__"}
wanted |= {f"qpole.spaces.{n}" for n in ("Space", "Box", "Discrete", "MultiDiscrete")}
wanted |= {f"qpole.{c}.{m}" for c, m in [("CartPole", "reset"), ("CartPole", "step"), ("Run", "policy"),
                                         ("Policy", "act"), ("Study", "runs")]}
missing = sorted(wanted - documented)
if missing:
    sys.exit(f"FAIL: the API reference lacks {missing}")
print(f"docs: {len(wanted)} public names documented ({len(documented)} entries)")
PY
echo "docs: passed ($out/html/index.html)"
