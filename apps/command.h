// The `flightid` subcommand registry. Each subcommand lives in its own file,
// defines its own gflags there, and registers itself with
// FLIGHTID_REGISTER_COMMAND; `flightid help <command>` lists the flags whose
// definition is in that file and nothing else.
#pragma once

#include <functional>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace flightid::apps {

// Exit codes (README, "Guarantees").
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure =
    1;  // the computation could not be done (numerical fault)
inline constexpr int kExitBadInput =
    2;  // bad flags, files or tables: nothing was written

struct Command {
  std::string name;
  std::string summary;
  std::string
      usage;  // e.g. "flightid modes --model=<table.csv> [--axes=...] [--json]"
  std::string
      flag_file;  // __FILE__ of the command's source, to select its flags
  int (*run)(const std::vector<std::string>& positional);
  // Flags of shared_flags.cc this command takes as well.
  std::vector<std::string> shared_flags = {};
};

std::vector<Command>& Commands();

// Runs a command's body and turns the library's errors into the README's
// promise (one message line, "flightid <command>: <what>", on err): an
// InputError exits kExitBadInput, a NumericalError kExitFailure.
int Guarded(const std::string& command,
            std::ostream& err,
            const std::function<int()>& body);

// Flag values: "a,b,c" -> {a, b, c}; "x=1,y=2.5" -> {x: 1, y: 2.5} (SI
// numbers; InputError naming --flag and the item otherwise).
std::vector<std::string> SplitList(const std::string& text);
std::map<std::string, double> NameValues(const std::string& flag,
                                         const std::string& text);

// The command line of this process, as main() got it (for the provenance of
// a fit: FitSummary::command_line).
void SetCommandLine(int argc, char** argv);
const std::string& CommandLine();

struct CommandRegistration {
  explicit CommandRegistration(Command command);
};

}  // namespace flightid::apps

#define FLIGHTID_REGISTER_COMMAND(id, ...)                            \
  static ::flightid::apps::CommandRegistration flightid_command_##id( \
      ::flightid::apps::Command{__VA_ARGS__})
