#!/usr/bin/env bash
# Run the Blender tests with a throw-away Blender user config (the user's own config is never touched).
# usage: tests/blender/run.sh [BUILD_DIR] [SUMMARY.json] [-- extra args, e.g. -k CommandLine]
set -eu
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$repo/build}"
summary="${2:-$build/blender-tests.json}"
shift $(( $# >= 2 ? 2 : $# )) || true
[ "${1:-}" = "--" ] && shift
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
mkdir -p "$scratch/scripts" "$scratch/config"
BLENDER_USER_SCRIPTS="$scratch/scripts" BLENDER_USER_CONFIG="$scratch/config" \
  "${GENUSMAP_BLENDER:-blender}" --background --factory-startup --python-exit-code 1 \
  --python "$repo/tests/blender/run_blender_tests.py" -- \
  --zip "$(ls "$build"/genusmap-*.zip | head -n 1)" --samples "$repo/blend_samples" --summary "$summary" "$@"
