#!/usr/bin/env bash
# The README and the pages under docs/ stay true: the config-key reference
# (docs/config-keys.md, between the keys markers) is exactly what
# `qpole keys` prints, every file path they name as a config exists, and
# every relative link in them reaches a local file (and, with a #anchor into
# a Markdown file, one of its headings).
# Usage: readme_test.sh QPOLE_BINARY SOURCE_DIR
set -u
qpole="$1"
src="$2"
pages=("$src/README.md" "$src"/docs/*.md)
keys_page="$src/docs/config-keys.md"
fail=0
passed=0
check_done() {  # check_done NAME FAILED_BEFORE
  if [[ $fail -eq $2 ]]; then passed=$((passed + 1)); else echo "FAIL: $1"; fi
}

# 1. The keys block: exactly one, and identical to `qpole keys`.
before=$fail
n_blocks="$(cat "${pages[@]}" | grep -c '<!-- keys:begin -->')"
if [[ "$n_blocks" != 1 ]]; then
  echo "FAIL: $n_blocks keys blocks in README.md and docs/*.md (want 1, in docs/config-keys.md)"
  fail=$((fail + 1))
fi
want="$("$qpole" keys)"
got="$(sed -n '/<!-- keys:begin -->/,/<!-- keys:end -->/p' "$keys_page" | sed '1,2d;$d' | sed '$d')"
if [[ "$want" != "$got" ]]; then
  echo "FAIL: docs/config-keys.md's config keys differ from 'qpole keys' (regenerate the block: tools/update_readme_keys.sh):"
  diff <(echo "$want") <(echo "$got") | head -20
  fail=$((fail + 1))
fi
check_done "keys block" "$before"

# 2. Every configs/*.toml path named in the README or a docs page exists.
before=$fail
for page in "${pages[@]}"; do
  for f in $(grep -oE 'configs/[A-Za-z0-9_/.-]+\.toml' "$page" | sort -u); do
    [[ -f "$src/$f" ]] || { echo "FAIL: ${page#"$src"/} names $f, which does not exist"; fail=$((fail + 1)); }
  done
done
check_done "config paths" "$before"

# 3. Every relative link ](target) reaches a local file; an anchor into a
# Markdown file must be one of its headings (GitHub's slugs: lower case,
# punctuation other than '-' and '_' dropped, spaces to '-').
slugs() {  # the heading anchors of a Markdown file, one a line
  awk '/^```/ { fence = !fence; next } !fence && /^#+ / { sub(/^#+ /, ""); print }' "$1" |
    tr 'A-Z' 'a-z' | sed 's/[^a-z0-9 _-]//g; s/ /-/g'
}
before=$fail
for page in "${pages[@]}"; do
  dir="$(dirname "$page")"
  while IFS= read -r target; do
    [[ -z "$target" ]] && continue
    case "$target" in
      http://* | https://* | mailto:*) continue ;;
    esac
    path="${target%%#*}"
    anchor=""
    [[ "$target" == *"#"* ]] && anchor="${target#*#}"
    if [[ -z "$path" ]]; then file="$page"; else file="$dir/$path"; fi
    if [[ ! -e "$file" ]]; then
      echo "FAIL: ${page#"$src"/} links to $target, which does not exist"
      fail=$((fail + 1))
      continue
    fi
    if [[ -n "$anchor" && "$file" == *.md ]] && ! slugs "$file" | grep -qxF -- "$anchor"; then
      echo "FAIL: ${page#"$src"/} links to $target: no heading with that anchor"
      fail=$((fail + 1))
    fi
  done < <(awk '/^```/ { fence = !fence; next } !fence' "$page" |
             grep -oE '\]\([^) ]+\)' | sed 's/^](//; s/)$//')
done
check_done "relative links" "$before"

if [[ $fail -eq 0 ]]; then echo "readme: $passed passed, 0 failed"; else echo "readme: $passed passed, $((3 - passed)) failed"; fi
[[ $fail -eq 0 ]]
