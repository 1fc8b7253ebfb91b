# Shared by tools/*: installs the Debian packages the workspace needs and builds it.
# Source it from a bash script; it defines functions only.

AIRPATH_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"

# Every Debian package the project builds, tests or runs with. Keep in one place.
AIRPATH_APT_PACKAGES=(
  build-essential cmake git python3 pkg-config iproute2
  cyclonedds-dev cyclonedds-tools
  libyaml-cpp-dev libcli11-dev libspdlog-dev libeigen3-dev libopencv-dev
  nlohmann-json3-dev libtinyxml2-dev libssl-dev openssl tcpdump libgtest-dev libgmock-dev libbenchmark-dev python3-scipy
  colcon python3-colcon-core python3-colcon-cmake python3-colcon-ros
  python3-colcon-test-result python3-colcon-package-selection python3-colcon-parallel-executor
  python3-colcon-output python3-colcon-defaults python3-colcon-library-path
  python3-colcon-metadata python3-colcon-recursive-crawl python3-colcon-bash
  python3-colcon-package-information
)

# tools/fuzz's compiler and its libFuzzer runtime (Debian 12: clang 14).
AIRPATH_FUZZ_PACKAGES=(clang libclang-rt-14-dev)

airpath_log() { printf '\033[1m[airpath]\033[0m %s\n' "$*" >&2; }

# Installs whatever of AIRPATH_APT_PACKAGES (and of the packages named as arguments) is missing
# (or only unpacked, not configured).
airpath_install_packages() {
  local missing=() pkg status
  for pkg in "${AIRPATH_APT_PACKAGES[@]}" "$@"; do
    status=$(dpkg-query -W -f='${db:Status-Abbrev}' "$pkg" 2>/dev/null || true)
    [[ "$status" == ii* ]] || missing+=("$pkg")
  done
  if ((${#missing[@]} == 0)); then
    return 0
  fi
  airpath_log "installing ${#missing[@]} Debian package(s): ${missing[*]}"
  local sudo=()
  if [[ $(id -u) -ne 0 ]]; then
    sudo=(sudo)
  fi
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
}

# colcon build of the whole workspace into build/ and install/ at the repo root.
# Extra arguments go to colcon build (e.g. --packages-up-to NAME).
airpath_build() {
  cd "$AIRPATH_ROOT"
  airpath_log "building (colcon, 2 workers)"
  colcon build --merge-install --parallel-workers 2 \
    --event-handlers console_cohesion- console_direct- console_start_end+ summary+ \
    "$@"
}

# Sources the workspace environment (set -u safe).
airpath_source() {
  set +u
  # shellcheck disable=SC1091
  source "$AIRPATH_ROOT/install/setup.bash"
  set -u
}
