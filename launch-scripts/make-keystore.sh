#!/usr/bin/env bash
# Makes an SROS2-layout DDS Security keystore with openssl alone (the `ros2 security`
# command of sros2 is not on PyPI): one CA (ECDSA P-256) for identities and permissions,
# a signed governance document (encrypt discovery, liveliness and data on every domain),
# and per enclave a key, a certificate and a signed permissions document that allows
# everything on every domain. Same file names as `ros2 security create_keystore` /
# `create_enclave`, so ros2-client's `enable_security(enclave_dir, "")` and rcl's
# ROS_SECURITY_KEYSTORE both read it.
#
# Usage: launch-scripts/make-keystore.sh KEYSTORE ENCLAVE...
#   e.g. launch-scripts/make-keystore.sh /tmp/keystore /test/bearing_monitor /test/bearing_loadgen
# Test keystores only: the CA key sits unencrypted in KEYSTORE/private.
set -euo pipefail
if [[ $# -lt 2 ]]; then
    echo "usage: $0 KEYSTORE ENCLAVE..." >&2
    exit 2
fi
ks="$1"
shift
mkdir -p "$ks/public" "$ks/private" "$ks/enclaves"
ca_key="$ks/private/ca.key.pem" ca_cert="$ks/public/ca.cert.pem"
if [[ ! -f "$ca_key" ]]; then
    openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$ca_key"
    openssl req -new -x509 -sha256 -key "$ca_key" -out "$ca_cert" -days 3650 -subj "/CN=bearing_monitor_test_ca"
fi
cat >"$ks/enclaves/governance.xml" <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
sign() { openssl smime -sign -text -in "$1" -out "$2" -signer "$ca_cert" -inkey "$ca_key"; }
sign "$ks/enclaves/governance.xml" "$ks/enclaves/governance.p7s"
for enclave in "$@"; do
    dir="$ks/enclaves${enclave}"
    mkdir -p "$dir"
    openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$dir/key.pem"  # PKCS#8, as sros2 writes (RustDDS reads only PKCS#8)
    openssl req -new -sha256 -key "$dir/key.pem" -out "$dir/req.csr" -subj "/CN=${enclave//\//\\/}"
    openssl x509 -req -sha256 -in "$dir/req.csr" -CA "$ca_cert" -CAkey "$ca_key" -CAcreateserial \
        -out "$dir/cert.pem" -days 3650 2>/dev/null
    rm -f "$dir/req.csr"
    cp "$ca_cert" "$dir/identity_ca.cert.pem"
    cp "$ca_cert" "$dir/permissions_ca.cert.pem"
    cp "$ks/enclaves/governance.p7s" "$dir/governance.p7s"
    cat >"$dir/permissions.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <permissions>
    <grant name="${enclave}">
      <subject_name>CN=${enclave}</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2035-01-01T00:00:00</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <publish><topics><topic>*</topic></topics></publish>
        <subscribe><topics><topic>*</topic></topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
    sign "$dir/permissions.xml" "$dir/permissions.p7s"
    echo "enclave $enclave: $dir"
done
