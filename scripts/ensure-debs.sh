#!/usr/bin/env bash
# Install the Debian packages named as arguments when they are missing.
# As root this runs apt-get; otherwise it stops with the one command the user must run.
#
# Another apt-get or dpkg (unattended upgrades, a second `make test`) may hold the package
# manager's locks: we wait for them, at most GIELIS_APT_WAIT seconds (default 300), with
# a line saying so, then give up with one line. apt and dpkg hold fcntl (POSIX) locks, so
# the wait tests them with fcntl too (flock(1) would not see them). GIELIS_APT_LOCKS and
# GIELIS_APT_GET exist for the tests: other lock files, another apt-get.
set -euo pipefail
missing=()
for pkg in "$@"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
[ ${#missing[@]} -eq 0 ] && exit 0
if [ "$(id -u)" -ne 0 ]; then
  echo "Missing Debian packages. Run: sudo apt-get install -y ${missing[*]}" >&2
  exit 1
fi

wait_s=${GIELIS_APT_WAIT:-300}
locks=${GIELIS_APT_LOCKS:-/var/lib/dpkg/lock-frontend /var/lib/dpkg/lock /var/lib/apt/lists/lock /var/cache/apt/archives/lock}
apt_get=${GIELIS_APT_GET:-apt-get}

# Prints the first lock file some process holds (and exits 0), or exits 1 when none is held.
held_lock() {
  python3 - $locks <<'EOF'
import fcntl, os, sys
for path in sys.argv[1:]:
    try:
        fd = os.open(path, os.O_RDWR)
    except OSError:
        continue  # missing (or unreadable): nobody holds it through this path
    try:
        fcntl.lockf(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        print(path)
        sys.exit(0)
    finally:
        os.close(fd)  # closing drops a lock we took
sys.exit(1)
EOF
}

# Milliseconds, not bash's SECONDS: that one counts whole seconds of the shell's life, so
# a wait begun at 0.99 s read "2 s" one second later.
now_ms() { date +%s%3N; }
start=$(now_ms)
said=""
while lock=$(held_lock); do
  if [ -z "$said" ]; then
    echo "Waiting for another apt-get or dpkg to finish (it holds $lock); up to ${wait_s} s..." >&2
    said=1
  fi
  waited=$(( ($(now_ms) - start) / 1000 ))
  if [ "$waited" -ge "$wait_s" ]; then
    echo "Gave up after ${waited} s waiting for the package manager's lock ($lock): another apt-get or dpkg is still running; run this again when it is done" >&2
    exit 1
  fi
  sleep 1
done
[ -n "$said" ] && echo "The package manager is free after $(( ($(now_ms) - start) / 1000 )) s." >&2

echo "Installing Debian packages: ${missing[*]}"
# The lock can still be taken between our look and apt's: apt waits for it too.
"$apt_get" -o DPkg::Lock::Timeout="$wait_s" update -qq
DEBIAN_FRONTEND=noninteractive "$apt_get" -o DPkg::Lock::Timeout="$wait_s" install -y -qq \
  --no-install-recommends "${missing[@]}" >/dev/null
