// The one exception type for bad input: a file, option or value a user gave that cannot be
// used. Its message names the input first ("--pose a.json: ..."), and the CLI turns it (like
// every std::invalid_argument) into one line on stderr and exit code 2. Anything else that
// reaches the CLI is a bug and exits 1 ("internal error").
#pragma once

#include <stdexcept>
#include <string>

namespace twoview {

class InputError : public std::invalid_argument {
 public:
  // `input` names what was given (a path, an option, "--image0 a.png"); `problem` says what
  // is wrong with it.
  InputError(const std::string& input, const std::string& problem)
      : std::invalid_argument(input + ": " + problem), input_(input) {}
  const std::string& input() const { return input_; }

 private:
  std::string input_;
};

}  // namespace twoview
