#!/usr/bin/env bash
# Prints the IPv4 address by which other nodes reach NODE (a host name):
#   deploy/node_address.sh NODE
# Not a loopback one (Debian maps the host name to 127.0.1.1 in /etc/hosts)
# unless there is nothing else. Exits 2 when NODE resolves to nothing.
set -uo pipefail
node="${1:?usage: deploy/node_address.sh NODE}"
address="$(getent ahostsv4 "$node" | awk '$1 !~ /^127\./ {print $1; exit}')"
if [ -z "$address" ] && { [ "$node" = "$(hostname)" ] || [ "$node" = "$(hostname -s)" ] || [ "$node" = "${SLURMD_NODENAME:-}" ]; }; then
  address="$(hostname -I 2> /dev/null | awk '{print $1}')"  # this host's own first address
fi
[ -n "$address" ] || address="$(getent ahostsv4 "$node" | awk 'NR == 1 {print $1}')"
[ -n "$address" ] || { echo "node_address.sh: cannot resolve the node name $node to an address" >&2; exit 2; }
echo "$address"
