#pragma once
// Loading driver params from YAML text in the driver tests.

#include <string>

#include "evrace/core/params.hpp"
#include "evrace/driver/driver_params.hpp"

namespace evrace::driver::test {

// The driver's params from the body of its ros__parameters map (indented 4 spaces).
inline DriverParams from_yaml(const std::string& body, const std::string& source = "test_driver.yaml") {
  core::ParamFile f = core::ParamFile::from_string("driver:\n  ros__parameters:\n" + body, "driver", source);
  return load_driver_params(f);
}

// The error message of loading body, or "" if it loaded.
inline std::string error_of(const std::string& body) {
  try {
    from_yaml(body);
  } catch (const core::ParamError& e) {
    return e.what();
  }
  return "";
}

}  // namespace evrace::driver::test
