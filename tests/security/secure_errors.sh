#!/usr/bin/env bash
# A secured participant that cannot be set up fails at once with exit 2 and a
# message naming the cause, on every vendor: no key store, an unknown or
# missing identity, a participant without a default identity, and (Fast DDS
# 2.9: no security in its discovery-server client) a discovery server.
# usage: secure_errors.sh DOMAIN DDS...
source "$SRC/tests/process/lib.sh"
source "$(dirname "$0")/lib.sh"
DOMAIN=$1
shift
fresh_work
make_store 1
expect_refused() {  # expect_refused DDS PATTERN ENV...: flocktrack-rogue exits 2 with PATTERN on stderr
  local dds=$1 pattern=$2
  shift 2
  set +e
  env "$@" timeout 30 "$BIN/flocktrack-rogue" --dds "$dds" --domain "$DOMAIN" --seconds 5 > "$WORK/out.txt" 2>&1
  local rc=$?
  set -e
  [ "$rc" = 2 ] || fail "$dds, $*: exit $rc, expected 2: $(tail -1 "$WORK/out.txt")"
  grep -q "$pattern" "$WORK/out.txt" || fail "$dds, $*: no '$pattern' in: $(tail -1 "$WORK/out.txt")"
}
for dds in "$@"; do
  expect_refused "$dds" "is not a directory" FLOCKTRACK_DDS_SECURITY="$WORK/none" FLOCKTRACK_DDS_IDENTITY=observer
  expect_refused "$dds" "no identity 'nobody'" FLOCKTRACK_DDS_SECURITY="$KEYS" FLOCKTRACK_DDS_IDENTITY=nobody
  expect_refused "$dds" "has no default identity" FLOCKTRACK_DDS_SECURITY="$KEYS" FLOCKTRACK_DDS_IDENTITY=
  rm -f "$KEYS/identities/observer/permissions.p7s.moved"
  mv "$KEYS/identities/observer/permissions.p7s" "$KEYS/identities/observer/permissions.p7s.moved"
  expect_refused "$dds" "missing .*observer/permissions.p7s" FLOCKTRACK_DDS_SECURITY="$KEYS" FLOCKTRACK_DDS_IDENTITY=observer
  mv "$KEYS/identities/observer/permissions.p7s.moved" "$KEYS/identities/observer/permissions.p7s"
  if [ "$dds" = fastdds ]; then
    expect_refused fastdds "discovery-server client has no security" FLOCKTRACK_DDS_SECURITY="$KEYS" \
      FLOCKTRACK_DDS_IDENTITY=observer FLOCKTRACK_FASTDDS_DISCOVERY_SERVER=127.0.0.1:11811
  fi
done
echo "PASS: $*: every set-up error refused with exit 2 and its cause"
