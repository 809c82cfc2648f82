# Sourced by the build scripts: when ccache is installed, compile through it,
# with paths taken relative to the checkout so that another clone of the same
# sources (CI's fresh clone, a worktree) reuses the cache. Results are the
# same bytes as without it; it only skips recompiling unchanged sources.
# Sets `launcher` (CMake arguments) for the caller; the checkout's root is
# found from this file, not taken from the caller.
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  CCACHE_BASEDIR=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
  export CCACHE_BASEDIR CCACHE_NOHASHDIR=1
fi
