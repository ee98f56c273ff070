#!/usr/bin/env bash
# Fails when a tracked C++ file differs from what clang-format (the repository's
# .clang-format) makes of it. Fix with:
#   git ls-files '*.cpp' '*.h' | xargs clang-format -i
set -euo pipefail
cd "$(dirname "$0")/.."
git ls-files '*.cpp' '*.h' '*.hpp' | xargs clang-format --dry-run --Werror
echo "check_format: $(git ls-files '*.cpp' '*.h' '*.hpp' | wc -l) files as clang-format $(clang-format --version | grep -o '[0-9][0-9.]*' | head -1) makes them"
