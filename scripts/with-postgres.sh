#!/usr/bin/env bash
# A throw-away PostgreSQL cluster for the tests: initdb and pg_ctl of Debian's postgresql package,
# in a folder of its own, listening on a Unix socket in that folder only (no TCP port).
#
#   scripts/with-postgres.sh COMMAND [ARGS...]  start a cluster, run COMMAND with PGHOST, PGUSER and
#                                               PGDATABASE set (and LDVRIG_TEST_PGHOST), stop and remove
#                                               the cluster; exits with COMMAND's code
#   scripts/with-postgres.sh start DIR          make a cluster in DIR (if DIR has none) and start it
#   scripts/with-postgres.sh fresh DIR          destroy whatever DIR holds (a cluster left by a killed run), then start
#   scripts/with-postgres.sh stop DIR           stop it (fast shutdown), keep it
#   scripts/with-postgres.sh destroy DIR        stop it if it runs and remove DIR
#
# The superuser is ldvrig_admin, trusted on the socket; every other role logs in with a password
# (scram-sha-256), as a station would. The server refuses to run as root: under root it runs as
# the postgres user (which Debian's package makes). Each step waits at most 60 s (pg_ctl -t 60).
set -euo pipefail

bindir=$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1)
[ -x "${bindir}/initdb" ] || { echo "with-postgres: no PostgreSQL server (scripts/install-deps.sh installs Debian's postgresql)" >&2; exit 2; }

as_server() {  # runs a server program as the cluster's owner
  if [ "$(id -u)" -eq 0 ]; then runuser -u postgres -- "$@"; else "$@"; fi
}

start() {
  local dir=$1
  mkdir -p "$dir"
  if [ ! -f "$dir/data/PG_VERSION" ]; then
    [ "$(id -u)" -ne 0 ] || chown postgres: "$dir"
    as_server "${bindir}/initdb" -D "$dir/data" -U ldvrig_admin --auth=trust -E UTF8 --locale=C.UTF-8 >"$dir/initdb.log" 2>&1 ||
      { cat "$dir/initdb.log" >&2; exit 2; }
    printf 'local all ldvrig_admin trust\nlocal all all scram-sha-256\n' >"$dir/data/pg_hba.conf"
    cat >>"$dir/data/postgresql.conf" <<CONF
listen_addresses = ''
unix_socket_directories = '$dir'
max_connections = 200
CONF
    [ "$(id -u)" -ne 0 ] || chown postgres: "$dir/data/pg_hba.conf"
  fi
  as_server "${bindir}/pg_ctl" -D "$dir/data" -l "$dir/server.log" -w -t 60 start >/dev/null ||
    { cat "$dir/server.log" >&2; exit 2; }
}

stop() {
  local dir=$1
  [ -f "$dir/data/postmaster.pid" ] || return 0
  as_server "${bindir}/pg_ctl" -D "$dir/data" -w -t 60 -m fast stop >/dev/null
}

destroy() {
  stop "$1" || true
  rm -rf "$1"
}

fresh() {
  destroy "$1"
  start "$1"
}

case "${1:-}" in
  start | stop | destroy | fresh)
    [ $# -eq 2 ] || { echo "usage: $0 start|stop|destroy|fresh DIR" >&2; exit 2; }
    "$1" "$2"
    ;;
  "" | -h | --help)
    sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'
    ;;
  *)
    dir=$(mktemp -d /tmp/ldvrig-pg.XXXXXX)
    trap 'destroy "$dir"' EXIT
    start "$dir"
    export PGHOST=$dir PGUSER=ldvrig_admin PGDATABASE=postgres LDVRIG_TEST_PGHOST=$dir
    set +e
    "$@"
    rc=$?
    exit $rc
    ;;
esac
