#!/usr/bin/env bash
# Installs every Debian package btrl needs to build, test and run. Idempotent: packages already
# present are skipped, so running it on a prepared machine costs one dpkg query. Nothing is fetched
# from anywhere but Debian's archive.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev
  libbullet-dev
  libtorch-dev libopenblas0-pthread
  libprotobuf-dev protobuf-compiler
  libsqlite3-dev sqlite3
  libtinyxml2-dev
  libfastrtps-dev fastddsgen fastdds-tools
  libgtest-dev libgmock-dev
  libssl-dev openssl             # btrl pki (DDS-Security certificates and signed documents)
  iproute2                       # multi-host tests in network namespaces
  slurmctld slurmd slurm-client munge  # deploy/slurm and its test on a private Slurm cluster
  gnuplot-nox fonts-dejavu-core  # btrl report draws its figures with gnuplot (SVG + pngcairo)
  libpng-dev chromium            # report tests: decode PNGs; render index.html headless
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
