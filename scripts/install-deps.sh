#!/usr/bin/env bash
# Installs the Debian packages boomsim needs that are not installed yet.
# Quiet when everything is already there. With the argument `bench` (make bench)
# also MuJoCo, the peer the benchmark times the boom against (DESIGN.md).
set -eu
packages="build-essential pkg-config libode-dev libccd-dev libcjson-dev libosmesa6-dev
libpng-dev libfftw3-dev liblapacke-dev liblapack-dev libblas-dev libnlopt-dev
libplplot-dev plplot-driver-cairo fonts-dejavu-core calculix-ccx ffmpeg parallel time chromium
slurm-wlm munge clang libclang-rt-dev"
[ "${1:-}" = bench ] && packages="$packages libmujoco-dev"
missing=""
for p in $packages; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
echo "install-deps: installing:$missing"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
# shellcheck disable=SC2086
$sudo apt-get install -y -qq --no-install-recommends $missing >/dev/null
