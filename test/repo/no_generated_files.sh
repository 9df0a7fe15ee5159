#!/usr/bin/env bash
# No generated file is tracked (issue 23, item 4): a telemetry log, a build tree or product, a
# package, Python's caches. The committed report/ is generated too, but on purpose: report.smoke
# checks that it is this code's. Skipped (77) outside a git checkout.
# usage: no_generated_files.sh REPO
set -u
cd "$1" || exit 1
git rev-parse --is-inside-work-tree >/dev/null 2>&1 || { echo "SKIPPED: not a git checkout"; exit 77; }
bad=$(git ls-files | grep -E '(^|/)build/|(^|/)__pycache__/|\.(lcmlog|deb|pyc|o|a|so)$|(^|/)CMakeCache\.txt$|(^|/)\.venv/' || true)
if [[ -n $bad ]]; then
  echo "FAIL: generated files tracked by git (remove them with git rm --cached; .gitignore keeps them out):"
  echo "$bad"
  exit 1
fi
echo "ok: $(git ls-files | wc -l) tracked files, none generated"
