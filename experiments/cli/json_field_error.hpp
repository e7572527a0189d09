// An input error located by the JSON pointer of the offending field.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace g4motion::cli {

/// pointer() is the JSON pointer of the field ("" for the whole document); what() is
/// "<pointer>: <message>".
class JsonFieldError : public std::runtime_error {
 public:
  JsonFieldError(std::string pointer, const std::string& message)
      : std::runtime_error((pointer.empty() ? std::string("(document)") : pointer) + ": " + message),
        pointer_(std::move(pointer)),
        message_(message) {}
  const std::string& pointer() const noexcept { return pointer_; }
  const std::string& message() const noexcept { return message_; }

 private:
  std::string pointer_;
  std::string message_;
};

}  // namespace g4motion::cli
