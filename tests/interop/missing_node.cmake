# Registered instead of the node interop test when CMake found no node executable.
message(FATAL_ERROR "interop test needs Node.js (>= 18) and its packages: "
  "run `bash tools/quickstart.sh test` (installs nodejs/npm and runs `npm ci` in tests/interop), "
  "then re-run cmake so it finds node.")
