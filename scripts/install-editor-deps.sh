#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs what the editor tests need (run as root): Debian's python3 for the scripted LSP
# client, emacs-nox for mpg-mode.el's test, node and npm, then the locked npm dependencies
# (`npm ci`) of the VS Code extension and of editors/screenshot (Monaco), so that ctest runs the
# Emacs and TextMate grammar tests, builds the .vsix and runs Monaco against `mpgc lsp`
# (chromium is in install-deps.sh) instead of skipping them.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
missing=()
[ -x /usr/bin/python3 ] || missing+=(python3)
command -v emacs >/dev/null || missing+=(emacs-nox)
command -v node >/dev/null || missing+=(nodejs)
command -v npm >/dev/null || missing+=(npm)
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
for dir in editors/vscode editors/screenshot; do
  cd "$root/$dir"
  if [ ! -d node_modules ] || [ package-lock.json -nt node_modules ]; then
    npm ci --no-audit --no-fund --prefer-offline --loglevel=error
  fi
done
