#pragma once
// Certificates in gains files: `shoal design synth` writes the gains and,
// under `certificate:`, what they were certified for (vehicle and
// uncertainty files, echoed box) and per law T, M, c, rho, the absorbing set
// and the bounds. `shoal design check` recomputes every certificate from the
// gains, the vehicle and the box alone, independently of the search that
// produced it, and compares.
#include <optional>
#include <string>
#include <vector>

#include "control/gains.h"
#include "design/certificate.h"
#include "design/uncertainty.h"

namespace shoal::design {

struct CertificateFile {
  std::string vehicle, uncertainty;  // paths relative to the gains file's folder
  std::vector<LawCertificate> laws;  // path following, formation, avoidance, gathering
  std::string box_echo;              // the echoed box, normalized (check compares it with the file)
};

// The gains file text: gains (control::parse_gains reads it back) and certificate.
std::string write_gains_file(const control::Gains& g, const CertificateFile& cert, const UncertaintyBox& box);

// The `certificate:` section of a gains file, or nothing if it has none.
// Problems are shoal::InputError naming the file, line and key.
std::optional<CertificateFile> parse_certificate(const std::string& text, const std::string& source);

struct CheckResult {
  Law law = Law::path_following;
  bool ok = false;
  std::string why;           // when not ok
  LawCertificate recomputed;
};

// Every law recomputed with the stored method (lift, subdivisions; T and
// blocks for one-period certificates) and compared with the stored one:
// the same states by name and order, the same cuts, valid, rho and every
// bound no larger than stored (up to 1e-6 relative), gathering periods no
// more; the gains' nominal speed inside the box and the echoed box equal to
// the uncertainty file's. With no stored certificate, certify_all().
std::vector<CheckResult> check_certificates(const control::Gains& g, const UncertaintyBox& box,
                                            const CertificateFile* stored);

}  // namespace shoal::design
