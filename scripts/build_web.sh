#!/usr/bin/env bash
# Builds the studio's web bundle (web/dist) with esbuild from the committed lockfile.
# `npm ci` runs when web/node_modules is missing or older than the lockfile; the build itself
# rewrites only the files of web/dist whose content changed (so CMake re-embeds only then).
# Skips when there is no web/package.json.
set -euo pipefail
cd "$(dirname "$0")/../web" 2>/dev/null || exit 0
[ -f package.json ] || exit 0
if ! command -v npm >/dev/null 2>&1; then
  echo "build_web: npm not found (scripts/setup.sh installs it); the studio is built without its page" >&2
  exit 1
fi
if [ ! -d node_modules ] || [ package-lock.json -nt node_modules ]; then
  npm ci --no-audit --no-fund --loglevel=error
  touch node_modules
fi
npm run --silent build
