// A request the studio refuses with an HTTP status other than 400 (403 outside the project or a
// foreign origin, 404 no such file, 409 the file exists, 413 too large). Bad input that the
// library refuses (facies::Error) is a 400.
#pragma once

#include <stdexcept>
#include <string>

namespace facies::studio {

class HttpError : public std::runtime_error {
 public:
  HttpError(int status, const std::string& message)
      : std::runtime_error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

}  // namespace facies::studio
