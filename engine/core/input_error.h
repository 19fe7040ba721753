// InputError: a user's mistake in a campaign file or on the command line. Its message is one line
// naming the file, the key and the reason; the CLI prints it and exits with status 2.
#pragma once

#include <stdexcept>
#include <string>

namespace esv {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string key, std::string reason)
      : std::runtime_error(format(file, key, reason)),
        file_(std::move(file)),
        key_(std::move(key)),
        reason_(std::move(reason)) {}

  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  static std::string format(const std::string& file, const std::string& key,
                            const std::string& reason) {
    std::string s = file.empty() ? std::string("<input>") : file;
    if (!key.empty()) s += ": " + key;
    return s + ": " + reason;
  }
  std::string file_, key_, reason_;
};

}  // namespace esv
