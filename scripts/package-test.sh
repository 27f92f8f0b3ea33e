#!/usr/bin/env bash
# The Debian package, tried as an operator would get it: builds the release preset and its .deb
# (cpack), installs it (dpkg, then apt for its dependencies), and as a new user who is not root runs
# `ldvrig --version`, `ldvrig station check --sim`, a short `ldvrig fat --sim` and `ldvrig serve --sim`
# (its page fetched, then SIGTERM) from that user's home; then removes the package and the user. Needs root (it installs a package and adds a user).
set -euo pipefail
cd "$(dirname "$0")/.."
[ "$(id -u)" -eq 0 ] || { echo "package-test: run as root (it installs a package and adds a user)"; exit 2; }
./scripts/install-deps.sh >/dev/null
cmake --preset release >/dev/null
cmake --build --preset release
(cd build/release && cpack -G DEB >/dev/null)
deb=$(ls -t build/release/ldvrig_*.deb | head -1)
echo "package-test: built $deb"
dpkg-deb --field "$deb" Package Version Depends
user=ldvrig-pkgtest-$$
cleanup() {
  pkill -KILL -u "$user" >/dev/null 2>&1 || true
  userdel -r "$user" >/dev/null 2>&1 || true
  dpkg -r ldvrig >/dev/null 2>&1 || true
}
trap cleanup EXIT
dpkg -i "$deb" >/dev/null || DEBIAN_FRONTEND=noninteractive apt-get install -y -qq -f >/dev/null
useradd -m "$user"
as_user() { su "$user" -s /bin/bash -c "cd ~ && $*"; }
as_user "ldvrig --version"
as_user "ldvrig station check --sim" | tail -1
set +e
as_user "ldvrig -q fat --sim --time-limit-s 5 --out fat" >/dev/null
code=$?
set -e
[ "$code" -eq 2 ] || { echo "package-test: the short FAT as $user ended with $code, not 2 (TIMEOUT)"; exit 1; }
as_user "grep -q '/usr/share/ldvrig/limits/fat-limits.toml' fat/record.json" ||
  { echo "package-test: the record does not name the packaged limits"; exit 1; }
as_user "ldvrig results list" | tail -1
# The station server as that user: it serves its page on a free loopback port and stops on SIGTERM with 3.
as_user "{ ldvrig -q serve --sim --listen 127.0.0.1:0 > serve.txt 2>&1 & }; echo \$! > serve.pid"
port=""
for _ in $(seq 1 100); do
  port=$(as_user "grep -o 'listening on http://127.0.0.1:[0-9]*' serve.txt 2>/dev/null | grep -o '[0-9]*\$'" || true)
  [ -n "$port" ] && break
  sleep 0.1
done
[ -n "$port" ] || { echo "package-test: ldvrig serve did not start: $(as_user 'cat serve.txt')"; exit 1; }
python3 -c "import sys, urllib.request; page = urllib.request.urlopen('http://127.0.0.1:$port/', timeout=10).read().decode();
sys.exit(0 if 'ldvrig station' in page else 1)" || { echo "package-test: the station page is not served"; exit 1; }
pid=$(as_user "cat serve.pid")
kill -TERM "$pid"
for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
as_user "grep -q 'stopped by SIGTERM' serve.txt" || { echo "package-test: ldvrig serve did not stop on SIGTERM"; exit 1; }
echo "package-test: ldvrig serve served its page on port $port and stopped on SIGTERM"
echo "package-test: the package installs, runs as $user, and is removed"
