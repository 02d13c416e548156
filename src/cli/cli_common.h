// Helpers shared by the `concord` subcommands: how results and errors reach the terminal.
// Only the CLI prints; the library reports through Status/Result.
#pragma once

#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include "concord/core/result.h"
#include "concord/geometry/point_cloud.h"
#include "concord/io/json.h"

namespace CLI {
class App;
}

namespace concord::cli {

// Exit codes: 0 success, 1 the command failed (bad input, I/O, ...), 2 bad command line.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

// What a subcommand runs once the command line has parsed.
using Action = std::function<int()>;

// Prints "error: <message>" as one line on stderr and returns kExitFailure.
int report_error(const std::string& message);
int report_error(const Status& status);
// Prints "warning: <message>" on stderr.
void report_warning(const std::string& message);
// Prints the object as one line of JSON on stdout.
void print_json(const io::Json& json);

// Each file src/cli/cmd_<name>.cpp registers one subcommand; the chosen one sets `action`.
void add_info_command(CLI::App& app, Action& action);
void add_clique_command(CLI::App& app, Action& action);
void add_bench_clique_command(CLI::App& app, Action& action);
void add_simulate_command(CLI::App& app, Action& action);
void add_eval_command(CLI::App& app, Action& action);
void add_register_command(CLI::App& app, Action& action);
void add_odometry_command(CLI::App& app, Action& action);
void add_compare_command(CLI::App& app, Action& action);
void add_sweep_command(CLI::App& app, Action& action);
void add_match_command(CLI::App& app, Action& action);
void add_bench_match_command(CLI::App& app, Action& action);
void add_posegraph_command(CLI::App& app, Action& action);
void add_import_command(CLI::App& app, Action& action);

// Parses the command line with the given subcommands, runs the chosen one and maps failures to
// exit codes (usage errors 2, failures and internal errors 1); --help and --version as CLI11
// prints them. Both the thin executable (main.cpp) and the full command line (full_cli.cpp).
using AddCommand = void (*)(CLI::App& app, Action& action);
int run_command_line(int argc, char** argv, std::initializer_list<AddCommand> commands);

// A cloud file by its extension: .pcd (NaN points dropped with `drop_non_finite`), .csv with a
// header, else binary float32 records of `bin_fields` (KITTI's x y z intensity when empty).
Result<PointCloud> read_cloud_file(const std::string& path, bool drop_non_finite,
                                   const std::vector<std::string>& bin_fields = {});

// The whole of `text` as a number (std::from_chars: no spaces, no trailing characters).
bool parse_number(const std::string& text, double* value);

// Segment lengths as JSON keys: "1", "10", "0.5".
std::string format_length(double length);

}  // namespace concord::cli
