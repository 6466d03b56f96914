#!/usr/bin/env bash
# Installs the Debian 12 packages flightid needs, and only those that are missing, so a second
# run does nothing. Needs root (or sudo) only when something is missing.
#   install_dependencies.sh          the build (make demo)
#   install_dependencies.sh test     also Debian's chromium for the report test and python3-numpy,
#                                    python3-scipy for the peer comparison (bench/peer), where they
#                                    can be installed (those tests skip, saying so, where not);
#                                    pybind11-dev and python3-pybind11 to build `import flightid`
#                                    (python/), python3-pytest to run its tests, python3-dask and
#                                    python3-distributed for its Dask batch engine's test, and
#                                    poppler-utils (pdfinfo) to count the pages of the report's PDF
#   install_dependencies.sh fuzz     also clang and its sanitizer/libFuzzer runtime (make fuzz)
set -euo pipefail
packages=(build-essential cmake libceres-dev libeigen3-dev libsuitesparse-dev libgflags-dev
          libgoogle-glog-dev libgtest-dev libgmock-dev libbenchmark-dev libyaml-cpp-dev)
optional=()
[ "${1:-}" = "test" ] && optional=(chromium python3-numpy python3-scipy
                                   pybind11-dev python3-pybind11 python3-pytest python3-dask
                                   python3-distributed poppler-utils)
[ "${1:-}" = "fuzz" ] && packages+=(clang libclang-rt-14-dev)
missing_optional=()
for p in "${optional[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing_optional+=("$p")
done
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && [ ${#missing_optional[@]} -eq 0 ] && exit 0
[ ${#missing[@]} -gt 0 ] && echo "flightid: installing missing Debian packages: ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if [ ${#missing[@]} -eq 0 ]; then
    echo "flightid: optional ${missing_optional[*]} not installed (not root): the browser, peer and Python tests will skip"
    exit 0
  fi
  if command -v sudo >/dev/null 2>&1; then sudo_cmd=(sudo); else
    echo "flightid: these packages are missing and you are not root: ${missing[*]}" >&2
    echo "flightid: run 'make demo' as root, or install them with apt-get." >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
if [ ${#missing[@]} -gt 0 ]; then
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
if [ ${#missing_optional[@]} -gt 0 ]; then
  echo "flightid: installing ${missing_optional[*]} for the report's browser test, the peer comparison and the Python package"
  for p in "${missing_optional[@]}"; do
    "${sudo_cmd[@]}" apt-get install -y -qq "$p" ||
      echo "flightid: could not install $p: the test that needs it will skip"
  done
fi
