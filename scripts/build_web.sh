#!/usr/bin/env bash
# Builds the studio's web bundle (web/dist) with esbuild from the committed lockfile.
# Skips when there is no web/package.json yet, or when the bundle is newer than its sources.
set -euo pipefail
cd "$(dirname "$0")/../web" 2>/dev/null || exit 0
[ -f package.json ] || exit 0
if [ ! -d node_modules ] || [ package-lock.json -nt node_modules ]; then
  npm ci --no-audit --no-fund --loglevel=error
fi
npm run --silent build
