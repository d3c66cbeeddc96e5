#!/usr/bin/env bash
# Run on the VISION host before starting vision_node against a motion_node on
# another host (docs/two_hosts.md). Checks, and says what is wrong and how to
# fix it:
#   1. the link config (config/link.yaml layout: link.consumer for motion_node,
#      link.producer for vision_node) is readable, names a port and an
#      allowlist, and its producer.host/port point at the motion host;
#   2. the motion node listens on an address other hosts can reach;
#   3. this host's address (as the motion host will see it) is in the allowlist;
#   4. the motion host's link port accepts a TCP connection (routing, firewall,
#      motion_node running).
#
#   scripts/check_two_hosts.sh --motion-host 192.168.10.2 [--port 5555]
#       [--link-config config/link.yaml] [--vision-host 192.168.10.1]
#
# --vision-host defaults to the source address this host uses to reach the
# motion host (ip route get). --port defaults to the config's port.
# Exit status: 0 all checks passed, 1 a check failed, 2 bad usage.
set -euo pipefail
caller_dir=$PWD
cd "$(dirname "$0")/.."

motion_host=""
port=""
link_config=config/link.yaml
vision_host=""
connect_timeout=3
while [ $# -gt 0 ]; do
  case "$1" in
    --motion-host) motion_host=${2:?--motion-host needs an address}; shift 2 ;;
    --port) port=${2:?--port needs a number}; shift 2 ;;
    --link-config) link_config=${2:?--link-config needs a file}; shift 2
                   case "$link_config" in /*) ;; *) link_config=$caller_dir/$link_config ;; esac ;;
    --vision-host) vision_host=${2:?--vision-host needs an address}; shift 2 ;;
    --timeout) connect_timeout=${2:?--timeout needs seconds}; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) echo "check_two_hosts: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
done
[ -n "$motion_host" ] || { echo "check_two_hosts: --motion-host is required (try --help)" >&2; exit 2; }
if [ -n "$port" ] && ! [[ "$port" =~ ^[0-9]+$ && "$port" -ge 1 && "$port" -le 65535 ]]; then
  echo "check_two_hosts: --port '$port' is not a TCP port (1-65535)" >&2; exit 2
fi

failures=0
pass() { printf 'PASS  %s\n' "$*"; }
fail() { printf 'FAIL  %s\n' "$*"; failures=$((failures + 1)); }
hint() { printf '      -> %s\n' "$*"; }

# 1. The link config. Python's yaml reads it the way yaml-cpp does for these
# plain mappings; the keys are looked up below the top-level "link" mapping
# if there is one.
if ! command -v python3 >/dev/null 2>&1 || ! python3 -c 'import yaml' 2>/dev/null; then
  echo "check_two_hosts: needs python3 with the yaml module (Debian: python3-yaml)" >&2; exit 1
fi
config_values=$(python3 - "$link_config" <<'PY' 2>&1
import sys, yaml
path = sys.argv[1]
try:
    with open(path) as f:
        doc = yaml.safe_load(f) or {}
except OSError as e:
    sys.exit(f"cannot read {path}: {e.strerror}")
except yaml.YAMLError as e:
    sys.exit(f"{path} is not valid YAML: {e}")
link = doc.get("link", doc) if isinstance(doc, dict) else {}
# config/link.yaml: link.consumer (motion_node: listen_address, port,
# allowlist) and link.producer (vision_node: host, port).
consumer = link.get("consumer", link) if isinstance(link, dict) else {}
producer = link.get("producer", {}) if isinstance(link, dict) else {}
if not isinstance(consumer, dict): consumer = {}
if not isinstance(producer, dict): producer = {}
allow = consumer.get("allowlist")
if isinstance(allow, str): allow = [allow]
def s(v): return "" if v is None else str(v)
print("port=" + s(consumer.get("port")))
print("listen=" + s(consumer.get("listen_address")))
print("allow=" + (" ".join(str(a) for a in allow) if isinstance(allow, list) else ("<none>" if allow is None else "<bad>")))
print("producer_host=" + s(producer.get("host")))
print("producer_port=" + s(producer.get("port")))
PY
) || { fail "link config: $config_values"; echo "check_two_hosts: $failures check(s) failed"; exit 1; }
cfg_port=$(sed -n 's/^port=//p' <<<"$config_values")
cfg_listen=$(sed -n 's/^listen=//p' <<<"$config_values")
cfg_allow=$(sed -n 's/^allow=//p' <<<"$config_values")
cfg_producer_host=$(sed -n 's/^producer_host=//p' <<<"$config_values")
cfg_producer_port=$(sed -n 's/^producer_port=//p' <<<"$config_values")
pass "link config $link_config read (port '${cfg_port}', listen '${cfg_listen}', allowlist '${cfg_allow}')"

if [ -z "$port" ]; then
  if [[ "$cfg_port" =~ ^[0-9]+$ ]]; then port=$cfg_port; else
    fail "no link port: $link_config names none and --port was not given"; hint "add 'port:' under link.consumer: or pass --port"
    echo "check_two_hosts: $failures check(s) failed"; exit 1
  fi
elif [ -n "$cfg_port" ] && [ "$cfg_port" != "$port" ]; then
  fail "--port $port differs from the config's port $cfg_port"; hint "both hosts must use the same link config"
fi

# The vision node's side of the same file: where it connects to.
if [ -n "$cfg_producer_host" ] && [ "$cfg_producer_host" != "$motion_host" ]; then
  fail "link.producer.host is '$cfg_producer_host' but the motion host is '$motion_host': vision_node would connect elsewhere"
  hint "set link.producer.host: $motion_host in the vision host's $link_config (or start vision_node with --motion-host $motion_host)"
fi
if [ -n "$cfg_producer_port" ] && [ "$cfg_producer_port" != "$port" ]; then
  fail "link.producer.port $cfg_producer_port differs from the motion node's port $port"
  hint "use the same port in link.consumer.port and link.producer.port"
fi

# 2. The listen address.
case "$motion_host" in 127.*|localhost|::1) local_only=1 ;; *) local_only=0 ;; esac
case "$cfg_listen" in
  127.*|localhost|::1)
    if [ "$local_only" -eq 1 ]; then
      pass "listen address '$cfg_listen' is loopback, and so is the motion host (one machine)"
      cfg_listen_ok=1
    fi
    ;;
esac
case "${cfg_listen_ok:-0}:$cfg_listen" in
  1:*) ;;
  *:127.*|*:localhost|*:::1)
    fail "motion_node would listen on '$cfg_listen' (loopback only): the vision host cannot reach it"
    hint "on the motion host set the listen address to 0.0.0.0 or to its address on the vision network" ;;
  *) pass "listen address '${cfg_listen:-<default>}' is not loopback-only" ;;
esac

# 3. The allowlist must hold the address the motion host sees as the peer.
if [ -z "$vision_host" ]; then
  vision_host=$(ip route get "$motion_host" 2>/dev/null | sed -n 's/.* src \([0-9a-fA-F.:]*\).*/\1/p' | head -n 1)
  if [ -z "$vision_host" ]; then
    fail "no route from this host to '$motion_host'"; hint "check the address, the cable/VLAN and 'ip route'"
  fi
fi
if [ -n "$vision_host" ]; then
  case "$cfg_allow" in
    "<none>") fail "$link_config has no allowlist; motion_node would refuse (or accept anyone)"; hint "add 'allowlist: [\"$vision_host/32\"]' under link.consumer:" ;;
    "<bad>") fail "the allowlist in $link_config is neither a list nor a string" ;;
    *)
      if python3 - "$vision_host" $cfg_allow <<'PY'
import ipaddress, sys
host = ipaddress.ip_address(sys.argv[1])
for entry in sys.argv[2:]:
    try:
        if host in ipaddress.ip_network(entry, strict=False): sys.exit(0)
    except ValueError:
        pass
sys.exit(1)
PY
      then pass "vision host $vision_host is in the allowlist ($cfg_allow)"
      else fail "vision host $vision_host is not in the allowlist ($cfg_allow)"; hint "add \"$vision_host/32\" to link.consumer.allowlist in the motion host's $link_config"
      fi ;;
  esac
fi

# 4. TCP reachability of the link port (bash's /dev/tcp; no extra tools).
if timeout "$connect_timeout" bash -c "exec 3<>/dev/tcp/$motion_host/$port" 2>/dev/null; then
  pass "$motion_host:$port accepts TCP connections"
else
  fail "$motion_host:$port does not accept a TCP connection within ${connect_timeout}s"
  hint "is motion_node running there and listening on that port? (ss -ltnp on the motion host)"
  hint "firewall on the motion host: nft add rule inet filter input ip saddr ${vision_host:-VISION_HOST} tcp dport $port accept"
fi

if [ "$failures" -gt 0 ]; then
  echo "check_two_hosts: $failures check(s) failed"
  exit 1
fi
echo "check_two_hosts: all checks passed"
