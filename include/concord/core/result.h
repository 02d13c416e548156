// Status and Result<T>: how every concord function reports failure.
//
// The library never prints and never throws across its API for bad input: a function that can
// fail returns a Status (or a Result<T> holding either a value or a non-ok Status) whose message
// names what was wrong (file, line, parameter). Only the CLI turns a Status into text on stderr.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace concord {

enum class StatusCode {
  kOk,
  kInvalidArgument,         // a parameter or option is out of range or unknown
  kInvalidInput,            // input data is malformed (NaN, wrong sizes, bad file contents)
  kIoError,                 // a file could not be opened, read or written
  kTooFewCorrespondences,   // not enough data to estimate anything
  kDegenerate,              // the data do not constrain the estimate (all points equal, ...)
  kTimeLimit,               // a time limit was hit; the result holds the best answer so far
  kNotConverged,            // an iterative method stopped at its iteration limit
  kDiverged,                // an iterative method produced a non-finite or exploding estimate
  kCancelled,               // the caller asked a long run to stop (Ctrl-C); no result
  kInternal,                // a bug: an invariant of concord itself was broken
};

// Stable lower-case name ("ok", "invalid_argument", ...), used in JSON output.
std::string_view to_string(StatusCode code);

class Status {
 public:
  Status() = default;  // ok
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "invalid_input: scan.bin: record 12: x is NaN" (or "ok").
  std::string to_string() const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status ok_status() { return {}; }
inline Status invalid_argument(std::string message) {
  return {StatusCode::kInvalidArgument, std::move(message)};
}
inline Status invalid_input(std::string message) {
  return {StatusCode::kInvalidInput, std::move(message)};
}
inline Status io_error(std::string message) { return {StatusCode::kIoError, std::move(message)}; }

// Either a value or a non-ok Status. Accessing value() of an error is a programming error
// (asserted in debug builds); check ok() first.
template <class T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}              // NOLINT: implicit by design
  Result(Status status) : status_(std::move(status)) {}      // NOLINT: implicit by design

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }
  const T& value() const& { return *value_; }
  T& value() & { return *value_; }
  T&& value() && { return std::move(*value_); }
  const T* operator->() const { return &*value_; }
  T* operator->() { return &*value_; }
  const T& operator*() const& { return *value_; }
  T& operator*() & { return *value_; }

 private:
  std::optional<T> value_;
  Status status_;
};

}  // namespace concord
