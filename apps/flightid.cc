// flightid: aircraft system identification from the command line.
//   flightid <command> [flags] [arguments]      flightid help [command]
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <algorithm>
#include <cstring>
#include <iostream>
#include <tuple>
#include <utility>
#include <vector>

#include "command.h"
#include "flightid/core/memory.h"
#include "flightid/core/names.h"

namespace flightid::apps {

namespace {

std::string BaseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// The flags a command takes: those defined in its own file, and the shared
// ones it names.
bool TakesFlag(const Command& command, const gflags::CommandLineFlagInfo& f) {
  if (BaseName(f.filename) == BaseName(command.flag_file)) return true;
  if (BaseName(f.filename) != "shared_flags.cc") return false;
  for (const auto& name : command.shared_flags) {
    if (name == f.name) return true;
  }
  return false;
}

const Command* FindCommand(const std::string& name) {
  for (const auto& c : Commands()) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

void PrintOverview() {
  std::cout << "flightid - aircraft system identification\n\n"
               "usage: flightid <command> [flags] [arguments]\n"
               "       flightid help <command>     the flags of one "
               "command\n\ncommands:\n";
  auto commands = Commands();
  std::sort(commands.begin(), commands.end(),
            [](const Command& a, const Command& b) { return a.name < b.name; });
  for (const auto& c : commands) {
    std::cout << "  " << c.name
              << std::string(c.name.size() < 12 ? 12 - c.name.size() : 1, ' ')
              << c.summary << "\n";
  }
}

void PrintCommandHelp(const Command& command) {
  std::cout << command.summary << "\n\nusage: " << command.usage
            << "\n\nflags:\n";
  std::vector<gflags::CommandLineFlagInfo> flags;
  gflags::GetAllFlags(&flags);
  for (const auto& f : flags) {
    if (!TakesFlag(command, f)) continue;
    std::cout << "  --" << f.name << " (" << f.type << ", default: "
              << (f.default_value.empty() ? "\"\"" : f.default_value)
              << ")\n      " << f.description << "\n";
  }
}

// A flag set on the command line that belongs to another command is a usage
// error. `flags` are the flags that were set: those the arguments name, in
// the order of gflags::GetAllFlags (by file, then name), or all flags where
// the arguments read others from elsewhere (--flagfile, --fromenv); the
// first of another command's is named.
bool CheckForeignFlags(const Command& command,
                       std::vector<gflags::CommandLineFlagInfo> flags) {
  std::sort(flags.begin(), flags.end(),
            [](const gflags::CommandLineFlagInfo& a,
               const gflags::CommandLineFlagInfo& b) {
              return std::tie(a.filename, a.name) <
                     std::tie(b.filename, b.name);
            });
  for (const auto& f : flags) {
    if (f.is_default || TakesFlag(command, f)) continue;
    for (const auto& other : Commands()) {
      if (other.name != command.name && TakesFlag(other, f)) {
        std::cerr << "flightid " << command.name << ": --" << f.name
                  << " is a flag of 'flightid " << other.name << "', not of '"
                  << command.name << "' (see 'flightid help " << command.name
                  << "')\n";
        return false;
      }
    }
  }
  return true;
}

}  // namespace

int Main(int argc, char** argv) {
  SetCommandLine(argc, argv);  // before gflags rearranges argv
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = 1;
  google::InitGoogleLogging(argv[0]);
  gflags::SetUsageMessage(
      "flightid <command> [flags]; 'flightid help' lists the commands");
  if (argc < 2 || std::strcmp(argv[1], "help") == 0 ||
      std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    if (argc >= 3 && std::strcmp(argv[1], "help") == 0) {
      const Command* c = FindCommand(argv[2]);
      if (!c) {
        std::cerr << "flightid: unknown command '" << argv[2]
                  << "' (see 'flightid help')\n";
        return kExitBadInput;
      }
      PrintCommandHelp(*c);
      return kExitOk;
    }
    PrintOverview();
    return argc < 2 ? kExitBadInput : kExitOk;
  }
  const Command* command = FindCommand(argv[1]);
  if (!command) {
    std::cerr << "flightid: unknown command '" << argv[1]
              << "' (see 'flightid help')\n";
    return kExitBadInput;
  }
  // An unknown flag is a usage error (exit 2) with the closest flag of this
  // command; gflags alone would exit 1. Every flag is listed (GetAllFlags,
  // which formats each one's value: four fifths of the instructions from
  // main to the command) only for such a message, or where the arguments
  // read flags from elsewhere.
  auto own_flags = [&] {
    std::vector<gflags::CommandLineFlagInfo> flags;
    gflags::GetAllFlags(&flags);
    std::vector<std::string> own;
    for (const auto& f : flags) {
      if (TakesFlag(*command, f)) own.push_back(f.name);
    }
    return own;
  };
  std::vector<gflags::CommandLineFlagInfo> named;  // the flags set here
  bool elsewhere = false;  // --flagfile, --fromenv or --tryfromenv
  for (int i = 2; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--") break;
    if (arg.size() < 2 || arg[0] != '-') continue;
    arg.erase(0, arg.find_first_not_of('-'));
    const std::string name = arg.substr(0, arg.find('='));
    gflags::CommandLineFlagInfo info;
    const bool known =
        gflags::GetCommandLineFlagInfo(name.c_str(), &info) ||
        (name.rfind("no", 0) == 0 &&
         gflags::GetCommandLineFlagInfo(name.substr(2).c_str(), &info) &&
         info.type == "bool");
    if (!known) {
      std::cerr << "flightid " << command->name << ": unknown flag --" << name
                << DidYouMean(name, own_flags()) << " (see 'flightid help "
                << command->name << "')\n";
      return kExitBadInput;
    }
    elsewhere = elsewhere || info.name == "flagfile" ||
                info.name == "fromenv" || info.name == "tryfromenv";
    info.is_default = false;
    named.push_back(info);
    // A value the flag's type cannot hold (--runs=abc, --seed=-1) is a usage
    // error too; gflags alone would exit 1. SetCommandLineOption parses it as
    // ParseCommandLineFlags will, without exiting.
    const size_t eq = arg.find('=');
    const bool separate = eq == std::string::npos && info.type != "bool" &&
                          info.name == name && i + 1 < argc;
    if ((eq != std::string::npos || separate) && info.name == name &&
        info.type != "string") {
      const std::string value = separate ? argv[i + 1] : arg.substr(eq + 1);
      if (gflags::SetCommandLineOption(name.c_str(), value.c_str()).empty()) {
        std::cerr << "flightid " << command->name << ": --" << name << "="
                  << value << " is not a valid " << info.type
                  << " (see 'flightid help " << command->name << "')\n";
        return kExitBadInput;
      }
    }
  }
  // Parse the flags after the command name; what is left are positional
  // arguments.
  std::vector<char*> args = {argv[0]};
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  int count = static_cast<int>(args.size());
  char** data = args.data();
  gflags::ParseCommandLineFlags(&count, &data, /*remove_flags=*/true);
  if (elsewhere) {
    named.clear();
    gflags::GetAllFlags(&named);
  }
  if (!CheckForeignFlags(*command, std::move(named))) return kExitBadInput;
  std::vector<std::string> positional(data + 1, data + count);
  return command->run(positional);
}

}  // namespace flightid::apps

int main(int argc, char** argv) {
  flightid::RetainFreedMemory();
  return flightid::apps::Main(argc, argv);
}
