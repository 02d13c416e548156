// A plain-text table for terminal output: columns sized to their widest cell, text columns
// left-aligned and numeric ones right-aligned.
#pragma once

#include <string>
#include <vector>

namespace concord::cli {

class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void add_row(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  std::string to_string() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

// Fixed-point text with `digits` decimals ("0.012").
std::string fixed(double value, int digits);
// fixed(), or "-" for a value that is not defined (an RPE length no segment reaches).
std::string fixed_if(bool defined, double value, int digits);

}  // namespace concord::cli
