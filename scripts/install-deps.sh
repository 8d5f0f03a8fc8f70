#!/bin/sh
# Installs the Debian 12 packages yawsweep needs to build, test and run.
# Idempotent and non-interactive: packages already present are left alone.
set -eu

# libssl-dev: libcrypto for the SHA-256 of a turbine's source files (libcore) and
# `yawsweep security` (CA, identities, signed documents);
# openssl: the tests verify what it makes. fastddsgen, libfastrtps-dev and g++:
# the Fast DDS 2.9 subscriber of service.fastdds (another vendor on the bus).
# libclang-rt-dev: clang's sanitizer and libFuzzer runtimes (scripts/fuzz.sh);
# clang only recommends it, and recommends are not installed here.
# iptables and libnetfilter-queue-dev: the netns tests' impaired links on
# kernels without tc netem (loss, duplication, partitions; ys_netdelay's
# delay and reordering through NFQUEUE).
# python3-*: the Python package (python/): numpy, xarray, netCDF4, the plots
# (matplotlib), its tests (pytest), the FLORIS bridge's FLORIS dependencies
# (FLORIS 4.4 itself is not a Debian package: PYTHONPATH), and its offline
# install into a virtual environment (venv, pip, setuptools: python.install).
pkgs="build-essential cmake pkg-config git clang libclang-rt-dev
cyclonedds-dev cyclonedds-tools libnlopt-dev libyaml-dev libgsl-dev
libcsv-dev libnetcdf-dev netcdf-bin libsqlite3-dev libcmocka-dev iproute2 iptables
libnetfilter-queue-dev procps bc time
python3 python3-numpy python3-scipy python3-netcdf4 python3-xarray python3-matplotlib
python3-pandas python3-attr python3-yaml python3-shapely python3-numexpr python3-coloredlogs
python3-pytest python3-venv python3-pip python3-setuptools
libssl-dev openssl fastddsgen libfastrtps-dev libfastcdr-dev g++"

missing=""
for p in $pkgs; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done

if [ -n "$missing" ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "install-deps: installing:$missing"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing
else
  echo "install-deps: all packages present"
fi
