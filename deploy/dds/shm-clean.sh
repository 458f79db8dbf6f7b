#!/usr/bin/env bash
# Removes from /dev/shm what killed Fast DDS processes left behind, and
# nothing that a live process uses. A graceful exit leaves nothing; kill -9
# leaves the process's data segment and the shared-memory ports it opened,
# and `fastdds shm clean` removes only part of them.
#
# A file goes only if it is the current user's, older than 5 s (one being
# created is not mapped yet), and no process maps it or holds it open: a
# data segment (fastrtps_<hex>, with its _el lock), a port
# (fastrtps_port<N>, with its _el lock and sem.fastrtps_port<N>_mutex) or
# a data-sharing pool (fast_datasharing_*).
#
# Usage: deploy/dds/shm-clean.sh [--quiet]
# Prints each file it removes, and how many, unless --quiet.
set -euo pipefail
quiet=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h|--help) sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --quiet) quiet=1; shift ;;
    *) echo "shm-clean: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done

# Every /dev/shm file some process maps or holds open. The maps of another
# user's processes are unreadable, but their files are not ours either.
in_use=$( { awk '$6 ~ /^\/dev\/shm\// { print $6 }' /proc/[0-9]*/maps 2>/dev/null || true
            find /proc/[0-9]*/fd -lname '/dev/shm/*' -printf '%l\n' 2>/dev/null || true; } | sort -u)
used() { grep -qxF "$1" <<< "$in_use"; }

removed=0
remove() {
  for f in "$@"; do
    [[ -e "$f" ]] || continue
    rm -f -- "$f" && removed=$((removed + 1))
    ((quiet)) || echo "shm-clean: removed $f"
  done
}

candidates=$(find /dev/shm -maxdepth 1 -user "$(id -u)" \( -name 'fastrtps_*' -o -name 'fast_datasharing_*' \) \
               ! -name '*_el' ! -newerct '5 seconds ago' -printf '%p\n' 2>/dev/null | sort)
while IFS= read -r f; do
  [[ -n "$f" ]] || continue
  used "$f" || used "${f}_el" || remove "$f" "${f}_el" "/dev/shm/sem.${f#/dev/shm/}_mutex"
done <<< "$candidates"
((quiet)) || echo "shm-clean: $removed file(s) removed"
