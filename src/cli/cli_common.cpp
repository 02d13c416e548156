#include "cli_common.h"

#include <CLI/CLI.hpp>
#include <charconv>
#include <exception>
#include <filesystem>
#include <iostream>

#include "concord/io/pcd.h"
#include "concord/io/scan_io.h"

namespace concord::cli {

int run_command_line(int argc, char** argv, std::initializer_list<AddCommand> commands) {
  CLI::App app{"concord: robust estimation by graph-theoretic outlier rejection (PCM)"};
  app.name("concord");
  app.require_subcommand(1);
  app.set_version_flag("--version", "concord 0.1.0");
  Action action;
  for (const AddCommand add : commands) add(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << " (run 'concord --help')\n";
    return kExitUsage;
  }
  if (!action) return report_error("no subcommand given (run 'concord --help')");
  try {
    return action();
  } catch (const std::exception& e) {
    return report_error(std::string("internal error: ") + e.what());
  }
}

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

Result<PointCloud> read_cloud_file(const std::string& path, bool drop_non_finite,
                                   const std::vector<std::string>& bin_fields) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".pcd") return io::read_pcd(path, {drop_non_finite});
  if (ext == ".csv") return io::read_csv_scan(path);
  return io::read_bin_scan(path, bin_fields.empty() ? io::kitti_bin_fields() : bin_fields);
}

bool parse_number(const std::string& text, double* value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end;
}

}  // namespace concord::cli
