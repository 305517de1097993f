# Installs the Debian packages named after $1 (the calling script's name, for its messages) that
# are missing; idempotent: does nothing when all are present. Sourced by the install-*.sh scripts.
installMissingPackages() {
  local who=$1 p
  shift
  local missing=()
  for p in "$@"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "$who: all $# packages present"
    return 0
  fi
  echo "$who: installing ${#missing[@]} missing packages: ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "$who: need root to install packages (run as root or with sudo)" >&2
    return 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
  echo "$who: done"
}
