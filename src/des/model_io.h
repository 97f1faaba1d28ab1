#pragma once
// Reading and writing model files by extension, and atomic output.
//   .yaml/.yml  shoal YAML      .gen  libFAUDES      .fsm  DESUMA/UMDES
//   .xml        Supremica "Automata" (several typed automata)   .dot  export only
#include <optional>
#include <string>
#include <vector>

#include "des/formats.h"

namespace shoal::des {

enum class Format { Yaml, Gen, Fsm, Supremica, Dot };

std::optional<Format> format_from_name(const std::string& name);  // "yaml", "gen", ...
std::optional<Format> format_from_path(const std::string& path);   // by extension
const char* format_name(Format f);

// All automata in a file; single-automaton formats give one, typed Plant.
std::vector<TypedAutomaton> read_models(const std::string& path);
// The one automaton of a file (a Supremica file must then hold exactly one).
Automaton read_automaton(const std::string& path);

std::string render(const Automaton& a, Format f);  // Supremica output is not supported
// Writes through a temporary file in the same folder and renames it, so the
// target is either the complete new file or untouched. An existing target
// that is not a regular file (a folder, a device, a link) is refused.
void write_file_atomically(const std::string& path, const std::string& content);

std::string read_text_file(const std::string& path);  // InputError if unreadable

}  // namespace shoal::des
