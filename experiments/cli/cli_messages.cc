#include "experiments/cli/cli_messages.h"

#include <cctype>

#include "geometry/util/nearest_name.h"
#include "geometry/util/options.h"

namespace twoview::cli {
namespace {

bool IsKeyChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.';
}

bool HasFlag(const CLI::App& command, const std::string& flag) {
  return command.get_option_no_throw(flag) != nullptr;
}

// Every long flag of `command`, with its dashes.
std::vector<std::string> Flags(const CLI::App& command) {
  std::vector<std::string> flags;
  for (const CLI::Option* o : command.get_options()) {
    for (const std::string& n : o->get_lnames()) flags.push_back("--" + n);
  }
  return flags;
}

}  // namespace

std::string FlagOfKey(const CLI::App& command, const std::string& key) {
  if (key.empty() || key.find('.') != std::string::npos) return "";
  const std::string flag = OptionFlag(key);
  if (HasFlag(command, flag)) return flag;
  // Image 0's camera is --camera, --intrinsics, ... (no 0).
  if (key.back() == '0' && HasFlag(command, flag.substr(0, flag.size() - 1)))
    return flag.substr(0, flag.size() - 1);
  return "";
}

std::string KeysToFlags(const std::string& message, const CLI::App& command) {
  std::string out;
  size_t lead = 0;
  while (lead < message.size() && IsKeyChar(message[lead])) ++lead;
  size_t i = 0;
  if (lead > 0 && lead < message.size() && (message[lead] == ':' || message[lead] == ' ')) {
    const std::string flag = FlagOfKey(command, message.substr(0, lead));
    if (!flag.empty()) {
      out = flag;
      i = lead;
    }
  }
  while (i < message.size()) {
    const size_t open = message.find('`', i);
    const size_t close = open == std::string::npos ? open : message.find('`', open + 1);
    if (close == std::string::npos) {
      out += message.substr(i);
      break;
    }
    out += message.substr(i, open - i);
    const std::string key = message.substr(open + 1, close - open - 1);
    const std::string flag = FlagOfKey(command, key);
    out += flag.empty() ? key : flag;
    i = close + 1;
  }
  return out;
}

std::string UnknownCommandMessage(const CLI::App& app, const std::string& word) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  for (const std::string& n : names)
    if (n == word) return "";
  std::string known;
  for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  const auto near = NearestName(word, names);
  return "unknown command '" + word + "' (" + (near ? "did you mean '" + *near + "'?; " : "") +
         "commands: " + known + ")";
}

std::string UnexpectedArgumentsMessage(const CLI::App& command,
                                       const std::vector<std::string>& extras) {
  const std::vector<std::string> flags = Flags(command);
  std::string unknown, values;
  for (const std::string& e : extras) {
    if (e.size() > 1 && e[0] == '-') {
      const std::string name = e.substr(0, e.find('='));
      unknown += (unknown.empty() ? "" : ", ") + ("'" + name + "'") + DidYouMean(name, flags);
    } else {
      values += (values.empty() ? "" : " ") + e;
    }
  }
  // The values after an unknown flag are most likely its own: name the flag alone then.
  if (!unknown.empty()) return command.get_name() + ": unknown option " + unknown;
  return command.get_name() + ": unexpected argument" +
         (values.find(' ') != std::string::npos ? "s" : "") + " '" + values + "'";
}

}  // namespace twoview::cli
