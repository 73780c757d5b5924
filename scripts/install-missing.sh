# Sourced by scripts/test.sh and scripts/main.sh (the README's two commands).
# install_missing PACKAGE...: apt-get install those not installed yet; on a
# fresh Debian 12 machine as root this brings everything the build needs.
install_missing() {
  local missing=() p
  if ! command -v dpkg-query >/dev/null 2>&1; then
    echo "== no dpkg-query: not a Debian system, assuming these are present: $*"
    return 0
  fi
  for p in "$@"; do
    if ! dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q ' installed$'; then
      missing+=("$p")
    fi
  done
  if [ "${#missing[@]}" -eq 0 ]; then
    echo "== all required Debian packages are installed"
    return 0
  fi
  echo "== installing missing Debian packages: ${missing[*]}"
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then
      sudo=(sudo)
    else
      echo "error: packages missing (${missing[*]}) and not root (no sudo): install them and rerun" >&2
      exit 1
    fi
  fi
  "${sudo[@]}" apt-get update
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y "${missing[@]}"
}
