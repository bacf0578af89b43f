#!/usr/bin/env bash
# Headless Neovim drives `mien lsp` (nvim_init.lua): the four diagnostics through
# vim.diagnostic.get() and completion after "[sm".  nvim_test.sh MIEN_BINARY STDLIB_DIR SOURCE_ROOT
# Exits 77 (skipped) without nvim.
set -euo pipefail
mien=$(realpath "$1") stdlib=$(realpath "$2") root=$(realpath "$3")
command -v nvim >/dev/null || { echo "nvim is not installed (Debian: neovim)"; exit 77; }
work=$(mktemp -d)
# Neovim does not wait for `mien lsp` to exit: the server may still be writing its explain pages
# into $work/cache while the folder is removed, so removal is retried and never decides the result.
trap 'for _ in 1 2 3 4 5 6; do rm -rf "$work" 2>/dev/null && break; sleep 0.5; done; true' EXIT
# The scene of tests/lsp/lsp_test.cpp: non-ASCII text and an emoji before the four problems.
cat >"$work/scene.mien" <<'SCENE'
ANNA: Café 😀 I was [listening] all ears, [boredom] then bored.
Is [question_brows] this the way to the station?
Héllo 😀 [smlie] there.
Open [AU26+AU27] wide.
SCENE
cd "$work"
export MIEN_BINARY=$mien MIEN_STDLIB_DIR=$stdlib HOME=$work XDG_CACHE_HOME=$work/cache XDG_STATE_HOME=$work/state
timeout 60 nvim --headless -i NONE --noplugin -u "$root/tests/lsp/nvim_init.lua" scene.mien
