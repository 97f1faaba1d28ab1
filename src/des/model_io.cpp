#include "des/model_io.h"

#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "common/input_error.h"

namespace shoal::des {

std::optional<Format> format_from_name(const std::string& name) {
  if (name == "yaml" || name == "yml") return Format::Yaml;
  if (name == "gen") return Format::Gen;
  if (name == "fsm") return Format::Fsm;
  if (name == "xml") return Format::Supremica;
  if (name == "dot") return Format::Dot;
  return std::nullopt;
}

std::optional<Format> format_from_path(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (ext.empty()) return std::nullopt;
  return format_from_name(ext.substr(1));
}

const char* format_name(Format f) {
  switch (f) {
    case Format::Yaml: return "yaml";
    case Format::Gen: return "gen";
    case Format::Fsm: return "fsm";
    case Format::Supremica: return "xml";
    case Format::Dot: return "dot";
  }
  return "?";
}

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, 0, "is a directory, not a model file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<TypedAutomaton> read_models(const std::string& path) {
  auto f = format_from_path(path);
  if (!f) throw InputError(path, 0, "unknown model file extension (expected .yaml, .gen, .fsm or .xml)");
  const std::string text = read_text_file(path);
  std::vector<TypedAutomaton> out;
  switch (*f) {
    case Format::Yaml: out.push_back({parse_yaml(text, path), Role::Plant}); break;
    case Format::Gen: out.push_back({parse_gen(text, path), Role::Plant}); break;
    case Format::Fsm: out.push_back({parse_fsm(text, path), Role::Plant}); break;
    case Format::Supremica: out = parse_supremica(text, path); break;
    case Format::Dot: throw InputError(path, 0, "DOT files are written, not read");
  }
  for (auto& t : out) t.automaton.set_source(path);
  return out;
}

Automaton read_automaton(const std::string& path) {
  auto all = read_models(path);
  if (all.size() != 1) {
    throw InputError(path, 0, fmt::format("holds {} automata; this command takes one", all.size()));
  }
  return std::move(all.front().automaton);
}

std::string render(const Automaton& a, Format f) {
  switch (f) {
    case Format::Yaml: return write_yaml(a);
    case Format::Gen: return write_gen(a);
    case Format::Fsm: return write_fsm(a);
    case Format::Dot: return write_dot(a);
    case Format::Supremica: break;
  }
  throw InputError("", 0, "writing Supremica XML is not supported (use yaml, gen, fsm or dot)");
}

void write_file_atomically(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (path.empty()) throw InputError("", 0, "empty output path");
  // An output file replaces a file; never a folder, a device or a link.
  std::error_code st_ec;
  const fs::file_status st = fs::symlink_status(target, st_ec);
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    throw InputError(path, 0, "exists and is not a regular file (a folder, device or link); not replaced");
  }
  // A fresh temporary file beside the target (mkstemp: created exclusively,
  // so neither a link planted there nor a concurrent run is written through).
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::string templ = (dir / (".tmp." + target.filename().string() + ".XXXXXX")).string();
  const int fd = ::mkstemp(templ.data());
  if (fd < 0) throw InputError(path, 0, "cannot write output file");
  const fs::path tmp(templ);
  {
    const char* p = content.data();
    std::size_t left = content.size();
    bool ok = true;
    while (ok && left > 0) {
      const ssize_t n = ::write(fd, p, left);
      ok = n > 0;
      if (ok) {
        p += n;
        left -= static_cast<std::size_t>(n);
      }
    }
    ok = (::close(fd) == 0) && ok;
    if (!ok) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw InputError(path, 0, "cannot write output file");
    }
    // mkstemp's 0600, as a new file would have been created.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    std::error_code pec;
    fs::permissions(tmp, static_cast<fs::perms>(0666 & ~mask), pec);
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(path, 0, "cannot move output into place");
  }
}

}  // namespace shoal::des
