#pragma once
// Error types. Configuration and programming errors are exceptions that carry context (what is
// wrong, where, how to fix it); expected outcomes (timeouts, no improvement) are status values
// returned by the interfaces, never exceptions.
#include <stdexcept>
#include <string>

namespace reconplan {

/// Base of every reconplan exception. what() is one line a user can act on.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad configuration: unknown key, wrong type, value out of range. what() starts with file:line:col.
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// Bad input data: unreadable or invalid mesh, point cloud, raster, pose file.
class InputError : public Error {
 public:
  using Error::Error;
};

/// A plugin could not be found, loaded or constructed.
class PluginError : public Error {
 public:
  using Error::Error;
};

/// A device (GPU) problem: no device, driver too old, out of memory.
class DeviceError : public Error {
 public:
  using Error::Error;
};

}  // namespace reconplan
