#!/usr/bin/env bash
# Debian sid in a chroot this script builds and caches (debootstrap,
# minbase): Blender 5.2 LTS (Python 3.14), Python 3.13 with its headers, the
# compiler and Debian's own python3-scikit-build-core and python3-pybind11,
# so that the core's wheels for Python 3.13 (blender.org's 5.x) and 3.14
# (Debian's 5.2) are built here without build isolation
# (scripts/build_addon.py), and PyPI's bpy 5.2 runs in a Python 3.13
# virtual environment. Then, inside the chroot:
#
#   scripts/blender52.sh test [ZIP]      # Debian's 5.2: the Blender tests, then the zip installed and baking
#   scripts/blender52.sh bpy52 [ZIP]     # the same with PyPI's bpy 5.2 (Python 3.13) in /opt/bpy52
#   scripts/blender52.sh demo [ZIP]      # the main job's demo bake and previews in 5.2, into out/blender52
#   scripts/blender52.sh screenshot [PNG] # the Dragonfly sidebar in a real 5.2 window (Xvfb): docs/images/panel.png
#   scripts/blender52.sh window          # the modal bake and its Esc in a real 5.2 window (Xvfb)
#   scripts/blender52.sh run CMD...      # any command (the repository is at /repo)
#
# ZIP defaults to the one scripts/build_addon.py builds (build/addon/).
#
# The chroot lives in $DRAGONFLY_CHROOT (default ~/.cache/dragonfly_flight/
# blender52-sid) and is reused while its package list is unchanged. Needs
# root, or sudo, for debootstrap, chroot and mount.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)
chroot_dir=${DRAGONFLY_CHROOT:-${XDG_CACHE_HOME:-$HOME/.cache}/dragonfly_flight/blender52-sid}
mirror=${DEBIAN_MIRROR:-http://deb.debian.org/debian}
# python3-cattr and python3-requests: sid's blender imports them at start-up
# (its extensions add-on) without depending on them. python3.13-dev and
# -venv: the wheel for blender.org's 5.x (Python 3.13) is built here, and
# PyPI's bpy 5.2 runs in a Python 3.13 virtual environment (bpy52), with
# the X11/GL client libraries its module loads (as scripts/setup.sh on the
# host). xvfb, xauth and x11-apps (xwd): the screenshot of the sidebar is
# taken from a real Blender window on a virtual X server (Blender's own
# screenshot operator renders black there); Mesa's software OpenGL comes with
# blender.
packages=(blender g++ cmake ninja-build python3-dev python3-pip python3-numpy python3-pytest
          python3-scikit-build-core python3-pybind11 libglm-dev libxsimd-dev python3-cattr python3-requests
          python3.13-dev python3.13-venv
          libx11-6 libxrender1 libxxf86vm1 libxfixes3 libxi6 libxkbcommon0 libsm6 libice6 libgl1 libegl1
          xvfb xauth x11-apps)
sudo=""
[[ $(id -u) -eq 0 ]] || sudo="sudo"
log() { printf '\033[1m[blender52]\033[0m %s\n' "$*"; }

mounted=()
mount_once() {  # source target [mount options]
  local target="$chroot_dir$2"
  $sudo mkdir -p "$target"
  if ! mountpoint -q "$target"; then
    $sudo mount "${@:3}" "$1" "$target"
    mounted=("$target" "${mounted[@]}")
  fi
}
cleanup() { for m in "${mounted[@]}"; do $sudo umount -l "$m" || true; done; }
trap cleanup EXIT

if [[ ! -x $chroot_dir/usr/bin/apt-get ]]; then
  log "debootstrap sid into $chroot_dir"
  $sudo mkdir -p "$chroot_dir"
  $sudo debootstrap --variant=minbase sid "$chroot_dir" "$mirror" >/dev/null
fi
mount_once proc /proc -t proc
mount_once /dev /dev --bind
mount_once devpts /dev/pts -t devpts
mount_once "$repo" /repo --bind

apt() { $sudo chroot "$chroot_dir" env DEBIAN_FRONTEND=noninteractive apt-get -o Acquire::Check-Valid-Until=false "$@"; }
stamp="$chroot_dir/.dragonfly-packages"
if [[ ! -f $stamp || "$(cat "$stamp")" != "${packages[*]}" ]]; then
  log "installing ${packages[*]}"
  apt update -qq
  apt install -y -qq --no-install-recommends "${packages[@]}" >/dev/null
  echo "${packages[*]}" | $sudo tee "$stamp" >/dev/null
fi

# pip inside trusts what the host's pip trusts: the host's CA bundle (some
# networks re-sign TLS through a proxy whose CA only the host knows).
host_ca=${PIP_CERT:-${SSL_CERT_FILE:-/etc/ssl/certs/ca-certificates.crt}}
if [[ -f $host_ca ]] && ! cmp -s "$host_ca" "$chroot_dir/etc/dragonfly-host-ca.crt"; then
  $sudo cp "$host_ca" "$chroot_dir/etc/dragonfly-host-ca.crt"
fi
inside() {
  $sudo chroot "$chroot_dir" env HOME=/root LANG=C.UTF-8 PIP_CERT=/etc/dragonfly-host-ca.crt SSL_CERT_FILE=/etc/dragonfly-host-ca.crt \
    PIP_DISABLE_PIP_VERSION_CHECK=1 bash -c "cd /repo && $*"
}

zip_arg() {  # the zip the host built (scripts/build_addon.py), as seen from /repo
  local zip=${1:-build/addon/dragonfly_flight-$(sed -n 's/^__version__ = "\(.*\)"/\1/p' cpp/python/dragonfly_core/_version.py).zip}
  [[ -f $zip ]] || { echo "no $zip: run scripts/build_addon.py first" >&2; exit 1; }
  echo "${zip#"$repo"/}"
}

case "${1:-test}" in
  test)  # Debian's Blender 5.2 (Python 3.14): the Blender tests with the zip's cp314 core, then the zip as a user installs it
    zip=$(zip_arg "${2:-}")
    log "$(inside 'blender --version | head -1'), Python $(inside 'python3 -c "import sys; print(sys.version.split()[0])"')"
    log "running the Blender tests in blender -b (the core: the zip's cp314 wheel)"
    inside "DRAGONFLY_ADDON_ZIP=/repo/$zip DRAGONFLY_CORE_PATH=/repo/build/addon/cores/cp314 blender -b --factory-startup \
      --python-exit-code 1 --python tests/blender/run_in_blender.py"
    inside "python3 scripts/check_zip.py /repo/$zip --blender blender"
    ;;
  bpy52)  # PyPI's bpy 5.2 (Python 3.13, as blender.org's 5.2) in a virtual environment of its own
    zip=$(zip_arg "${2:-}")
    if ! inside "test -x /opt/bpy52/bin/python && /opt/bpy52/bin/python -c 'import bpy, pytest'" 2>/dev/null; then
      log "creating /opt/bpy52: Python 3.13 with PyPI's bpy 5.2 and pytest"
      inside "python3.13 -m venv /opt/bpy52 && /opt/bpy52/bin/pip install -q --disable-pip-version-check 'bpy==5.2.*' pytest"
    fi
    log "$(inside "/opt/bpy52/bin/python -c 'import bpy; print(\"bpy\", bpy.app.version_string)'" | tail -1), Python 3.13"
    log "running the Blender tests (the core: the zip's cp313 wheel)"
    inside "DRAGONFLY_ADDON_ZIP=/repo/$zip DRAGONFLY_CORE_PATH=/repo/build/addon/cores/cp313 \
      DRAGONFLY_CLEAN_PYTHON=/opt/bpy52/bin/python /opt/bpy52/bin/python -m pytest tests/blender -q -p no:cacheprovider"
    inside "python3 scripts/check_zip.py /repo/$zip --python /opt/bpy52/bin/python"
    ;;
  demo)
    zip=$(zip_arg "${2:-}")
    inside "user=\$(mktemp -d) && BLENDER_USER_RESOURCES=\$user blender -b --factory-startup --python-exit-code 1 \
      --python scripts/blender_demo.py -- --out out/blender52 --addon-zip /repo/$zip"
    ;;
  screenshot)  # a real Blender 5.2 window on a virtual X server, grabbed with xwd (scripts/screenshot_panel.py)
    out=${2:-docs/images/panel.png}
    size=${DRAGONFLY_SCREEN:-1280x1600}  # the Bake panel whole; every sub-panel open (PNG --open-all) needs about 1280x3800
    log "the Dragonfly sidebar in a Blender 5.2 window under Xvfb -> $out"
    # The script fails on a Python traceback; Blender's own complaints about
    # a layout (a property or operator that is not there) are C-side
    # messages, so the log is searched for those too.
    inside "log=\$(mktemp) && user=\$(mktemp -d) && BLENDER_USER_RESOURCES=\$user \
      DRAGONFLY_CORE_PATH=/repo/build/addon/cores/cp314 xvfb-run -a -s '-screen 0 ${size}x24' \
      blender --factory-startup --window-geometry 0 0 ${size/x/ } --python-exit-code 1 \
      --python scripts/screenshot_panel.py -- --out '$out' ${3:-} >\$log 2>&1; status=\$?; cat \$log; \
      if grep -qE 'Traceback|property not found|unknown operator|not found in' \$log; then status=1; fi; exit \$status"
    ;;
  window)  # the modal bake clicked in a real 5.2 window (Xvfb), then cancelled by Esc (scripts/window_bake_check.py)
    log "the modal bake and Esc in a Blender 5.2 window under Xvfb"
    inside "user=\$(mktemp -d) && BLENDER_USER_RESOURCES=\$user DRAGONFLY_CORE_PATH=/repo/build/addon/cores/cp314 \
      xvfb-run -a -s '-screen 0 1280x900x24' blender --factory-startup --enable-event-simulate \
      --window-geometry 0 0 1280 900 --python-exit-code 1 --python scripts/window_bake_check.py 2>&1 \
      | grep -E '^\[window_bake_check\]|Traceback|Error'; exit \${PIPESTATUS[0]}"
    ;;
  run)
    shift
    inside "$*"
    ;;
  *)
    echo "usage: scripts/blender52.sh [test [ZIP] | bpy52 [ZIP] | demo [ZIP] | screenshot [PNG] | window | run CMD...]" >&2
    exit 2
    ;;
esac
