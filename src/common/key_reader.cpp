#include "common/key_reader.h"

#include <fstream>
#include <sstream>

namespace shoal {

std::string read_text_file(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, fmt::format("cannot open {}", what));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace shoal
