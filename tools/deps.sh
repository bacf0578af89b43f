#!/usr/bin/env bash
# Installs the Debian packages Mien needs, only those that are missing. Sourced by quickstart.sh
# and test.sh; safe to run again.
set -euo pipefail

MIEN_PACKAGES=(
  cmake ninja-build g++ pkg-config
  antlr4 libantlr4-runtime-dev        # grammar tool and C++ runtime
  libfmt-dev nlohmann-json3-dev libeigen3-dev libcli11-dev
  googletest libgtest-dev libbenchmark-dev
  zlib1g-dev                          # reads the gzip-compressed face shapes
  libxml2-dev                         # Greta face libraries (XML) and BML checks
  libtinygltf-dev                     # glTF 2.0 / GLB reading and writing (tinygltf 2.7, header only)
  python3-scipy                       # benchmark baseline (scipy's Nelder-Mead)
  python3-pandas                      # FACSvatar's CSV reader, repeated by tests/interop (read_like_facsvatar.py)
  libespeak-ng-dev                    # offline speech timing and WAV (pulls espeak-ng-data)
  neovim                              # a real LSP client for `mien lsp`'s test (tests/lsp/nvim_test.sh)
  clang-format python3                # the format and layering checks (tests/layering)
  chromium                            # the preview page and stills, headless (SwiftShader WebGL2)
  ffmpeg                              # `mien preview --video`: encodes the page's frames as WebM (VP9, Opus)
)
# npm (with Debian's nodejs) installs the pinned web parts: three.js for `mien preview`, the
# Khronos glTF validator and the editor tests. Only where no npm is on PATH, so that a Node.js
# installed otherwise (nodesource, nvm) is used as it is.
command -v npm >/dev/null 2>&1 || MIEN_PACKAGES+=(npm)
if [ -n "${MIEN_EXTRA_PACKAGES:-}" ]; then
  read -r -a extra <<<"$MIEN_EXTRA_PACKAGES"
  MIEN_PACKAGES+=("${extra[@]}")
fi

missing=()
for p in "${MIEN_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "mien: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
