#pragma once
/// @file status.hpp
#include <string>
#include <utility>

namespace gf {

/// The result of a node method. Errors carry a message; the runtime adds the node id and frame number.
class Status {
 public:
  enum class Code { Ok, Error, EndOfStream };
  Status() = default;
  static Status ok() { return {}; }
  static Status error(std::string message) { return Status(Code::Error, std::move(message)); }
  /// Returned by a source's process() when it has no more packets.
  static Status end_of_stream() { return Status(Code::EndOfStream, {}); }

  bool is_ok() const { return code_ == Code::Ok; }
  bool is_error() const { return code_ == Code::Error; }
  bool is_end_of_stream() const { return code_ == Code::EndOfStream; }
  Code code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  Status(Code c, std::string m) : code_(c), message_(std::move(m)) {}
  Code code_ = Code::Ok;
  std::string message_;
};

}  // namespace gf
