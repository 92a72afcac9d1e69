#!/usr/bin/env bash
# Installs every Debian 12 package sabot builds, tests and plots with. Run as root.
# libsundials-dev pulls in PETSc and Open MPI (about 1.4 GB, about two minutes). The python3-*
# packages: the Python module's arrays (numpy), its tests (pytest) and examples (matplotlib,
# scipy) with the system's Python (docs/python.md); python3-pandas, if installed, gives tables
# as DataFrames.
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends \
  build-essential cmake pkg-config git ca-certificates \
  libnlopt-dev libsundials-dev libyaml-dev libjansson-dev libcmocka-dev \
  libplplot-dev plplot-driver-cairo libgsl-dev jq \
  strace locales \
  python3-numpy python3-pytest python3-matplotlib python3-scipy \
  clang clang-format clang-tidy libclang-rt-14-dev \
  chromium tidy python3-pil   # fuzz harnesses, format and tidy checks; strace: kills injected by cli_outputs.sh; locales: the de_DE source test_locale.c builds with localedef; chromium, tidy, python3-pil: cli_report.sh loads each report in headless Chromium, validates it as HTML5 and checks the screenshot
