#pragma once
// The project's one error style.
//
//   Result<Scene> s = loadScene(dir);          // a value or the reason there is none
//   if (!s) return Status::fail(s.error());    // "problem.yaml: workspace.min: expected 3 numbers"
//   use(*s);
//
//   Status v = validate(params);               // nothing to return, only whether it is right
//   if (!v) report(v.error());
//
// An error message names what is wrong with its field path first ("nodes[3].frame ...",
// "parameters[2].value ..."), so a user can find it in the input. Functions that can fail on
// input return Result<T> or Status; ece::Error is thrown only where a return value cannot
// carry the failure (a constructor, a typed config getter deep in a call chain), and is
// caught at the boundary that turns it into a Result or an exit code.
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace ece {

// The one exception class, for the cases above. what() is the message, field path first.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Success, or a failure with its reason.
class [[nodiscard]] Status {
 public:
  static Status ok() { return Status(); }
  // An empty reason would read as success: it is replaced by "unspecified error".
  static Status fail(std::string why) { return Status(why.empty() ? "unspecified error" : std::move(why)); }
  explicit operator bool() const { return error_.empty(); }
  const std::string& error() const { return error_; }

 private:
  Status() = default;
  explicit Status(std::string why) : error_(std::move(why)) {}
  std::string error_;
};

// A value, or the reason there is none.
template <class T>
class [[nodiscard]] Result {
 public:
  static Result ok(T v) {
    Result r;
    r.value_.emplace(std::move(v));
    return r;
  }
  static Result fail(std::string why) {
    Result r;
    r.error_ = why.empty() ? "unspecified error" : std::move(why);
    return r;
  }
  // A failed Status carried over (a Status that is ok cannot become a Result without a value).
  static Result fail(const Status& s) { return fail(s.error()); }

  explicit operator bool() const { return value_.has_value(); }
  bool hasValue() const { return value_.has_value(); }
  const std::string& error() const { return error_; }
  Status status() const { return value_ ? Status::ok() : Status::fail(error_); }

  const T& operator*() const& { return *value_; }
  T& operator*() & { return *value_; }
  T&& operator*() && { return std::move(*value_); }
  const T* operator->() const { return &*value_; }
  T* operator->() { return &*value_; }
  // The value, or ece::Error with the reason (for callers that may not fail, e.g. tests
  // and loaders of shipped files).
  const T& value() const& {
    if (!value_) throw Error(error_);
    return *value_;
  }
  T&& value() && {
    if (!value_) throw Error(error_);
    return std::move(*value_);
  }

 private:
  Result() = default;
  std::optional<T> value_;
  std::string error_;
};

}  // namespace ece
