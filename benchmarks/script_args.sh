# shellcheck shell=bash
# Sourced by the benchmark scripts that take [BUILD_DIR] [DATA_DIR] among
# their --options (cli_speed.sh, scale.sh).
#
# parseArgs ARGS...: each argument that the script's own `option ARG` does
# not take (it returns 1) is positional: the first sets `build`, the second
# `data`; more are ignored. The script sets their defaults first.
parseArgs() {
  local a pos=()
  for a in "$@"; do
    option "$a" || pos+=("$a")
  done
  # shellcheck disable=SC2034  # build and data are the sourcing script's
  if [ ${#pos[@]} -gt 0 ]; then build="${pos[0]}"; fi
  # shellcheck disable=SC2034

  if [ ${#pos[@]} -gt 1 ]; then data="${pos[1]}"; fi
  return 0
}
