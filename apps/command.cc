#include "command.h"

#include <cstdlib>
#include <sstream>

#include "flightid/core/error.h"

namespace flightid::apps {

namespace {
std::string& CommandLineText() {
  static std::string text;
  return text;
}
}  // namespace

void SetCommandLine(int argc, char** argv) {
  std::string& text = CommandLineText();
  text.clear();
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool plain =
        !arg.empty() && arg.find_first_of(" \t\"'\\$`") == std::string::npos;
    text += (i ? " " : "") + (plain ? arg : "'" + arg + "'");
  }
}

const std::string& CommandLine() { return CommandLineText(); }

std::vector<Command>& Commands() {
  static std::vector<Command> commands;
  return commands;
}

CommandRegistration::CommandRegistration(Command command) {
  Commands().push_back(std::move(command));
}

int Guarded(const std::string& command,
            std::ostream& err,
            const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    err << "flightid " << command << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const NumericalError& e) {
    err << "flightid " << command << ": " << e.what() << "\n";
    return kExitFailure;
  }
}

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    if (!item.empty()) parts.push_back(item);
  }
  return parts;
}

std::map<std::string, double> NameValues(const std::string& flag,
                                         const std::string& text) {
  std::map<std::string, double> values;
  for (const auto& item : SplitList(text)) {
    const size_t eq = item.find('=');
    char* end = nullptr;
    const double v = eq == std::string::npos
                         ? 0.0
                         : std::strtod(item.c_str() + eq + 1, &end);
    if (eq == std::string::npos || end == item.c_str() + eq + 1 || *end) {
      throw InputError("--" + flag + ": '" + item +
                       "' is not name=value (a number in SI units)");
    }
    values[item.substr(0, eq)] = v;
  }
  return values;
}

}  // namespace flightid::apps
