#!/usr/bin/env bash
# Installs those of the named Debian packages that are missing (apt-get update first, no
# recommends; sudo when not root). The first argument names the caller in the one line it prints.
#   scripts/debian-packages.sh setup build-essential cmake ...
set -euo pipefail
caller=$1
shift
sudo_cmd=""
if [ "$(id -u)" -ne 0 ]; then sudo_cmd="sudo"; fi
missing=""
for p in "$@"; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
if [ -n "$missing" ]; then
  echo "$caller: installing Debian packages:$missing"
  $sudo_cmd apt-get update -qq
  # shellcheck disable=SC2086
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends $missing
fi
