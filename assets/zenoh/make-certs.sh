#!/bin/sh
# Makes a certificate authority for one cell and signs certificates with it: the node's (for
# the host or address consoles connect to) and one per console user (its common name is the
# user's name). The keys stay in FOLDER; never commit them.
#   sh assets/zenoh/make-certs.sh FOLDER NODE_HOST USER...
#   sh assets/zenoh/make-certs.sh certs 192.168.1.20 alice bob
set -eu
dir=${1:?usage: make-certs.sh FOLDER NODE_HOST USER...}
host=${2:?usage: make-certs.sh FOLDER NODE_HOST USER...}
shift 2
mkdir -p "$dir"
cd "$dir"
umask 077
key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2>/dev/null; }
key ca-key.pem
openssl req -x509 -new -key ca-key.pem -days 825 -subj "/CN=teleassist cell CA" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign" \
    -out ca.pem
sign() { # name, common name, extensions
    key "$1-key.pem"
    openssl req -new -key "$1-key.pem" -subj "/CN=$2" -out "$1.csr"
    printf '%s\n' "$3" > "$1.ext"
    openssl x509 -req -in "$1.csr" -CA ca.pem -CAkey ca-key.pem -CAcreateserial -days 825 \
        -extfile "$1.ext" -out "$1.pem" 2>/dev/null
    rm -f "$1.csr" "$1.ext"
}
case "$host" in
    *[!0-9.]*) san="DNS:$host" ;;
    *) san="IP:$host" ;;
esac
sign node node "basicConstraints=CA:FALSE
keyUsage=critical,digitalSignature
extendedKeyUsage=serverAuth,clientAuth
subjectAltName=$san"
for user in "$@"; do
    sign "$user" "$user" "basicConstraints=CA:FALSE
keyUsage=critical,digitalSignature
extendedKeyUsage=clientAuth"
done
chmod 0644 ca.pem ./*.pem 2>/dev/null || true
chmod 0600 ./*-key.pem
echo "made $(pwd): ca.pem, node.pem, $(for u in "$@"; do printf '%s.pem ' "$u"; done)and their keys"
