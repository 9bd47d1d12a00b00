#include "sph/json_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace sph {

std::string json_error_text(const nlohmann::json::exception& e) {
  std::string s = e.what();
  if (s.rfind("[json.exception.", 0) == 0) {
    const auto end = s.find("] ");
    if (end != std::string::npos) s.erase(0, end + 2);
  }
  for (const char* lead : {"parse error at ", "parse error: "}) {
    if (s.rfind(lead, 0) == 0) s.erase(0, std::strlen(lead));
  }
  return s;
}

nlohmann::json read_json_file(const std::filesystem::path& file) {
  errno = 0;
  std::ifstream in(file);
  if (!in) {
    const int err = errno;
    throw std::invalid_argument(file.string() + ": cannot read it" +
                                (err != 0 ? std::string(": ") + std::strerror(err) : ""));
  }
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(file.string() + ": not JSON: " + json_error_text(e));
  }
}

}  // namespace sph
