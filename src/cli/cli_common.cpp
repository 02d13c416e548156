#include "cli_common.h"

#include <charconv>
#include <iostream>

namespace concord::cli {

int report_error(const std::string& message) {
  std::string line = message;
  for (char& c : line) {
    if (c == '\n') c = ' ';
  }
  std::cerr << "error: " << line << '\n';
  return kExitFailure;
}

int report_error(const Status& status) { return report_error(status.message()); }

void report_warning(const std::string& message) { std::cerr << "warning: " << message << '\n'; }

void print_json(const io::Json& json) { std::cout << json.dump() << '\n'; }

bool parse_number(const std::string& text, double* value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end;
}

}  // namespace concord::cli
