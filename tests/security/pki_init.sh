#!/usr/bin/env bash
# flocktrack pki init: every identity certificate verifies against the CA,
# the governance and every permissions document carry a valid CA signature,
# each grant names its certificate's subject, the world/agent/observer write
# rights are as documented, the CA and identity keys are private, and bad
# usage exits 2 without touching an existing store.
source "$SRC/tests/process/lib.sh"
fresh_work
K="$WORK/keys"
"$BIN/flocktrack" pki init "$K" --agents 3 > "$WORK/pki.txt" 2>&1 || fail "pki init: $(cat "$WORK/pki.txt")"
openssl smime -verify -text -in "$K/governance.p7s" -CAfile "$K/ca.cert.pem" -out "$WORK/gov.xml" 2> "$WORK/v.txt" \
  || fail "governance signature: $(cat "$WORK/v.txt")"
cmp -s <(tr -d '\r' < "$WORK/gov.xml") "$K/governance.xml" || fail "governance.p7s does not hold governance.xml"
grep -q '<allow_unauthenticated_participants>false' "$K/governance.xml" || fail "governance allows unauthenticated participants"
for kind in discovery_protection_kind liveliness_protection_kind data_protection_kind; do
  grep -q "<$kind>ENCRYPT</$kind>" "$K/governance.xml" || fail "governance: $kind is not ENCRYPT"
done
[ "$(stat -c %a "$K/ca.key.pem")" = 600 ] || fail "ca.key.pem is not 0600"
for id in world target observer agent_0 agent_1 agent_2; do
  d="$K/identities/$id"
  openssl verify -CAfile "$K/ca.cert.pem" "$d/cert.pem" > /dev/null 2>&1 || fail "$id: certificate does not verify"
  openssl smime -verify -text -in "$d/permissions.p7s" -CAfile "$K/ca.cert.pem" -out /dev/null 2>/dev/null \
    || fail "$id: permissions signature does not verify"
  subject=$(openssl x509 -in "$d/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  grep -q "<subject_name>$subject</subject_name>" "$d/permissions.xml" || fail "$id: grant is not for '$subject'"
  [ "$(stat -c %a "$d/key.pem")" = 600 ] || fail "$id: key.pem is not 0600"
done
[ ! -e "$K/identities/agent_3" ] || fail "agent_3 made for --agents 3"
grep -q '<topic>ft_control\*</topic>' "$K/identities/agent_1/permissions.xml" || fail "agents may not write ft_control"
grep -q '<topic>ft_body\*</topic>' "$K/identities/world/permissions.xml" || fail "the world may not write ft_body"
! grep -q '<topic>ft_control' "$K/identities/world/permissions.xml" || fail "the world may write ft_control"
! grep -q '<publish>' "$K/identities/observer/permissions.xml" || fail "the observer may write"
# A tampered permissions document no longer verifies.
sed 's/ft_join/ft_jxin/' "$K/identities/agent_0/permissions.p7s" > "$WORK/tampered.p7s"
! openssl smime -verify -text -in "$WORK/tampered.p7s" -CAfile "$K/ca.cert.pem" -out /dev/null 2>/dev/null \
  || fail "a tampered permissions document verifies"
# Bad usage: exit 2, the store unchanged.
before=$(sha256sum "$K/ca.cert.pem")
for args in "init $K --agents 3" "init $WORK/other --agents 0" "init $WORK/other --agents x" "init $WORK/other" \
            "init --agents 3" "init $WORK/a $WORK/b --agents 1" "create $WORK/other --agents 1" "init $WORK/o --agents 1 --bogus"; do
  set +e
  # shellcheck disable=SC2086
  "$BIN/flocktrack" pki $args > "$WORK/bad.txt" 2>&1
  rc=$?
  set -e
  [ "$rc" = 2 ] || fail "'flocktrack pki $args' exited $rc, expected 2: $(head -1 "$WORK/bad.txt")"
done
[ "$before" = "$(sha256sum "$K/ca.cert.pem")" ] || fail "a refused init changed the store"
"$BIN/flocktrack" pki init "$K" --agents 1 --force > /dev/null 2>&1 || fail "--force failed"
[ ! -e "$K/identities/agent_1" ] || fail "--force kept the old identities"
echo "PASS: key store verified (CA, governance, 6 identities with signed permissions); bad usage exits 2"
