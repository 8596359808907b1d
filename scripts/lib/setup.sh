# Shared set-up for the scripts: install what is missing (only what is missing), configure once, build
# incrementally. Source it; then call `forcelink_build [extra cmake args]`.
set -euo pipefail

FORCELINK_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
FORCELINK_BUILD="${FORCELINK_BUILD:-$FORCELINK_ROOT/build}"

# Debian 12 packages the build and the tests need.
FORCELINK_PACKAGES=(g++ cmake ninja-build libeigen3-dev libboost-dev libyaml-cpp-dev libcli11-dev
  libspdlog-dev libfmt-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev python3-matplotlib
  pkg-config libzmq3-dev libopenigtlink-dev iproute2  # iproute2: ip and tc for the network-namespace tests
  libusb-1.0-0-dev umockdev libumockdev-dev libglib2.0-dev  # the Falcon's driver; its simulation below libusb
  libcomedi-dev  # the ±10 V boards (comedilib)
  libssl-dev openssl  # TLS of the link (docs/SECURITY.md); openssl: scripts/certs
  ccache  # a compiler cache: a second build of the same sources (CI's next run, a sanitizer tree) is cheap
  universal-ctags  # scripts/check-function-length finds each function's first and last line with it
  libsystemd-dev  # sd_notify: the daemons tell their systemd units when they listen
  help2man dpkg-dev lintian systemd adduser)  # the package: man pages, dpkg-shlibdeps, its checks, systemd-analyze

# Each line stamped with the time of day: scripts/lib/phases.py turns a saved log into the time of each step.
forcelink_log() { printf '\033[1m[forcelink %s]\033[0m %s\n' "$(date +%T)" "$*" >&2; }

forcelink_as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

# Installs each named Debian package that dpkg does not already report as installed.
forcelink_ensure_packages() {
  local missing=()
  local p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  forcelink_log "installing missing packages: ${missing[*]}"
  forcelink_as_root apt-get update -qq
  forcelink_as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# The view's page needs three.js (and its browser test playwright-core), from npm, pinned by
# view/web/package-lock.json, into view/web/node_modules (git ignores it). Node 18 or later.
forcelink_setup_web() {
  local web="$FORCELINK_ROOT/view/web"
  if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
    forcelink_ensure_packages nodejs npm
  fi
  # A copy of the lock file it was installed from says node_modules is up to date.
  if ! cmp -s "$web/package-lock.json" "$web/node_modules/.forcelink-lock.json"; then
    forcelink_log "installing the view's JavaScript packages (npm ci, from view/web/package-lock.json)"
    (cd "$web" && npm ci --no-audit --no-fund --loglevel=error >&2)
    cp "$web/package-lock.json" "$web/node_modules/.forcelink-lock.json"
  fi
}

# True when clang and its libFuzzer runtime are here (the fuzz targets need both).
forcelink_can_fuzz() {
  command -v clang++ >/dev/null && [ -n "$(ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a 2>/dev/null)" ]
}

# The compiler cache, when installed (FORCELINK_CCACHE=0 builds without it): keyed on paths relative to the
# checkout, so that a clone in another folder (CI's) hits the entries of this one, and not on the build
# folder's name that -g writes into the objects. Sets FORCELINK_CACHE_ARGS for cmake.
FORCELINK_CACHE_ARGS=()
forcelink_compiler_cache() {
  if [ "${FORCELINK_CCACHE:-1}" != 0 ] && command -v ccache >/dev/null; then
    export CCACHE_BASEDIR="$FORCELINK_ROOT" CCACHE_NOHASHDIR=1 CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-8G}"
    FORCELINK_CACHE_ARGS=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  fi
}

# Configures (once) and builds the project into $FORCELINK_BUILD.
forcelink_build() {
  forcelink_ensure_packages "${FORCELINK_PACKAGES[@]}"
  forcelink_setup_web
  forcelink_compiler_cache
  if [ ! -f "$FORCELINK_BUILD/build.ninja" ]; then
    forcelink_log "configuring $FORCELINK_BUILD"
    cmake -S "$FORCELINK_ROOT" -B "$FORCELINK_BUILD" -G Ninja "${FORCELINK_CACHE_ARGS[@]}" "$@" >/dev/null
  fi
  forcelink_log "building"
  local log status=0
  log=$(mktemp)
  cmake --build "$FORCELINK_BUILD" --parallel "$(nproc)" >"$log" 2>&1 || status=$?
  grep -v '^\[' "$log" >&2 || true  # compiler messages (not the progress lines), on stderr: stdout is the tool's
  rm -f "$log"
  [ "$status" -eq 0 ] || { forcelink_log "the build failed"; return "$status"; }
}

# The first free TCP port on loopback from $1 (default 7700) on, so a slave already running is left alone.
forcelink_free_port() {
  local port="${1:-7700}"
  while (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null; do port=$((port + 1)); done
  echo "$port"
}

# Waits (at most 5 s, then goes on: the master retries) until loopback port $1 accepts; fails, printing its
# log $3, if process $2 ends first.
forcelink_wait_for_port() {
  local port="$1" pid="$2" log="$3"
  for _ in $(seq 50); do
    (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null && return 0
    kill -0 "$pid" 2>/dev/null || { cat "$log"; return 1; }
    sleep 0.1
  done
}
