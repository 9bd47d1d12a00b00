// TLS for listeners that remote clients reach: the daemon's certificate (made self-signed at
// first start unless given), its SHA-256 fingerprint for clients that pin it, and the rule of
// which listener speaks TLS. OpenSSL's C API; no shelling out to the openssl tool.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace sph::server {

// True for 127.0.0.0/8, ::1 and "localhost": addresses only this machine can reach.
bool is_loopback_host(std::string_view host);

// Writes a new self-signed certificate (EC P-256, SHA-256, valid 10 years, CN = `common_name`,
// subjectAltName localhost, 127.0.0.1, ::1 and `common_name`) to `cert` and its private key to
// `key` (mode 0600), both PEM. Throws std::runtime_error.
void write_self_signed_certificate(const std::filesystem::path& cert,
                                   const std::filesystem::path& key,
                                   const std::string& common_name);

// The SHA-256 digest of the DER form of the first certificate in a PEM file, as 64 lower-case
// hex digits: what `openssl x509 -fingerprint -sha256` shows, without the colons.
std::string certificate_fingerprint(const std::filesystem::path& cert_pem);

}  // namespace sph::server
