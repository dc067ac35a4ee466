// Gatun core: error reporting without exceptions crossing the API.
#pragma once
#include <string>
#include <utility>

namespace gatun {

enum class StatusCode {
  Ok = 0,
  InvalidArgument, // the caller's mesh or options cannot be coded (e.g. bad index)
  Unsupported,     // valid input the format cannot hold (e.g. too many points)
  Corrupt,         // the bytes are not a valid .gtn stream (bad magic, checksum, value)
  Truncated,       // the bytes end before the stream does
  IoError          // the file system said no
};

/// Outcome of a codec call. Messages are complete sentences meant for a user.
class Status {
public:
  Status() = default;
  Status(StatusCode code, std::string message) : Code(code), Message(std::move(message)) {}
  static Status ok() { return {}; }
  bool isOk() const { return Code == StatusCode::Ok; }
  explicit operator bool() const { return isOk(); }
  StatusCode code() const { return Code; }
  const std::string& message() const { return Message; }

private:
  StatusCode Code = StatusCode::Ok;
  std::string Message;
};

} // namespace gatun
